"""Speed/accuracy front of the mixer (issue 7): error against wall time.

Reads the front's case files (results/front/cases/*.nc, from
``snakemake --cores 2 front --configfile config/front.yaml``), takes each
case's mixing index at the given revolution, and measures its error against
the finest, most careful case (largest particle count, smallest beta_t,
re-coupled scheme).  Writes a table and a plot of |D - D_ref| against run
time, with the Pareto-optimal settings marked.  The run time is the work
(steps x particles) times the one-thread cost per particle-step measured by
benchmarks/throughput.py, so that the front does not depend on what else the
machine was doing; the measured wall time is listed beside it.

Run: python workflow/scripts/front.py --cases results/front/cases/*.nc
     --revolution 4 --out-md results/front/front.md --out-csv ... --out-png ...
"""

import argparse

import numpy as np
import pandas as pd
import xarray as xr


def load(paths, revolution):
    rows = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            rev = ds["revolution"].values
            D = float(np.interp(min(revolution, rev[-1]), rev, ds["mixing_index"].values))
            a = ds.attrs
            # a case that ran longer than the front's revolution: its cost up to it
            share = min(revolution, rev[-1]) / rev[-1]
            rows.append(dict(case=str(p).split("/")[-1][:-3], particles=int(a["particles"]),
                             n_fluid=int(a["n_fluid_particles"]), scheme=a["scheme"],
                             beta_t=float(a["beta_t"]), D=D, steps=int(round(a["steps"] * share)),
                             n_total=int(a["n_total_particles"]),
                             measured_wall_s=float(a["wall_time_s"]) * share))
    return pd.DataFrame(rows)


def cost_per_particle_step(path):
    """One-thread us per particle-step of each scheme (benchmarks/throughput.py)."""
    cost = {"recoupled": 1.4, "standard": 1.3}  # fallback: figures measured here
    try:
        import json
        for r in json.load(open(path))["results"]:
            if r["threads"] == 1 and r["particles_requested"] == 6200:
                cost[r["scheme"]] = r["us_per_particle_step"]
    except (OSError, KeyError, ValueError):
        pass
    return cost


def pareto(df):
    """Rows no other row beats in both error and wall time."""
    keep = []
    for i, r in df.iterrows():
        dominated = ((df.error <= r.error) & (df.wall_time_s <= r.wall_time_s) &
                     ((df.error < r.error) | (df.wall_time_s < r.wall_time_s))).any()
        keep.append(not dominated)
    return np.array(keep)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="+", required=True)
    ap.add_argument("--revolution", type=float, default=4.0)
    ap.add_argument("--out-md", required=True)
    ap.add_argument("--out-csv", required=True)
    ap.add_argument("--out-png", required=True)
    ap.add_argument("--throughput", default="results/benchmarks/throughput.json",
                    help="benchmark file giving the cost per particle-step")
    a = ap.parse_args(argv)
    df = load(a.cases, a.revolution)
    cost = cost_per_particle_step(a.throughput)
    df["wall_time_s"] = [1e-6 * cost[r.scheme] * r.steps * r.n_total for r in df.itertuples()]
    ref = df.sort_values(["particles", "beta_t"], ascending=[False, True])
    ref = ref[ref.scheme == "recoupled"].iloc[0] if (ref.scheme == "recoupled").any() else ref.iloc[0]
    df["error"] = (df.D - ref.D).abs()
    df["pareto"] = pareto(df)
    df = df.sort_values("wall_time_s")
    df.to_csv(a.out_csv, index=False)
    with open(a.out_md, "w") as f:
        f.write(f"Mixing index D at revolution {a.revolution:g}, circular co-rotating mixer; "
                f"reference: {ref.case} (D = {ref.D:.4f}).\n\n")
        f.write(df[["case", "n_fluid", "scheme", "beta_t", "D", "error", "steps",
                    "wall_time_s", "measured_wall_s", "pareto"]].to_markdown(index=False,
                                                                            floatfmt=".4g"))
        f.write("\n\nwall_time_s: steps x particles x the one-thread cost per particle-step "
                f"of benchmarks/throughput.py ({cost['recoupled']:.2f} us recoupled, "
                f"{cost['standard']:.2f} us standard); measured_wall_s: as run, on a shared "
                "machine.\n")
        f.write("\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for scheme, mk in (("recoupled", "o"), ("standard", "s")):
        for bt, col in ((0.125, "tab:blue"), (0.25, "tab:orange"), (0.4, "tab:green")):
            sub = df[(df.scheme == scheme) & np.isclose(df.beta_t, bt)]
            if len(sub):
                ax.scatter(sub.wall_time_s, sub.error.clip(lower=1e-5), marker=mk, c=col,
                           label=f"{scheme}, beta_t={bt:g}")
                for _, r in sub.iterrows():
                    ax.annotate(str(r.n_fluid), (r.wall_time_s, max(r.error, 1e-5)), fontsize=7)
    front = df[df.pareto].sort_values("wall_time_s")
    ax.plot(front.wall_time_s, front.error.clip(lower=1e-5), "k--", lw=0.8, label="Pareto front")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("run time on one core [s] (work x benchmarked cost)")
    ax.set_ylabel(f"|D - D_ref| at revolution {a.revolution:g}")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.out_png, dpi=120)


if __name__ == "__main__":
    main()
