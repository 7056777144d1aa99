"""The implicit viscous step (sphsolver.numerics.viscous): its matrix, its walls, analytical flows.

Start-up Couette and Poiseuille (Morris, Fox & Zhu 1997 parameters, 20 rows
across) at 10 and 100 times the explicit step beta_t dx^2 / nu, against the
series solutions at the explicit tests' times (0.02 ... 1 s; L^2/nu = 1 s).
Measured maximum errors (fraction of the peak velocity) over those times:

    scheme          Couette 10x / 100x   Poiseuille 10x / 100x   (explicit: 0.5 % / 0.2 %)
    backward Euler  3.6 % / 12.3 %       1.1 % / 6.0 %
    Crank-Nicolson  1.0 % / 43 %         0.06 % / 0.8 %
    TR-BDF2         0.11 % / 12.0 %      0.06 % / 0.36 %
                    (100x from t = 0.05 s: 1.5 %)

Backward Euler is first order (the error at t = 0.2 s grows 7x from 10x to
100x) and L-stable; Crank-Nicolson is second order but rings after the
impulsive start of the Couette wall at 100x; TR-BDF2 is second order and
L-stable.  Its one miss is the first sample of the impulsive Couette start at
100x: t = 0.02 s is reached in one step of 32x the explicit limit, and no
one-step method of low order follows the wall's jump that closely (the modes
with nu k^2 dt ~ 1-10 carry the error; in a 1-D finite-difference model of
the same channel TR-BDF2 gives 12.8 % there too).  All reach the explicit
step's steady profile: the error at t = 1 s is <= 0.06 %, that of the explicit
step.
"""

import numpy as np
import pytest

from sphsolver.numerics import analytical as an
from sphsolver.numerics import boundaries as bcs
from sphsolver.numerics import schemes, viscous
from sphsolver.numerics.simulation import Simulation, SimulationDiverged, SolverOptions
from sphsolver.scenes.channel import channel
from sphsolver.scenes.mixer import build_mixer
from sphsolver.scenes.spinup import solid_body, spinup
from sphsolver.scenes.taylor_couette import exact_velocity, taylor_couette

L, NU, U0, F = 1e-3, 1e-6, 1.25e-5, 1e-4
TIMES = (0.02, 0.05, 0.1, 0.2, 1.0)


def _context_after(sim, steps):
    for _ in range(steps):
        sim.step()
    ctx = sim._context()
    schemes._boundary_velocity(ctx, sim.s.u, sim.s.v)
    return ctx


@pytest.mark.parametrize("scene", ["channel", "mixer"])
def test_assembled_laplacian_is_the_explicit_one(scene):
    """The assembled L_eff u_f + L_fb c equals the fused pass's Laplacian (eq. 8) to
    round-off, walls and moving ghosts included; and c + G u_f equals the no-slip wall
    values (eq. 36)."""
    if scene == "channel":
        sim = Simulation(channel(20, L=L, nu=NU, force=0.0, u_wall=U0), SolverOptions(shifting=0.0))
    else:
        sim = Simulation(build_mixer("circular", "counter", 3.94, particles=800,
                                     spin_up_rev=0.25), SolverOptions(beta_t=0.4))
    ctx = _context_after(sim, 30)
    s, nf = sim.s, sim.nf
    _, lap, _, _ = schemes._grad_lap(ctx, s, np.stack((s.u, s.v)), ())
    A, wall = viscous.system_matrix(ctx, 1.0)        # A = I - L_eff
    cu, cv = viscous.wall_velocity_offsets(ctx, s.u.size)
    nl = ctx.nl
    g, _ = bcs.velocity_coupling(nf, nl.start, nl.j, nl.rx, nl.ry, nl.w, ctx.bnx, ctx.bny,
                                 ctx.bdepth)
    for k, (vel, c) in enumerate(((s.u, cu), (s.v, cv))):
        # u_b = c_b - g_b sum_f W_bf u_f
        gu = np.array([-g[b] * np.sum(nl.w[nl.start[nf + b]:nl.start[nf + b + 1]]
                                      * vel[nl.j[nl.start[nf + b]:nl.start[nf + b + 1]]])
                       for b in range(g.size)])
        assert np.max(np.abs(c + gu - vel[nf:])) <= 1e-12 * np.max(np.abs(vel))
        got = vel[:nf] - A @ vel[:nf] + wall(c)
        scale = np.max(np.abs(lap[k])) or 1.0
        if scale > 0 and np.max(np.abs(vel)) > 0:
            assert np.max(np.abs(got - lap[k])) <= 1e-11 * scale


