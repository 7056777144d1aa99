"""Convergence of Table 1 in each numerical parameter (results/convergence/numerics.*).

    python workflow/scripts/numerics.py \\
        --cases results/cases/*re3.94*.nc results/convergence/numerics/cases/*.nc \\
        --out-csv results/convergence/numerics.csv --out-md results/convergence/numerics.md \\
        --out-png results/convergence/numerics.png

The runs are grouped into sets that share every numerical parameter (particle
count, beta_t, the sound speed's density variation delta or an explicit Mach
number, shifting); eps (paper eq. 44) is computed within each set against its
circular co-rotating run.  The base set is the one at --base-particles with the
study's defaults; every other set differs from it in one parameter, which
labels its rows (a set that differs in two is refused).  Each row: D at the
revolution, eps, the largest density error after the spin-up, steps and wall
time, and the change against the same case of the base set.  Goal (issue 13):
|d eps| <= 1 point and |d D| <= 2 % for each change.
"""

import argparse
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

sys.path.insert(0, str(Path(__file__).resolve().parent))
from table import CASE_ORDER, REFERENCE, _scalar, mixing_index_at, package_version  # noqa: E402

# the numerical parameters a set is defined by, as the NetCDF attributes name them
PARAMETERS = ("particles", "beta_t", "density_variation", "mach", "shifting", "shifting_form")
GOAL_EPS_POINTS = 1.0
GOAL_D_PERCENT = 2.0


def load(path, revolution):
    with xr.open_dataset(path) as ds:
        a = {k: _scalar(v) for k, v in ds.attrs.items()}
        rev = np.asarray(ds["revolution"].values, float)
        D = np.asarray(ds["mixing_index"].values, float)
        err = np.asarray(ds["max_density_error"].values, float)
    if str(a.get("status", "complete")) != "complete":
        raise SystemExit(f"numerics.py: {path} did not complete ({a['status']})")
    d, _, reached = mixing_index_at(rev, D, revolution)
    if not reached:
        raise SystemExit(f"numerics.py: {path} stops before revolution {revolution:g}")
    spun = rev > float(a["spin_up_revolutions"]) + 0.25
    row = {k: a.get(k) for k in ("geometry", "rotation", "re")}
    row["case"] = f"{a['geometry']}-{a['rotation']}-re{float(a['re']):g}"
    # an explicit Mach number: delta is NaN and the Mach number defines the set
    explicit = a.get("c0_criterion", "mach") == "mach"   # (files before it: Mach given)
    a.setdefault("mach", a.get("scene_mach"))
    row.update(particles=int(a["particles"]), beta_t=float(a["beta_t"]),
               density_variation=math.nan if explicit else float(a["density_variation"]),
               mach=float(a["mach"]) if explicit else math.nan,
               shifting=float(a["shifting"]), shifting_form=str(a["shifting_form"]),
               c0_criterion=a.get("c0_criterion", "mach"), mach_run=float(a["mach"]),
               n_fluid=int(a["n_fluid_particles"]), D=d,
               max_density_error=float(np.max(err[spun])) if spun.any() else math.nan,
               steps=int(a["steps"]), wall_time_s=float(a["wall_time_s"]), file=str(path))
    return row


def default_set(particles):
    """The set key of the study's defaults at ``particles``."""
    from sphsolver.scenefile import DEFAULT_PHYSICS
    from sphsolver.studies.mixer import DEFAULTS
    return set_key(dict(particles=particles, beta_t=DEFAULTS["beta_t"],
                        density_variation=DEFAULT_PHYSICS["density_variation"], mach=math.nan,
                        shifting=DEFAULTS["shifting"], shifting_form=DEFAULTS["shifting_form"]))


def set_key(row):
    return tuple("nan" if isinstance(row[k], float) and math.isnan(row[k]) else row[k]
                 for k in PARAMETERS)


