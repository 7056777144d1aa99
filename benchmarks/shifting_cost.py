"""Cost of the shifting forms in a whole mixer step (sphsolver.numerics.shifting).

The circular co-rotating mixer at 6,200 particles (re-coupled, concentration,
the mixer study's options), one thread: after 60 warm-up steps, 7 blocks of
30 steps per form, each form run twice in alternation; prints and writes the
median us per fluid-particle-step of each form.  Run on an idle machine:

    python benchmarks/shifting_cost.py [--out results/front_shifting/shifting_cost.md]
"""

import argparse
import datetime as _dt
import time
from pathlib import Path

import numba
import numpy as np

from sphsolver.numerics.options import SolverOptions
from sphsolver.numerics.simulation import Simulation
from sphsolver.scenes.mixer import build_mixer
from sphsolver.studies.mixer import DEFAULTS

ROOT = Path(__file__).resolve().parents[1]


def block_times(form, particles, blocks=7, steps=30, warm=60):
    sc = build_mixer("circular", "co", 3.94, particles=particles,
                     spin_up_rev=DEFAULTS["spin_up_revolutions"])
    sim = Simulation(sc, SolverOptions(beta_t=DEFAULTS["beta_t"], shifting_form=form,
                                       conservative_diffusion=True,
                                       max_density_error=DEFAULTS["max_density_error"]))
    for _ in range(warm):
        sim.step()
    out = []
    for _ in range(blocks):
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.step()
        out.append((time.perf_counter() - t0) / steps / sc.n_fluid * 1e6)
    return sc.n_fluid, out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=6200)
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "front_shifting" /
                    "shifting_cost.md")
    a = ap.parse_args(argv)
    numba.set_num_threads(1)
    med = {}
    for form in ("paper", "fickian", "paper", "fickian"):
        n, ts = block_times(form, a.particles)
        med.setdefault(form, []).append(float(np.median(ts)))
        print(f"{form}: {np.median(ts):.3f} us per fluid-particle-step "
              f"(blocks {min(ts):.3f}-{max(ts):.3f})", flush=True)
    p, f = np.median(med["paper"]), np.median(med["fickian"])
    lines = ["# Cost of the shifting forms in a mixer step", "",
             f"Circular co-rotating mixer, {n:,} fluid particles, one thread; median of 7 "
             "blocks of 30 steps, each form run twice (`python benchmarks/shifting_cost.py`, "
             f"{_dt.datetime.now(_dt.timezone.utc).isoformat(timespec='minutes')}).", "",
             "| form | us per fluid-particle-step (runs) |", "|---|---|",
             f"| paper | {p:.3f} ({', '.join(f'{v:.3f}' for v in med['paper'])}) |",
             f"| fickian | {f:.3f} ({', '.join(f'{v:.3f}' for v in med['fickian'])}) |", "",
             f"The fickian form adds {f - p:.3f} us ({100 * (f / p - 1):+.0f} %)."]
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
