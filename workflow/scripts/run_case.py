#!/usr/bin/env python
"""Run one mixer case (paper sections 7-8) and write its NetCDF file.

Used by the Snakemake rule ``run_case`` and equally by hand, e.g.

    python workflow/scripts/run_case.py --geometry twin --rotation co --re 3.94 \\
        --particles 800 --revolutions 0.5 --output results/cases/test.nc

This script is only the command-line front end: it checks the options and
hands them to ``sphsolver.mixer_case.run_case(**kwargs)``, one keyword per
option (dashes as underscores; paths as str, --snapshots as a sorted tuple of
floats).
Bad values stop it with exit status 2 and a message naming the option and the
allowed values, before anything is written.
"""

import argparse
import logging
import math
import os
import sys
from pathlib import Path

GEOMETRIES = ("circular", "twin")
ROTATIONS = ("co", "counter")
SCHEMES = ("recoupled", "standard")
MIN_PARTICLES = 200
DEFAULT_SNAPSHOTS = "0,1,2,4,8,15"


class _HelpFormatter(argparse.HelpFormatter):
    """Show '(default: ...)' only for options that have a meaningful default."""

    def _get_help_string(self, action):
        text = action.help or ""
        if action.default not in (None, False, argparse.SUPPRESS) and "%(default)" not in text:
            text += " (default: %(default)s)"
        return text


def build_parser():
    p = argparse.ArgumentParser(
        prog="run_case.py",
        description=(
            "Simulate one two-blade mixer case with the sphsolver WCSPH solver "
            "and write the time series (mixing index, kinetic energy, density "
            "error, total concentration, time step) and particle snapshots to "
            "a NetCDF file."
        ),
        formatter_class=_HelpFormatter,
        allow_abbrev=False,
    )
    case = p.add_argument_group("case")
    case.add_argument("--geometry", required=True, choices=GEOMETRIES,
                      help="chamber shape: circular, or twin (two lobes of equal total area)")
    case.add_argument("--rotation", required=True, choices=ROTATIONS,
                      help="blade rotation sense: co (omega1/omega2 = +1) or counter (-1)")
    case.add_argument("--re", required=True, type=float, metavar="RE",
                      help="Reynolds number Re = L^2 omega / (2 nu), > 0 (paper: 3.94, 5.91, 7.88)")
    case.add_argument("--sc", type=float, default=1000.0, metavar="SC",
                      help="Schmidt number Sc = nu / alpha, > 0")
    case.add_argument("--scene", type=Path, default=None, metavar="FILE",
                      help="YAML file of scene parameters overriding the default geometry "
                           "(docs/geometry.md); must exist")

    num = p.add_argument_group("numerics")
    num.add_argument("--particles", type=int, default=6200, metavar="N",
                     help=f"approximate number of fluid particles, >= {MIN_PARTICLES}")
    num.add_argument("--revolutions", type=float, default=15.0, metavar="R",
                     help="blade revolutions to simulate, > 0")
    num.add_argument("--scheme", choices=SCHEMES, default="recoupled",
                     help="time stepping: recoupled (paper eqs. 18-27) or standard WCSPH (eqs. 14-17)")
    num.add_argument("--beta-t", type=float, default=0.4, metavar="BETA",
                     help="time-step factor beta_t of eq. 28, 0 < BETA <= 2")
    num.add_argument("--shifting", type=float, default=0.05, metavar="EPS",
                     help="particle-shifting coefficient of eqs. 29-34, >= 0 (0 disables shifting)")
    num.add_argument("--conservative-diffusion", action=argparse.BooleanOptionalAction,
                     default=True,
                     help="concentration: pairwise antisymmetric diffusion, no Taylor "
                          "correction of C by shifting (conserves total C, keeps C in "
                          "[0, 1]); --no-conservative-diffusion: eq. 8 and the Taylor "
                          "correction of eq. 34, as printed (not bounded: C left [0, 1] "
                          "over 15 revolutions)")
    num.add_argument("--threads", type=int, default=1, metavar="N",
                     help="Numba threads for this case, >= 1")

    out = p.add_argument_group("output")
    out.add_argument("--output", required=True, type=Path, metavar="FILE",
                     help="NetCDF file to write (must end in .nc)")
    out.add_argument("--samples-per-revolution", type=int, default=20, metavar="K",
                     help="time-series samples per blade revolution, >= 1")
    out.add_argument("--snapshots", default=None, metavar="LIST",
                     help="comma-separated revolutions at which particle snapshots are stored, "
                          f"each in [0, --revolutions] (default: those of {DEFAULT_SNAPSHOTS} "
                          "within --revolutions, plus the last revolution)")
    out.add_argument("--vtk", type=Path, default=None, metavar="DIR",
                     help="also write ParaView (VTK) particle files to DIR at the snapshots")
    out.add_argument("--checkpoint-minutes", type=float, default=5.0, metavar="MIN",
                     help="wall-time minutes between checkpoints, >= 0 (0 disables checkpoints)")
    out.add_argument("--keep-diverged", action="store_true",
                     help="if the watchdog stops the run, write what was computed to --output "
                          "(its 'status' attribute holds the diagnosis) and exit 0, for "
                          "studies in which a diverged run is a result; by default it goes "
                          "to <output stem>.partial.nc and the exit status is 1")
    out.add_argument("--resume", action="store_true",
                     help="continue from this case's checkpoint if one exists "
                          "(otherwise start from t = 0)")
    return p


def _parse_snapshots(text):
    """'0,1,2.5' -> (0.0, 1.0, 2.5); raises ValueError on a bad entry."""
    items = [s.strip() for s in str(text).split(",") if s.strip()]
    if not items:
        raise ValueError("empty list")
    return tuple(sorted({float(s) for s in items}))


