"""SPHERIC test 6 (moving square, paper section 6): run, reference data and metrics.

Used by ``workflow/scripts/spheric6.py`` (one run -> NetCDF),
``workflow/scripts/spheric6_report.py`` (figures and table) and
``tests/test_spheric6.py`` (a coarse run against the reference).

The benchmark's reference (Colicchio et al., finite differences with a level
set, 600 x 300 grid) is published with the SPHERIC validation tests (test 6,
https://www.spheric-sph.org/tests/test-06).  Unmodified copies ship in the
package, ``sphsolver/data/spheric6/`` (its README says where they come from
and how to cite them); ``reference_dir`` points elsewhere.

Metrics over the window t in [1.5, 8] (after the acceleration pulse):

* MAD % = mean |C_D(t) - C_D,ref(t)| / mean C_D,ref x 100, the simulation
  interpolated linearly to the reference times.  The reference is first
  smoothed by a centred 0.1 s moving average (SMOOTH),
  because its high-frequency wiggles are numerical and "to be ignored when
  comparing" (reference README); ``mad_raw_percent`` uses the raw records.
* noise = RMS of (C_D - its centred 0.5 s moving average) (NOISE_WIDTH, issue
  14's definition; the reference's own noise by it is 0.057-0.060), and the
  fast noise ``noise_fast`` = the same with 0.1 s (FAST_NOISE_WIDTH; the
  residual of a 0.1 s average passes above about 7 Hz; reference 0.045 at
  Re = 150, 0.047 in the task statement, whose window convention is not known),
  this study's measure until 2026-12-21.
* MAD of the 0.5 s moving average of C_D ("lowpass", a diagnostic): the part of
  the deviation that is not oscillation faster than ~2 Hz (bias and slow drift).
"""

import dataclasses
import os
from pathlib import Path

import numpy as np
import xarray as xr

from .. import io
from ..numerics import forces
from ..scenes.moving_square import moving_square, square_vertices
from ..threads import threads_in_use, use_threads
from .driver import Run, checkpoint_path

WINDOW = (1.5, 8.0)
SMOOTH = 0.1     # s, moving average of the reference's records (their wiggles are numerical)
NOISE_BANDS = (0.0, 10.0, 20.0, 40.0)  # Hz, noise_band_shares: the box's sound up to the
# cut-offs of the acoustic damper with 5, 10 and 20 modes at c0 = 40 (c0 modes / 20 Hz)
NOISE_WIDTH = 0.5  # s, issue 14's noise: RMS of C_D minus its 0.5 s centred moving average
FAST_NOISE_WIDTH = SMOOTH  # s, the fast noise (above about 7 Hz; this study's measure until
                           # 2026-12-21, which the README's older noise figures use)
LOWPASS = 0.5    # s, moving average that keeps only the slow part of C_D (diagnostic)
COVER_TOL = 0.01  # s, how far the samples may stop short of the window's end

# Where the benchmark's runs depart from SolverOptions' defaults (the validation
# set, results/validation/; README "SPHERIC test 6"):
# * c0 = 20 U_max (Mach 0.05) with the acoustic damper: at Re 100, 41,209
#   particles, c0 = 20 / 30 / 40 give MAD 6.8 / 6.5 / 6.7 % and noise 0.090 /
#   0.104 / 0.130 at 993 / 1,392 / 1,853 s (results/spheric6_acoustic/);
# * the acoustic damper, damping ratio 0.5 on the 10 longest modes, and the bulk
#   viscosity zeta / rho0 = 3: the box's sound (MAD 12.8 -> 9.8 -> 6.7 % at Re 100,
#   c0 = 40, neither / bulk only / both);
# * the wall clearance 0.25 dx: without it a stagnation-line particle gets
#   behind the front face at t = 1.2 s above 30,000 particles;
# * the default time-step factor 0.25 (beta_t = 0.4 is not stable at 4,900
#   particles: README, "SPHERIC test 6 at Re 100");
# * the fickian shifting (Re 100, recoupled: MAD 28.9 % against 34.0 % at 9,604
#   particles, the same at 19,600 with half the noise; the standard scheme runs to
#   t = 8 with it but stops at t = 1.35-1.78 s with the paper's form).
SOLVER = dict(c0=20.0, beta_t=0.25, shifting=0.05, shifting_form="fickian", fickian_a=2.0,
              max_density_error=0.05, wall_clearance=0.25, bulk_viscosity=3.0,
              acoustic_damping=0.5, acoustic_modes=10)
