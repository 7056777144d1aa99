"""Analytical validation cases: one runner per case, shared by the tests and the report.

Every ``run_*`` function builds its scene (``sphsolver.scenes.*``), advances
it and returns a flat dict of plain numbers (errors, figures, run time), so
that ``tests/test_validation.py`` asserts on the same figures that
``workflow/scripts/validation_report.py`` writes to
``results/validation/analytical.{md,json}``.  The analytical solutions are
those of ``sphsolver.numerics.analytical``.

Resolutions and physical parameters are the scene defaults unless noted; the
reasons for them are in the scene modules' docstrings.
"""

import math
import time

import numpy as np

from ..numerics import analytical as an
from ..numerics import neighbours
from ..numerics.simulation import Simulation, SimulationDiverged, SolverOptions
from ..scenes.channel import channel
from ..scenes.diffusion_box import diffusion_box
from ..scenes.diffusion_box import exact as diffusion_exact
from ..scenes.spinup import solid_body, spinup
from ..scenes.taylor_green import taylor_green
from .driver import sample


# ----------------------------------------------------------------- metrics
def pressure_noise(x, y, p, h, lo, hi, periodic=(False, False), scale=1.0, degree=2):
    """High-frequency (particle-scale) content of a particle pressure field.

    p~_i is the value at r_i of the kernel-weighted least-squares polynomial
    fit (degree 1 or 2) of p over the support of i (weights W_ij, i itself
    included): a moving-least-squares smoothing that reproduces any
    polynomial of that degree exactly, also at the truncated supports next to
    walls, and removes the particle-to-particle (checkerboard) oscillations
    that no smooth field of the support size can follow.  The metric is

        noise = sqrt(mean_i (p_i - p~_i)^2) / scale,

    scale = rho0 U^2 for a flow of velocity scale U.  With degree 2 a smooth
    field contributes only O(h^3 |grad^3 p|) (the linear fit would leave the
    curvature, h^2 |Hessian p| ~ rho0 omega^2 h^2 in a rotating flow).
    """
    x = np.ascontiguousarray(x, float)
    y = np.ascontiguousarray(y, float)
    p = np.asarray(p, float)
    n = x.size
    nl = neighbours.build(x, y, h, np.asarray(lo, float), np.asarray(hi, float),
                          tuple(bool(a) for a in periodic))
    row = np.repeat(np.arange(n), np.diff(nl.start))
    w = nl.w
    dx = -nl.rx / h  # (r_j - r_i) / h: a well-scaled basis
    dy = -nl.ry / h
    w0 = 7.0 / (math.pi * h * h)  # W(0), the self term (dr = 0)
    one = np.ones_like(dx)
    basis = [one, dx, dy] + ([dx * dx, dx * dy, dy * dy] if degree == 2 else [])
    if degree not in (1, 2):
        raise ValueError(f"degree: must be 1 or 2, got {degree}")
    m = len(basis)
    M = np.empty((n, m, m))
    rhs = np.empty((n, m))
    pj = p[nl.j]
    for a in range(m):
        rhs[:, a] = np.bincount(row, weights=w * basis[a] * pj, minlength=n)
        for b in range(a, m):
            M[:, a, b] = M[:, b, a] = np.bincount(row, weights=w * basis[a] * basis[b],
                                                  minlength=n)
    M[:, 0, 0] += w0
    rhs[:, 0] += w0 * p
    coef = np.linalg.solve(M, rhs[:, :, None])[:, :, 0]
    return float(np.sqrt(np.mean((p - coef[:, 0]) ** 2)) / scale)


def _fluid_noise(sim, scale, degree=2):
    f = sim.fluid()
    sc = sim.scene
    return pressure_noise(f["x"], f["y"], f["p"], sc.h, sc.lo, sc.hi, sc.periodic, scale,
                          degree)