def validate_args(args):
    """Check option values; return a list of messages (empty when all is well).

    Each message names the option, the value and the allowed values.  Choices
    (--geometry, --rotation, --scheme) and number syntax are already enforced
    by argparse; this checks ranges, files and the snapshot list.
    """
    errors = []

    def check(option, value, ok, allowed):
        if value is None:
            return
        bad = isinstance(value, float) and not math.isfinite(value)
        if bad or not ok(value):
            errors.append(f"argument {option}: {value!r} is not allowed; allowed: {allowed}")

    if getattr(args, "geometry", None) not in GEOMETRIES:
        errors.append(f"argument --geometry: {args.geometry!r} is not allowed; "
                      f"allowed: {', '.join(GEOMETRIES)}")
    if getattr(args, "rotation", None) not in ROTATIONS:
        errors.append(f"argument --rotation: {args.rotation!r} is not allowed; "
                      f"allowed: {', '.join(ROTATIONS)}")
    if getattr(args, "scheme", None) not in SCHEMES:
        errors.append(f"argument --scheme: {args.scheme!r} is not allowed; "
                      f"allowed: {', '.join(SCHEMES)}")
    check("--re", args.re, lambda v: v > 0, "a number > 0")
    check("--sc", args.sc, lambda v: v > 0, "a number > 0")
    check("--particles", args.particles, lambda v: v >= MIN_PARTICLES,
          f"an integer >= {MIN_PARTICLES}")
    check("--revolutions", args.revolutions, lambda v: v > 0, "a number > 0")
    check("--beta-t", args.beta_t, lambda v: 0 < v <= 2, "a number in (0, 2]")
    check("--shifting", args.shifting, lambda v: v >= 0, "a number >= 0")
    check("--samples-per-revolution", args.samples_per_revolution, lambda v: v >= 1,
          "an integer >= 1")
    check("--checkpoint-minutes", args.checkpoint_minutes, lambda v: v >= 0, "a number >= 0")
    check("--threads", args.threads, lambda v: v >= 1, "an integer >= 1")

    if args.snapshots is None:
        pass  # default list, fitted to --revolutions by parse_args
    else:
        try:
            snaps = _parse_snapshots(args.snapshots)
        except ValueError:
            errors.append(f"argument --snapshots: {args.snapshots!r} is not allowed; "
                          "allowed: a comma-separated list of numbers, e.g. 0,1,2,4,8,15")
        else:
            limit = args.revolutions if isinstance(args.revolutions, (int, float)) else math.inf
            outside = [s for s in snaps if not (0 <= s <= limit) or not math.isfinite(s)]
            if outside:
                errors.append(f"argument --snapshots: {', '.join(f'{s:g}' for s in outside)} "
                              f"not allowed; allowed: revolutions in [0, {limit:g}] "
                              "(--revolutions)")

    if args.output is None or Path(args.output).suffix != ".nc":
        errors.append(f"argument --output: {str(args.output)!r} is not allowed; "
                      "allowed: a file name ending in .nc")
    elif Path(args.output).is_dir():
        errors.append(f"argument --output: {str(args.output)!r} is a directory; "
                      "allowed: a file name ending in .nc")
    if args.scene is not None and not Path(args.scene).is_file():
        errors.append(f"argument --scene: {str(args.scene)!r} is not an existing file; "
                      "allowed: a path to a scene parameter file")
    if args.vtk is not None and Path(args.vtk).exists() and not Path(args.vtk).is_dir():
        errors.append(f"argument --vtk: {str(args.vtk)!r} exists and is not a directory; "
                      "allowed: a directory path")
    return errors


def parse_args(argv=None):
    """Parse and validate; exits with status 2 and a message on bad values."""
    parser = build_parser()
    args = parser.parse_args(argv)
    errors = validate_args(args)
    if errors:
        parser.error("\n  ".join(errors))
    if args.snapshots is None:
        default = _parse_snapshots(DEFAULT_SNAPSHOTS)
        args.snapshots = tuple(sorted({s for s in default if s <= args.revolutions}
                                      | {args.revolutions}))
    else:
        args.snapshots = _parse_snapshots(args.snapshots)
    return args


def _import_run_case():
    """Import sphsolver.mixer_case.run_case, from ../../src if not installed."""
    try:
        from sphsolver.mixer_case import run_case
    except ModuleNotFoundError as err:
        if err.name not in ("sphsolver", "sphsolver.mixer_case"):
            raise
        src = Path(__file__).resolve().parents[2] / "src"
        if err.name == "sphsolver" and (src / "sphsolver").is_dir():
            sys.path.insert(0, str(src))
            from sphsolver.mixer_case import run_case
        else:
            raise
    return run_case


def main(argv=None):
    args = parse_args(argv)
    # The solver reports progress through `logging`; send it to stderr (the job log).
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s %(levelname)s: %(message)s")
    # Numba reads its thread count when it is first imported.
    os.environ["NUMBA_NUM_THREADS"] = str(args.threads)
    try:
        run_case = _import_run_case()
    except ImportError as err:
        print(f"run_case.py: error: the solver entry point sphsolver.mixer_case.run_case "
              f"is not available ({err})", file=sys.stderr)
        return 1
    args.output.parent.mkdir(parents=True, exist_ok=True)
    # Paths as plain strings: they end up in NetCDF attributes.
    kwargs = {k: str(v) if isinstance(v, Path) else v for k, v in vars(args).items()}
    run_case(**kwargs)
    return 0


if __name__ == "__main__":
    sys.exit(main())
