"""One mixer case, from parameters to a CF-style NetCDF file (paper section 7).

Used by ``workflow/scripts/run_case.py`` (by hand and from Snakemake):
builds the scene, runs it for the requested revolutions, samples the mixing
index (eq. 43) and diagnostics, stores particle snapshots, writes checkpoints
every few minutes and resumes from them, and writes the result atomically.
"""

import logging
import math
import os
from dataclasses import replace

import numpy as np
import xarray as xr

from .. import io
from ..numerics.analytical import mixing_index
from ..scenes.mixer import GEOMETRY_DEFAULTS
from ..threads import use_threads
from .driver import Run, checkpoint_path, write


# The blades reach full speed over the first quarter revolution (smooth ramp):
# an impulsive start in a weakly compressible fluid sends a pressure shock of
# relative size ~Mach through the chamber.
SPIN_UP_REVOLUTIONS = 0.25
# The sound speed keeps |rho/rho0 - 1| near 1 % (physics.density_variation,
# sphsolver.numerics.soundspeed); the watchdog's 10 % leaves room for the blade tips'
# local peaks and for runs at an explicit Mach number (at Mach 0.1 the tip
# gap reaches 5-7 %, measured after the spin-up at 6,200 particles).
MAX_DENSITY_ERROR = 0.10

# The study's defaults: the one place the command line (sphsolver.cli), the
# workflow config (checked against them by tests/test_defaults.py) and the
# README take them from.  Where they depart from SolverOptions, the reason:
DEFAULTS = dict(
    sc=1000.0,                    # paper eq. 42
    speed_ratio=1.0,              # |omega2 / omega1|: the paper's blades turn equally fast
    hub_separation=1.0,           # hub spacing / L (docs/geometry.md); other speeds need more
    particles=6200,               # the paper's resolution (Table 1)
    revolutions=15.0,             # Table 1 is read at revolution 15
    scheme="recoupled",           # the paper's scheme; the standard one cannot run the mixer
    beta_t=0.4,                   # stable here; D at revolution 2 within 0.6 % of 0.25, 1.6x fewer steps
    shifting=0.05,                # eps of eq. 29
    shifting_form="paper",        # the paper's eqs. 29-34
    fickian_a=2.0,                # A of the fickian form (SolverOptions)
    viscous="explicit",           # SolverOptions' (the acoustic limit binds at Re >= 1)
    transport="conservative",     # eq. 8 with the Taylor correction drove C out of [0, 1]
    # the geometry of docs/geometry.md: left blade horizontal, right vertical;
    # the twin chamber's outline and its waist fillets / L
    blade_phases="hv", outline=GEOMETRY_DEFAULTS["outline"], fillet=GEOMETRY_DEFAULTS["fillet"],
    max_density_error=MAX_DENSITY_ERROR,
    spin_up_revolutions=SPIN_UP_REVOLUTIONS,
    samples_per_revolution=20,
    snapshots=(0.0, 1.0, 2.0, 4.0, 8.0, 15.0),
    checkpoint_minutes=5.0,
)

SERIES = {
    "mixing_index": ("1", "mixing index D_l (paper eq. 43)"),
    "kinetic_energy": ("J m-1", "kinetic energy of the fluid per unit depth"),
    "max_density_error": ("1", "max |rho/rho0 - 1| over fluid particles"),
    "total_concentration": ("m2", "sum of m_i C_i / rho0 over fluid particles"),
    "dt": ("s", "last time step"),
}
# Per rotating body <b> (the blades): the fluid's torque on it about its hub,
# and the power it puts into the fluid, -torque x omega (forces.body_torque:
# the surface-stress integral of eqs. 39-41 with a second-order wall shear).
BODY_SERIES = {
    "torque": ("N", "torque of the fluid on {b} about its hub, per unit depth (N m / m)"),
    "power": ("W m-1", "power {b} puts into the fluid, -torque x omega, per unit depth"),
}
ENERGY_SERIES = {
    "power_total": ("W m-1", "power the blades put into the fluid, per unit depth"),
    "dissipation": ("W m-1", "viscous dissipation rate, integral of 2 mu e:e over the fluid "
                             "(particle sum plus the wall layers), per unit depth"),
}
SNAP = {"x": ("m", "x position of the fluid particle"),
        "y": ("m", "y position of the fluid particle"),
        "u": ("m s-1", "x velocity of the fluid particle"),
        "v": ("m s-1", "y velocity of the fluid particle"),
        "p": ("Pa", "pressure of the fluid particle"),
        "C": ("1", "concentration of the fluid particle")}
