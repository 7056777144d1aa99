"""Speed/accuracy fronts (issue 7): error against run time, with the Pareto set.

    python workflow/scripts/front.py mixer --cases results/front/cases/*.nc \\
        --revolution 15 --out-md ... --out-csv ... --out-png ...
    python workflow/scripts/front.py spheric6 --cases results/spheric6_front/*.nc \\
        --out-md ... --out-csv ... --out-png ...

mixer:    error = |D / D_ref - 1| of the mixing index D at --revolution, D_ref
          that of the finest, most careful run (most particles, then smallest
          beta_t, re-coupled scheme).  Also the observed order of convergence of
          D over the resolution ladder of the reference's scheme and beta_t.
spheric6: error = MAD of C_D from the benchmark's reference over t in [1.5, 8]
          (sphsolver.studies.spheric6.metrics), in %.
Run time: the run's measured wall time (one thread; the workflow runs two jobs
at a time on this 2-core machine).  A run the watchdog stopped has no error
and is listed as diverged, with the time at which it stopped.
"""

import argparse
import itertools
import re
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

import checkout  # noqa: E402,F401  (this folder: the checkout's sphsolver)
from sphsolver.numerics.options import shifting_form_of   # no Numba


def _status(a):
    s = str(a.get("status", "complete"))
    if s == "complete":
        return s
    m = re.search(r"t = ([0-9.eE+-]+) s: (.*?)(?: \(fluid particle.*)?$", s)
    return f"diverged at t = {float(m.group(1)):.3g} s: {m.group(2)}" if m else s


def load_mixer(paths, revolution):
    rows = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            a = ds.attrs
            rev = ds["revolution"].values
            status = _status(a)
            D = (float(np.interp(revolution, rev, ds["mixing_index"].values))
                 if status == "complete" and rev[-1] >= revolution - 1e-9 else np.nan)
            rows.append(dict(case=Path(p).stem, n_fluid=int(a["n_fluid_particles"]),
                             n_total=int(a["n_total_particles"]), scheme=a["scheme"],
                             beta_t=float(a["beta_t"]), shifting_form=shifting_form_of(a),
                             value=D, steps=int(a["steps"]),
                             wall_time_s=float(a["wall_time_s"]), status=status))
    return pd.DataFrame(rows)


def load_spheric6(paths, reference_dir, second=None):
    """One row per run; with ``second`` (a file with C_D on time: a finite-difference run,
    workflow/scripts/spheric6_fd.py) also the MAD against that second solution."""
    from sphsolver.studies import spheric6
    other = None
    if second is not None:
        with xr.open_dataset(second) as ds:
            other = dict(t=ds["time"].values, cd=ds["cd"].values)
    rows = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            ds.load()
        a = ds.attrs
        status = _status(a)
        mad = noise = mad_second = np.nan
        if status == "complete":
            ref = spheric6.read_reference(reference_dir, float(a["reynolds_number"]))
            m = spheric6.metrics(ds, ref)
            mad, noise = m["mad_percent"], m["noise"]
            if other is not None:
                mad_second = spheric6.mad_percent(ds["time"].values, ds["cd"].values, other,
                                                  smooth_reference=False)
        rows.append(dict(case=Path(p).stem, n_fluid=int(a["n_fluid"]),
                         n_total=int(a.get("n_total", a["n_fluid"])), scheme=a["scheme"],
                         beta_t=float(a["beta_t"]), c0=float(a["c0"]),
                         shifting_form=shifting_form_of(a),
                         value=mad, error=mad, noise=noise, mad_second=mad_second,
                         steps=int(a["steps"]), wall_time_s=float(a["wall_time_s"]),
                         status=status))
    return pd.DataFrame(rows)


def pareto(df):
    """Rows no other row beats in both error and run time (diverged rows: never)."""
    ok = df.error.notna()
    keep = []
    for _, r in df.iterrows():
        if not np.isfinite(r.error):
            keep.append(False)
            continue
        other = df[ok]
        dominated = ((other.error <= r.error) & (other.wall_time_s <= r.wall_time_s)
                     & ((other.error < r.error) | (other.wall_time_s < r.wall_time_s))).any()
        keep.append(not dominated)
    return np.array(keep)