def _channel_errors(kind, factor, theta=1.0, viscous="implicit"):
    """Largest error (fraction of the peak velocity) at each of TIMES, stepping at
    factor x the explicit limit with the given viscous predictor."""
    if kind == "couette":
        sc = channel(20, L=L, nu=NU, force=0.0, u_wall=U0)
        peak, ref = U0, (lambda y, t: an.couette(y, t, L, NU, U0))
    else:
        sc = channel(20, L=L, nu=NU, force=F)
        peak, ref = F * L * L / (8 * NU), (lambda y, t: an.poiseuille(y, t, L, NU, F))
    sim = Simulation(sc, SolverOptions(shifting=0.0, viscous=viscous, viscous_theta=theta))
    dt = factor * sim.opt.beta_t * sc.dx ** 2 / sc.nu
    assert dt < sim.stable_dt()      # below the acoustic limit: the viscous one is gone
    errs = []
    for T in TIMES:
        while sim.t < T * (1 - 1e-12):
            sim.step(min(dt, T - sim.t))
        f = sim.fluid()
        errs.append(float(np.max(np.abs(f["u"] - ref(f["y"], T)))) / peak)
    return errs


@pytest.mark.parametrize("kind, theta, factor, bound", [
    ("couette", 1.0, 10, 0.045), ("poiseuille", 1.0, 10, 0.015),
    ("couette", 0.5, 10, 0.015), ("poiseuille", 0.5, 10, 0.002),
    ("poiseuille", 0.5, 100, 0.012),
])
def test_startup_channel_at_large_steps(kind, theta, factor, bound):
    errs = _channel_errors(kind, factor, theta)
    assert max(errs) <= bound, errs
    assert errs[-1] <= 1e-3, errs      # the steady profile (explicit: 0.05 %)


@pytest.mark.parametrize("kind, factor, bound", [
    ("couette", 10, 0.003), ("poiseuille", 10, 0.002), ("poiseuille", 100, 0.006),
])
def test_trbdf2_within_the_explicit_steps_accuracy_at_large_steps(kind, factor, bound):
    """TR-BDF2 at 10x and 100x: within the 2 % of the issue at every time (measured
    0.11, 0.06, 0.36 %); at 10x within the explicit step's own error (Couette 0.5 %,
    Poiseuille 0.2 %)."""
    errs = _channel_errors(kind, factor, viscous="trbdf2")
    assert max(errs) <= bound, errs
    assert errs[-1] <= 1e-3, errs


def test_trbdf2_after_the_impulsive_start_at_100x():
    """Couette at 100x: within 2 % from t = 0.05 s (measured 1.5 %, backward Euler
    6.8 %), and at t = 0.2 s near the explicit step's error (0.13 %; backward Euler
    3.5 %); the first sample, one step of 32x after the wall's jump, as backward
    Euler's (12.0 % against 12.3 %)."""
    tr, be = _channel_errors("couette", 100, viscous="trbdf2"), _channel_errors("couette", 100)
    assert max(tr[1:]) <= 0.02, tr
    assert tr[3] <= 0.2 * be[3], (tr, be)
    assert tr[0] <= be[0] * 1.01, (tr, be)


