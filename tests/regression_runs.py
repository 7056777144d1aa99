"""The short runs behind tests/data/regression_<commit>.npz (the regression reference).

200 steps each of the twin co-rotating and circular counter-rotating mixers
(Re 3.94, 1,500 particles, the workflow's numerics) and of SPHERIC test 6
(Re 100, 2,000 particles), from the scene builders and the Simulation alone,
so that refactoring the layers above them cannot change what they compute.

    python tests/regression_runs.py tests/data/regression_<commit>.npz

writes a new reference; do so only for a change that is meant to alter the
numbers, name the commit, and say why in its message.
"""

import sys

import numpy as np

STEPS = 200
MIXERS = (("twin", "co"), ("circular", "counter"))


def runs():
    """Dict of arrays: each run's fluid fields and time after STEPS steps."""
    from sphsolver.numerics.analytical import mixing_index
    from sphsolver.scenes.mixer import build_mixer
    from sphsolver.scenes.moving_square import moving_square
    from sphsolver.numerics.simulation import Simulation, SolverOptions

    out = {}
    for geom, rot in MIXERS:
        scn = build_mixer(geometry=geom, rotation=rot, re=3.94, sc=1000.0, particles=1500,
                          revolutions=15.0, scene_file=None, spin_up_rev=0.25,
                          mach=0.1)   # the c0 the reference was written with
        sim = Simulation(scn, SolverOptions(scheme="recoupled", beta_t=0.4, shifting=0.05,
                                            conservative_diffusion=True,
                                            max_density_error=0.10))
        for _ in range(STEPS):
            sim.step()
        f = sim.fluid()
        for k in ("x", "y", "u", "v", "p", "rho", "C"):
            out[f"mixer_{geom}_{rot}_{k}"] = f[k]
        out[f"mixer_{geom}_{rot}_t"] = np.float64(sim.t)
        out[f"mixer_{geom}_{rot}_D"] = np.float64(
            mixing_index(f["C"], float(np.mean(scn.fluid_C))))
    scn = moving_square(re=100.0, particles=2000, c0=20.0, t_end=10.0)
    sim = Simulation(scn, SolverOptions(scheme="recoupled", beta_t=0.25, shifting=0.05,
                                        max_density_error=0.05))
    for _ in range(STEPS):
        sim.step()
    f = sim.fluid()
    for k in ("x", "y", "u", "v", "p", "rho"):
        out[f"spheric6_{k}"] = f[k]
    out["spheric6_t"] = np.float64(sim.t)
    return out


if __name__ == "__main__":
    np.savez_compressed(sys.argv[1], **runs())
