#!/usr/bin/env python
"""Run SPHERIC benchmark test 6 (moving square, paper section 6) and write its NetCDF file.

By hand, e.g.

    python workflow/scripts/spheric6.py --re 150 --output spheric6_Re150.nc

(the study's validated settings; 8-16 min on one core, by host) or, coarse and quick,

    python workflow/scripts/spheric6.py --re 150 --particles 5000 --output coarse.nc

Samples the drag coefficient C_D (pressure and viscous parts, sphsolver.numerics.forces)
every --sample-dt seconds and writes a CF-style NetCDF file (variables
cd_pressure, cd_viscous, cd on dimension time; the final fluid x, y, u, v, p
as snapshot_* on dimension particle; every run parameter, the step count and
the wall time as global attributes), atomically.  With the reference folder
present it also prints the run's deviation from the benchmark reference.
The run logic lives in ``sphsolver.studies.spheric6.run_case``.

The validation set behind results/validation/spheric6_table.md is the study's
defaults (sphsolver.studies.spheric6.SOLVER and PARTICLES: 40,000 particles,
c0 = 20, the acoustic damper, the bulk viscosity and the wall clearance), one
thread; ``snakemake --cores 2 validation`` runs it (the options spelt out from
the config's spheric6_validation), then ``spheric6_report.py``:

    for re in 150 100 50; do for s in recoupled standard; do
      python workflow/scripts/spheric6.py --re $re --scheme $s \
        --output results/validation/spheric6_Re$(printf %03d $re)_$s.nc; done; done

The folder's earlier sets (suffixes _c40, _xi0, _zeta0, _n20000, ...) record
their own options in their attributes (``option_*``, ``c0``, ``n_fluid``).
"""

import argparse
import math
import sys
from pathlib import Path

import checkout  # noqa: E402,F401  (this folder: the checkout's sphsolver)
from sphsolver import cli, errors
from sphsolver.numerics.options import (  # noqa: E402  (no Numba)
    SCHEMES, SHIFTING_FORMS, check_overrides, parse_overrides)


