"""The Runge-Kutta-Chebyshev viscous step (sphsolver.numerics.viscous, SolverOptions(viscous="rkc")).

Its polynomial (exact properties), the stage recurrence against it, one
stage against the fused pass's Laplacian, the bound on the spectral radius
against the assembled Laplacian (its norm and eigs), the analytical start-up
flows at 10 and 100 times the explicit step, and a resume that continues bit
for bit.  Spin-up and Taylor-Couette at low Re with the acoustic step run for
both steps in tests/test_implicit_viscous.py.  The start-up errors are in the
README ("Runge-Kutta-Chebyshev stages") beside the implicit step's.
"""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from sphsolver.numerics import viscous
from sphsolver.numerics.simulation import Simulation, SolverOptions
from sphsolver.scenes.channel import channel
from test_implicit_viscous import F, L, NU, U0, _channel_errors, _context_after


def _R(s, z, damping=None):
    """R_s(z) = T_s(w0 + w1 z) / T_s(w0), by the Chebyshev recurrence."""
    w0, w1, T = viscous.chebyshev_coefficients(s, damping)
    x = w0 + w1 * np.asarray(z, float)
    a, b = np.ones_like(x), x
    for _ in range(2, s + 1):
        a, b = b, 2.0 * x * b - a
    return (b if s >= 1 else a) / T[s]


@pytest.mark.parametrize("s", [1, 2, 3, 5, 10, 20])
def test_polynomial_is_first_order_and_stable_on_its_interval(s):
    beta = viscous.stability_interval(s)
    z = np.linspace(-beta, 0.0, 4001)
    assert np.max(np.abs(_R(s, z))) <= 1.0 + 1e-12
    # with the damping that damping_for spends the slack on: still stable, and the
    # stiff part of the interval damped by 1 / T_s(w0)
    eps = viscous.damping_for(s, 0.8 * beta)
    beta_e = viscous.stability_interval(s, eps)
    assert eps >= viscous.RKC_DAMPING and beta_e >= 0.8 * beta * (1 - 1e-12)
    w0, _, T = viscous.chebyshev_coefficients(s, eps)
    ze = np.linspace(-beta_e, -0.5 * beta_e, 2001)
    assert np.max(np.abs(_R(s, ze, eps))) <= 1.0 / T[s] + 1e-12
    h = 1e-6
    assert abs((_R(s, h) - _R(s, -h)) / (2 * h) - 1.0) < 1e-6      # R'(0) = 1
    assert abs(_R(s, -beta * 1.05)) > 1.0                           # and not beyond it
    # damping eps -> 0 gives the undamped Chebyshev interval 2 s^2
    assert abs(viscous.stability_interval(s, 1e-9) - 2.0 * s * s) < 1e-5 * s * s


def test_stage_count_is_the_fewest_that_covers():
    for z in (0.5, 1.9, 2.5, 12.6, 15.7, 126.0, 1e4):
        s = viscous.stages_for(z)
        assert viscous.stability_interval(s) >= z
        assert s == 1 or viscous.stability_interval(s - 1) < z


@pytest.mark.parametrize("s, damping", [(1, None), (2, None), (4, None), (9, None),
                                        (3, 0.7), (9, 1.0)])