@pytest.mark.parametrize("kind", ["couette", "poiseuille"])
def test_backward_euler_error_shrinks_with_the_step(kind):
    """First order: ten times the step, several times the error at t = 0.2 s (measured 7x);
    the steady state is held at 100x too."""
    e10, e100 = _channel_errors(kind, 10, 1.0), _channel_errors(kind, 100, 1.0)
    assert e100[3] > 3.0 * e10[3]
    assert e100[-1] <= 1e-3


@pytest.mark.parametrize("viscous", ["implicit", "trbdf2", "rkc"])
def test_spinup_at_low_re_with_the_acoustic_step(viscous):
    """Re = omega R^2 / nu = 0.1: the acoustic step is 12x the explicit viscous one; the
    container's fluid reaches solid-body rotation within 1 % of omega R at t = R^2 / nu,
    with each of the steps without a viscous limit."""
    sc = spinup(12, Re=0.1)
    sim = Simulation(sc, SolverOptions(viscous=viscous))
    explicit = sim.opt.beta_t * sc.dx ** 2 / sc.nu
    assert sim.stable_dt() > 10 * explicit
    sim.run_until(sc.params["spinup_time"])
    f = sim.fluid()
    ue, ve = solid_body(f["x"], f["y"], sc.params["omega"])
    err = np.max(np.hypot(f["u"] - ue, f["v"] - ve)) / (abs(sc.params["omega"]) * sc.params["R"])
    assert err <= 0.01


@pytest.mark.parametrize("viscous", ["implicit", "trbdf2", "rkc"])
def test_taylor_couette_at_low_re(viscous):
    """Re 0.05, 12 across the gap, 1.3 diffusion times after the disc's spin-up at the
    acoustic step (12x the viscous one): the steady profile within 0.2 % of omega r1
    (explicit at Re 1: the same bound), with each of the steps without a viscous limit."""
    sc = taylor_couette(12, r1=0.5, r2=1.0, omega=1.0, Re=0.05, spin_up=0.05)
    sim = Simulation(sc, SolverOptions(viscous=viscous))
    assert sim.stable_dt() > 10 * sim.opt.beta_t * sc.dx ** 2 / sc.nu
    sim.run_until(0.05 + 1.3 * sc.params["diffusion_time"])
    f = sim.fluid()
    r = np.hypot(f["x"], f["y"])
    ut = (-f["u"] * f["y"] + f["v"] * f["x"]) / r
    assert np.max(np.abs(ut - exact_velocity(r, 1.0, 0.5, 1.0))) < 2e-3 * 0.5


def test_auto_is_explicit_where_the_acoustic_limit_binds():
    sim = Simulation(build_mixer("circular", "co", 3.94, particles=800), SolverOptions(viscous="auto"))
    sim.stable_dt()
    assert sim.viscous_mode() == "explicit"
    low = Simulation(channel(20, L=L, nu=NU, force=F), SolverOptions(viscous="auto"))
    assert low.stable_dt() > 100 * low.opt.beta_t * low.scene.dx ** 2 / NU
    assert low.viscous_mode() == "rkc"


def test_a_solve_that_does_not_converge_stops_the_run(monkeypatch):
    monkeypatch.setattr(viscous, "MAX_ITERATIONS", 1)
    sim = Simulation(channel(20, L=L, nu=NU, force=F),
                     SolverOptions(shifting=0.0, viscous="implicit", viscous_rtol=1e-15))
    with pytest.raises(SimulationDiverged, match="implicit viscous solve for u did not converge"):
        sim.step(0.05)


def test_bad_viscous_option_names_the_allowed_values():
    with pytest.raises(ValueError, match="allowed: explicit, implicit, trbdf2, rkc, auto"):
        SolverOptions(viscous="implicitly").validate()
    with pytest.raises(ValueError, match="viscous_theta"):
        SolverOptions(viscous_theta=0.3).validate()
    with pytest.raises(ValueError, match="viscous_theta: 0.5 is used only with viscous implicit"):
        SolverOptions(viscous="trbdf2", viscous_theta=0.5).validate()