SUMMARY = ("One case of the two-blade mixer study (Shamsoddini, Sefid & Fatehi 2014): "
           "the mixing index D and diagnostics on time (revolution as a second "
           "coordinate), and fluid-particle snapshots on snapshot x particle, in the "
           "initial particle order. Global attributes hold every run parameter; "
           "parameter_units gives their units.")


class _Snapshots:
    """Particle snapshots taken during a run (checkpointed with it by the driver)."""

    def __init__(self, nsnap, nf):
        self.snap = {k: np.full((nsnap, nf), np.nan) for k in SNAP}
        self.snap_done = np.zeros(nsnap, bool)

    def to_arrays(self):
        d = {"snap_" + k: v for k, v in self.snap.items()}
        d["snap_done"] = self.snap_done
        return d

    def from_arrays(self, d):
        self.snap = {k: d["snap_" + k].copy() for k in SNAP}
        self.snap_done = d["snap_done"].copy()


def _sample(sim, t_rev, C_mean):
    """One sample of the time series: the mixing index (eq. 43) and diagnostics."""
    f = sim.fluid()
    dg = sim.diagnostics()
    row = {"time": sim.t, "revolution": sim.t / t_rev,
           "mixing_index": mixing_index(f["C"], C_mean)}
    row.update({k: dg[k] for k in ("kinetic_energy", "max_density_error", "total_concentration")})
    row["dt"] = sim.dt
    row.update(_energy(sim))
    return row, f


def rotating_bodies(scene):
    """Indices and names of the bodies that turn (the blades)."""
    return [(k, b.name) for k, b in enumerate(scene.bodies)
            if getattr(b.motion, "omega", 0.0) != 0.0]


def _energy(sim):
    """Torque and power of each blade, their total, and the viscous dissipation.

    Read only: nothing here changes the run (the D series is the same with
    and without these diagnostics).
    """
    from ..numerics import forces
    row, total = {}, 0.0
    for k, name in rotating_bodies(sim.scene):
        omega = sim.scene.bodies[k].motion.state(sim.t)[7]
        torque = sum(forces.body_torque(sim, k))
        row[f"torque_{name}"] = torque
        row[f"power_{name}"] = -torque * omega
        total += -torque * omega
    row["power_total"] = total
    row["dissipation"] = sim.viscous_dissipation() + sum(
        forces.wall_layer_dissipation(sim, k) for k in range(len(sim.scene.bodies)))
    return row


def _dataset(series, snaps, params, snap_revs, half, info):
    s = series
    ds = xr.Dataset(coords={"time": ("time", np.asarray(s["time"]),
                                     {"units": "s", "long_name": "time", "standard_name": "time",
                                      "axis": "T"})})
    ds = ds.assign_coords(revolution=("time", np.asarray(s["revolution"]),
                                      {"units": "1", "long_name": "blade revolutions"}))
    for k, (units, name) in SERIES.items():
        ds[k] = ("time", np.asarray(s[k]), {"units": units, "long_name": name})
    for k in sorted(s):
        kind, _, body = k.partition("_")
        if kind in BODY_SERIES and body:
            units, name = BODY_SERIES[kind]
            ds[k] = ("time", np.asarray(s[k]), {"units": units, "long_name": name.format(b=body)})
    for k, (units, name) in ENERGY_SERIES.items():
        if k in s:
            ds[k] = ("time", np.asarray(s[k]), {"units": units, "long_name": name})
    if "power_total" in s:
        # trapezoidal rule over the samples (20 per revolution)
        t, p = np.asarray(s["time"]), np.asarray(s["power_total"])
        energy = np.concatenate([[0.0], np.cumsum(0.5 * (p[1:] + p[:-1]) * np.diff(t))])
        ds["energy_input"] = ("time", energy, {
            "units": "J m-1", "long_name": "energy the blades put into the fluid since t = 0, "
                                          "per unit depth (trapezoidal rule over the samples)"})
    ds = ds.assign_coords(snapshot_revolution=("snapshot", np.asarray(snap_revs, float),
                                               {"units": "1",
                                                "long_name": "blade revolutions at the snapshot"}))
    for k, (units, name) in SNAP.items():
        ds["snapshot_" + k] = (("snapshot", "particle"), snaps.snap[k],
                           {"units": units, "long_name": name})
    ds["initial_half"] = ("particle", half.astype(np.int8),
                       {"units": "1", "long_name": "initial half (1 upper, 0 lower)"})
    attrs = dict(params)
    attrs.update(info)
    ds.attrs = io.global_attrs("Two-blade mixer: mixing index time series and snapshots",
                                attrs, SUMMARY)
    return ds