# about 40,000 fluid particles: at Re 100, c0 = 20 (results/spheric6_front/), 19,600 /
# 41,209 / 78,400 particles are 5.0 / 3.0 / 1.8 % (MAD) from the finite differences at
# the reference's grid, with noise 0.135 / 0.087 / 0.070; doubling them moves the mean
# C_D by 1.3 %.  Against the reference the MAD floors at 6.5-8.1 %, the two grid
# solutions' own disagreement (README "SPHERIC test 6 at Re 100")
PARTICLES = 40000
DEFAULT_REFERENCE = Path(__file__).resolve().parents[1] / "data" / "spheric6"

SERIES = {
    "cd_pressure": ("1", "pressure part of the drag coefficient C_D"),
    "cd_viscous": ("1", "viscous part of the drag coefficient C_D"),
    "cd_bulk": ("1", "bulk-stress share of cd_pressure (bulk viscosity; 0 without)"),
    "cd": ("1", "drag coefficient C_D = -F_x / (0.5 rho0 U_max^2 L)"),
    "cl": ("1", "lift coefficient F_y / (0.5 rho0 U_max^2 L)"),
    "cd_instantaneous": ("1", "C_D at the sample time (not interval-averaged)"),
    "body_x": ("m", "x position of the square's centre"),
    "body_u": ("m s-1", "x velocity of the square"),
    "kinetic_energy": ("J m-1", "kinetic energy of the fluid per unit depth"),
    "max_density_error": ("1", "max |rho/rho0 - 1| over fluid particles"),
    "dt": ("s", "last time step"),
}
SNAP = {"x": ("m", "x position at the end of the run"),
        "y": ("m", "y position at the end of the run"),
        "u": ("m s-1", "x velocity at the end of the run"),
        "v": ("m s-1", "y velocity at the end of the run"),
        "p": ("Pa", "pressure at the end of the run")}


# --------------------------------------------------------------------------- reference
def reference_file(folder, re):
    folder = DEFAULT_REFERENCE if folder is None else folder
    return Path(folder) / f"Force_Re{int(round(re)):03d}.dat"


def read_columns(path, ncol=3):
    """Numeric rows of a Tecplot-headed text file (lines that do not parse are skipped)."""
    rows = []
    with open(path) as fh:
        for line in fh:
            parts = line.replace(",", " ").split()
            if len(parts) < ncol:
                continue
            try:
                rows.append([float(v) for v in parts[:ncol]])
            except ValueError:
                continue
    if not rows:
        raise ValueError(f"{path}: no numeric rows")
    return np.array(rows)


def read_reference(folder=None, re=150.0):
    """Reference C_D(t): dict of numpy arrays t, cd_pressure, cd_viscous, cd."""
    path = reference_file(folder, re)
    if not path.is_file():
        raise FileNotFoundError(f"SPHERIC test 6 reference for Re = {re:g} not found: {path}")
    a = read_columns(path, 3)
    a = a[np.argsort(a[:, 0], kind="stable")]
    return dict(t=a[:, 0], cd_pressure=a[:, 1], cd_viscous=a[:, 2], cd=a[:, 1] + a[:, 2])


