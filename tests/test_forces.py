"""Body force from the surface stress (sphsolver.numerics.forces, paper eqs. 39-41).

Exactness on fields the discretisation must reproduce (on the initial lattice
of the moving-square scene, dx = 1/8):

* surface elements: every face of the square integrates to its length and the
  closed sum of n ds vanishes, so a uniform pressure exerts no force;
* hydrostatic pressure p = rho g x with the body force g (the wall pressure
  condition, eq. 37, extrapolates along g exactly): F = -rho g V_body;
* any linear pressure field with the "linear" (moving least squares) option;
* linear shear u = gamma (y - 3) above the top face: du/dy = gamma exactly
  (corrected one-sided gradient), traction mu gamma;
* linear normal velocity v = beta (y - 3) above the top face: the bulk
  stress (bulk viscosity zeta) at an element is rho0 zeta times the Shepard
  mean of the solver's div V^n, beta away from the first fluid row;
* a fluid at rest at t = 0 exerts no force;
* a square moving steadily through a viscous fluid (Re = 10) has a positive
  pressure drag and a positive viscous drag.
"""

import numpy as np
import pytest

from sphsolver.numerics import forces
from sphsolver.numerics.kernel import wendland_w
from sphsolver.numerics.motion import Translation
from sphsolver.numerics.simulation import Simulation
from sphsolver.scenes.moving_square import moving_square, square_vertices


@pytest.fixture(scope="module")
def setup():
    sc = moving_square(re=150, particles=3000, c0=20.0)
    sim = Simulation(sc)
    surf = forces.polygon_surface(square_vertices(), sc.dx)
    return sc, sim, surf


def test_surface_elements(setup):
    sc, _, surf = setup
    assert surf.ds.sum() == pytest.approx(4.0, rel=1e-12)
    assert abs(np.sum(surf.nx * surf.ds)) < 1e-12 and abs(np.sum(surf.ny * surf.ds)) < 1e-12
    for nx, ny in ((1, 0), (-1, 0), (0, 1), (0, -1)):
        face = (np.abs(surf.nx - nx) < 1e-12) & (np.abs(surf.ny - ny) < 1e-12)
        assert surf.ds[face].sum() == pytest.approx(1.0, rel=1e-12)


def test_rest_gives_zero(setup):
    _, sim, surf = setup
    f = forces.body_force(sim, "square", surf)
    assert (f.fx, f.fy) == (0.0, 0.0)
    assert forces.drag_coefficients(f) == (0.0, 0.0, 0.0)


def test_hydrostatic_pressure_exact(setup):
    sc, sim, surf = setup
    nf = sim.nf
    saved_g, saved_p = sc.g, sim.s.p.copy()
    try:
        G = 0.7
        sc.g = (G, 0.0)
        sim.s.p[:nf] = sc.rho0 * G * sim.s.x[:nf]
        for mode in ("shepard", "linear"):
            f = forces.body_force(sim, "square", surf, pressure=mode)
            assert f.fx_p == pytest.approx(-sc.rho0 * G * 1.0, rel=1e-10)
            assert abs(f.fy_p) < 1e-10
    finally:
        sc.g = saved_g
        sim.s.p[:] = saved_p


def test_linear_pressure_exact_with_mls(setup):
    sc, sim, surf = setup
    nf = sim.nf
    saved = sim.s.p.copy()
    try:
        sim.s.p[:nf] = 0.7 * sim.s.x[:nf] + 0.3 * sim.s.y[:nf] + 5.0
        f = forces.body_force(sim, "square", surf, pressure="linear")
        assert f.fx_p == pytest.approx(-0.7, rel=1e-9)
        assert f.fy_p == pytest.approx(-0.3, rel=1e-9)
    finally:
        sim.s.p[:] = saved


def test_linear_shear_exact(setup):
    sc, sim, surf = setup
    nf = sim.nf
    saved = sim.s.u.copy()
    try:
        gamma = 2.0
        sim.s.u[:nf] = gamma * (sim.s.y[:nf] - 3.0)
        f = forces.body_force(sim, "square", surf, elements=True)
        el = f.elements
        top = (np.abs(el["y"] - 3.0) < 1e-12) & (el["ny"] > 0.5) & (el["x"] > 1.0) & (el["x"] < 2.0)
        assert top.sum() >= 5
        np.testing.assert_allclose(el["grad_u"][top, 1], gamma, rtol=1e-10)
        np.testing.assert_allclose(el["traction_v"][top, 0], sc.rho0 * sc.nu * gamma, rtol=1e-10)
    finally:
        sim.s.u[:] = saved


