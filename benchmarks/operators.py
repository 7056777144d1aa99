"""Timing of the neighbour list and the corrected SPH operators.

For a jittered lattice (0.3 dx) in the unit square at each requested size, with
h = 2.5 dx and V = dx^2, times (median of --repeats calls, after one warm-up
call so that Numba compilation is excluded):

  build        neighbours.build (a fresh single search, as the API offers it)
  refresh      NeighbourSearch.update with the solver's Verlet skin (0.2 h) and
               unchanged positions: the per-step cost between two searches
  B+B^         operators.correction_tensors
  gradient     operators.gradient of one scalar
  laplacian    operators.laplacian of one scalar (its gradient given)
  divergence   operators.divergence
  gradient (recomputed), divergence (recomputed)
               operators.gradient_recomputed / divergence_recomputed: the same
               operators with r_ij and grad W recomputed from the positions
               instead of loaded from the list (issue 12: flops against
               memory traffic)
  corrections  operators.corrections: B, B^, the Laplacian's E vector and the
               shifting vector in one pass (what the solver calls)
  grad+lap     operators.gradient_laplacian of one scalar: both in one pass
               (what the solver calls)
  fickian      shifting.concentration_gradient: the extra pass of the fickian
               shifting form (the paper's form rides in `corrections`)

on one thread (numba.set_num_threads(1)) and on all threads
(numba.config.NUMBA_NUM_THREADS).  Reports us per particle and ns per
neighbour-list entry, and total = build + B+B^ + gradient + laplacian per
particle; the target is total <= 0.4 us per particle on one thread at 6,200
particles.  solver_total = refresh + corrections + grad+lap is the same work
as the solver does it.

    python benchmarks/operators.py [--sizes 6200 25000 100000] [--repeats 7]
                                   [--out results/benchmarks/operators.json]
"""

import argparse
import datetime as _dt
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import numba
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
try:
    import sphsolver  # noqa: F401
except ImportError:  # run from a checkout without installation
    sys.path.insert(0, str(ROOT / "src"))
import sphsolver  # noqa: E402
from sphsolver.numerics import neighbours  # noqa: E402
from sphsolver.numerics import operators as op  # noqa: E402
from sphsolver.numerics import shifting  # noqa: E402
from sphsolver.numerics.kernel import wendland_w  # noqa: E402

TARGET_US = 0.4
TARGET_N = 6200
TOTAL_PARTS = ("build", "B+B^", "gradient", "laplacian")
SKIN = 0.2  # Verlet skin / h, the solver's default


def jittered_lattice(n, jitter=0.3, seed=0):
    nx = max(2, int(round(np.sqrt(n))))
    dx = 1.0 / nx
    g = (np.arange(nx) + 0.5) * dx
    X, Y = np.meshgrid(g, g, indexing="ij")
    rng = np.random.default_rng(seed)
    x = X.ravel() + rng.uniform(-jitter, jitter, X.size) * dx
    y = Y.ravel() + rng.uniform(-jitter, jitter, X.size) * dx
    return x, y, dx


def timed(fn, repeats):
    """Median wall time of repeats calls after a warm-up; also the process CPU time
    per call (on one thread a contention-robust estimate when other jobs run)."""
    fn()  # warm-up (JIT compile / first-touch)
    ts, cs = [], []
    for _ in range(repeats):
        c0 = time.process_time()
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
        cs.append(time.process_time() - c0)
    return float(np.median(ts)), ts, float(np.median(cs))


