"""Command line of one mixer case: ``sphsolver-case`` (= ``workflow/scripts/run_case.py``).

    sphsolver-case --geometry twin --rotation co --re 3.94 --output twin-co.nc
    sphsolver-case --scene my_mixer.yaml --rotation co --re 3.94 --output mine.nc

The options are checked before anything is written; each one maps to a
keyword of :func:`sphsolver.studies.mixer.run_case` (dashes as underscores).
A user's mistake ends in one line with a documented exit code
(:mod:`sphsolver.errors`): 2 bad input, 3 stopped by the watchdog, 130
interrupted; ``--debug`` shows the traceback as well.
"""

import argparse
import logging
import math
import sys
import tempfile
import traceback
from pathlib import Path

from .errors import EXIT_DIVERGED, EXIT_INTERRUPTED, EXIT_OK, UserError
from .numerics.options import check_overrides, parse_overrides
from .studies import sweep
from .studies.mixer import DEFAULTS
from .threads import use_threads  # noqa: F401  (the scripts call cli.use_threads)

# --------------------------------------------------------------------------- errors
class OneLineParser(argparse.ArgumentParser):
    """argparse whose errors are one line (no usage block), exit status 2."""

    def error(self, message):
        raise UserError(f"{message} (see --help)")


def _one_line(text):
    return "; ".join(line.strip() for line in str(text).splitlines() if line.strip())


