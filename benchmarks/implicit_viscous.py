"""Cost of the implicit (backward Euler, TR-BDF2) and the RKC viscous steps against the explicit one.

The circular co-rotating mixer at a low Re (default 0.01, where the viscous
limit binds), sound speed from the physics, re-coupled scheme, one thread:
for each particle count, the time per step of the explicit, the implicit (backward Euler), TR-BDF2 and
the Runge-Kutta-Chebyshev viscous predictor (median of --repeats blocks of
--steps steps, each run at its own stable step), the implicit step's parts
(matrix assembly, GMRES with its ILU) and GMRES iterations per solve, the RKC
stages per step and the time in viscous.rkc_update (the stages after the
first; storing the Laplacian's coefficients and row bounds in the operator
pass counts in the step's total only), the steps and seconds per revolution,
and the cost per
revolution against the explicit step at --reference-re (default 3.94, the
paper's lowest; the goal of issue 16 is at most 25 times).

    python benchmarks/implicit_viscous.py [--sizes 6200 25000] [--re 0.01]
        [--reference-re 3.94] [--out results/benchmarks/implicit_viscous.json]
"""

import argparse
import json
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))


def measure(particles, re, viscous_mode, steps, repeats):
    import numpy as np

    from sphsolver.numerics import viscous
    from sphsolver.scenes.mixer import build_mixer
    from sphsolver.numerics.simulation import Simulation, SolverOptions
    scene = build_mixer("circular", "co", re=re, particles=particles, spin_up_rev=0.25)
    sim = Simulation(scene, SolverOptions(beta_t=0.4, viscous=viscous_mode,
                                          conservative_diffusion=True, max_density_error=0.1))
    parts = {"assembly": 0.0, "solve": 0.0, "iterations": [], "calls": 0, "stages": []}
    matrix, update, rkc = viscous.system_matrix, viscous.implicit_update, viscous.rkc_update
    trbdf2 = viscous.trbdf2_update
    solves = 4 if viscous_mode == "trbdf2" else 2     # per step: u and v, per stage

    def timed_matrix(*a, **k):
        t0 = time.perf_counter()
        out = matrix(*a, **k)
        parts["assembly"] += time.perf_counter() - t0
        return out

    def timed(fn):
        def run(*a, **k):
            t0 = time.perf_counter()
            out = fn(*a, **k)
            parts["solve"] += time.perf_counter() - t0
            parts["iterations"].append(out[2]["iterations_u"] + out[2]["iterations_v"])
            parts["calls"] += 1
            return out
        return run

    def timed_rkc(*a, **k):
        t0 = time.perf_counter()
        out = rkc(*a, **k)
        parts["solve"] += time.perf_counter() - t0
        parts["stages"].append(out[2])
        return out

    for _ in range(20):                       # compile, fill the lists
        sim.step(sim.stable_dt())
    viscous.system_matrix, viscous.implicit_update = timed_matrix, timed(update)
    viscous.trbdf2_update, viscous.rkc_update = timed(trbdf2), timed_rkc
    try:
        blocks = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            for _ in range(steps):
                sim.step(sim.stable_dt())
            blocks.append((time.perf_counter() - t0) / steps)
    finally:
        viscous.system_matrix, viscous.implicit_update = matrix, update
        viscous.trbdf2_update, viscous.rkc_update = trbdf2, rkc
    t = float(np.median(blocks))
    calls = max(1, parts["calls"])
    steps_per_rev = scene.params["t_rev"] / sim.stable_dt()
    row = {"particles_requested": particles, "n_fluid": sim.nf, "re": re,
           "viscous": viscous_mode, "mach": scene.params["mach"], "s_per_step": t,
           "us_per_fluid_particle_step": 1e6 * t / sim.nf,
           "spread_us": 1e6 * (max(blocks) - min(blocks)) / sim.nf,
           "steps_per_revolution": steps_per_rev, "s_per_revolution": steps_per_rev * t}
    if parts["calls"]:
        # the solve includes the assembly; per fluid particle and step
        row.update(assembly_us=1e6 * parts["assembly"] / calls / sim.nf,
                   implicit_solve_us=1e6 * (parts["solve"] - parts["assembly"]) / calls / sim.nf,
                   gmres_iterations_per_solve=float(np.mean(parts["iterations"])) / solves)
    if parts["stages"]:
        row.update(rkc_stages=float(np.mean(parts["stages"])),
                   rkc_us=1e6 * parts["solve"] / len(parts["stages"]) / sim.nf)
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[6200, 25000])
    ap.add_argument("--re", type=float, default=0.01)
    ap.add_argument("--reference-re", type=float, default=3.94,
                    help="Re of the explicit reference run for the cost ratio")
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", default=str(ROOT / "results" / "benchmarks" / "implicit_viscous.json"))
    a = ap.parse_args(argv)
    import numba
    numba.set_num_threads(1)
    rows = []
    for n in a.sizes:
        ref = measure(n, a.reference_re, "explicit", a.steps, a.repeats)
        rows.append(ref)
        for mode in ("explicit", "implicit", "trbdf2", "rkc"):
            r = measure(n, a.re, mode, a.steps, a.repeats)
            r["cost_per_revolution_vs_reference"] = r["s_per_revolution"] / ref["s_per_revolution"]
            rows.append(r)
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    meta = {"machine": platform.machine(), "python": platform.python_version(),
            "threads": 1, "steps": a.steps, "repeats": a.repeats}
    out.write_text(json.dumps({"meta": meta, "rows": rows}, indent=1) + "\n")
    lines = [f"# Viscous step at Re {a.re:g}: explicit, implicit, TR-BDF2, RKC (one thread)", "",
             "| fluid particles | Re | viscous | Mach | us / particle-step (spread) | assembly us | "
             "GMRES+ILU us | iterations / solve | RKC stages (us) | steps / rev. | s / rev. | "
             f"cost / rev. vs Re {a.reference_re:g} |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        rkc_cell = (f"{r['rkc_stages']:.1f} ({r['rkc_us']:.3f})" if "rkc_stages" in r else "")
        ratio = r.get("cost_per_revolution_vs_reference")
        lines.append(f"| {r['n_fluid']} | {r['re']:g} | {r['viscous']} | {r['mach']:.4f} | "
                     f"{r['us_per_fluid_particle_step']:.3f} ({r['spread_us']:.3f}) | "
                     f"{r.get('assembly_us', 0.0):.3f} | {r.get('implicit_solve_us', 0.0):.3f} | "
                     f"{r.get('gmres_iterations_per_solve', 0.0):.1f} | {rkc_cell} | "
                     f"{r['steps_per_revolution']:.0f} | {r['s_per_revolution']:.0f} | "
                     f"{'' if ratio is None else f'{ratio:.1f}'} |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