# ------------------------------------------------------------------- cases
def run_channel(kind="poiseuille", scheme="recoupled", n_across=20,
                times=(0.02, 0.05, 0.1, 0.2, 1.0)):
    """Start-up Poiseuille (body force) or Couette (moving upper wall) flow.

    Morris, Fox & Zhu (1997) parameters: L = 1 mm, nu = 1e-6 m^2/s, F = 1e-4
    m/s^2 (peak 1.25e-5 m/s) or U0 = 1.25e-5 m/s; t in s, L^2 / nu = 1 s, so
    t = 0.02-0.2 s is the developing flow and t = 1 s steady (the slowest mode
    is down to exp(-pi^2) = 5e-5).  Shifting is off: the particles of this
    parallel flow stay on their lattice rows, and shifting would only move
    the rows next to the walls.
    Returns the max over particles of |u - u_exact| / u_peak at each time.
    """
    L, nu = 1e-3, 1e-6
    if kind == "poiseuille":
        sc = channel(n_across, L=L, nu=nu, force=1e-4)
        peak = 1e-4 * L * L / (8 * nu)
        ref = lambda y, t: an.poiseuille(y, t, L, nu, 1e-4)  # noqa: E731
    elif kind == "couette":
        U0 = 1.25e-5
        sc = channel(n_across, L=L, nu=nu, force=0.0, u_wall=U0)
        peak = U0
        ref = lambda y, t: an.couette(y, t, L, nu, U0)  # noqa: E731
    else:
        raise ValueError(f"kind: unknown value {kind!r}; allowed: poiseuille, couette")
    sim = Simulation(sc, SolverOptions(scheme=scheme, shifting=0.0))
    t0 = time.perf_counter()
    out = {"case": kind, "scheme": scheme, "resolution": n_across, "times": list(times)}

    def error(sim, k):
        f = sim.fluid()
        return {"error": float(np.max(np.abs(f["u"] - ref(f["y"], times[k]))) / peak)}

    errs = sample(sim, times, error)["error"]
    out["max_error"] = errs
    out["error"] = max(errs)
    out["max_abs_v"] = float(np.max(np.abs(sim.fluid()["v"])) / peak)
    out["steps"] = sim.nstep
    out["run_time"] = time.perf_counter() - t0
    return out


def run_taylor_green(scheme="recoupled", n=30, Re=20.0, samples=20, shifting=0.05,
                     duration=1.0):
    """Kinetic-energy decay rate of the Taylor-Green vortex over one decay time.

    The decay time is tau = 1 / |2b| = 1 / (16 pi^2 nu), over which the kinetic
    energy falls by e.  The rate is the least-squares slope of ln E(t) at
    ``samples`` equally spaced times in [0, duration * tau]; the error is
    rate / 2b - 1.

    Re = 20, not the customary 100: at Re = 100 the run stops after ~0.23
    decay times whatever the resolution (the particle lattice degenerates at
    the stagnation points; scenes/taylor_green.py explains why and why
    shifting does not help); ``duration`` < 1 measures the rate over a
    shorter window.
    """
    sc = taylor_green(n, Re=Re)
    sim = Simulation(sc, SolverOptions(scheme=scheme, shifting=shifting))
    rate_exact = an.taylor_green_decay_rate(sc.nu)
    tau = 1.0 / abs(rate_exact)
    t0 = time.perf_counter()
    series = sample(sim, [k * duration * tau / samples for k in range(samples + 1)],
                    lambda sim, k: {"t": sim.t, "E": sim.diagnostics()["kinetic_energy"]})
    ts, Es = series["t"], series["E"]
    rate = float(np.polyfit(ts, np.log(Es), 1)[0])
    return {"case": "taylor_green", "scheme": scheme, "resolution": n, "Re": Re,
            "duration": duration, "decay_rate": rate, "decay_rate_exact": float(rate_exact),
            "error": abs(rate / rate_exact - 1.0), "signed_error": rate / rate_exact - 1.0,
            "energy_ratio": Es[-1] / Es[0], "steps": sim.nstep,
            "run_time": time.perf_counter() - t0}


