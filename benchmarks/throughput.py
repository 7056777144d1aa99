"""Throughput of a full solver step on the circular mixer (issue 7, item 1).

For the circular co-rotating mixer at each requested fluid-particle count,
times whole steps of the re-coupled and the standard scheme (median over
--repeats blocks of --steps steps, after a warm-up that compiles and fills the
Verlet list), on 1 and on 2 threads, and measures the peak memory of each
configuration in a fresh subprocess (ru_maxrss).  Reports microseconds per
particle-step, counting all particles (fluid + wall/ghost) and fluid only.
Target: re-coupled <= 0.5 us per particle-step on one core at 6,200 particles.

    python benchmarks/throughput.py [--sizes 6200 25000 100000] [--threads 1 2]
                                    [--out results/benchmarks/throughput.json]
"""

import argparse
import datetime as _dt
import json
import os
import platform
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))


def measure(particles, scheme, threads, steps, repeats):
    """Run in this process: returns timing figures (the caller sets the threads)."""
    import numba
    import numpy as np

    from sphsolver.scenes.mixer import build_mixer
    from sphsolver.simulation import Simulation, SolverOptions
    numba.set_num_threads(threads)
    scene = build_mixer("circular", "co", re=3.94, particles=particles, spin_up_rev=0.0)
    sim = Simulation(scene, SolverOptions(scheme=scheme, max_density_error=0.5))
    for _ in range(20):  # compile, fill the Verlet list, start the flow
        sim.step()
    per_step = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.step()
        per_step.append((time.perf_counter() - t0) / steps)
    t = float(np.median(per_step))
    n = sim.nf + sim.nb
    return {"particles_requested": particles, "n_fluid": sim.nf, "n_total": n,
            "scheme": scheme, "threads": threads, "s_per_step": t,
            "us_per_particle_step": 1e6 * t / n, "us_per_fluid_particle_step": 1e6 * t / sim.nf,
            "neighbour_searches_per_step": sim.search.searches / sim.nstep,
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[6200, 25000, 100000])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--schemes", nargs="+", default=["recoupled", "standard"])
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", default=str(ROOT / "results" / "benchmarks" / "throughput.json"))
    ap.add_argument("--one", nargs=3, metavar=("PARTICLES", "SCHEME", "THREADS"),
                    help=argparse.SUPPRESS)  # internal: one measurement, JSON on stdout
    a = ap.parse_args(argv)
    if a.one:
        steps = a.steps if int(a.one[0]) < 50000 else max(5, a.steps // 4)
        print(json.dumps(measure(int(a.one[0]), a.one[1], int(a.one[2]), steps, a.repeats)))
        return
    rows = []
    for n in a.sizes:
        for scheme in a.schemes:
            for th in a.threads:
                env = dict(os.environ, NUMBA_NUM_THREADS=str(max(a.threads)))
                out = subprocess.run([sys.executable, __file__, "--one", str(n), scheme, str(th),
                                      "--steps", str(a.steps), "--repeats", str(a.repeats)],
                                     capture_output=True, text=True, env=env, check=True)
                r = json.loads(out.stdout.strip().splitlines()[-1])
                rows.append(r)
                print(f"{r['n_total']:7d} particles ({r['n_fluid']} fluid) {scheme:9s} "
                      f"{th} thread(s): {r['us_per_particle_step']:.3f} us/particle-step, "
                      f"{r['s_per_step'] * 1e3:.1f} ms/step, peak {r['peak_rss_mb']:.0f} MB",
                      flush=True)
    load = os.getloadavg()
    import numba
    import sphsolver
    info = {"date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            "platform": platform.platform(), "cpu_count": os.cpu_count(),
            "numba": numba.__version__, "sphsolver": sphsolver.__version__,
            "load_average_at_end": load}
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps({"machine": info, "results": rows}, indent=1))
    six = [r for r in rows if r["scheme"] == "recoupled" and r["threads"] == 1
           and r["particles_requested"] == 6200]
    if six:
        v = six[0]["us_per_particle_step"]
        print(f"target re-coupled <= 0.5 us/particle-step on one core at 6,200: "
              f"{v:.3f} -> {'met' if v <= 0.5 else 'NOT met'}")
    md = ["| particles (fluid) | scheme | threads | us / particle-step | us / fluid-particle-step "
          "| ms / step | peak memory [MB] |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r['n_total']} ({r['n_fluid']}) | {r['scheme']} | {r['threads']} | "
                  f"{r['us_per_particle_step']:.3f} | {r['us_per_fluid_particle_step']:.3f} | "
                  f"{r['s_per_step'] * 1e3:.1f} | {r['peak_rss_mb']:.0f} |")
    md.append("")
    md.append(f"Measured {info['date']} on {info['platform']} ({info['cpu_count']} CPUs), "
              f"numba {info['numba']}, sphsolver {info['sphsolver']}; load average at the end "
              f"{load[0]:.2f}.")
    Path(a.out).with_suffix(".md").write_text("\n".join(md) + "\n")


if __name__ == "__main__":
    main()