def build(rows, base_particles):
    df = pd.DataFrame(rows)
    df["set"] = [set_key(r) for r in rows]
    ref = {r["set"]: r["D"] for _, r in df.iterrows()
           if (r["geometry"], r["rotation"]) == REFERENCE}
    missing = sorted({str(s) for s in df["set"] if s not in ref})
    if missing:
        raise SystemExit(f"numerics.py: no circular-co run for the set(s) {', '.join(missing)}")
    df["D_ref"] = [ref[s] for s in df["set"]]
    df["eps_percent"] = 100.0 * (df["D_ref"] - df["D"]) / df["D_ref"]
    base = default_set(base_particles)
    if base not in ref:
        raise SystemExit(f"numerics.py: no run at the defaults "
                         f"({', '.join(f'{k} {v}' for k, v in zip(PARAMETERS, base))})")
    labels = {}
    for s in ref:
        differ = [k for k, a, b in zip(PARAMETERS, s, base) if a != b]
        if s == base:
            labels[s] = ("default", math.nan)
        elif sorted(differ) == ["density_variation", "mach"]:   # a Mach number given
            labels[s] = ("mach", s[PARAMETERS.index("mach")])
        elif len(differ) == 1:
            labels[s] = (differ[0], s[PARAMETERS.index(differ[0])])
        else:
            raise SystemExit(f"numerics.py: the set {s} differs from the base {base} in "
                             f"{', '.join(differ)}; change one parameter at a time")
    df["parameter"] = [labels[s][0] for s in df["set"]]
    df["value"] = [labels[s][1] for s in df["set"]]
    b = df[df["set"] == base].set_index("case")
    df["D_change_percent"] = [100.0 * (r.D / b.loc[r.case, "D"] - 1.0) for r in df.itertuples()]
    df["eps_change_points"] = [r.eps_percent - b.loc[r.case, "eps_percent"]
                               for r in df.itertuples()]
    df["converged"] = [(p == "default") or (abs(de) <= GOAL_EPS_POINTS and
                                            abs(dd) <= GOAL_D_PERCENT)
                       for p, de, dd in zip(df["parameter"], df["eps_change_points"],
                                            df["D_change_percent"])]
    order = {c: i for i, c in enumerate(CASE_ORDER)}
    df["_o"] = [order[(g, r)] for g, r in zip(df["geometry"], df["rotation"])]
    df = df.sort_values(["parameter", "value", "re", "_o"]).drop(columns=["_o", "set"])
    cols = ["case", "parameter", "value", "particles", "n_fluid", "beta_t", "density_variation",
            "mach_run", "c0_criterion", "D", "D_change_percent", "eps_percent",
            "eps_change_points", "converged", "max_density_error", "steps", "wall_time_s"]
    return df[cols]


def write_md(df, path, revolution):
    lines = [f"# Convergence of Table 1 in the numerical parameters (revolution {revolution:g})",
             "",
             "Each set changes one parameter from the defaults at the base resolution "
             "(`default` rows); eps (eq. 44) against the circular co-rotating run of the "
             "same set; changes against the same case of the default set. Goal: "
             f"|d eps| <= {GOAL_EPS_POINTS:g} point, |d D| <= {GOAL_D_PERCENT:g} %. "
             "mach_run: the Mach number of the tip speed that ran; max density error: "
             "the largest |rho/rho0 - 1| after the spin-up. Wall time: one thread per "
             "run, two runs at a time on 2 cores.",
             "",
             "| case | parameter | value | D | d D [%] | eps [%] | d eps [pp] | converged | "
             "Mach | max density error [%] | steps | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in df.itertuples():
        value = "" if isinstance(r.value, float) and math.isnan(r.value) else f"{r.value:g}"
        lines.append(f"| {r.case} | {r.parameter} | {value} | {r.D:.4f} | "
                     f"{r.D_change_percent:+.2f} | {r.eps_percent:.2f} | "
                     f"{r.eps_change_points:+.2f} | {'yes' if r.converged else 'no'} | "
                     f"{r.mach_run:.4f} | {100 * r.max_density_error:.2f} | {r.steps} | "
                     f"{r.wall_time_s:.0f} |")
    lines += ["", f"sphsolver {package_version()}."]
    Path(path).write_text("\n".join(lines) + "\n")


def plot(df, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    changes = df[df["parameter"] != "default"]
    sets = list(dict.fromkeys(zip(changes["parameter"], changes["value"])))
    cases = [f"{g}-{r}" for g, r in CASE_ORDER]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    width = 0.8 / max(1, len(sets))
    for k, (par, val) in enumerate(sets):
        sub = changes[(changes["parameter"] == par) & (changes["value"] == val)]
        by = {c.rsplit("-re", 1)[0]: r for c, r in zip(sub["case"], sub.itertuples())}
        x = np.arange(len(cases)) + (k - 0.5 * (len(sets) - 1)) * width
        for ax, col in zip(axes, ("D_change_percent", "eps_change_points")):
            ax.bar(x, [getattr(by[c], col) if c in by else np.nan for c in cases], width,
                   label=f"{par} = {val:g}")
    for ax, goal, lab in zip(axes, (GOAL_D_PERCENT, GOAL_EPS_POINTS),
                             ("change of D at revolution 15 [%]", "change of eps [points]")):
        for s in (-1, 1):
            ax.axhline(s * goal, color="k", ls="--", lw=0.8)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xticks(np.arange(len(cases)))
        ax.set_xticklabels(cases, rotation=20)
        ax.set_ylabel(lab)
    axes[0].legend(fontsize=8)
    fig.suptitle("Table 1 against one numerical parameter at a time (dashed: the goal)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="+", required=True, help="case files (NetCDF)")
    ap.add_argument("--revolution", type=float, default=15.0)
    ap.add_argument("--base-particles", type=int, default=3100,
                    help="particle count of the base set (default 3100)")
    ap.add_argument("--out-csv", required=True)
    ap.add_argument("--out-md", required=True)
    ap.add_argument("--out-png", required=True)
    a = ap.parse_args(argv)
    df = build([load(p, a.revolution) for p in a.cases], a.base_particles)
    for p in (a.out_csv, a.out_md, a.out_png):
        Path(p).parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(a.out_csv, index=False)
    write_md(df, a.out_md, a.revolution)
    plot(df, a.out_png)
    print(df.to_string(index=False))


if __name__ == "__main__":
    main()