# --------------------------------------------------------------------------- metrics
def moving_average(t, f, width=SMOOTH):
    """Centred moving average over |t' - t| <= width/2 (uniform sampling assumed)."""
    t = np.asarray(t, float)
    f = np.asarray(f, float)
    dt = float(np.median(np.diff(t)))
    k = max(0, int(round(0.5 * width / dt)))
    if k == 0 or f.size < 2 * k + 1:
        return f.copy()
    c = np.cumsum(np.concatenate([[0.0], f]))
    out = f.copy()
    out[k:-k] = (c[2 * k + 1:] - c[:-2 * k - 1]) / (2 * k + 1)
    for i in list(range(k)) + list(range(f.size - k, f.size)):   # shrinking window at the ends
        a, b = max(0, i - k), min(f.size, i + k + 1)
        out[i] = f[a:b].mean()
    return out


def _residual(t, f, window, width):
    """f - its centred moving average of the given width, over the window: (t, r)."""
    t = np.asarray(t, float)
    r = np.asarray(f, float) - moving_average(t, f, width)
    w = (t >= window[0]) & (t <= window[1])
    return t[w], r[w]


def noise(t, f, window=WINDOW, width=NOISE_WIDTH):
    """RMS of (f - its centred moving average of the given width) over the window."""
    return float(np.sqrt(np.mean(_residual(t, f, window, width)[1] ** 2)))


def noise_spectrum(t, f, window=WINDOW, width=NOISE_WIDTH):
    """Hann-windowed periodogram of noise()'s residual on the samples' median spacing: (freq, power)."""
    t, r = _residual(t, f, window, width)
    r = r - np.mean(r)
    dt = float(np.median(np.diff(t)))
    return np.fft.rfftfreq(r.size, dt), np.abs(np.fft.rfft(r * np.hanning(r.size))) ** 2


def box_mode_share(t, f, f1, window=WINDOW, width=NOISE_WIDTH, half_band=0.35):
    """Share of the noise's power (noise() with this width) within f1 (1 +- half_band):
    the box's fundamental sound mode, f1 = c0 / (2 box length)."""
    freq, power = noise_spectrum(t, f, window, width)
    return float(power[np.abs(freq - f1) <= half_band * f1].sum() / power.sum())


def noise_share_keys(edges=NOISE_BANDS):
    """metrics()' names of noise_band_shares: noise_share_0_10hz, ..., noise_share_above_40hz."""
    return [f"noise_share_{a:g}_{b:g}hz" for a, b in zip(edges[:-1], edges[1:])] + [
        f"noise_share_above_{edges[-1]:g}hz"]


def noise_band_shares(t, f, edges=NOISE_BANDS, window=WINDOW, width=NOISE_WIDTH):
    """Shares of the noise's power in the bands [edges[i], edges[i + 1]) Hz, the last open."""
    freq, power = noise_spectrum(t, f, window, width)
    bounds = list(edges) + [np.inf]
    return [float(power[(freq >= a) & (freq < b)].sum() / power.sum())
            for a, b in zip(bounds[:-1], bounds[1:])]


def mad_percent(t, cd, ref, window=WINDOW, smooth_reference=True, key="cd"):
    """Mean |C_D - C_D,ref| over the window / mean C_D,ref, in %."""
    tr = ref["t"]
    fr = moving_average(tr, ref[key]) if smooth_reference else ref[key]
    w = (tr >= window[0]) & (tr <= window[1])
    t = np.asarray(t, float)
    # time stamps are interval centroids: the last one is up to a few ms before t_end
    if t.size < 2 or t[-1] < window[1] - COVER_TOL or t[0] > window[0] + COVER_TOL:
        raise ValueError(f"the run does not cover the window {window}")
    sim = np.interp(tr[w], t, cd)
    return float(100.0 * np.mean(np.abs(sim - fr[w])) / np.mean(fr[w]))