def ladder_convergence(df, ref):
    """Observed order and Richardson estimate of D over the reference's resolution ladder.

    Levels of the reference's scheme, beta_t and shifting form, dx ~ n^-1/2.  From the last
    three levels: p = ln(dD_1 / dD_2) / ln(dx_1 / dx_2) with dD the changes
    between consecutive levels, and D_inf = D_N + dD_2 / ((dx_1/dx_2)^p - 1).
    Returns (p, D_inf, list of (n, D)), or None with fewer than three levels.
    """
    lad = df[(df.scheme == ref.scheme) & np.isclose(df.beta_t, ref.beta_t)
             & (df.shifting_form == ref.shifting_form) & df.value.notna()].sort_values("n_fluid")
    if len(lad) < 3:
        return None
    n = lad.n_fluid.values[-3:].astype(float)
    D = lad.value.values[-3:]
    d1, d2 = D[1] - D[0], D[2] - D[1]
    if d1 == 0 or d2 == 0 or np.sign(d1) != np.sign(d2):
        return np.nan, np.nan, list(zip(lad.n_fluid, lad.value))
    r = np.sqrt(n[2] / n[1])
    p = float(np.log(abs(d1) / abs(d2)) / np.log(np.sqrt(n[1] / n[0])))
    return p, float(D[2] + d2 / (r ** p - 1.0)), list(zip(lad.n_fluid, lad.value))


