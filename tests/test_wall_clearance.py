"""No-penetration wall condition (boundaries.wall_clearance, SolverOptions.wall_clearance).

Exact properties of the displacement limit on a flat wall, and a particle
thrown at a wall in a closed box: without the limit it goes behind the wall
row and the watchdog stops the run; with it, it never comes closer than the
clearance.
"""

import numpy as np
import pytest

from sphsolver.numerics import neighbours
from sphsolver.numerics.boundaries import wall_clearance
from sphsolver.numerics.simulation import Simulation, SimulationDiverged, SolverOptions
from sphsolver.scenes.diffusion_box import diffusion_box

DX = 0.1
H = 2.5 * DX
DMIN = 0.25 * DX


def _plate(fluid, wall_v=0.0):
    """A wall along y = 0 (normal +y, wall row and two ghost rows) and fluid points."""
    xs = np.arange(-10, 11) * DX
    bx = np.tile(xs, 3)
    by = np.repeat([0.0, -DX, -2 * DX], xs.size)
    depth = np.repeat([0.0, DX, 2 * DX], xs.size)
    fx, fy = np.array(fluid, float).T
    x = np.concatenate([fx, bx])
    y = np.concatenate([fy, by])
    nf = fx.size
    nbnd = bx.size
    bnx, bny = np.zeros(nbnd), np.ones(nbnd)
    nl = neighbours.build(x, y, H, (-2.0, -1.0), (2.0, 1.0), nfluid=nf, bnx=bnx, bny=bny,
                          bdepth=depth)
    return nf, nl, bnx, bny, depth, np.zeros(nbnd), np.full(nbnd, wall_v)


def _limit(fluid, u, v, dt, wall_v=0.0):
    nf, nl, bnx, bny, depth, ub, vb = _plate(fluid, wall_v)
    return wall_clearance(nf, nl.start, nl.j, nl.rx, nl.ry, nl.r, bnx, bny, depth, ub, vb,
                          np.asarray(u, float), np.asarray(v, float), dt, DMIN)


def test_an_approach_stops_at_the_clearance_and_nothing_else_moves():
    U, dt = 1.0, 0.5 * DX          # dt U = dx / 2
    fluid = [(0.0, 0.3 * DX),      # approaching: would end at -0.2 dx
             (0.2, 0.6 * DX),      # moving along the wall
             (0.4, 0.3 * DX),      # moving away
             (0.6, 0.1 * DX),      # already below the clearance, approaching
             (-0.4, 0.5 * DX)]     # approaching, but stays above it
    u = [0.0, U, 0.0, 0.0, 0.0]
    v = [-U, 0.0, U, -U, -0.2 * U]
    dx, dy, acted = _limit(fluid, u, v, dt)
    new_y = np.array(fluid)[:, 1] + dt * np.array(v) + dy
    assert acted == 2
    np.testing.assert_array_equal(dx, 0.0)
    assert new_y[0] == pytest.approx(DMIN, rel=1e-12)
    assert new_y[3] == pytest.approx(0.1 * DX, rel=1e-12)      # stops, is not pushed out
    np.testing.assert_array_equal(dy[[1, 2, 4]], 0.0)


def test_a_moving_wall_carries_the_particle_at_the_clearance():
    """Fluid at rest, wall moving into it: the relative approach is what is limited."""
    U, dt = 1.0, 0.5 * DX
    y0 = 0.3 * DX
    dx, dy, acted = _limit([(0.0, y0)], [0.0], [0.0], dt, wall_v=U)
    assert acted == 1
    # height over the moved wall (at dt U) is the clearance
    assert y0 + dy[0] - dt * U == pytest.approx(DMIN, rel=1e-12)


def _thrown(clearance, steps=40, speed=3.0):
    sc = diffusion_box(n=20, nu=0.01, c0=10.0)
    i = int(np.argmin(np.hypot(sc.fluid_x - 0.5, sc.fluid_y)))   # first row, bottom wall
    sc.fluid_v[i] = -speed                                      # 0.3 c0 into the wall
    sim = Simulation(sc, SolverOptions(shifting=0.0, wall_clearance=clearance,
                                       max_density_error=0.5))
    lowest = np.inf
    for _ in range(steps):
        sim.step()
        lowest = min(lowest, float(sim.s.y[np.flatnonzero(sim.ids == i)[0]]) / sc.dx)
    return lowest, sim


def test_a_particle_thrown_at_a_wall_stays_in_front_of_it():
    with pytest.raises(SimulationDiverged, match="crossed a wall"):
        _thrown(0.0)
    lowest, sim = _thrown(0.25)
    assert lowest == pytest.approx(0.25, rel=1e-9)
    assert sim.clearance_acted > 0


def test_wall_clearance_is_off_by_default_and_checked():
    assert SolverOptions().wall_clearance == 0.0
    with pytest.raises(ValueError, match="wall_clearance"):
        SolverOptions(wall_clearance=0.5).validate()