def metrics(ds, ref, window=WINDOW):
    """MAD (smoothed and raw reference), noise (NOISE_WIDTH) and fast noise
    (FAST_NOISE_WIDTH), parts' MAD, of one run's Dataset; for a
    run with a bulk viscosity also the MAD, noise and mean of C_D without its
    bulk stress (``*_no_bulk``: C_D - cd_bulk)."""
    t = ds["time"].values
    w = (t >= window[0]) & (t <= window[1])
    out = dict(mad_percent=mad_percent(t, ds["cd"].values, ref, window),
               mad_raw_percent=mad_percent(t, ds["cd"].values, ref, window,
                                           smooth_reference=False),
               mad_pressure_percent=mad_percent(t, ds["cd_pressure"].values, ref, window,
                                                key="cd_pressure"),
               mad_lowpass_percent=mad_percent(t, moving_average(t, ds["cd"].values, LOWPASS),
                                               ref, window),
               noise=noise(t, ds["cd"].values, window),
               noise_fast=noise(t, ds["cd"].values, window, FAST_NOISE_WIDTH),
               mean_cd=float(np.mean(ds["cd"].values[w])),
               mean_cd_reference=float(np.mean(ref["cd"][(ref["t"] >= window[0])
                                                         & (ref["t"] <= window[1])])))
    out.update(zip(noise_share_keys(), noise_band_shares(t, ds["cd"].values, window=window)))
    if "c0" in ds.attrs and "box_x" in ds.attrs:   # a run file (not a bare test Dataset)
        out["noise_box_mode_share"] = box_mode_share(
            t, ds["cd"].values, float(ds.attrs["c0"]) / (2.0 * float(ds.attrs["box_x"])), window)
    wv = (ref["t"] >= window[0]) & (ref["t"] <= window[1])
    for part in ("viscous", "pressure"):   # each part's mean on the reference's times
        sim_part = np.interp(ref["t"][wv], t, ds[f"cd_{part}"].values)
        out[f"mean_cd_{part}"] = float(np.mean(sim_part))
        out[f"mean_cd_{part}_reference"] = float(np.mean(ref[f"cd_{part}"][wv]))
    if "cd_bulk" in ds and np.any(ds["cd_bulk"].values != 0.0):
        # the same run's drag without the bulk stress zeta (div V) I, an acoustic
        # damper that vanishes with div V in the incompressible limit: the drag of
        # the thermodynamic pressure p plus the viscous stress (body_force integrates
        # p - zeta div V; cd_bulk is the -zeta div V part)
        cd = ds["cd"].values - ds["cd_bulk"].values
        out.update(mad_no_bulk_percent=mad_percent(t, cd, ref, window),
                   noise_no_bulk=noise(t, cd, window),
                   noise_fast_no_bulk=noise(t, cd, window, FAST_NOISE_WIDTH),
                   mean_cd_no_bulk=float(np.mean(cd[w])))
    return out


# --------------------------------------------------------------------------- running
FORCE_METHODS = {
    "surface": "surface stress on wall-row elements (sphsolver.numerics.forces.body_force, eqs. 39-41)",
    "pairwise": "sum of fluid-on-body-particle pair forces (sphsolver.numerics.forces.pairwise_force)",
}


def _coefficients(sim, surf, pressure, force="surface"):
    """(C_D pressure, C_D viscous, C_L, C_D bulk) of the force body at sim.t; the
    bulk stress's share is part of the pressure one."""
    sc = sim.scene
    k = forces.force_bodies(sc)[0]
    f = (forces.pairwise_force(sim, k) if force == "pairwise"
         else forces.body_force(sim, k, surf, pressure=pressure))
    u_max, L = sc.params["u_max"], sc.params["L"]
    cp, cv, _ = forces.drag_coefficients(f, sc.rho0, u_max, L)
    q = 0.5 * sc.rho0 * u_max ** 2 * L
    return np.array([cp, cv, f.fy / q, -f.fx_b / q])


def _row(sim, t, coef, inst):
    """One sample: the interval-mean coefficients, the instantaneous C_D, body and fluid."""
    sc = sim.scene
    st = sc.bodies[forces.force_bodies(sc)[0]].motion.state(t)
    dg = sim.diagnostics()
    vals = dict(time=t, cd_pressure=coef[0], cd_viscous=coef[1], cd=coef[0] + coef[1],
                cl=coef[2], cd_bulk=coef[3], cd_instantaneous=inst[0] + inst[1],
                body_x=st[0], body_u=st[2],
                kinetic_energy=dg["kinetic_energy"], max_density_error=dg["max_density_error"],
                dt=sim.dt)
    return {k: float(v) for k, v in vals.items()}


