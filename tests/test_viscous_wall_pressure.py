"""The wall pressure with the viscous stress (SolverOptions.viscous_wall_pressure).

At a no-slip wall the momentum equation gives grad p = rho (g - a) + mu lap u;
eq. 37 as printed keeps the first term only.  With the option the wall and
ghost pressures (boundaries.boundary_pressure) and the surface pressure of the
force (forces.body_force) extrapolate along both.  Exact properties, on the
initial lattice of the moving-square scene (dx = 1/8):

* a linear pressure p = G . r balanced by a uniform viscous acceleration
  nu lap u = G / rho (plane Poiseuille's balance) is continued to every wall and
  ghost particle exactly, and the surface force is -G times the body's area, as
  the hydrostatic case with g is; eq. 37 without the term misses both;
* zero viscous acceleration gives eq. 37's values bit for bit, and the option
  off leaves the solver unchanged (the 200-step regression test);
* a checkpoint carries the last step's nu lap u, so a resumed run continues
  bit for bit, and one made without the option is refused; the cell
  re-ordering permutes it with the particles.
"""

import numpy as np
import pytest

from sphsolver.numerics import forces, schemes
from sphsolver.numerics.options import SolverOptions
from sphsolver.numerics.simulation import Simulation
from sphsolver.scenes.moving_square import moving_square, square_vertices

G = np.array([0.7, -0.3])


def _sim(on=True):
    sc = moving_square(re=50, particles=3000, c0=20.0)
    return Simulation(sc, SolverOptions(viscous_wall_pressure=on))


def _linear_balance(sim):
    """p = p0 + G . r in the fluid, nu lap u = G / rho (the option's own arrays)."""
    s, nf = sim.s, sim.nf
    s.p[:nf] = sim.scene.p0 + G[0] * s.x[:nf] + G[1] * s.y[:nf]
    n = s.x.size
    accel = (np.full(n, G[0] / sim.scene.rho0), np.full(n, G[1] / sim.scene.rho0))
    accel[0][nf:] = accel[1][nf:] = 0.0
    return accel


def test_linear_pressure_continued_exactly_to_the_ghosts():
    sim = _sim()
    accel = _linear_balance(sim)
    ctx = sim._context()
    nf = sim.nf
    exact = sim.scene.p0 + G[0] * sim.s.x[nf:] + G[1] * sim.s.y[nf:]
    seen = np.diff(ctx.nl.start)[nf:] > 0          # boundary particles with fluid in range
    assert seen.sum() > 500
    p = sim.s.p.copy()
    schemes._boundary_pressure(ctx, p, sim.s.rho, accel)
    np.testing.assert_allclose(p[nf:][seen], exact[seen], rtol=0, atol=1e-12)
    # eq. 37 as printed (no viscous term) misses it by O(G h)
    p37 = sim.s.p.copy()
    schemes._boundary_pressure(ctx, p37, sim.s.rho, schemes._NO_ACCEL)
    assert np.max(np.abs(p37[nf:][seen] - exact[seen])) > 0.05 * np.hypot(*G) * sim.scene.dx


def test_zero_viscous_acceleration_is_eq37_bit_for_bit():
    on, off = _sim(), _sim(on=False)
    for sim in (on, off):
        _linear_balance(sim)
    n = on.s.x.size
    a, b = on.s.p.copy(), off.s.p.copy()
    schemes._boundary_pressure(on._context(), a, on.s.rho, (np.zeros(n), np.zeros(n)))
    ctx_off = off._context()
    assert ctx_off.wall_accel is None            # the option off: eq. 37's own branch
    schemes._boundary_pressure(ctx_off, b, off.s.rho)
    assert np.array_equal(a, b)


def test_reordering_keeps_each_particles_viscous_acceleration():
    """The cell re-ordering (every reorder_every steps) permutes the lagged
    nu lap u with the particles: after it, entry i still belongs to ids[i]."""
    sim = _sim()
    s, nf = sim.s, sim.nf
    rev = np.arange(nf)[::-1]                    # an order the re-ordering must undo
    for k in ("x", "y", "u", "v", "rho", "p", "m"):
        getattr(s, k)[:nf] = getattr(s, k)[:nf][rev]
    sim.ids = sim.ids[rev]
    sim.wall_accel[0][:nf] = sim.ids
    sim.wall_accel[1][:nf] = -sim.ids
    sim._reorder()
    assert not np.array_equal(sim.ids, rev)      # it did permute
    np.testing.assert_array_equal(sim.wall_accel[0][:nf], sim.ids)
    np.testing.assert_array_equal(sim.wall_accel[1][:nf], -sim.ids)
    assert np.all(sim.wall_accel[0][nf:] == 0.0)


def test_surface_force_of_the_balanced_linear_pressure():
    sim = _sim()
    sim.wall_accel = _linear_balance(sim)
    surf = forces.polygon_surface(square_vertices(), sim.scene.dx)
    f = forces.body_force(sim, "square", surf)
    # the unit square's area times -grad p, as for hydrostatic pressure
    assert f.fx_p == pytest.approx(-G[0], rel=1e-10)
    assert f.fy_p == pytest.approx(-G[1], rel=1e-10)
    sim.wall_accel = None        # eq. 37 as printed extrapolates the fluid pressure flat
    f37 = forces.body_force(sim, "square", surf)
    assert abs(f37.fx_p + G[0]) > 1e-3


def test_checkpoint_carries_the_viscous_acceleration():
    a = _sim()
    for _ in range(5):
        a.step()
    assert np.any(a.wall_accel[0][:a.nf] != 0.0)
    b = _sim()
    b.restore(a.checkpoint())
    for sim in (a, b):
        sim.step()
    for k in ("x", "y", "u", "v", "p", "rho"):
        assert np.array_equal(getattr(a.s, k), getattr(b.s, k)), k


def test_restore_refuses_a_checkpoint_without_it():
    d = _sim(on=False).checkpoint()
    with pytest.raises(ValueError, match="checkpoint has no wall_accel"):
        _sim().restore(d)


def test_option_must_be_a_boolean():
    with pytest.raises(ValueError, match="viscous_wall_pressure: must be true or false"):
        SolverOptions(viscous_wall_pressure="yes").validate()