def build_parser():
    p = cli.OneLineParser(
        prog="spheric6.py",
        description="SPHERIC test 6: drag on a square moving through a closed box "
                    "(Re = U_max L / nu), written to NetCDF.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter, allow_abbrev=False)
    p.add_argument("--re", type=float, default=150.0, help="Reynolds number (> 0; benchmark: 50, 100, 150)")
    p.add_argument("--scheme", choices=tuple(SCHEMES), default="recoupled",
                   help="time stepping scheme")
    p.add_argument("--particles", type=int, default=None,
                   help="approximate number of fluid particles (>= 500); default: the study's "
                        "(sphsolver.studies.spheric6.PARTICLES: 40000)")
    p.add_argument("--t-end", type=float, default=8.0, help="end time [s] (> 0)")
    p.add_argument("--c0", type=float, default=20.0, help="artificial sound speed (> 1)")
    p.add_argument("--beta-t", type=float, default=0.25, help="time-step factor of eq. 28, in (0, 1]")
    p.add_argument("--shifting", type=float, default=0.05,
                   help="shifting coefficient eps of eq. 29 (>= 0; 0: no shifting of either form)")
    p.add_argument("--shifting-form", choices=tuple(SHIFTING_FORMS), default=None,
                   help="paper (eps R_i every step, eqs. 29-34) or fickian "
                        "(dr = -A h U dt grad C, per unit time); default: the study's "
                        "(sphsolver.studies.spheric6.SOLVER: fickian)")
    p.add_argument("--fickian-a", type=float, default=None,
                   help="coefficient A of the fickian form (> 0; default: the study's, 2)")
    p.add_argument("--pressure", choices=("shepard", "linear"), default="shepard",
                   help="wall-pressure evaluation for the force (sphsolver.numerics.forces)")
    p.add_argument("--max-density-error", type=float, default=0.05,
                   help="watchdog bound on |rho/rho0 - 1| (stops a diverging run), in (0, 1)")
    p.add_argument("--density-diffusion", type=float, default=0.0, metavar="DELTA",
                   help="delta of delta-SPH density diffusion, >= 0 (about 0.1; 0: off)")
    p.add_argument("--wall-clearance", type=float, default=None, metavar="FRACTION",
                   help="no-penetration: keep fluid at least this x dx in front of walls, "
                        "in [0, 0.5) (0: off); default: the study's (SOLVER: 0.25)")
    p.add_argument("--force", choices=["surface", "pairwise"], default="surface",
                   help="force on the square: surface stress (eqs. 39-41) or the sum of the "
                        "fluid-on-body-particle pair forces")
    p.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                   help="any further SolverOptions field, e.g. corrected=false (repeatable); "
                        "the study's bulk viscosity and acoustic damper (SOLVER: "
                        "bulk_viscosity=3, acoustic_damping=0.5, acoustic_modes=10) are "
                        "switched off with bulk_viscosity=0 and acoustic_damping=0")
    p.add_argument("--sample-dt", type=float, default=0.01, help="C_D sampling interval [s]")
    p.add_argument("--motion-file", type=Path, default=None,
                   help="use this Motion_Body.dat instead of the Gaussian fit of the pulse")
    p.add_argument("--reference-dir", type=Path, default=None,
                   help="folder of the benchmark's Force_Re*.dat (only for the summary printed at the end; default: the copies shipped in sphsolver/data/spheric6)")
    p.add_argument("--threads", type=int, default=1, help="Numba threads")
    p.add_argument("--output", type=Path, required=True, help="NetCDF file to write (.nc)")
    p.add_argument("--checkpoint-minutes", type=float, default=5.0, metavar="MIN",
                   help="wall-time minutes between checkpoints (<output>.ckpt.npz), >= 0 "
                        "(0: only on Ctrl-C)")
    p.add_argument("--resume", action="store_true",
                   help="continue from the output's checkpoint if there is one (refused if it "
                        "was made with other parameters)")
    return p


# SolverOptions that have a flag of their own (the run records them under their names)
FLAGGED = {"scheme": "--scheme", "beta_t": "--beta-t", "shifting": "--shifting",
           "shifting_form": "--shifting-form", "fickian_a": "--fickian-a",
           "max_density_error": "--max-density-error", "density_diffusion": "--density-diffusion",
           "wall_clearance": "--wall-clearance"}


def validate(args):
    errors = []

    def bad(name, value, allowed):
        errors.append(f"argument {name}: {value!r} is not allowed; allowed: {allowed}")

    if not (args.re > 0 and math.isfinite(args.re)):
        bad("--re", args.re, "a number > 0")
    if args.particles is not None and args.particles < 500:
        bad("--particles", args.particles, "an integer >= 500")
    if not args.t_end > 0:
        bad("--t-end", args.t_end, "a number > 0")
    if not args.c0 > 1:
        bad("--c0", args.c0, "a number > 1")
    if not 0 < args.beta_t <= 1:
        bad("--beta-t", args.beta_t, "a number in (0, 1]")
    if not args.shifting >= 0:
        bad("--shifting", args.shifting, "a number >= 0")
    if args.fickian_a is not None and not args.fickian_a > 0:
        bad("--fickian-a", args.fickian_a, "a number > 0")
    if not 0 < args.max_density_error < 1:
        bad("--max-density-error", args.max_density_error, "a number in (0, 1)")
    if not args.density_diffusion >= 0:
        bad("--density-diffusion", args.density_diffusion, "a number >= 0")
    if args.wall_clearance is not None and not 0 <= args.wall_clearance < 0.5:
        bad("--wall-clearance", args.wall_clearance, "a number in [0, 0.5)")
    if not 0 < args.sample_dt <= args.t_end:
        bad("--sample-dt", args.sample_dt, "a number in (0, --t-end]")
    if args.threads < 1:
        bad("--threads", args.threads, "an integer >= 1")
    if not args.checkpoint_minutes >= 0:
        bad("--checkpoint-minutes", args.checkpoint_minutes, "a number >= 0")
    if args.output.suffix != ".nc":
        bad("--output", str(args.output), "a file name ending in .nc")
    errors += check_overrides(args.option, FLAGGED)[1]
    if args.motion_file is not None and not args.motion_file.is_file():
        bad("--motion-file", str(args.motion_file), "an existing Motion_Body.dat")
    return errors