def test_stages_apply_the_polynomial(s, damping):
    """For dy/dt = lambda y the recurrence returns R_s(dt lambda) y0, to round-off, at the
    default damping and at the larger ones damping_for picks."""
    lam = -np.array([0.0, 0.3, 2.0, 7.0, 0.9 * viscous.stability_interval(s, damping)])
    y0 = (np.ones_like(lam), np.full_like(lam, 2.0))
    f0 = (lam * y0[0], lam * y0[1])
    ys = viscous.chebyshev_stages(y0, f0, viscous.linear_stage(lambda y: (lam * y[0], lam * y[1])),
                                  1.0, s, damping)
    np.testing.assert_allclose(ys[0], _R(s, lam, damping), rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(ys[1], 2.0 * _R(s, lam, damping), rtol=1e-12, atol=1e-14)


def test_stage_count_refuses_a_non_finite_step():
    for z in (np.inf, np.nan, -1.0):
        with pytest.raises(ValueError, match="finite and >= 0"):
            viscous.stages_for(z)


def test_stage_is_the_fused_pass_laplacian():
    """A stage (pair coefficients stored by the fused pass, the walls and moving ghosts
    refilled from the stage's own velocity) equals the stage recurrence on the fused
    pass's Laplacian (eq. 8) of that velocity with its walls, to round-off, under a
    body force; the stored coefficients are laplacian_coefficients' bit for bit, and
    storing them leaves the pass's own results unchanged."""
    from dataclasses import replace

    from sphsolver.numerics import boundaries as bcs
    from sphsolver.numerics import operators as op
    from sphsolver.scenes.mixer import build_mixer
    sim = Simulation(build_mixer("circular", "counter", 3.94, particles=800, spin_up_rev=0.25),
                     SolverOptions(beta_t=0.4))
    ctx, s, nf = replace(_context_after(sim, 30), g=np.array([0.3, -0.2])), sim.s, sim.nf
    nl = ctx.nl
    none = np.empty((0, s.u.size))
    args = (nf, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy, ctx.V, ctx.B, ctx.Bh, ctx.E,
            np.stack((s.u, s.v, s.p)), s.m, s.rho, none)
    grad, lap, _ = op.gradient_laplacian(*args)
    a, rows = np.full(nl.start[nf], np.nan), np.full(nf, np.nan)
    grad_a, lap_a, _ = op.gradient_laplacian(*args, a, viscous.norm_weights(ctx), rows)
    assert np.array_equal(grad, grad_a) and np.array_equal(lap, lap_a)
    assert np.array_equal(a, viscous.pair_coefficients(ctx))
    assert np.all(np.isfinite(rows))
    # a stage mu Y1 + nu Y0 + c (g + nu L Y1) at a velocity Y1 that is not V^n
    cur = (0.7 * s.u[:nf] + 0.1 * np.max(np.abs(s.u)) * s.y[:nf] / np.max(np.abs(s.y)),
           -0.5 * s.v[:nf])
    prev = (0.5 * s.u[:nf], -0.25 * s.v[:nf])
    mu, nu_, c = 1.3, -0.3, 0.7 * sim.dt
    got = viscous.stage_operator(ctx, s, a)(cur, prev, mu, nu_, c)
    uf, vf = s.u.copy(), s.v.copy()
    uf[:nf], vf[:nf] = cur
    bcs.boundary_velocity(nf, nl.start, nl.j, nl.rx, nl.ry, nl.w, ctx.bnx, ctx.bny, ctx.bdepth,
                          ctx.bu, ctx.bv, ctx.bomega, uf, vf)
    assert np.max(np.abs(uf[nf:] - s.u[nf:])) > 0.01 * np.max(np.abs(s.u[nf:]))  # walls moved
    _, lap_cur, _ = op.gradient_laplacian(*args[:12], np.stack((uf, vf)), s.m, s.rho, none)
    for q in range(2):
        ref = mu * cur[q] + nu_ * prev[q] + c * (ctx.g[q] + ctx.nu * lap_cur[q])
        assert np.max(np.abs(got[q] - ref)) <= 1e-12 * np.max(np.abs(ref))
    with pytest.raises(ValueError, match="coefficients, weights and row_bounds must hold"):
        op.gradient_laplacian(*args, np.empty(3), viscous.norm_weights(ctx), rows)
    with pytest.raises(ValueError, match="all three or none"):
        op.gradient_laplacian(*args, a)


def _largest_eigenvalue(ctx, nf):
    A, _ = viscous.system_matrix(ctx, 1.0)          # A = I - L_eff
    lap = sp.identity(nf, format="csr") - A
    return lap, float(np.max(np.abs(spla.eigs(lap, k=3, which="LM", return_eigenvectors=False,
                                              tol=1e-8, maxiter=20000))))


@pytest.mark.parametrize("scene", ["channel", "mixer", "periodic"])
def test_norm_bound_covers_the_largest_eigenvalue(scene):
    """The stage count's bound (the fused pass's row bounds) is >= the exact
    ||L_eff||_inf of the assembled Laplacian with its walls (the triangle inequality
    it rests on), and so >= rho(L_eff) from eigs, at several steps; and not
    wasteful: measured 1.41-1.50 rho in these scenes (the channel's largest
    |lambda| dx^2 = 4.12); without walls (periodic Taylor-Green) it is the exact
    norm, 1.41 rho."""
    from dataclasses import replace

    from sphsolver.numerics import schemes
    if scene == "channel":
        sim = Simulation(channel(20, L=L, nu=NU, force=0.0, u_wall=U0), SolverOptions(shifting=0.0))
    elif scene == "periodic":      # no walls: the bound is the exact norm
        from sphsolver.scenes.taylor_green import taylor_green
        sim = Simulation(taylor_green(16), SolverOptions())
    else:
        from sphsolver.scenes.mixer import build_mixer
        sim = Simulation(build_mixer("circular", "co", 0.01, particles=800, spin_up_rev=0.25),
                         SolverOptions(beta_t=0.4, viscous="rkc"))
    for block in range(3):
        for _ in range(20):
            sim.step()
        ctx = replace(sim._context(), chebyshev=True)
        s = sim.s
        schemes._boundary_velocity(ctx, s.u, s.v)
        _, laps, _, (a, bound) = schemes._grad_lap(ctx, s, np.stack((s.u, s.v)), ())
        lap, top = _largest_eigenvalue(ctx, sim.nf)
        exact = float(np.max(np.abs(lap).sum(axis=1)))
        assert exact * (1 - 1e-12) <= bound <= (1 + 1e-12 if scene == "periodic" else 1.2) * exact
        assert top <= bound <= 1.6 * top
        # and the step takes the fewest stages that cover dt nu bound
        _, _, stages = viscous.rkc_update(ctx, s, sim.dt, laps, a, bound)
        assert stages == viscous.stages_for(sim.dt * ctx.nu * bound)
        assert stages == (2 if scene == "mixer" else 1)


# Measured errors at t = 0.02, 0.05, 0.1, 0.2, 1 s (% of the peak velocity):
#   Couette 10x     5.45 0.94 0.48 0.29 0.00     (backward Euler 3.6 at t = 0.02)
#   Poiseuille 10x  0.35 0.46 0.61 0.48 0.05     (backward Euler 1.1)
#   Poiseuille 100x 2.24 2.78 4.74 4.17 0.06     (backward Euler 6.0)
#   Couette 100x    34.0 12.3 5.70 3.25 0.06     (backward Euler 12.3 / 6.8 / 5.1 / 3.6)
# RKC is not L-stable: the one 0.02 s step from the Couette wall's impulsive
# start at 100x leaves its stiffest modes damped only by 1 / T_s(w0).  The
# bounds are the measured values plus 10 %.
@pytest.mark.parametrize("kind, factor, bounds", [
    ("couette", 10, (5.45, 0.94, 0.48, 0.29, 0.01)),
    ("poiseuille", 10, (0.35, 0.46, 0.61, 0.48, 0.05)),
    ("poiseuille", 100, (2.24, 2.78, 4.74, 4.17, 0.06)),
    ("couette", 100, (34.0, 12.3, 5.70, 3.25, 0.06)),
])
def test_startup_channel_at_large_steps(kind, factor, bounds):
    errs = _channel_errors(kind, factor, viscous="rkc")
    for e, b in zip(errs, bounds):
        assert 100 * e <= 1.1 * b, errs
    assert errs[-1] <= 1e-3, errs      # the steady profile (explicit: 0.05 %)


def test_resume_continues_bit_for_bit():
    """Nothing of the RKC step is kept between steps: a restored run continues bit for bit."""
    def make():
        return Simulation(channel(20, L=L, nu=NU, force=F), SolverOptions(viscous="rkc"))
    dt = 10 * 0.25 * (L / 20) ** 2 / NU
    a = make()
    for _ in range(7):
        a.step(dt)
    ck = {k: np.copy(v) for k, v in a.checkpoint().items()}
    b = make()
    b.restore(ck)
    for sim in (a, b):
        for _ in range(5):
            sim.step(dt)
    for k in ("x", "y", "u", "v", "p"):
        np.testing.assert_array_equal(a.fluid()[k], b.fluid()[k])