def test_bulk_stress_is_the_shepard_mean_of_the_solvers_divergence():
    """One tiny step of v = beta (y - 3), then the top face's middle elements.

    The solver's div V^n (Simulation.velocity_divergence) is beta to round-off
    from the second fluid row on; on the first row it is 0.954 beta at 3,000,
    12,000 and 48,000 particles alike (measured): the no-slip wall values of
    eq. 36 are not a linear extrapolation.  The element's bulk stress must be
    rho0 zeta times the Shepard mean of exactly those values over the fluid it
    sees, and add rho0 zeta div V n to the pressure traction.
    """
    sc = moving_square(re=150, particles=3000, c0=20.0)
    sim = Simulation(sc)
    surf = forces.polygon_surface(square_vertices(), sc.dx)
    beta, zeta = 0.8, 0.05
    nf = sim.nf
    sim.s.v[:nf] = beta * (sim.s.y[:nf] - 3.0)
    sim.step(dt=1e-9)
    x, y, div = sim.s.x[:nf], sim.s.y[:nf], sim.velocity_divergence()
    inner = (np.abs(x - 1.5) < 0.5) & (y > 3.0 + 1.5 * sc.dx) & (y < 3.0 + sc.h)
    np.testing.assert_allclose(div[inner], beta, rtol=1e-9)
    with_bulk = forces.body_force(sim, "square", surf, elements=True, bulk_viscosity=zeta)
    without = forces.body_force(sim, "square", surf, elements=True)   # the run's zeta: 0
    el = with_bulk.elements
    mid = np.nonzero((np.abs(el["y"] - 3.0) < 1e-12) & (el["ny"] > 0.5)
                     & (np.abs(el["x"] - 1.5) < 0.2))[0]
    assert mid.size >= 3
    for e in mid:
        r = np.hypot(x - el["x"][e], y - el["y"][e])
        seen = (r < sc.h) & ((y - el["y"][e]) > -0.2 * sc.h)
        w = np.array([wendland_w(q, sc.h) for q in r[seen]])
        shepard = np.sum(w * div[seen]) / np.sum(w)
        assert el["p_bulk"][e] == pytest.approx(sc.rho0 * zeta * shepard, rel=1e-12)
        assert 0.95 * beta < shepard < beta
    assert np.all(without.elements["p_bulk"] == 0.0)
    np.testing.assert_array_equal(el["p"], without.elements["p"])
    extra = el["traction_p"][:, 1] - without.elements["traction_p"][:, 1]
    np.testing.assert_allclose(extra[mid], el["p_bulk"][mid], rtol=1e-12)
    assert with_bulk.fy_b == pytest.approx(np.sum(el["p_bulk"] * el["ny"] * el["ds"]), rel=1e-12)
    assert with_bulk.fy_p - without.fy_p == pytest.approx(with_bulk.fy_b, rel=1e-9)
    assert without.fx_b == without.fy_b == 0.0


def test_steady_motion_low_re_positive_drag():
    """Square at U = 1 after a smooth 0.3 s ramp, Re = 10: pressure and viscous drag > 0."""
    sc = moving_square(re=10, particles=2000, c0=20.0)
    t = np.linspace(0.0, 0.3, 31)
    u = 0.5 * (1.0 - np.cos(np.pi * t / 0.3))
    sq = sc.bodies[1]
    sq.motion = Translation(t=np.append(t, 5.0), u=np.append(u, 1.0), v=np.zeros(32),
                            centre=sq.motion.centre)
    sim = Simulation(sc)
    surf = forces.polygon_surface(square_vertices(), sc.dx)
    cps, cvs = [], []
    while sim.t < 1.2:
        sim.step()
        if sim.t > 0.8:
            cp, cv, _ = forces.drag_coefficients(forces.body_force(sim, 1, surf))
            cps.append(cp)
            cvs.append(cv)
    assert np.mean(cps) > 0.5      # the pressure part of C_D at Re = 10 is O(1-3)
    assert np.mean(cvs) > 0.2      # and the viscous part is a sizeable fraction of it