def guard(main, argv=None, prog=None):
    """Run ``main(argv)`` and turn the errors a user can cause into one line and an exit code.

    Exit codes as in :mod:`sphsolver.errors`.  With ``--debug`` in argv the
    traceback is printed first.  Anything else is a bug and propagates
    (Python prints its traceback, exit status 1).
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    prog = prog or Path(sys.argv[0]).name or "sphsolver-case"
    debug = "--debug" in argv
    try:
        return main(argv)
    except UserError as exc:
        error, code, line = exc, exc.exit_code, f"error: {_one_line(exc)}"
    except KeyboardInterrupt as exc:
        error, code = exc, EXIT_INTERRUPTED
        line = "interrupted before a checkpoint could be written; nothing was saved"
    except Exception as exc:   # the watchdog and Ctrl-C during a run
        error = exc
        from .errors import RunInterrupted
        from .numerics.simulation import SimulationDiverged
        if isinstance(exc, RunInterrupted):
            code, line = exc.exit_code, _one_line(exc)
        elif isinstance(exc, SimulationDiverged):
            partial = getattr(exc, "partial", None)
            kept = f"; what was computed is in {partial}" if partial else ""
            code, line = EXIT_DIVERGED, f"stopped by the watchdog: {_one_line(exc)}{kept}"
        else:
            raise
    if debug:
        traceback.print_exception(error)
    print(f"{prog}: {line}", file=sys.stderr, flush=True)
    return code


# --------------------------------------------------------------------------- options
class _HelpFormatter(argparse.HelpFormatter):
    """Show '(default: ...)' only for options that have a meaningful default."""

    def _get_help_string(self, action):
        text = action.help or ""
        if action.default not in (None, False, argparse.SUPPRESS) and "%(default)" not in text:
            text += " (default: %(default)s)"
        return text


def build_parser(prog="sphsolver-case"):
    p = OneLineParser(
        prog=prog,
        description=(
            "Simulate one two-blade mixer case with the sphsolver WCSPH solver "
            "and write the time series (mixing index, kinetic energy, density "
            "error, total concentration, time step) and particle snapshots to "
            "a NetCDF file.  Exit status: 0 done, 2 bad input, 3 stopped by "
            "the watchdog (partial results in <output>.partial.nc), 130 "
            "interrupted (a checkpoint; --resume continues)."
        ),
        formatter_class=_HelpFormatter,
        allow_abbrev=False,
    )
    # the sweep axes (sphsolver/studies/mixer_axes.yaml), defaults from the study
    groups = {"case": p.add_argument_group("case"), "numerics": p.add_argument_group("numerics")}
    for axis in sweep.load_axes():
        group = groups["case" if axis.role == "compared" or axis.name in ("re", "sc")
                       else "numerics"]
        group.add_argument(axis.option, dest=axis.name, required=axis.required,
                           type={"string": str, "number": float, "integer": int}[axis.type],
                           choices=axis.allowed if axis.type == "string" else None,
                           default=DEFAULTS.get(axis.name),
                           metavar=None if axis.type == "string" else axis.name.upper(),
                           help=f"{axis.help}" + ("" if axis.type == "string"
                                                  else f"; {axis.allowed_text()}"))
    case, num = groups["case"], groups["numerics"]
    case.add_argument("--scene", type=Path, default=None, metavar="FILE",
                      help="YAML scene file (format: sphsolver.scenes.scenefile; examples in "
                           "config/scenes/) instead of --geometry; its 'name' labels the case")
    num.add_argument("--revolutions", type=float, default=DEFAULTS["revolutions"], metavar="R",
                     help="blade revolutions to simulate, > 0")
    num.add_argument("--mach", type=float, default=None, metavar="MA",
                     help="Mach number of the fastest blade tip, c0 = tip speed / MA, > 0; "
                          "wins over --density-variation (default: none, c0 from the "
                          "blades' pressures); a sweep takes it as an extra axis "
                          "(config/convergence_mach.yaml)")
    num.add_argument("--density-variation", type=float, default=None, metavar="DELTA",
                     help="density variation |rho/rho0 - 1| that sets c0 from the largest "
                          "pressure the blades make, in (0, 1) (sphsolver.numerics.soundspeed; "
                          "default: the scene's, 0.01)")
    num.add_argument("--threads", type=int, default=1, metavar="N",
                     help="Numba threads for this case, >= 1")
    num.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                     help="any further SolverOptions field, e.g. bulk_viscosity=1e-9 "
                          "(repeatable; recorded as the option_* attributes)")

    out = p.add_argument_group("output")
    out.add_argument("--output", required=True, type=Path, metavar="FILE",
                     help="NetCDF file to write (must end in .nc)")
    out.add_argument("--samples-per-revolution", type=int,
                     default=DEFAULTS["samples_per_revolution"], metavar="K",
                     help="time-series samples per blade revolution, >= 1")
    out.add_argument("--snapshots", default=None, metavar="LIST",
                     help="comma-separated revolutions at which particle snapshots are stored, "
                          f"each in [0, --revolutions] (default: those of {_snapshot_text()} "
                          "within --revolutions, plus the last revolution)")
    out.add_argument("--vtk", type=Path, default=None, metavar="DIR",
                     help="also write ParaView (VTK) particle files to DIR at the snapshots")
    out.add_argument("--checkpoint-minutes", type=float, default=DEFAULTS["checkpoint_minutes"],
                     metavar="MIN",
                     help="wall-time minutes between checkpoints, >= 0 (0 disables the "
                          "periodic ones; Ctrl-C always writes one)")
    out.add_argument("--keep-diverged", action="store_true",
                     help="if the watchdog stops the run, write what was computed to --output "
                          "(its 'status' attribute holds the diagnosis) and exit 0, for "
                          "studies in which a diverged run is a result; by default it goes "
                          "to <output stem>.partial.nc and the exit status is 3")
    out.add_argument("--resume", action="store_true",
                     help="continue from this case's checkpoint if one exists "
                          "(otherwise start from t = 0); refused if it was made with "
                          "other parameters")
    out.add_argument("--debug", action="store_true",
                     help="on an error, show the Python traceback as well as the one-line message")
    return p


def _snapshot_text():
    return ",".join(sweep.fmt(s) for s in DEFAULTS["snapshots"])


def _parse_snapshots(text):
    """'0,1,2.5' -> (0.0, 1.0, 2.5); raises ValueError on a bad entry."""
    items = [s.strip() for s in str(text).split(",") if s.strip()]
    if not items:
        raise ValueError("empty list")
    return tuple(sorted({float(s) for s in items}))


# SolverOptions that have a flag of their own here (--option refuses them)
FLAGGED = {"scheme": "--scheme", "beta_t": "--beta-t", "shifting": "--shifting",
           "shifting_form": "--shifting-form", "fickian_a": "--fickian-a",
           "conservative_diffusion": "--transport", "viscous": "--viscous"}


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

    geometry = next(a for a in sweep.load_axes() if a.name == "geometry")
    if args.scene is None and args.geometry is None:
        errors.append(f"argument --geometry: required unless --scene is given; "
                      f"allowed: {geometry.allowed_text()}")
    elif args.geometry is not None and not geometry.ok(args.geometry):
        errors.append(f"argument --geometry: {args.geometry!r} is not allowed; "
                      f"allowed: {geometry.allowed_text()}")
    for axis in sweep.load_axes():
        if axis.name != "geometry":
            check(axis.option, getattr(args, axis.name, None), axis.ok, axis.allowed_text())
    check("--revolutions", args.revolutions, lambda v: v > 0, "a number > 0")
    check("--samples-per-revolution", args.samples_per_revolution, lambda v: v >= 1,
          "an integer >= 1")
    check("--checkpoint-minutes", args.checkpoint_minutes, lambda v: v >= 0, "a number >= 0")
    check("--threads", args.threads, lambda v: v >= 1, "an integer >= 1")
    if args.mach is not None:
        check("--mach", args.mach, lambda v: v > 0 and math.isfinite(v), "a number > 0")
    if args.density_variation is not None:
        check("--density-variation", args.density_variation, lambda v: 0 < v < 1,
              "a number in (0, 1)")

    errors += check_overrides(args.option, FLAGGED)[1]

    if args.snapshots is not None:   # None: the default list, fitted to --revolutions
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


def parse_args(argv=None, prog="sphsolver-case"):
    """Parse and validate; raises UserError (exit status 2) naming every bad option."""
    args = build_parser(prog).parse_args(argv)
    errors = validate_args(args)
    if errors:
        raise UserError("; ".join(errors))
    if args.snapshots is None:
        default = DEFAULTS["snapshots"]
        args.snapshots = tuple(sorted({s for s in default if s <= args.revolutions}
                                      | {args.revolutions}))
    else:
        args.snapshots = _parse_snapshots(args.snapshots)
    return args


def writable_folder(path, option):
    """Create ``path``'s folder and prove it takes a file; UserError naming the option if not."""
    folder = Path(path).parent
    for parent in (folder, *folder.parents):
        if parent.exists() and not parent.is_dir():
            raise UserError(f"argument {option}: '{parent}' is a file, not a folder; "
                            "allowed: a path in a writable folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass   # creating it is the test: the folder takes a file
    except OSError as exc:
        raise UserError(f"argument {option}: cannot write to folder '{folder}' "
                        f"({exc.strerror or exc}); allowed: a path in a writable folder") from None


def _run(argv, prog):
    args = parse_args(argv, prog)
    writable_folder(args.output, "--output")
    # The solver reports progress through `logging`; send it to stderr (the job log).
    logging.basicConfig(level=logging.INFO,
                        format="%(asctime)s %(name)s %(levelname)s: %(message)s")
    use_threads(args.threads)
    from .studies.mixer import run_case
    # Paths as plain strings: they end up in NetCDF attributes.
    kwargs = {k: str(v) if isinstance(v, Path) else v for k, v in vars(args).items()
              if k != "debug"}
    kwargs["options"] = parse_overrides(kwargs.pop("option"))
    run_case(**kwargs)
    return EXIT_OK


def case_main(argv=None, prog=None):
    """Entry point of ``sphsolver-case``; returns the exit status."""
    prog = prog or Path(sys.argv[0]).name or "sphsolver-case"
    return guard(lambda a: _run(a, prog), argv, prog)


if __name__ == "__main__":
    sys.exit(case_main())