def run_case(re=150.0, scheme="recoupled", particles=PARTICLES, t_end=8.0, c0=SOLVER["c0"],
             sample_dt=0.01, beta_t=SOLVER["beta_t"], shifting=SOLVER["shifting"],
             shifting_form=SOLVER["shifting_form"], fickian_a=SOLVER["fickian_a"],
             pressure="shepard", motion_file=None, progress=None, progress_every=0.25,
             threads=None, max_density_error=SOLVER["max_density_error"], density_diffusion=0.0,
             wall_clearance=SOLVER["wall_clearance"], force="surface", options=None,
             checkpoint=None,
             checkpoint_minutes=0.0, resume=False):
    """Run SPHERIC test 6 and return an xarray Dataset (time series + final snapshot).

    The force is evaluated after every time step; each sample k is the mean
    over the steps in the interval ((k - 1/2) sample_dt, (k + 1/2) sample_dt]
    (weights dt, time stamp = the weighted mean time), so that the sampled
    series is not aliased by the solver's pressure fluctuations at the time
    step scale; the instantaneous value at the sample time is kept as
    ``cd_instantaneous``.  Sample 0 is the state at t = 0.  The run goes
    through the study driver (``studies.driver``); a run the watchdog stops
    is returned with the diagnosis in ``status``.
    progress: callable(str) for progress lines (None: through ``logging``
    every ``progress_every`` of t_end... as the driver reports).
    max_density_error: the watchdog's bound on |rho/rho0 - 1| (SolverOptions).
    density_diffusion: delta of delta-SPH (SolverOptions; 0: off).
    wall_clearance: no-penetration clearance / dx (SolverOptions; 0: off).
    force: a key of FORCE_METHODS (how the force on the square is evaluated).
    options: further SolverOptions fields {name: value} (``options.parse_overrides``),
    applied last; the study's bulk viscosity and acoustic damper (SOLVER) are switched
    off with ``{"bulk_viscosity": 0, "acoustic_damping": 0}``.
    checkpoint: file for the driver's checkpoints (every ``checkpoint_minutes``
    of wall time, and on Ctrl-C, which raises RunInterrupted); with ``resume``
    the run continues from it, bit for bit, and refuses one made with other
    parameters.  The caller removes it once the result is written.
    """
    from ..numerics.simulation import Simulation, SolverOptions
    if force not in FORCE_METHODS:
        raise ValueError(f"force: unknown value {force!r}; allowed: {', '.join(FORCE_METHODS)}")
    if threads:
        use_threads(threads)
    scene = moving_square(re=re, particles=particles, c0=c0, motion_file=motion_file,
                          t_end=max(10.0, t_end + 1.0))
    opts = SolverOptions(scheme=scheme, beta_t=beta_t, shifting=shifting,
                         shifting_form=shifting_form, fickian_a=fickian_a,
                         max_density_error=max_density_error,
                         density_diffusion=density_diffusion, wall_clearance=wall_clearance,
                         **{k: SOLVER[k] for k in ("bulk_viscosity", "acoustic_damping",
                                                   "acoustic_modes")})
    if options:
        opts = dataclasses.replace(opts, **options).validate()
    sim = Simulation(scene, opts)
    solver_options = {f"option_{k}": v for k, v in sim.options_dict().items()}
    surf = forces.polygon_surface(square_vertices(), scene.dx)
    nsample = max(1, int(round(t_end / sample_dt)))
    interval = {}

    def advance(sim, k, tk):
        """Step through sample k's interval, accumulating the dt-weighted coefficients."""
        if k == 0:
            c = _coefficients(sim, surf, pressure, force)
            interval.update(t=0.0, coef=c, inst=c)
            return
        edges = (tk, min((k + 0.5) * sample_dt, t_end)) if k < nsample else (t_end,)
        acc, tw, wsum, inst = np.zeros(4), 0.0, 0.0, None

        def accumulate(sim):
            nonlocal acc, tw, wsum
            c = _coefficients(sim, surf, pressure, force)
            acc += sim.dt * c
            tw += sim.dt * sim.t
            wsum += sim.dt

        for edge in edges:
            sim.run_until(edge, callback=accumulate)
            if inst is None:
                inst = _coefficients(sim, surf, pressure, force)
        interval.update(t=tw / wsum, coef=acc / wsum, inst=inst)

    def measure(sim, k):
        return _row(sim, interval["t"], interval["coef"], interval["inst"])

    def describe(row):
        line = (f"t = {sim.t:6.3f} / {t_end:g} s  steps {sim.nstep:7d}  C_D = {row['cd']:7.3f} "
                f"(p {row['cd_pressure']:6.3f}, v {row['cd_viscous']:6.3f})  max|drho| "
                f"{row['max_density_error']:.4f}")
        if progress is not None:
            progress(line)
        return line

    targets = [min(k * sample_dt, t_end) for k in range(nsample + 1)]
    run = Run(sim, targets, measure, advance=advance, label=f"SPHERIC 6 Re={re:g} {scheme}",
              progress_every=progress_every / t_end if progress_every else 0.0,
              describe=describe, checkpoint=checkpoint, checkpoint_minutes=checkpoint_minutes,
              params=dict(re=float(re), particles=int(particles), t_end=float(t_end),
                          c0=float(c0), sample_dt=float(sample_dt), pressure=pressure,
                          force=force, motion_file=str(motion_file or ""), **solver_options))
    out = run.execute(resume=resume)
    if not out.complete and progress is not None:
        progress(out.status)
    f = sim.fluid()
    params = dict(scene.params)
    params.update(scheme=scheme, t_end=float(t_end), sample_dt=float(sample_dt),
                  beta_t=float(beta_t), shifting=float(shifting), shifting_form=shifting_form,
                  fickian_a=float(fickian_a),
                  pressure_evaluation=pressure if force == "surface" else "pairwise",
                  force_method=f"{FORCE_METHODS[force]}, mean over each sampling interval",
                  reynolds_number=float(re))
    params.update(solver_options)
    info = dict(steps=int(sim.nstep), wall_time_s=float(out.wall_time_s), status=out.status,
                clearance_acted=int(sim.clearance_acted),
                numba_threads=threads_in_use(), t_final=float(sim.t), **io.provenance())
    return _dataset(out.series, f, params, info)