def _write_vtk(folder, rev, f):
    from pyevtk.hl import pointsToVTK  # well-kept writer of ParaView-readable .vtu files
    os.makedirs(folder, exist_ok=True)
    z = np.zeros_like(f["x"])
    pointsToVTK(os.path.join(folder, f"snapshot_rev{rev:g}"), np.ascontiguousarray(f["x"]),
                np.ascontiguousarray(f["y"]), z,
                data={k: np.ascontiguousarray(f[k]) for k in ("u", "v", "p", "C")})


D = DEFAULTS


def case_scene(geometry, rotation, re, sc=D["sc"], particles=D["particles"],
               revolutions=D["revolutions"], scene=None, speed_ratio=D["speed_ratio"],
               hub_separation=D["hub_separation"], blade_phases=D["blade_phases"],
               outline=D["outline"], fillet=D["fillet"],
               spin_up_revolutions=D["spin_up_revolutions"], mach=None, density_variation=None):
    """The mixer Scene of one case (the run_case parameters that shape it)."""
    from ..scenes.mixer import BLADE_PHASES, build_mixer
    return build_mixer(geometry=geometry, rotation=rotation, re=re, sc=sc, particles=particles,
                       revolutions=revolutions, scene_file=scene, speed_ratio=speed_ratio,
                       spin_up_rev=spin_up_revolutions,
                       **({} if mach is None else {"mach": float(mach)}),
                       **({} if density_variation is None
                          else {"density_variation": float(density_variation)}),
                       # the scene file holds its own hubs, blades and outline
                       **({} if scene else dict(
                           hub_separation=hub_separation, outline=outline, fillet=fillet,
                           phase_left_deg=BLADE_PHASES[blade_phases][0],
                           phase_right_deg=BLADE_PHASES[blade_phases][1])))