def run_taylor_green_long(scheme="recoupled", n=50, Re=100.0, shifting_form="fickian",
                          shifting=0.05, fickian_a=None, t_end=2.0, window=(0.5, 2.0),
                          error_time=1.0, samples_per_unit=20):
    """Taylor-Green over several decay times: decay rate and L2 velocity error.

    The rate is the least-squares slope of ln E(t) over ``window`` (samples
    every 1/samples_per_unit), against the exact 2b = -16 pi^2 nu; the error
    is rate / 2b - 1.  The L2 error at ``error_time`` is
    sqrt(mean |u - u_exact|^2) / sqrt(mean |u_exact|^2) over the particles.
    At Re = 100 and t = 2 the kinetic energy has fallen by e^-3.2: the
    arrangement must survive the stretching at the stagnation points, which
    the paper's shifting cannot undo (scenes/taylor_green.py) and the fickian
    form does (sphsolver.numerics.shifting).
    """
    from ..scenes.taylor_green import exact
    sc = taylor_green(n, Re=Re)
    opts = SolverOptions(scheme=scheme, shifting=shifting, shifting_form=shifting_form,
                         **({} if fickian_a is None else {"fickian_a": fickian_a}))
    sim = Simulation(sc, opts)
    rate_exact = an.taylor_green_decay_rate(sc.nu)
    k_end = int(round(t_end * samples_per_unit))
    k_err = int(round(error_time * samples_per_unit))
    targets = [k / samples_per_unit for k in range(k_end + 1)]

    def measure(sim, k):
        out = {"t": sim.t, "E": sim.diagnostics()["kinetic_energy"], "l2": math.nan}
        if k == k_err:
            f = sim.fluid()
            u, v, _ = exact(f["x"], f["y"], sim.t, Re=Re)
            out["l2"] = float(np.sqrt(np.mean((f["u"] - u) ** 2 + (f["v"] - v) ** 2)
                                      / np.mean(u * u + v * v)))
        return out

    t0 = time.perf_counter()
    series = sample(sim, targets, measure)
    ts, Es = np.asarray(series["t"]), np.asarray(series["E"])
    m = (ts >= window[0] - 1e-12) & (ts <= window[1] + 1e-12)
    rate = float(np.polyfit(ts[m], np.log(Es[m]), 1)[0])
    return {"case": "taylor_green_long", "scheme": scheme, "resolution": n, "Re": Re,
            "shifting_form": shifting_form, "t_end": t_end, "window": list(window),
            "decay_rate": rate, "decay_rate_exact": float(rate_exact),
            "error": abs(rate / rate_exact - 1.0), "signed_error": rate / rate_exact - 1.0,
            "l2_error": float(series["l2"][k_err]), "error_time": error_time,
            "energy_ratio": float(Es[-1] / Es[0]), "steps": sim.nstep,
            "run_time": time.perf_counter() - t0}


def run_diffusion(n=80, times=(0.005, 0.01, 0.02, 0.05), conservative=False,
                  x_step=None):
    """Concentration step in the closed insulated box vs the cosine series.

    Lx = 1, alpha = 1 (time in units of Lx^2/alpha), fluid at rest, shifting
    off (diffusion_box docstring).  Returns the max over particles and times
    of |C - C_exact| (C is 0..1, so this is the error relative to the step)
    and the relative drift of the total concentration at the last time.
    """
    sc = diffusion_box(n, x_step=x_step)
    sim = Simulation(sc, SolverOptions(shifting=0.0, conservative_diffusion=conservative))
    total0 = sim.diagnostics()["total_concentration"]
    t0 = time.perf_counter()

    def error(sim, k):
        f = sim.fluid()
        return {"error": float(np.max(np.abs(f["C"] - diffusion_exact(f["x"], times[k],
                                                                       x_step=x_step)))),
                "drift": (sim.diagnostics()["total_concentration"] - total0) / total0}

    series = sample(sim, times, error)
    errs, drift = series["error"], series["drift"]
    f = sim.fluid()
    return {"case": "diffusion", "resolution": n, "conservative": conservative,
            "x_step": sc.params["x_step"], "times": list(times), "max_error": errs,
            "error": max(errs), "drift": drift, "final_drift": drift[-1],
            "max_speed": float(np.max(np.hypot(f["u"], f["v"]))), "steps": sim.nstep,
            "run_time": time.perf_counter() - t0}