def _dataset(rec, f, params, info):
    ds = xr.Dataset(coords={"time": ("time", np.asarray(rec["time"]),
                                     {"units": "s", "long_name": "time", "standard_name": "time", "axis": "T"})})
    for k, (units, name) in SERIES.items():
        ds[k] = ("time", np.asarray(rec[k]), {"units": units, "long_name": name})
    for k, (units, name) in SNAP.items():
        ds["snapshot_" + k] = ("particle", np.asarray(f[k]), {"units": units, "long_name": name})
    ds["snapshot_time"] = ((), float(info["t_final"]),
                           {"units": "s", "long_name": "time of the particle snapshot"})
    attrs = dict(params)
    attrs.update(info)
    ds.attrs = io.global_attrs(
        "SPHERIC benchmark test 6: drag on a square moving in a box", attrs,
        "Drag and lift coefficients of the square, each sample the mean over its "
        "sampling interval, with the square's position and speed and fluid "
        "diagnostics on time; the fluid particles at the end of the run as "
        "snapshot_* on particle. Nondimensional: rho0 = 1, U_max = 1, L = 1.")
    return ds


def write(ds, path, checkpoint=None):
    """Write atomically (io.write_atomic: a temporary file, then a rename); a complete
    run then removes its ``checkpoint``."""
    io.write_atomic(ds, path)
    if checkpoint and ds.attrs["status"] == "complete" and os.path.exists(checkpoint):
        os.remove(checkpoint)