def _run(argv):
    args = build_parser().parse_args(argv)
    problems = validate(args)
    if problems:
        raise errors.UserError("; ".join(problems))
    cli.writable_folder(args.output, "--output")
    cli.use_threads(args.threads)
    from sphsolver.studies import spheric6 as s6

    print(f"SPHERIC test 6: Re = {args.re:g}, scheme {args.scheme}, "
          f"~{args.particles or s6.PARTICLES} particles, "
          f"c0 = {args.c0:g}, t_end = {args.t_end:g} s -> {args.output}", flush=True)
    ckpt = s6.checkpoint_path(args.output)
    ds = s6.run_case(re=args.re, scheme=args.scheme, t_end=args.t_end,
                     c0=args.c0, sample_dt=args.sample_dt, beta_t=args.beta_t,
                     shifting=args.shifting, pressure=args.pressure,
                     **{k: v for k, v in (("particles", args.particles),
                                          ("shifting_form", args.shifting_form),
                                          ("fickian_a", args.fickian_a),
                                          ("wall_clearance", args.wall_clearance))
                        if v is not None},
                     max_density_error=args.max_density_error,
                     density_diffusion=args.density_diffusion,
                     force=args.force, options=parse_overrides(args.option),
                     motion_file=str(args.motion_file) if args.motion_file else None,
                     progress=lambda s: print(s, flush=True), threads=args.threads,
                     checkpoint=ckpt, checkpoint_minutes=args.checkpoint_minutes,
                     resume=args.resume)
    s6.write(ds, args.output, checkpoint=ckpt)
    print(f"wrote {args.output}: {ds.attrs['steps']} steps, {ds.attrs['wall_time_s']:.1f} s wall, "
          f"status {ds.attrs['status']}", flush=True)
    ref_file = s6.reference_file(args.reference_dir, args.re)
    if ref_file.is_file() and ds["time"].values[-1] >= s6.WINDOW[1] - s6.COVER_TOL:
        m = s6.metrics(ds, s6.read_reference(args.reference_dir, args.re))
        print("vs reference over t in [1.5, 8]: MAD {mad_percent:.2f} % (raw reference "
              "{mad_raw_percent:.2f} %), noise {noise:.3f} (fast {noise_fast:.3f}), mean C_D {mean_cd:.3f} "
              "(reference {mean_cd_reference:.3f})".format(**m), flush=True)
        if "noise_no_bulk" in m:
            print("without the bulk stress in the force: MAD {mad_no_bulk_percent:.2f} %, "
                  "noise {noise_no_bulk:.3f} (fast {noise_fast_no_bulk:.3f}), "
                  "mean C_D {mean_cd_no_bulk:.3f}".format(**m),
                  flush=True)
    elif not ref_file.is_file():
        print(f"(no reference file {ref_file}: comparison skipped)", flush=True)
    return errors.EXIT_OK if ds.attrs["status"] == "complete" else errors.EXIT_DIVERGED


def main(argv=None):
    """Exit status as sphsolver.errors: 0 done, 2 bad input, 3 stopped by the watchdog
    (the file is written, its 'status' attribute holds the diagnosis)."""
    return cli.guard(_run, argv, "spheric6.py")


if __name__ == "__main__":
    sys.exit(main())
