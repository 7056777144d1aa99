"""Table 1 against one parameter at a time: numerics (convergence) or the choices the
paper leaves open (sensitivity).

    python workflow/scripts/numerics.py \\
        --cases results/cases/*re3.94*.nc results/convergence/numerics/cases/*.nc \\
        --out-csv results/convergence/numerics.csv --out-md results/convergence/numerics.md \\
        --out-png results/convergence/numerics.png
    python workflow/scripts/numerics.py --study sensitivity \\
        --cases results/cases/*re3.94-n3100.nc results/sensitivity/cases/*.nc \\
        --out-csv results/sensitivity/sensitivity.csv --out-md results/sensitivity/sensitivity.md \\
        --out-png results/sensitivity/tornado.png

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
from sphsolver.scenes.scenefile import DEFAULT_PHYSICS  # noqa: E402  (on the path: table.py)
from sphsolver.studies.mixer import DEFAULTS  # noqa: E402

# the numerical parameters a set is defined by, as the NetCDF attributes name them
PARAMETERS = ("particles", "scheme", "beta_t", "density_variation", "mach", "shifting",
              "shifting_form", "fickian_a", "viscous", "speed_ratio")
# the choices the paper leaves open (issue 13 item 4), on top of the numerics
CHOICES = ("hub_separation", "blade_phases", "outline", "fillet", "spin_up_revolutions", "sc",
           "transport")
# choices that leave the circular chamber unchanged: a set that changes one of
# them is compared with the default set's circular co-rotating run
TWIN_ONLY = ("outline", "fillet")
STUDIES = {"numerics": PARAMETERS, "sensitivity": PARAMETERS + CHOICES}
GOAL_EPS_POINTS = 1.0
GOAL_D_PERCENT = 2.0


def _choices(a):
    """The paper's open choices a case file records (files before them: the defaults)."""
    if "transport" not in a and "conservative_diffusion" in a:   # files before the axis
        a = dict(a, transport="conservative" if a["conservative_diffusion"] else "paper")
    out = {k: a.get(k, DEFAULTS[k]) for k in CHOICES}
    for k in ("hub_separation", "fillet", "spin_up_revolutions", "sc"):
        if out[k] != "scene file":
            out[k] = float(out[k])
    return out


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
               scheme=str(a["scheme"]), fickian_a=float(a.get("fickian_a", DEFAULTS["fickian_a"])),
               viscous=str(a.get("viscous", "explicit")),
               speed_ratio=float(a.get("speed_ratio", 1.0)), **_choices(a),
               c0_criterion=a.get("c0_criterion", "mach"), mach_run=float(a["mach"]),
               n_fluid=int(a["n_fluid_particles"]), D=d,
               max_density_error=float(np.max(err[spun])) if spun.any() else math.nan,
               steps=int(a["steps"]), wall_time_s=float(a["wall_time_s"]), file=str(path))
    return row


def default_set(particles, parameters=PARAMETERS):
    """The set key of the study's defaults at ``particles``."""
    return set_key(dict(DEFAULTS, particles=particles, mach=math.nan,
                        density_variation=DEFAULT_PHYSICS["density_variation"]), parameters)


def set_key(row, parameters=PARAMETERS):
    return tuple("nan" if isinstance(row[k], float) and math.isnan(row[k]) else row[k]
                 for k in parameters)


def _label(s, base, parameters):
    differ = [k for k, a, b in zip(parameters, s, base) if a != b]
    if not differ:
        return "default", math.nan
    if sorted(differ) == ["density_variation", "mach"]:   # a Mach number given
        return "mach", s[parameters.index("mach")]
    if len(differ) == 1:
        return differ[0], s[parameters.index(differ[0])]
    raise SystemExit(f"numerics.py: the set {s} differs from the base {base} in "
                     f"{', '.join(differ)}; change one parameter at a time")