def test_scene_layout():
    """Lattice fluid tiling the 49 m^2 exactly, >= dx/2 from every wall; body rows and normals."""
    from sphsolver.scenes.moving_square import pulse_velocity
    sc = moving_square(re=150, particles=20000)
    dx = sc.dx
    assert dx == pytest.approx(0.05)
    assert sc.n_fluid == 19600 == round(49.0 / dx ** 2)
    x, y = sc.fluid_x, sc.fluid_y
    assert np.min(np.minimum.reduce([x, 10 - x, y, 5 - y])) == pytest.approx(dx / 2)
    qx = np.maximum(np.maximum(1.0 - x, x - 2.0), 0.0)
    qy = np.maximum(np.maximum(2.0 - y, y - 3.0), 0.0)
    assert np.min(np.hypot(qx, qy)) >= dx / 2 * (1 - 1e-9)
    box, sq = sc.bodies
    assert sq.force and not box.force
    b = sq.boundary
    assert set(np.round(b.depth / dx, 9)) == {0.0, 1.0, 2.0}
    # every square particle lies inside the square, normals point out of it
    assert np.all((b.x >= 1 - 1e-12) & (b.x <= 2 + 1e-12) & (b.y >= 2 - 1e-12) & (b.y <= 3 + 1e-12))
    assert np.all((b.x - 1.5) * b.nx + (b.y - 2.5) * b.ny > 0)
    # box particles on or outside the box, normals into it
    bb = box.boundary
    outside = (bb.x <= 1e-12) | (bb.x >= 10 - 1e-12) | (bb.y <= 1e-12) | (bb.y >= 5 - 1e-12)
    assert np.all(outside)
    assert np.all((5.0 - bb.x) * bb.nx + (2.5 - bb.y) * bb.ny > 0)
    # motion: the benchmark's Gaussian pulse
    m = sq.motion
    assert m.state(0.0)[2] == pytest.approx(0.0, abs=1e-12)
    assert pulse_velocity(0.856) == pytest.approx(0.99, abs=1e-3)
    assert m.state(8.0)[2] == pytest.approx(0.999899, abs=1e-5)
    assert m.state(8.0)[0] == pytest.approx(8.97355, abs=1e-3)   # Motion_Body.dat x(8) = 8.9736


# ------------------------------------------------------------ pairwise force
def test_pairwise_force_of_a_uniform_pressure_is_zero(setup):
    """A uniform pressure above p0 on a closed, symmetric body: no net force (the
    opposite faces' pair sums cancel to round-off), and none at rest."""
    sc, sim, _ = setup
    assert forces.pairwise_force(sim, "square").fx == 0.0
    saved = sim.s.p.copy()
    try:
        sim.s.p[:sim.nf] = sc.p0 + 1.0
        f = forces.pairwise_force(sim, "square")
        assert abs(f.fx_p) < 1e-9 and abs(f.fy_p) < 1e-9
    finally:
        sim.s.p[:] = saved


def test_pairwise_force_against_exact_fields(setup):
    """The pair sums on the fields the surface integral gets exactly (above), at
    dx = 1/8: within the few per cent their kernel truncation leaves (measured:
    4.6, 9.7 and 6.5 % here; 3.3, 5.7 and 1.6 % at dx = 1/16)."""
    sc, sim, _ = setup
    nf = sim.nf
    square = sc.bodies[[b.name for b in sc.bodies].index("square")].boundary
    saved_p, saved_u, saved_g = sim.s.p.copy(), sim.s.u.copy(), sc.g
    try:
        sim.s.p[:nf] = sc.p0 + 1.0 * (sim.s.x[:nf] > square.x.max())   # unit p on the back face
        assert forces.pairwise_force(sim, "square").fx_p == pytest.approx(-1.0, rel=0.06)
        G = 0.7
        sc.g = (G, 0.0)
        sim.s.p[:nf] = sc.p0 + sc.rho0 * G * sim.s.x[:nf]
        f = forces.pairwise_force(sim, "square")
        assert f.fx_p == pytest.approx(-sc.rho0 * G * 1.0, rel=0.12)
        assert abs(f.fy_p) < 1e-10
        sc.g = (0.0, 0.0)
        sim.s.p[:nf] = sc.p0
        gamma = 2.0
        sim.s.u[:nf] = gamma * (sim.s.y[:nf] - 3.0) * (sim.s.y[:nf] > 3.0)
        f = forces.pairwise_force(sim, "square")
        assert f.fx_v == pytest.approx(sc.rho0 * sc.nu * gamma * 1.0, rel=0.08)
    finally:
        sim.s.p[:], sim.s.u[:], sc.g = saved_p, saved_u, saved_g