def bench_size(n_req, repeats, threads, jitter, seed):
    x, y, dx = jittered_lattice(n_req, jitter, seed)
    n = x.size
    h = 2.5 * dx
    lo, hi = (0.0, 0.0), (1.0, 1.0)
    V = np.full(n, dx * dx)
    f = (np.sin(2 * x) * np.cos(3 * y))[None, :]
    u = np.sin(x) * y
    v = np.cos(y) * x
    numba.set_num_threads(threads)

    nl = neighbours.build(x, y, h, lo, hi)
    B, Bh = op.correction_tensors(n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy, V)
    grad = op.gradient(n, nl.start, nl.j, nl.gx, nl.gy, V, B, f)

    calls = {
        "build": lambda: neighbours.build(x, y, h, lo, hi),
        "B+B^": lambda: op.correction_tensors(n, nl.start, nl.j, nl.rx, nl.ry, nl.r,
                                              nl.gx, nl.gy, V),
        "gradient": lambda: op.gradient(n, nl.start, nl.j, nl.gx, nl.gy, V, B, f),
        "laplacian": lambda: op.laplacian(n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx,
                                          nl.gy, V, Bh, f, grad),
        "divergence": lambda: op.divergence(n, nl.start, nl.j, nl.gx, nl.gy, V, B, u, v),
        "gradient (recomputed)": lambda: op.gradient_recomputed(n, nl.start, nl.j, x, y, h,
                                                                V, B, f),
        "divergence (recomputed)": lambda: op.divergence_recomputed(n, nl.start, nl.j, x, y,
                                                                    h, V, B, u, v),
    }
    _, _, E, _ = op.corrections(n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.w, nl.gx, nl.gy, V)
    m_, rho_, none = V * 1000.0, np.full(n, 1000.0), np.empty((0, n))
    calls["corrections"] = lambda: op.corrections(n, nl.start, nl.j, nl.rx, nl.ry, nl.r,
                                                  nl.w, nl.gx, nl.gy, V)
    calls["grad+lap"] = lambda: op.gradient_laplacian(n, nl.start, nl.j, nl.rx, nl.ry, nl.r,
                                                      nl.gx, nl.gy, V, B, Bh, E, f, m_,
                                                      rho_, none)
    w_dx = wendland_w(dx, h)
    calls["fickian"] = lambda: shifting.concentration_gradient(
        n, nl.start, nl.j, nl.w, nl.gx, nl.gy, V, w_dx, shifting.ANTI_CLUMPING)
    search = neighbours.NeighbourSearch(h, lo, hi, skin=SKIN * h)
    search.update(x, y)
    calls["refresh"] = lambda: search.update(x, y)

    m = nl.n_entries
    out = dict(n=n, dx=dx, h=h, n_entries=m, entries_per_particle=m / n, threads=threads,
               timings={})
    for name, fn in calls.items():
        med, ts, cpu = timed(fn, repeats)
        out["timings"][name] = dict(median_s=med, us_per_particle=med / n * 1e6,
                                    ns_per_entry=med / m * 1e9, min_s=min(ts), all_s=ts,
                                    cpu_median_s=cpu)
    tot = sum(out["timings"][k]["median_s"] for k in TOTAL_PARTS)
    out["total_us_per_particle"] = tot / n * 1e6
    out["total_ns_per_entry"] = tot / m * 1e9
    out["total_min_us_per_particle"] = sum(out["timings"][k]["min_s"] for k in TOTAL_PARTS) / n * 1e6
    out["total_cpu_us_per_particle"] = sum(out["timings"][k]["cpu_median_s"]
                                           for k in TOTAL_PARTS) / n * 1e6
    if "refresh" in out["timings"]:
        tot_r = tot - out["timings"]["build"]["median_s"] + out["timings"]["refresh"]["median_s"]
        out["total_refresh_us_per_particle"] = tot_r / n * 1e6
        if "grad+lap" in out["timings"]:
            out["solver_total_us_per_particle"] = sum(
                out["timings"][k]["median_s"] for k in ("refresh", "corrections", "grad+lap")) / n * 1e6
    return out