def build(rows, base_particles, parameters=PARAMETERS):
    """One row per run: eps within its set, changes against the default set's same case."""
    df = pd.DataFrame(rows)
    df["set"] = [set_key(r, parameters) for r in rows]
    twice = df[df.duplicated(["set", "case"], keep=False)]
    if len(twice):
        raise SystemExit(f"numerics.py: two runs of {twice['case'].iloc[0]} with the same "
                         f"parameters: {', '.join(twice['file'])}")
    base = default_set(base_particles, parameters)
    labels = {s: _label(s, base, parameters) for s in set(df["set"])}
    # the reference of a set at each Re
    ref = {(r["set"], r["re"]): r["D"] for _, r in df.iterrows()
           if (r["geometry"], r["rotation"]) == REFERENCE}
    if not any(s == base for s, _ in ref):
        raise SystemExit(f"numerics.py: no circular-co run at the defaults "
                         f"({', '.join(f'{k} {v}' for k, v in zip(parameters, base))})")
    for s, re in set(zip(df["set"], df["re"])):   # a twin-only choice: the default reference
        if (s, re) not in ref and labels[s][0] in TWIN_ONLY and (base, re) in ref:
            ref[(s, re)] = ref[(base, re)]
    missing = sorted({f"{s} at Re {re:g}" for s, re in zip(df["set"], df["re"])
                      if (s, re) not in ref})
    if missing:
        raise SystemExit(f"numerics.py: no circular-co run for {', '.join(missing)}")
    df["D_ref"] = [ref[(s, re)] for s, re in zip(df["set"], df["re"])]
    df["eps_percent"] = 100.0 * (df["D_ref"] - df["D"]) / df["D_ref"]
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
    df["_v"] = [str(v) for v in df["value"]]
    df = df.sort_values(["parameter", "_v", "re", "_o"]).drop(columns=["_o", "_v", "set"])
    cols = ["case", "parameter", "value", "particles", "n_fluid", "beta_t", "density_variation",
            "mach_run", "c0_criterion", "D", "D_change_percent", "eps_percent",
            "eps_change_points", "converged", "max_density_error", "steps", "wall_time_s"]
    return df[cols]


def _fmt(value):
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:g}"
    return str(value)


TITLES = {"numerics": "Convergence of Table 1 in the numerical parameters",
          "sensitivity": "Sensitivity of Table 1 to the choices the paper leaves open"}


