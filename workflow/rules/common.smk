# Configuration checks, case list and helper functions used by the rules.

import itertools

from snakemake.utils import validate


validate(config, "../../config/schema/config.schema.yaml")

RESULTS = config["results_dir"].rstrip("/")
LOGS = config["logs_dir"].rstrip("/")


wildcard_constraints:
    geometry="circular|twin",
    rotation="co|counter",
    re=r"\d+(\.\d+)?",
    # Sweep-axis suffix of a case name; empty for a single-valued sweep.
    variant=r"(-n\d+)?(-(recoupled|standard))?(-bt[0-9.]+)?(-sh[0-9.]+)?",


def fmt(value):
    """Short, stable text for a number in a file name (3.94, 0.25, 6200)."""
    return f"{value:g}" if isinstance(value, float) else str(value)


def sweep(axis, single):
    """Values of an extra sweep axis: the list, or the single value if empty."""
    return list(config[axis]) or [config[single]]


# Extra sweep axes: (config list, single-value key, case-name prefix).
SWEEP_AXES = [
    ("resolutions", "particles", "-n"),
    ("schemes", "scheme", "-"),
    ("beta_ts", "beta_t", "-bt"),
    ("shiftings", "shifting", "-sh"),
]


def build_cases():
    """All cases of the study: case name -> parameters of run_case.py.

    The name is <geometry>-<rotation>-re<Re>, followed by one suffix per extra
    sweep axis that holds more than one value (e.g. -n3100-standard).  Above
    factorial_max_particles only the default scheme, beta_t and shifting run.
    """
    cases = {}
    axes = [sweep(axis, single) for axis, single, _ in SWEEP_AXES]
    prefixes = [prefix for _, _, prefix in SWEEP_AXES]
    defaults = [config[single] for _, single, _ in SWEEP_AXES[1:]]
    limit = config["factorial_max_particles"]
    for geometry, rotation, re_value, *values in itertools.product(
        config["geometries"], config["rotations"], config["re"], *axes
    ):
        if limit and values[0] > limit and values[1:] != defaults:
            continue
        variant = "".join(
            f"{prefix}{fmt(value)}"
            for prefix, value, axis_values in zip(prefixes, values, axes)
            if len(axis_values) > 1
        )
        name = f"{geometry}-{rotation}-re{fmt(re_value)}{variant}"
        particles, scheme, beta_t, shifting = values
        cases[name] = dict(
            particles=particles, scheme=scheme, beta_t=beta_t, shifting=shifting
        )
    return cases


CASES = build_cases()


def error_bar_cases():
    """The same cases at error_bar_particles (`snakemake errorbars`): name -> parameters.

    Named <case>-n<particles>; only for a study without a resolution axis.
    """
    if len(sweep("resolutions", "particles")) > 1:
        return {}
    n = config["error_bar_particles"]
    return {f"{name}-n{n}": dict(p, particles=n) for name, p in CASES.items()}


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


def case_name(wildcards):
    return f"{wildcards.geometry}-{wildcards.rotation}-re{wildcards.re}{wildcards.variant}"


def case_param(key):
    """Input function giving one run_case.py parameter of the job's case."""

    def get(wildcards):
        name = case_name(wildcards)
        if name not in CASES:
            raise ValueError(f"case {name!r} is not in the configured study")
        return CASES[name][key]

    return get


def resume_flag(wildcards):
    return "--resume" if config["resume"] else ""


def case_files():
    return [f"{RESULTS}/cases/{name}.nc" for name in CASES if name not in ERROR_BAR_CASES]


def error_bar_files():
    return [f"{RESULTS}/cases/{name}.nc" for name in ERROR_BAR_CASES]


def keep_diverged_flag(wildcards):
    # in the error-bar sweep a diverged coarse run is a finding (no bar), not a failure
    keep = config["keep_diverged"] or case_name(wildcards) in ERROR_BAR_CASES
    return "--keep-diverged" if keep else ""


def final_targets():
    """Everything `snakemake` builds by default: cases, table and figures."""
    return case_files() + [
        f"{RESULTS}/table.csv",
        f"{RESULTS}/table.md",
        f"{RESULTS}/figures",
    ]


# SPHERIC test 6 validation runs (workflow/rules/studies.smk).
SPHERIC6_RE = ["050", "100", "150"]  # as the reference files name them
SPHERIC6_SCHEMES = ["recoupled", "standard"]


def spheric6_files():
    """The validation runs: both schemes at the benchmark's three Re."""
    return expand(f"{RESULTS}/validation/spheric6_Re{{re}}_{{scheme}}.nc",
                  re=SPHERIC6_RE, scheme=SPHERIC6_SCHEMES)


def spheric6_front_files():
    """The SPHERIC test 6 front: resolution x scheme x beta_t (fine levels: first ones only)."""
    f = config["spheric6_front"]
    out = []
    for n, scheme, bt in itertools.product(f["resolutions"], f["schemes"], f["beta_ts"]):
        if n > f["factorial_max_particles"] and (scheme, bt) != (f["schemes"][0], f["beta_ts"][0]):
            continue
        out.append(f"{RESULTS}/spheric6_front/spheric6_Re{f['re']:03d}_{scheme}_n{n}_bt{fmt(bt)}.nc")
    return out
