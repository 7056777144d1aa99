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
  bit for bit.
"""

import numpy as np
import pytest

from sphsolver import forces, schemes
from sphsolver.options import SolverOptions
from sphsolver.scenes.moving_square import moving_square, square_vertices
from sphsolver.simulation import Simulation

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
    schemes._boundary_pressure(ctx, p37, sim.s.rho, None)
    assert np.max(np.abs(p37[nf:][seen] - exact[seen])) > 0.05 * np.hypot(*G) * sim.scene.dx


def test_zero_viscous_acceleration_is_eq37_bit_for_bit():
    sim = _sim()
    _linear_balance(sim)
    ctx = sim._context()
    n = sim.s.x.size
    a, b = sim.s.p.copy(), sim.s.p.copy()
    schemes._boundary_pressure(ctx, a, sim.s.rho, (np.zeros(n), np.zeros(n)))
    schemes._boundary_pressure(ctx, b, sim.s.rho, None)
    assert np.array_equal(a, b)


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


def test_option_must_be_a_boolean():
    with pytest.raises(ValueError, match="viscous_wall_pressure: must be true or false"):
        SolverOptions(viscous_wall_pressure="yes").validate()