def write_md(df, path, revolution, study="numerics"):
    lines = [f"# {TITLES[study]} (revolution {revolution:g})",
             "",
             "Each set changes one parameter from the defaults at the base resolution "
             "(`default` rows); eps (eq. 44) against the circular co-rotating run of the "
             "same set (for a twin-only choice, the default one); changes against the same "
             "case of the default set. Goal for the numerics: "
             f"|d eps| <= {GOAL_EPS_POINTS:g} point, |d D| <= {GOAL_D_PERCENT:g} %. "
             "Mach: the Mach number of the tip speed that ran; max density error: "
             "the largest |rho/rho0 - 1| after the spin-up. Wall time: one thread per "
             "run, two runs at a time on 2 cores.",
             "",
             "| case | parameter | value | D | d D [%] | eps [%] | d eps [pp] | within goal | "
             "Mach | max density error [%] | steps | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in df.itertuples():
        lines.append(f"| {r.case} | {r.parameter} | {_fmt(r.value)} | {r.D:.4f} | "
                     f"{r.D_change_percent:+.2f} | {r.eps_percent:.2f} | "
                     f"{r.eps_change_points:+.2f} | {'yes' if r.converged else 'no'} | "
                     f"{r.mach_run:.4f} | {100 * r.max_density_error:.2f} | {r.steps} | "
                     f"{r.wall_time_s:.0f} |")
    lines += ["", f"sphsolver {package_version()}."]
    Path(path).write_text("\n".join(lines) + "\n")


def _changes(df):
    changes = df[df["parameter"] != "default"]
    return changes, list(dict.fromkeys(zip(changes["parameter"], changes["value"])))


def plot(df, path):
    """Grouped bars: the change of D and of eps for each case and each changed parameter."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    changes, sets = _changes(df)
    cases = [f"{g}-{r}" for g, r in CASE_ORDER]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    width = 0.8 / max(1, len(sets))
    for k, (par, val) in enumerate(sets):
        sub = changes[(changes["parameter"] == par) & (changes["value"] == val)]
        by = {c.rsplit("-re", 1)[0]: r for c, r in zip(sub["case"], sub.itertuples())}
        x = np.arange(len(cases)) + (k - 0.5 * (len(sets) - 1)) * width
        for ax, col in zip(axes, ("D_change_percent", "eps_change_points")):
            ax.bar(x, [getattr(by[c], col) if c in by else np.nan for c in cases], width,
                   label=f"{par} = {_fmt(val)}")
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
    plt.close(fig)


def tornado(df, folder):
    """Per geometry, one panel per case: the changes sorted by size (eps; D for the reference)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    changes, _ = _changes(df)
    paths = []
    for geometry in dict.fromkeys(g for g, _ in CASE_ORDER):
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
        for ax, (g, rot) in zip(axes, [c for c in CASE_ORDER if c[0] == geometry]):
            sub = changes[changes["case"].str.startswith(f"{g}-{rot}-")]
            col, lab = (("D_change_percent", "change of D [%] (the reference)")
                        if (g, rot) == REFERENCE else ("eps_change_points", "change of eps [points]"))
            sub = sub.reindex(sub[col].abs().sort_values().index)
            ax.barh([f"{p} = {_fmt(v)}" for p, v in zip(sub["parameter"], sub["value"])],
                    sub[col], color=["tab:red" if v < 0 else "tab:blue" for v in sub[col]])
            ax.axvline(0.0, color="k", lw=0.6)
            ax.set_xlabel(lab)
            ax.set_title(f"{g} {rot}")
        fig.suptitle(f"{geometry} chamber: one choice at a time from the defaults")
        fig.tight_layout()
        p = Path(folder) / f"tornado_{geometry}.png"
        fig.savefig(p, dpi=120)
        plt.close(fig)
        paths.append(p)
    return paths


def envelope(df, table_csv, path):
    """Table 1's eps with the range the choices span (their Re 3.94 changes added at every
    Re), beside the paper's cells."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from table import paper_value
    t = pd.read_csv(table_csv)
    changes, _ = _changes(df)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    rows = []
    for k, (g, rot) in enumerate(c for c in CASE_ORDER if c != REFERENCE):
        d = changes[changes["case"].str.startswith(f"{g}-{rot}-")]["eps_change_points"]
        lo, hi = (float(d.min()), float(d.max())) if len(d) else (0.0, 0.0)
        for j, re in enumerate(sorted(t["re"].unique())):
            r = t[(t["geometry"] == g) & (t["rotation"] == rot) & (np.isclose(t["re"], re))]
            if r.empty:
                continue
            eps = float(r["eps_percent"].iloc[0])
            x = 4 * k + j
            ax.errorbar(x, eps, yerr=[[max(0.0, -lo)], [max(0.0, hi)]], fmt="o", color="tab:blue",
                        capsize=3, label="this work, choice range" if x == 0 else None)
            paper = paper_value(g, rot, re)
            if paper is not None:
                ax.plot(x, paper, "k*", ms=10, label="paper" if x == 0 else None)
            rows.append(dict(case=f"{g}-{rot}", re=re, eps=eps, eps_low=eps + min(0.0, lo),
                             eps_high=eps + max(0.0, hi), paper=paper))
    ax.set_xticks([4 * k + 1 for k in range(3)])
    ax.set_xticklabels([f"{g} {r}" for g, r in CASE_ORDER if (g, r) != REFERENCE])
    ax.set_ylabel("eps at revolution 15 [%] (Re 3.94, 5.91, 7.88 left to right)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return pd.DataFrame(rows)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--study", choices=tuple(STUDIES), default="numerics",
                    help="numerics: the numerical parameters; sensitivity: also the "
                         "choices the paper leaves open (tornado and envelope figures)")
    ap.add_argument("--cases", nargs="+", required=True, help="case files (NetCDF)")
    ap.add_argument("--revolution", type=float, default=15.0)
    ap.add_argument("--base-particles", type=int, default=3100,
                    help="particle count of the base set (default 3100)")
    ap.add_argument("--table", default=None,
                    help="sensitivity: Table 1's csv, for the envelope figure")
    ap.add_argument("--out-csv", required=True)
    ap.add_argument("--out-md", required=True)
    ap.add_argument("--out-png", required=True)
    a = ap.parse_args(argv)
    parameters = STUDIES[a.study]
    df = build([load(p, a.revolution) for p in a.cases], a.base_particles, parameters)
    for p in (a.out_csv, a.out_md, a.out_png):
        Path(p).parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(a.out_csv, index=False)
    write_md(df, a.out_md, a.revolution, a.study)
    plot(df, a.out_png)
    if a.study == "sensitivity":
        tornado(df, Path(a.out_png).parent)
        if a.table:
            envelope(df, a.table, Path(a.out_png).with_name("envelope.png")).to_csv(
                Path(a.out_csv).with_name("envelope.csv"), index=False)
    print(df.to_string(index=False))


if __name__ == "__main__":
    main()