def run_spinup(scheme="recoupled", n_radius=12, Re=5.0, times=(0.5, 1.0)):
    """Spin-up of a rotating container to solid-body rotation.

    times in units of the spin-up time R^2 / nu.  The slowest transient mode
    decays as exp(-14.7 nu t / R^2) (spinup docstring), i.e. to 6e-4 of
    omega R at t = 0.5 R^2/nu and 4e-7 at R^2/nu: both are steady state for a
    1 % test.  Returns the max over particles of |u - omega k x r| / (omega R),
    the largest particle radius / R and the mean density drift.

    Re = omega R^2 / nu = 5, i.e. R^2/nu = 5/omega (0.8 revolution): the
    recoupled scheme compresses a rotating fluid uniformly at a rate
    ~2 omega^2 dt (about 4e-3 omega per unit time at n_radius = 12, see the
    report of the validation), so a run to R^2/nu at Re = 10 reaches the
    watchdog's 5 % density error; at Re = 5 it ends at ~2.5 %.
    """
    sc = spinup(n_radius, Re=Re)
    sim = Simulation(sc, SolverOptions(scheme=scheme))
    R, om = sc.params["R"], sc.params["omega"]
    Ts = sc.params["spinup_time"]
    t0 = time.perf_counter()
    rmax = [float(np.max(np.hypot(sc.fluid_x, sc.fluid_y)) / R)]

    def watch_radius(s):  # largest radius after every step
        f = s.fluid()
        rmax.append(float(np.max(np.hypot(f["x"], f["y"])) / R))

    def error(sim, k):
        f = sim.fluid()
        ue, ve = solid_body(f["x"], f["y"], om)
        return {"error": float(np.max(np.hypot(f["u"] - ue, f["v"] - ve)) / (abs(om) * R)),
                "rho": float(np.mean(f["rho"]) / sc.rho0 - 1.0)}

    series = sample(sim, [T * Ts for T in times], error,
                    advance=lambda sim, k, t: sim.run_until(t, callback=watch_radius))
    errs, rho = series["error"], series["rho"]
    return {"case": "spinup", "scheme": scheme, "resolution": n_radius, "Re": Re,
            "times": list(times), "max_error": errs, "error": max(errs),
            "max_radius": max(rmax), "max_radius_start": rmax[0], "mean_density_drift": rho,
            "max_density_error": sim.diagnostics()["max_density_error"],
            "steps": sim.nstep, "run_time": time.perf_counter() - t0}


def run_pressure_noise(scheme="recoupled", n_radius=12, Re=10.0, times=(0.1, 0.2, 0.5, 1.0)):
    """Pressure noise after the impulsive start of the rotating container.

    The spin-up scene with the wall jumping from rest to omega R at t = 0
    (spin_up = 0): the impulsive start excites pressure waves, which the
    standard scheme carries as particle-scale (checkerboard) noise.  times in
    1/omega: the first sixth of a revolution, while the boundary layer grows
    from the wall and the pressure builds up.  The figure is the mean over
    these times of :func:`pressure_noise` (quadratic MLS, scale rho0 (omega R)^2).
    Re = 10 as in the spin-up case (the same scene); at Re = 100 and 12
    spacings across the radius the boundary layer (sqrt(nu t) ~ dx at t = 1)
    is unresolved and both schemes drift in mean density.
    """
    sc = spinup(n_radius, Re=Re)
    sim = Simulation(sc, SolverOptions(scheme=scheme))
    U = abs(sc.params["omega"]) * sc.params["R"]
    t0 = time.perf_counter()
    noise = sample(sim, [T / abs(sc.params["omega"]) for T in times],
                   lambda sim, k: {"noise": _fluid_noise(sim, sc.rho0 * U * U)})["noise"]
    return {"case": "pressure_noise", "scheme": scheme, "resolution": n_radius, "Re": Re,
            "times": list(times), "noise": noise, "error": float(np.mean(noise)),
            "steps": sim.nstep, "run_time": time.perf_counter() - t0}


def run_divergence(beta_t=3.0, n=20, max_steps=200):
    """A deliberately unstable time step: the watchdog must stop the run.

    Taylor-Green vortex (n x n) with beta_t = 3, i.e. a time step three times
    the acoustic limit dx / (c0 + U) of eq. 28.  Returns the exception's
    attributes (or None for each if it did not diverge within max_steps).
    """
    sc = taylor_green(n, Re=20.0)
    sim = Simulation(sc, SolverOptions(beta_t=beta_t))
    t0 = time.perf_counter()
    out = {"case": "divergence", "resolution": n, "beta_t": beta_t, "diverged": False,
           "step": None, "time": None, "particle": None, "position": None, "reason": None}
    try:
        for _ in range(max_steps):
            sim.step()
    except SimulationDiverged as exc:
        out.update(diverged=True, step=exc.step, time=exc.time, particle=exc.particle,
                   position=tuple(exc.position), reason=exc.reason, message=str(exc))
    out["steps"] = sim.nstep
    out["run_time"] = time.perf_counter() - t0
    return out