def machine_info():
    info = dict(
        platform=platform.platform(),
        machine=platform.machine(),
        processor=platform.processor(),
        python=platform.python_version(),
        cpu_count=os.cpu_count(),
        numba=numba.__version__,
        numba_num_threads=numba.config.NUMBA_NUM_THREADS,
        numba_threading_layer=None,
        numpy=np.__version__,
        sphsolver=sphsolver.__version__,
        date=_dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
    )
    try:
        info["cpu_affinity"] = len(os.sched_getaffinity(0))
    except AttributeError:
        pass
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    info["cpu_model"] = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT,
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "src"], cwd=ROOT,
                               capture_output=True, text=True, check=True).stdout.strip()
        info["git_commit"] = rev + ("+dirty(src)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        pass
    return info


COLS = ("build", "refresh", "B+B^", "gradient", "laplacian", "divergence", "corrections",
        "grad+lap", "fickian", "gradient (recomputed)", "divergence (recomputed)")


def table(results, unit="us_per_particle"):
    have = [c for c in COLS if any(c in r["timings"] for r in results)]
    label = "us / particle" if unit == "us_per_particle" else "ns / entry"
    head = ["N", "entries/particle", "threads"] + have + ["total"]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---:" for _ in head) + "|"]
    for r in results:
        row = [f"{r['n']:,}", f"{r['entries_per_particle']:.1f}", str(r["threads"])]
        for c in have:
            t = r["timings"].get(c)
            row.append("-" if t is None else f"{t[unit]:.3f}" if unit == "us_per_particle"
                       else f"{t[unit]:.1f}")
        row.append(f"{r['total_us_per_particle']:.3f}" if unit == "us_per_particle"
                   else f"{r['total_ns_per_entry']:.1f}")
        lines.append("| " + " | ".join(row) + " |")
    return f"Times in {label} (median).\n\n" + "\n".join(lines)


def summary(results):
    head = ["N", "threads", "total median", "total fastest repeat", "total CPU time (median)",
            "total with skin refresh", "solver path"]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---:" for _ in head) + "|"]
    for r in results:
        ref = r.get("total_refresh_us_per_particle")
        lines.append("| " + " | ".join([
            f"{r['n']:,}", str(r["threads"]), f"{r['total_us_per_particle']:.3f}",
            f"{r['total_min_us_per_particle']:.3f}", f"{r['total_cpu_us_per_particle']:.3f}",
            "-" if ref is None else f"{ref:.3f}",
            "-" if "solver_total_us_per_particle" not in r
            else f"{r['solver_total_us_per_particle']:.3f}"]) + " |")
    return ("Totals (build + B+B^ + gradient + laplacian) in us / particle; CPU time is "
            "summed over threads; solver path = refresh + corrections + grad+lap (the "
            "fused passes the solver runs).\n\n" + "\n".join(lines))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--sizes", type=int, nargs="+", default=[6200, 25000, 100000])
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--out", default="results/benchmarks/operators.json")
    p.add_argument("--md", default=None,
                   help="markdown table (default: --out with suffix .md)")
    p.add_argument("--jitter", type=float, default=0.3)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--note", default="",
                   help="free text stored with the results (e.g. other jobs running)")
    args = p.parse_args(argv)

    all_threads = numba.config.NUMBA_NUM_THREADS
    thread_counts = [1] if all_threads == 1 else [1, all_threads]
    info = machine_info()
    info["loadavg_start"] = os.getloadavg()
    results = []
    for n in args.sizes:
        for t in thread_counts:
            r = bench_size(n, args.repeats, t, args.jitter, args.seed)
            results.append(r)
            print(f"N={r['n']:>7,}  threads={t}  total {r['total_us_per_particle']:.3f} us/particle",
                  flush=True)
    numba.set_num_threads(all_threads)
    info["loadavg_end"] = os.getloadavg()
    try:
        info["numba_threading_layer"] = numba.threading_layer()
    except ValueError:
        pass
    info["note"] = args.note

    one = [r for r in results if r["threads"] == 1]
    ref = min(one, key=lambda r: abs(r["n"] - TARGET_N))
    met = ref["total_us_per_particle"] <= TARGET_US
    verdict = (f"Target (build + B/B^ + gradient + Laplacian <= {TARGET_US} us per particle on "
               f"1 thread at {TARGET_N:,} particles): measured "
               f"{ref['total_us_per_particle']:.3f} us at N = {ref['n']:,} (fastest repeat "
               f"{ref['total_min_us_per_particle']:.3f} us, CPU time "
               f"{ref['total_cpu_us_per_particle']:.3f} us) -> {'MET' if met else 'NOT MET'}")
    if "total_refresh_us_per_particle" in ref:
        verdict += (f"; with the Verlet-skin refresh instead of a fresh build the total is "
                    f"{ref['total_refresh_us_per_particle']:.3f} us")
    if "solver_total_us_per_particle" in ref:
        verdict += (f"; along the solver's path (refresh + fused corrections + fused "
                    f"gradient/Laplacian) {ref['solver_total_us_per_particle']:.3f} us")

    out = dict(machine=info,
               config=dict(sizes=args.sizes, repeats=args.repeats, jitter=args.jitter,
                           seed=args.seed, h_over_dx=2.5, skin_over_h=SKIN,
                           total=list(TOTAL_PARTS)),
               results=results,
               target=dict(us_per_particle=TARGET_US, n=TARGET_N, measured_n=ref["n"],
                           measured_us_per_particle=ref["total_us_per_particle"], met=met))
    out_path = Path(args.out)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    out_path.write_text(json.dumps(out, indent=1))

    t_us = table(results, "us_per_particle")
    t_ns = table(results, "ns_per_entry")
    t_sum = summary(results)
    print()
    print(t_us)
    print()
    print(t_ns)
    print()
    print(t_sum)
    print()
    print(verdict)

    md_path = Path(args.md) if args.md else out_path.with_suffix(".md")
    la0, la1 = info["loadavg_start"][0], info["loadavg_end"][0]
    md = [
        "# Operator benchmark",
        "",
        f"Jittered lattice (0.3 dx) in the unit square, h = 2.5 dx, median of "
        f"{args.repeats} calls after a warm-up call. `build` = `neighbours.build` "
        f"(one fresh search); `refresh` = `NeighbourSearch.update` with the solver's "
        f"Verlet skin {SKIN} h between two searches (filter to h only); "
        f"total = build + B+B^ + gradient + laplacian (one scalar each).",
        "",
        t_us,
        "",
        t_ns,
        "",
        t_sum,
        "",
        verdict + ".",
        "",
        f"Machine: {info.get('cpu_model', info['processor'])}, {info['cpu_count']} CPUs, "
        f"{info['platform']}; Python {info['python']}, numba {info['numba']}, numpy "
        f"{info['numpy']}, sphsolver {info['sphsolver']} ({info.get('git_commit', '?')}); "
        f"{info['date']}; Numba threading layer {info['numba_threading_layer']}; "
        f"1-min load average {la0:.2f} at start, {la1:.2f} at end.",
        "",
    ] + ([f"Note: {args.note}", ""] if args.note else []) + [
        f"Generated by `python benchmarks/operators.py` ({out_path.name} holds all figures).",
        "",
    ]
    md_path.write_text("\n".join(md))
    return 0


if __name__ == "__main__":
    sys.exit(main())
