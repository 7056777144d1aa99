"""Stability at the extremes: a matrix of short mixer runs (issue 7, item 4).

Each run is the circular co-rotating mixer at a coarse resolution with a step
budget; it either stays stable for the budget (or the revolutions asked) or is
stopped by the watchdog, whose diagnosis is recorded.  The matrix varies one
or two axes at a time around a base point (Re 3.94, Sc 1000, beta_t 0.25,
shifting 0.05, 800 particles, recoupled):

* Re x beta_t for both schemes (the explicit time step's two limits),
* Sc from 1 to 1e5, resolution from coarse to fine, shifting on and off.

Writes results/stability/stability.csv, stability.md and stability_map.png.
Run: python workflow/scripts/stability.py [--steps 600] [--out results/stability]
"""

import argparse
import itertools
import math
import os
import sys
import time

import numpy as np
import pandas as pd

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "src"))

from sphsolver.numerics.options import VISCOUS  # noqa: E402
from sphsolver.numerics.simulation import Simulation, SimulationDiverged, SolverOptions  # noqa: E402
from sphsolver.scenes.mixer import build_mixer  # noqa: E402

BASE = dict(re=3.94, sc=1000.0, beta_t=0.25, shifting=0.05, particles=800, scheme="recoupled")
RE = [0.01, 0.1, 1.0, 3.94, 100.0, 500.0]
BETA = [0.05, 0.25, 0.5, 1.0, 2.0]
SC = [1.0, 1000.0, 1e5]
PARTICLES = [400, 800, 3100]
SHIFTING = [0.0, 0.05, 0.2]


def matrix():
    runs = []
    for scheme, re, beta in itertools.product(("recoupled", "standard"), RE, BETA):
        runs.append({**BASE, "scheme": scheme, "re": re, "beta_t": beta})
    for scheme in ("recoupled", "standard"):
        runs += [{**BASE, "scheme": scheme, "sc": v} for v in SC if v != BASE["sc"]]
        runs += [{**BASE, "scheme": scheme, "particles": v} for v in PARTICLES
                 if v != BASE["particles"]]
        runs += [{**BASE, "scheme": scheme, "shifting": v} for v in SHIFTING
                 if v != BASE["shifting"]]
    return runs


def run_one(p, steps, revolutions, viscous="explicit", mach=None):
    scene = build_mixer("circular", "co", re=p["re"], sc=p["sc"], particles=p["particles"],
                        revolutions=revolutions, spin_up_rev=0.25,
                        **({} if mach is None else {"mach": mach}))
    sim = Simulation(scene, SolverOptions(scheme=p["scheme"], beta_t=p["beta_t"],
                                          shifting=p["shifting"], max_density_error=0.10,
                                          viscous=viscous))
    t_rev = 2 * math.pi / scene.params["omega"]
    t0 = time.time()
    outcome, diagnosis = "stable", ""
    try:
        while sim.nstep < steps and sim.t < revolutions * t_rev:
            sim.step()
    except SimulationDiverged as e:
        outcome, diagnosis = "diverged", f"step {e.step}: {e.reason}"
    d = sim.diagnostics()
    steps_per_rev = t_rev / sim.stable_dt() if outcome == "stable" else float("nan")
    return {**p, "outcome": outcome, "diagnosis": diagnosis, "steps": sim.nstep,
            "mach": scene.params["mach"], "c0_criterion": scene.params["c0_criterion"],
            "revolutions_reached": sim.t / t_rev,
            "steps_per_revolution": steps_per_rev,
            "max_density_error": d["max_density_error"],
            "finite": bool(np.isfinite(d["kinetic_energy"])) if outcome == "stable" else "",
            "wall_time_s": time.time() - t0}


def stability_map(df, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, scheme in zip(axes, ("recoupled", "standard")):
        sub = df[(df.scheme == scheme) & (df.sc == BASE["sc"]) &
                 (df.particles == BASE["particles"]) & (df.shifting == BASE["shifting"])]
        for _, r in sub.iterrows():
            ok = r.outcome == "stable"
            ax.scatter(r.re, r.beta_t, marker="o" if ok else "x", s=70,
                       c="tab:green" if ok else "tab:red")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("Re")
        ax.set_title(f"{scheme} (o stable, x stopped by watchdog)")
    axes[0].set_ylabel(r"$\beta_t$")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=600, help="step budget per run")
    ap.add_argument("--revolutions", type=float, default=2.0, help="revolution budget per run")
    ap.add_argument("--out", default="results/stability", help="output folder")
    ap.add_argument("--re", type=float, nargs="+", default=None,
                    help="run only the matrix's runs at these Re (default: all)")
    ap.add_argument("--viscous", choices=tuple(VISCOUS), default="explicit",
                    help="viscous predictor of every run (SolverOptions.viscous)")
    ap.add_argument("--mach", type=float, default=None,
                    help="Mach number of the tip speed (default: the sound speed from the "
                         "physics; the matrix in results/stability/ ran at 0.1)")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    runs = [p for p in matrix() if a.re is None or any(abs(p["re"] - r) < 1e-12 for r in a.re)]
    if not runs:
        raise SystemExit(f"stability.py: --re {a.re}: no run of the matrix has that Re; "
                         f"allowed: {', '.join(f'{r:g}' for r in RE)}")
    rows = []
    for k, p in enumerate(runs):
        rows.append(dict(run_one(p, a.steps, a.revolutions, a.viscous, a.mach), viscous=a.viscous))
        r = rows[-1]
        print(f"[{k + 1}] {p['scheme']:9s} Re={p['re']:<6g} Sc={p['sc']:<6g} beta={p['beta_t']:<4g} "
              f"eps={p['shifting']:<4g} N={p['particles']:<5d} -> {r['outcome']} "
              f"({r['steps']} steps, {r['revolutions_reached']:.3f} rev) {r['diagnosis']}",
              flush=True)
    df = pd.DataFrame(rows)
    df.to_csv(os.path.join(a.out, "stability.csv"), index=False)
    cols = ["scheme", "re", "sc", "beta_t", "shifting", "particles", "mach", "viscous", "outcome",
            "steps",
            "revolutions_reached", "steps_per_revolution", "max_density_error", "wall_time_s",
            "diagnosis"]
    with open(os.path.join(a.out, "stability.md"), "w") as f:
        f.write(df[cols].to_markdown(index=False, floatfmt=".4g"))
        f.write("\n")
    stability_map(df, os.path.join(a.out, "stability_map.png"))


if __name__ == "__main__":
    main()
