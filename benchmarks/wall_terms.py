"""Cost of the options of issue 14 on SPHERIC test 6 (moving square, Re 100).

Times whole steps (median of --repeats blocks of --steps steps, one thread,
after a warm-up that compiles and starts the flow) with the study's solver
settings and one option changed at a time:

  default             the study's numerics (SOLVER's time-step factor and shifting,
                      condition_limit = 5), none of the options below
  condition_limit=inf the conditioning bound off
  wall_clearance=0.25 the no-penetration limit on
  density_diffusion   delta-SPH, delta = 0.1
  bulk_viscosity=3    the bulk stress zeta div V (acoustic damper), zeta / rho0 = 3
  acoustic_damping=0.5 the damper of the box's longest sound waves (numerics.acoustic;
                      10 modes, 47 damped; with 20 modes, 172)
  viscous_wall_pressure the wall pressure with mu lap u . n (boundaries.boundary_pressure)
  study               the study's defaults (studies.spheric6.SOLVER): the wall clearance,
                      the bulk viscosity and the acoustic damper together

and one evaluation of the force on the square by the surface integral
(forces.body_force) and by the pairwise sum (forces.pairwise_force).
Reports us per particle-step (all particles) and the difference to default.

    python benchmarks/wall_terms.py [--particles 9604] [--steps 50] [--repeats 5]
                                    [--variants default acoustic_damping=0.5 ...]
                                    [--out results/benchmarks/wall_terms.json]

default is always timed first: the other rows are differences to it.
"""

import argparse
import datetime as _dt
import json
import os
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

VARIANTS = {"default": {}, "condition_limit=inf": {"condition_limit": float("inf")},
            "wall_clearance=0.25": {"wall_clearance": 0.25},
            "density_diffusion=0.1": {"density_diffusion": 0.1},
            "bulk_viscosity=3": {"bulk_viscosity": 3.0},
            "acoustic_damping=0.5": {"acoustic_damping": 0.5},
            "acoustic_damping=0.5, 20 modes": {"acoustic_damping": 0.5, "acoustic_modes": 20},
            "viscous_wall_pressure": {"viscous_wall_pressure": True},
            # None: the study's value (SOLVER, imported with Numba in main)
            "study": {k: None for k in ("wall_clearance", "bulk_viscosity",
                                        "acoustic_damping", "acoustic_modes")}}


def _median_block(fn, steps, repeats):
    import numpy as np
    t = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(steps):
            fn()
        t.append((time.perf_counter() - t0) / steps)
    return float(np.median(t)), float(np.min(t)), float(np.max(t))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=9604)
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), metavar="NAME",
                    help="the variants to time (default: all): " + ", ".join(VARIANTS))
    ap.add_argument("--out", default=str(ROOT / "results" / "benchmarks" / "wall_terms.json"))
    a = ap.parse_args(argv)
    unknown = [v for v in a.variants if v not in VARIANTS]
    if unknown:
        ap.error(f"--variants: unknown {', '.join(unknown)}; allowed: {', '.join(VARIANTS)}")
    variants = ["default"] + [v for v in a.variants if v != "default"]
    import numba
    numba.set_num_threads(1)
    from sphsolver.numerics import forces
    from sphsolver.scenes.moving_square import moving_square, square_vertices
    from sphsolver.numerics.simulation import Simulation, SolverOptions
    from sphsolver.studies.spheric6 import SOLVER
    base = dict(beta_t=SOLVER["beta_t"], shifting=SOLVER["shifting"],
                shifting_form=SOLVER["shifting_form"], fickian_a=SOLVER["fickian_a"],
                max_density_error=0.5)
    rows = []
    for name in variants:
        change = {k: SOLVER[k] if v is None else v for k, v in VARIANTS[name].items()}
        sim = Simulation(moving_square(re=100, particles=a.particles, c0=SOLVER["c0"]),
                         SolverOptions(**base, **change))
        for _ in range(100):   # compile; the square starts to move
            sim.step()
        med, lo, hi = _median_block(sim.step, a.steps, a.repeats)
        n = sim.nf + sim.nb
        rows.append({"variant": name, "n_fluid": sim.nf, "n_total": n, "s_per_step": med,
                     "us_per_particle_step": 1e6 * med / n,
                     "spread_us": [1e6 * lo / n, 1e6 * hi / n]})
        if name == "default":
            surf = forces.polygon_surface(square_vertices(), sim.scene.dx)
            for label, fn in (("body_force", lambda: forces.body_force(sim, "square", surf)),
                              ("pairwise_force", lambda: forces.pairwise_force(sim, "square"))):
                fn()
                med_f, lo_f, hi_f = _median_block(fn, a.steps, a.repeats)
                rows.append({"variant": f"force: {label}", "n_fluid": sim.nf, "n_total": n,
                             "s_per_step": med_f, "us_per_particle_step": 1e6 * med_f / n,
                             "spread_us": [1e6 * lo_f / n, 1e6 * hi_f / n]})
    ref = rows[0]["us_per_particle_step"]
    for r in rows:
        r["extra_us_vs_default"] = (r["us_per_particle_step"] - ref
                                    if not r["variant"].startswith("force") else None)
    import sphsolver
    meta = {"measured": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            "machine": f"{platform.platform()} ({os.cpu_count()} CPUs)",
            "numba": numba.__version__, "sphsolver": sphsolver.__version__,
            "load_average_end": os.getloadavg()[0], "steps": a.steps, "repeats": a.repeats}
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({"meta": meta, "rows": rows}, indent=2))
    lines = ["| variant | us / particle-step (min-max of blocks) | extra vs default |",
             "|---|---|---|"]
    for r in rows:
        extra = ("" if r["extra_us_vs_default"] is None
                 else f"{r['extra_us_vs_default']:+.3f}")
        lines.append(f"| {r['variant']} | {r['us_per_particle_step']:.3f} "
                     f"({r['spread_us'][0]:.3f}-{r['spread_us'][1]:.3f}) | {extra} |")
    lines += ["", f"SPHERIC test 6, Re 100, {rows[0]['n_fluid']} fluid particles "
              f"({rows[0]['n_total']} in all), one thread; force rows: one evaluation, per "
              f"particle of the scene. Measured {meta['measured']} on {meta['machine']}, "
              f"numba {meta['numba']}, sphsolver {meta['sphsolver']}; load average at the "
              f"end {meta['load_average_end']:.2f}."]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