def plot(df, png, ylabel, title=""):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    df = df[~(df.error == 0)]  # the reference itself (no error to plot): named in the title
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    if title:
        ax.set_title(title, fontsize=9)
    colours = {0.125: "tab:blue", 0.25: "tab:orange", 0.4: "tab:green", 0.5: "tab:red"}
    floor = 0.5 * df.error[df.error > 0].min() if (df.error > 0).any() else 1e-3
    markers = {("recoupled", "paper"): ("o", "x"), ("standard", "paper"): ("s", "+"),
               ("recoupled", "fickian"): ("D", "1"), ("standard", "fickian"): ("^", "2")}
    several = df.shifting_form.nunique() > 1
    c0s = sorted(set(df.c0)) if "c0" in df else [None]   # SPHERIC: filled at the first c0
    for (scheme, form), (mk, bad_mk) in markers.items():
        for bt, c0 in itertools.product(sorted(set(df.beta_t)), c0s):
            sub = df[(df.scheme == scheme) & (df.shifting_form == form)
                     & np.isclose(df.beta_t, bt)]
            if c0 is not None:
                sub = sub[np.isclose(sub.c0, c0)]
            if not len(sub):
                continue
            col = colours.get(round(bt, 3), "tab:gray")
            name = (f"{scheme}{f', {form} shifting' if several else ''}, beta_t = {bt:g}"
                    + (f", c0 = {c0:g}" if len(c0s) > 1 else ""))
            face = col if c0 in (None, c0s[0]) else "none"
            ok = sub[sub.error.notna()]
            if len(ok):
                ax.scatter(ok.wall_time_s, ok.error.clip(lower=floor), marker=mk,
                           facecolors=face, edgecolors=col, label=name)
            bad = sub[sub.error.isna()]
            if len(bad):
                ax.scatter(bad.wall_time_s, np.full(len(bad), floor), marker=bad_mk, c=col, s=60,
                           label=f"{name}: stopped by the watchdog")
            for _, r in sub.iterrows():
                y = r.error if np.isfinite(r.error) else floor
                ax.annotate(str(r.n_fluid), (r.wall_time_s, max(y, floor)), fontsize=7,
                            xytext=(3, 2), textcoords="offset points")
    if df.error.isna().any():
        ax.axhline(floor, color="0.7", lw=0.5)
        ax.annotate("stopped runs (no error), at their run time", (0.02, 0.02),
                    xycoords="axes fraction", fontsize=7, color="0.4")
    front = df[df.pareto].sort_values("wall_time_s")
    ax.plot(front.wall_time_s, front.error.clip(lower=floor), "k--", lw=0.8,
            label="Pareto front")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time of the run, one thread [s]")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)
    ax.grid(True, which="both", lw=0.3, alpha=0.5)
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("kind", choices=("mixer", "spheric6"))
    ap.add_argument("--cases", nargs="+", required=True)
    ap.add_argument("--revolution", type=float, default=15.0, help="mixer: revolution of D")
    ap.add_argument("--reference-dir", type=Path,
                    default=None,
                    help="spheric6: folder of the benchmark's Force_Re*.dat (default: the copies shipped in sphsolver/data/spheric6)")
    ap.add_argument("--second-solution", type=Path, default=None,
                    help="spheric6: a second solution's C_D on time (a finite-difference run, "
                         "workflow/scripts/spheric6_fd.py) to measure each run against too")
    ap.add_argument("--out-md", required=True)
    ap.add_argument("--out-csv", required=True)
    ap.add_argument("--out-png", required=True)
    a = ap.parse_args(argv)
    if a.kind == "mixer":
        df = load_mixer(a.cases, a.revolution)
        done = df[df.value.notna()]
        if not len(done):
            raise SystemExit("front.py: no run completed; nothing to compare")
        ref = done.sort_values(["n_fluid", "beta_t"], ascending=[False, True])
        ref = (ref[ref.scheme == "recoupled"] if (ref.scheme == "recoupled").any() else ref).iloc[0]
        df["error"] = 100.0 * (df.value / ref.value - 1.0).abs()
        head = (f"Mixing index D at revolution {a.revolution:g} of the circular co-rotating "
                f"mixer (Re 3.94) against the finest run, {ref.case} (D = {ref.value:.4f}); "
                "error = |D / D_ref - 1| in %.")
        ylabel = f"|D / D_ref - 1| at revolution {a.revolution:g} [%]"
        cols = ["case", "n_fluid", "scheme", "beta_t", "shifting_form", "value", "error",
                "steps", "wall_time_s", "status", "pareto"]
        names = {"value": "D", "error": "error [%]"}
    else:
        df = load_spheric6(a.cases, a.reference_dir, a.second_solution)
        head = ("SPHERIC test 6: MAD of C_D from the reference over t in [1.5, 8] s, in % "
                "of the reference mean, and the noise (RMS of C_D minus its 0.5 s moving "
                "average) (sphsolver.studies.spheric6)."
                + (f" MAD vs {a.second_solution.name}: the same MAD against that second "
                   "solution (raw, not smoothed)." if a.second_solution else ""))
        ylabel = "MAD of C_D from the reference [%]"
        cols = ["case", "n_fluid", "scheme", "beta_t", "c0", "shifting_form", "error", "noise",
                "steps", "wall_time_s", "status", "pareto"]
        names = {"error": "MAD [%]", "noise": "noise RMS"}
        if a.second_solution:
            cols.insert(cols.index("noise") + 1, "mad_second")
            names["mad_second"] = "MAD vs second solution [%]"
    df["pareto"] = pareto(df)
    df = df.sort_values("wall_time_s")
    df.to_csv(a.out_csv, index=False)
    md = df[cols].rename(columns=names)
    md["status"] = md["status"].str.replace("|", "\\|", regex=False)  # table cell
    with open(a.out_md, "w") as f:
        f.write(head + "\n\n")
        f.write(md.to_markdown(index=False, floatfmt=".4g"))
        f.write("\n\nwall_time_s: measured, one thread per run, two runs at a time on 2 cores.\n")
        if a.kind == "mixer":
            conv = ladder_convergence(df, ref)
            if conv is not None and np.isfinite(conv[0]):
                p, d_inf, lad = conv
                f.write(f"\nConvergence over the {ref.scheme}, beta_t = {ref.beta_t:g}, "
                        f"{ref.shifting_form}-shifting ladder "
                        f"(last three levels): observed order {p:.2f} in dx, Richardson "
                        f"estimate D_inf = {d_inf:.4f}; error of each level against it: "
                        + ", ".join(f"{int(k):,}: {100 * abs(v / d_inf - 1):.1f} %"
                                    for k, v in lad) + ".\n")
    plot(df, a.out_png, ylabel,
         f"reference: {ref.case} (D = {ref.value:.4f})" if a.kind == "mixer" else "")
    print(open(a.out_md).read())


if __name__ == "__main__":
    main()
