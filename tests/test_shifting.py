"""Particle shifting (sphsolver.numerics.shifting): the paper's form and the fickian form.

Exact properties: the fickian shift per unit time does not depend on dt, the
concentration gradient vanishes on a uniform lattice (by symmetry), and a
particle pushed towards a neighbour is shifted back.
"""

import numpy as np
import pytest

from sphsolver.numerics.options import SHIFTING_FORMS, SolverOptions
from sphsolver.numerics.simulation import Simulation
from sphsolver.scenes.taylor_green import taylor_green


def _scene(n=16):
    """The Taylor-Green lattice at uniform pressure (so uniform density and volume)."""
    sc = taylor_green(n, Re=100.0)
    sc.fluid_p[:] = 0.0
    return sc


def _sim(form, n=16, perturb=0.0, seed=3):
    sc = _scene(n)
    if perturb:
        rng = np.random.default_rng(seed)
        sc.fluid_x[:] = (sc.fluid_x + perturb * sc.dx * rng.uniform(-1, 1, sc.fluid_x.size)) % 1.0
        sc.fluid_y[:] = (sc.fluid_y + perturb * sc.dx * rng.uniform(-1, 1, sc.fluid_y.size)) % 1.0
    return Simulation(sc, SolverOptions(shifting_form=form))


def _shift(sim, dt):
    ctx = sim._context()
    nf = sim.nf
    return sim._shift(ctx, dt, sim.s.u[:nf], sim.s.v[:nf])


def test_fickian_shift_per_unit_time_does_not_depend_on_dt():
    sim = _sim("fickian", perturb=0.2)
    dt = 1e-4
    a, b = _shift(sim, dt), _shift(sim, 0.5 * dt)
    assert np.max(np.abs(a)) > 1e-3 * dt * sim.scene.h   # it does shift
    np.testing.assert_allclose(b / (0.5 * dt), a / dt, rtol=1e-14, atol=0.0)


def test_paper_shift_is_per_step():
    """The paper's eps R_i is the same for any dt: per unit time it grows as 1/dt."""
    sim = _sim("paper", perturb=0.2)
    a, b = _shift(sim, 1e-4), _shift(sim, 5e-5)
    assert np.max(np.abs(a)) > 0.0
    np.testing.assert_array_equal(a, b)


def test_fickian_shift_vanishes_on_a_uniform_lattice():
    sim = _sim("fickian")
    dr = _shift(sim, 1e-3)
    assert np.max(np.abs(dr)) < 1e-12 * sim.scene.dx


def test_fickian_shift_pushes_a_crowded_particle_back():
    """Particle i moved 0.2 dx towards its +x neighbour is shifted in -x, its neighbour in +x."""
    sc = _scene(16)
    n = 16
    i = 5 * n + 5                       # row 5, column 5; its +x neighbour is i + 1
    sc.fluid_x[i] += 0.2 * sc.dx
    sim = Simulation(sc, SolverOptions(shifting_form="fickian"))
    dr = _shift(sim, 1e-3)
    assert dr[i, 0] < 0.0 < dr[i + 1, 0]
    assert abs(dr[i, 1]) < 1e-9 * abs(dr[i, 0])          # symmetric in y


def test_unknown_shifting_form_names_the_allowed_values():
    with pytest.raises(ValueError, match="shifting_form: unknown value 'fick'; allowed: "
                       + ", ".join(SHIFTING_FORMS)):
        SolverOptions(shifting_form="fick").validate()
