# Configuration checks, case list and helper functions used by the rules.
#
# The sweep axes are declared once, in the package
# (src/sphsolver/studies/mixer_axes.yaml, plus any `extra_axes` of the config):
# the case names, the wildcard pattern, the run_case.py options and the
# parameters that pair a case with its reference all come from sphsolver.studies.sweep.

import itertools
from pathlib import Path
import sys

from snakemake.utils import validate

validate(config, "../../config/schema/config.schema.yaml")

try:
    from sphsolver.studies import sweep as sweeps
    from sphsolver.errors import UserError
    from sphsolver.numerics.options import SCHEMES, SHIFTING_FORMS
    from sphsolver.studies.mixer import DEFAULTS
except ModuleNotFoundError as err:   # a checkout without `pip install`
    if err.name != "sphsolver":
        raise
    sys.path.insert(0, str(Path(workflow.basedir) / "src"))
    from sphsolver.studies import sweep as sweeps
    from sphsolver.errors import UserError
    from sphsolver.numerics.options import SCHEMES, SHIFTING_FORMS
    from sphsolver.studies.mixer import DEFAULTS

RESULTS = config["results_dir"].rstrip("/")
LOGS = config["logs_dir"].rstrip("/")
fmt = sweeps.fmt


def _study_axes():
    """Axes and values of the configured sweep; a bad axis or value stops with one line."""
    try:
        axes = sweeps.load_axes(config["extra_axes"])
        problems = sweeps.check_sweep(config["sweep"], axes)
        if problems:
            raise UserError("; ".join(problems))
        return axes, sweeps.sweep_values(config["sweep"], axes, DEFAULTS)
    except UserError as err:
        raise WorkflowError(f"config: {err}") from None


AXES, SWEEP = _study_axes()
PAIRED = ",".join(sweeps.paired_axes(AXES))


wildcard_constraints:
    case=sweeps.case_pattern(AXES),


CASES = sweeps.build_cases(SWEEP, AXES, config["factorial_max_particles"])


def error_bar_cases():
    """The same cases at error_bar_particles (`snakemake errorbars`): name -> parameters.

    Named as a sweep with the particle count swept (circular-co-re3.94-n3100);
    only for a study with one particle count in all its blocks.
    """
    swept = sweeps.swept_axes(SWEEP, AXES)
    if "particles" in swept:
        return {}
    n = config["error_bar_particles"]
    return {sweeps.case_name(dict(p, particles=n), AXES, swept | {"particles"}):
            dict(p, particles=n) for p in CASES.values()}


ERROR_BAR_CASES = error_bar_cases()
CASES.update(ERROR_BAR_CASES)


def snapshot_revolutions():
    """Snapshot revolutions as a comma list, limited to the simulated span."""
    keep = [r for r in config["snapshot_revolutions"] if r <= config["revolutions"]]
    dropped = sorted(set(config["snapshot_revolutions"]) - set(keep))
    if dropped:
        logger.warning(
            f"snapshot_revolutions {dropped} exceed revolutions="
            f"{config['revolutions']} and are left out"
        )
    return ",".join(fmt(r) for r in keep) or "0"


def table_common_args():
    """table.py's --target-d / --equal-power, where the config sets them."""
    keys = (("table_target_d", "--target-d"), ("table_equal_power", "--equal-power"))
    return " ".join(f"{opt} {fmt(config[k])}" for k, opt in keys if config.get(k) is not None)


def case_args(wildcards):
    """The run_case.py options of the job's case, one per sweep axis."""
    if wildcards.case not in CASES:
        raise ValueError(f"case {wildcards.case!r} is not in the configured study")
    return sweeps.command_args(CASES[wildcards.case], AXES)


def resume_flag(wildcards):
    return "--resume" if config["resume"] else ""


def case_files():
    return [f"{RESULTS}/cases/{name}.nc" for name in CASES if name not in ERROR_BAR_CASES]


def error_bar_files():
    return [f"{RESULTS}/cases/{name}.nc" for name in ERROR_BAR_CASES]


def keep_diverged_flag(wildcards):
    # in the error-bar sweep a diverged coarse run is a finding (no bar), not a failure
    keep = config["keep_diverged"] or wildcards.case in ERROR_BAR_CASES
    return "--keep-diverged" if keep else ""


def final_targets():
    """Everything `snakemake` builds by default: cases, table and figures, and the
    paper's findings where the sweep varies nothing but geometry, rotation and Re."""
    findings = sweeps.swept_axes(SWEEP, AXES) <= {"geometry", "rotation", "re"}
    return case_files() + [
        f"{RESULTS}/table.csv",
        f"{RESULTS}/table.md",
        f"{RESULTS}/figures",
    ] + ([f"{RESULTS}/findings.md"] if findings else [])


# SPHERIC test 6 validation runs (workflow/rules/studies.smk).
SPHERIC6_RE = ["050", "100", "150"]  # as the reference files name them
SPHERIC6_SCHEMES = list(SCHEMES)


def spheric6_files():
    """The validation runs: both schemes at the benchmark's three Re."""
    return expand(f"{RESULTS}/validation/spheric6_Re{{re}}_{{scheme}}.nc",
                  re=SPHERIC6_RE, scheme=SPHERIC6_SCHEMES)


def spheric6_front_files():
    """The SPHERIC test 6 front: resolution x scheme x beta_t x c0 x shifting form.

    Above factorial_max_particles only the first scheme, beta_t and form run,
    at every c0 (resolution and sound speed are the axes the fine levels keep).
    """
    f = config["spheric6_front"]
    forms = f.get("shifting_forms", ["fickian"])
    c0s = f.get("c0s", [20.0])
    out = []
    for n, scheme, bt, c0, form in itertools.product(f["resolutions"], f["schemes"],
                                                     f["beta_ts"], c0s, forms):
        if n > f["factorial_max_particles"] and (scheme, bt, form) != (
                f["schemes"][0], f["beta_ts"][0], forms[0]):
            continue
        out.append(f"{RESULTS}/spheric6_front/"
                   f"spheric6_Re{f['re']:03d}_{scheme}_n{n}_bt{fmt(bt)}_c{fmt(c0)}_{form}.nc")
    return out


def spheric6_front_second_solution():
    """front.py's --second-solution: the finite differences at the reference's grid at the
    front's Re (results/spheric6_fd/, workflow/scripts/spheric6_fd.py), when committed."""
    f = Path(f"results/spheric6_fd/spheric6_fd_Re{config['spheric6_front']['re']:03d}_ny300.nc")
    return f"--second-solution {f}" if f.is_file() else ""


# spheric6.py's flags for a config block's physics options (spheric6_validation,
# spheric6_front's `physics`); a key left out keeps the study's default
# (sphsolver.studies.spheric6.SOLVER)
SPHERIC6_PHYSICS = {"wall_clearance": "--wall-clearance {}",
                    "bulk_viscosity": "--option bulk_viscosity={}",
                    "acoustic_damping": "--option acoustic_damping={}",
                    "acoustic_modes": "--option acoustic_modes={}"}


def spheric6_physics_flags(block):
    return " ".join(flag.format(block[k]) for k, flag in SPHERIC6_PHYSICS.items() if k in block)