def run_case(geometry, rotation, re, output, sc=D["sc"], speed_ratio=D["speed_ratio"],
             hub_separation=D["hub_separation"], particles=D["particles"],
             revolutions=D["revolutions"], scheme=D["scheme"], beta_t=D["beta_t"],
             shifting=D["shifting"], shifting_form=D["shifting_form"],
             fickian_a=D["fickian_a"], scene=None,
             samples_per_revolution=D["samples_per_revolution"], snapshots=D["snapshots"],
             checkpoint_minutes=D["checkpoint_minutes"], resume=False, vtk=None,
             transport=D["transport"], blade_phases=D["blade_phases"], outline=D["outline"],
             fillet=D["fillet"], viscous=D["viscous"], threads=None,
             progress_percent=5.0, spin_up_revolutions=D["spin_up_revolutions"],
             max_density_error=D["max_density_error"], keep_diverged=False, mach=None,
             density_variation=None, options=None):
    """Run one mixer case and write ``output`` (NetCDF).  Returns the Dataset.

    With a ``scene`` file, ``geometry`` may be None: the file's ``name`` labels
    the case.  On divergence the series recorded so far go to
    ``<output stem>.partial.nc`` (attribute ``status`` holds the watchdog's
    diagnosis) and the error is re-raised with that path as ``partial``;
    with keep_diverged (studies in which a diverged run is a result, e.g. the
    speed/accuracy front) they go to ``output`` itself, status "diverged: ...",
    and the Dataset is returned.  A Ctrl-C stops the run at the next sample,
    writes a checkpoint and raises :class:`RunInterrupted`; a resume whose
    checkpoint was made with other parameters raises :class:`ResumeMismatch`.
    ``options``: further SolverOptions fields, {name: value} (e.g.
    bulk_viscosity), over those the keywords set; every option that ran is
    recorded as an ``option_*`` attribute.
    """
    from ..numerics.options import TRANSPORTS
    from ..numerics.simulation import Simulation, SolverOptions
    if threads:
        use_threads(threads)
    scn = case_scene(geometry, rotation, re, sc=sc, particles=particles, revolutions=revolutions,
                     scene=scene, speed_ratio=speed_ratio, hub_separation=hub_separation,
                     blade_phases=blade_phases, outline=outline, fillet=fillet,
                     spin_up_revolutions=spin_up_revolutions, mach=mach,
                     density_variation=density_variation)
    opts = SolverOptions(scheme=scheme, beta_t=beta_t, shifting=shifting,
                         shifting_form=shifting_form, fickian_a=fickian_a,
                         conservative_diffusion=TRANSPORTS[transport], viscous=viscous,
                         max_density_error=max_density_error)
    opts = replace(opts, **(options or {})).validate()
    sim = Simulation(scn, opts)
    logging.getLogger(__name__).info("%s", _sound_speed_line(scn.params))
    if geometry is None:
        geometry = scn.params["geometry"]   # the scene file's name
    omega = abs(float(scn.params["omega"]))
    t_rev = 2 * math.pi / omega
    C0 = scn.fluid_C
    C_mean = float(np.mean(C0))
    half = np.asarray(scn.labels.get("half", C0 > 0.5))
    snap_revs = sorted({float(r) for r in snapshots if r <= revolutions + 1e-9})
    # with a scene file the hubs, blades and outline are the file's (scene_* attributes)
    geo = dict(hub_separation=float(hub_separation), blade_phases=blade_phases,
               outline=outline, fillet=float(fillet))
    if scene:
        geo = dict.fromkeys(geo, "scene file")
    params = dict(geometry=geometry, rotation=rotation, re=float(re), sc=float(sc),
                  speed_ratio=float(speed_ratio), hub_separation=geo["hub_separation"],
                  particles=int(particles), revolutions=float(revolutions), scheme=scheme,
                  beta_t=float(beta_t), shifting=float(shifting),
                  shifting_form=shifting_form, fickian_a=float(fickian_a),
                  transport=transport, conservative_diffusion=TRANSPORTS[transport],
                  blade_phases=geo["blade_phases"], outline=geo["outline"], fillet=geo["fillet"],
                  viscous=viscous,
                  samples_per_revolution=int(samples_per_revolution),
                  spin_up_revolutions=float(spin_up_revolutions),
                  max_density_error=float(opts.max_density_error),
                  scene_file=scene or "", omega=omega, t_revolution=t_rev,
                  # the c0 that ran: --mach, or the scene's criterion at its delta
                  mach=float(scn.params["mach"]), c0_criterion=scn.params["c0_criterion"],
                  density_variation=float(scn.params["density_variation"]))
    params.update({"scene_" + k: v for k, v in scn.params.items()})
    # every solver option that ran (condition_limit, skin, ...), as SPHERIC 6 records them
    params.update({f"option_{k}": v for k, v in sim.options_dict().items()})
    snaps = _Snapshots(len(snap_revs), scn.n_fluid)
    n_samples = int(round(revolutions * samples_per_revolution))

    def measure(sim, k):
        row, f = _sample(sim, t_rev, C_mean)
        for m, r in enumerate(snap_revs):
            if not snaps.snap_done[m] and row["revolution"] >= r - 1e-9:
                for key in SNAP:
                    snaps.snap[key][m] = f[key]
                snaps.snap_done[m] = True
                if vtk:
                    _write_vtk(vtk, r, f)
        return row

    ckpt = checkpoint_path(output)
    run = Run(sim, list(np.linspace(0.0, revolutions * t_rev, n_samples + 1)), measure,
              label=f"{geometry}/{rotation} Re={re:g}", progress_every=progress_percent / 100.0,
              describe=lambda row: f"revolution {row['revolution']:.2f}/{revolutions:g}, "
                                   f"D={row['mixing_index']:.4f}",
              checkpoint=ckpt, checkpoint_minutes=checkpoint_minutes, state=snaps,
              params=params)
    out = run.execute(resume=resume)
    info = dict(n_fluid_particles=scn.n_fluid, n_total_particles=scn.n_fluid + scn.n_boundary,
                steps=sim.nstep, wall_time_s=out.wall_time_s, status=out.status,
                total_concentration_drift=_drift(out.series), **io.provenance())
    ds = _dataset(out.series, snaps, params, snap_revs, half, info)
    write(ds, output, out, keep_diverged, checkpoint=ckpt)
    return ds


def _sound_speed_line(p):
    """'c0 = ... (Mach ...), set by ...' for the run's log."""
    if p["c0_criterion"] == "mach":
        return f"c0 = {p['c0']:.4g} m/s: Mach {p['mach']:.4g} given"
    return (f"c0 = {p['c0']:.4g} m/s (Mach {p['mach']:.4g}), set by the {p['c0_criterion']} "
            f"criterion at density variation {p['density_variation']:g}: p/rho = "
            f"{p['c0_pressure_' + p['c0_criterion']] / p['tip_speed'] ** 2:.3g} U^2")


def _drift(series):
    tc = series["total_concentration"]
    if len(tc) < 2 or tc[0] == 0:
        return 0.0
    return float(abs(tc[-1] - tc[0]) / abs(tc[0]))
