"""Throughput of a full solver step on the circular mixer (issues 7 and 12).

For the circular co-rotating mixer at each requested fluid-particle count,
times whole steps of the re-coupled and the standard scheme (median over
--repeats blocks of --steps steps, after a warm-up that compiles and fills the
Verlet list; the spread is the fastest and the slowest block), on 1 and on 2
threads, and measures the peak memory of each configuration in a fresh
subprocess (ru_maxrss).  Reports microseconds per particle-step, counting all
particles (fluid + wall/ghost) and fluid only.  --large adds 1,000,000
particles (re-coupled only).  --side-by-side also times two single-thread
runs at once (what ``snakemake --cores 2`` does with two cases) against one
two-thread run, at the first size: which setting gets the most steps out of
the two cores.

    python benchmarks/throughput.py [--sizes 6200 25000 100000] [--threads 1 2]
                                    [--large] [--side-by-side]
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


def measure(particles, scheme, threads, steps, repeats, start_at=None):
    """Run in this process: returns timing figures (the caller sets the threads).

    start_at: a wall-clock time (time.time()) to wait for after the warm-up, so
    that runs started together are timed over the same interval.
    """
    import numba
    import numpy as np

    from sphsolver.scenes.mixer import build_mixer
    from sphsolver.numerics.simulation import Simulation, SolverOptions
    numba.set_num_threads(threads)
    scene = build_mixer("circular", "co", re=3.94, particles=particles, spin_up_rev=0.0)
    sim = Simulation(scene, SolverOptions(scheme=scheme, max_density_error=0.5))
    for _ in range(20):  # compile, fill the Verlet list, start the flow
        sim.step()
    if start_at is not None:
        time.sleep(max(0.0, start_at - time.time()))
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
            "us_per_particle_step_min": 1e6 * min(per_step) / n,
            "us_per_particle_step_max": 1e6 * max(per_step) / n,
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
    ap.add_argument("--large", action="store_true",
                    help="add 1,000,000 particles (re-coupled only)")
    ap.add_argument("--side-by-side", action="store_true",
                    help="also time two single-thread runs at once against one two-thread run")
    ap.add_argument("--one", nargs=3, metavar=("PARTICLES", "SCHEME", "THREADS"),
                    help=argparse.SUPPRESS)  # internal: one measurement, JSON on stdout
    ap.add_argument("--start-at", type=float, default=None, help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.one:
        steps = a.steps if int(a.one[0]) < 50000 else max(5, a.steps // 4)
        print(json.dumps(measure(int(a.one[0]), a.one[1], int(a.one[2]), steps, a.repeats,
                                 a.start_at)))
        return
    env = dict(os.environ, NUMBA_NUM_THREADS=str(max(a.threads)))

    def one(n, scheme, th, start_at=None, steps=a.steps):
        extra = [] if start_at is None else ["--start-at", repr(start_at)]
        return subprocess.Popen([sys.executable, __file__, "--one", str(n), scheme, str(th),
                                 "--steps", str(steps), "--repeats", str(a.repeats)] + extra,
                                stdout=subprocess.PIPE, text=True, env=env)

    def result(proc):
        out, _ = proc.communicate()
        if proc.returncode:
            raise SystemExit(f"a measurement failed (exit {proc.returncode})")
        return json.loads(out.strip().splitlines()[-1])

    plan = [(n, scheme, th) for n in a.sizes for scheme in a.schemes for th in a.threads]
    if a.large:
        plan += [(1000000, "recoupled", th) for th in a.threads]
    rows = []
    for n, scheme, th in plan:
        r = result(one(n, scheme, th))
        rows.append(r)
        print(f"{r['n_total']:7d} particles ({r['n_fluid']} fluid) {scheme:9s} "
              f"{th} thread(s): {r['us_per_particle_step']:.3f} us/particle-step "
              f"({r['us_per_particle_step_min']:.3f}-{r['us_per_particle_step_max']:.3f}), "
              f"{r['s_per_step'] * 1e3:.1f} ms/step, peak {r['peak_rss_mb']:.0f} MB",
              flush=True)
    pair = None
    if a.side_by_side:
        n = a.sizes[0]
        # both timed over the same interval (after their warm-ups), 5x longer blocks
        start_at = time.time() + 60.0
        procs = [one(n, "recoupled", 1, start_at, 5 * a.steps) for _ in range(2)]
        try:
            both = [result(p) for p in procs]
        finally:
            for p in procs:
                if p.poll() is None:
                    p.kill()
        two = [r for r in rows if r["particles_requested"] == n and r["scheme"] == "recoupled"
               and r["threads"] == 2]
        pair = {"particles_requested": n, "n_total": both[0]["n_total"],
                "us_per_particle_step_each": [r["us_per_particle_step"] for r in both],
                # particle-steps per us of the two cores together
                "throughput_side_by_side": sum(1.0 / r["us_per_particle_step"] for r in both),
                "throughput_two_threads": 1.0 / two[0]["us_per_particle_step"] if two else None}
        print(f"side by side at {n}: {pair['us_per_particle_step_each']} us/particle-step each "
              f"-> {pair['throughput_side_by_side']:.2f} particle-steps/us; one two-thread run "
              f"{pair['throughput_two_threads'] or float('nan'):.2f}", flush=True)
    load = os.getloadavg()
    import numba
    import sphsolver
    info = {"date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            "platform": platform.platform(), "cpu_count": os.cpu_count(),
            "numba": numba.__version__, "sphsolver": sphsolver.__version__,
            "load_average_at_end": load}
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps({"machine": info, "results": rows, "side_by_side": pair},
                                      indent=1))
    six = [r for r in rows if r["scheme"] == "recoupled" and r["threads"] == 1
           and r["particles_requested"] == 6200]
    if six:
        v = six[0]["us_per_particle_step"]
        print(f"target re-coupled <= 0.5 us/particle-step on one core at 6,200: "
              f"{v:.3f} -> {'met' if v <= 0.5 else 'NOT met'}")
    md = ["| particles (fluid) | scheme | threads | us / particle-step (fastest-slowest block) "
          "| us / fluid-particle-step | ms / step | peak memory [MB] |",
          "|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r['n_total']} ({r['n_fluid']}) | {r['scheme']} | {r['threads']} | "
                  f"{r['us_per_particle_step']:.3f} ({r['us_per_particle_step_min']:.3f}-"
                  f"{r['us_per_particle_step_max']:.3f}) | {r['us_per_fluid_particle_step']:.3f} | "
                  f"{r['s_per_step'] * 1e3:.1f} | {r['peak_rss_mb']:.0f} |")
    md.append("")
    if pair:
        md.append(f"Two single-thread runs side by side at {pair['n_total']} particles: "
                  + " and ".join(f"{v:.3f}" for v in pair["us_per_particle_step_each"])
                  + f" us per particle-step, {pair['throughput_side_by_side']:.2f} particle-steps "
                  f"per us together; one run on two threads: "
                  + (f"{pair['throughput_two_threads']:.2f}." if pair["throughput_two_threads"]
                     else "not measured."))
        md.append("")
    md.append(f"Measured {info['date']} on {info['platform']} ({info['cpu_count']} CPUs), "
              f"numba {info['numba']}, sphsolver {info['sphsolver']}; load average at the end "
              f"{load[0]:.2f}.")
    Path(a.out).with_suffix(".md").write_text("\n".join(md) + "\n")


if __name__ == "__main__":
    main()
