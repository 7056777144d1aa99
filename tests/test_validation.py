"""Time-stepping validation against analytical solutions (sphsolver.numerics.analytical).

Each case is a runner of ``sphsolver.studies.validation`` (the same runners write
``results/validation/analytical.{md,json}`` through
``workflow/scripts/validation_report.py``, at these and finer resolutions).
Coarse resolutions keep every case under a few seconds once Numba's cache is
warm (the whole module takes well under a minute on one thread).

Tolerances: the brief's targets (2 % start-up channel flows, 2 % Taylor-Green
decay rate, 1 % diffusion, 1 % solid-body rotation); the figures measured at
these resolutions are quoted next to each assertion, so the margins are
visible.  The figures of every test are printed and written to
``results/validation/test_figures.json``.
"""

import json
import math
import os
from pathlib import Path

import numpy as np
import pytest

from sphsolver.studies import validation as val

RESULTS = Path(__file__).resolve().parents[1] / "results" / "validation"
FIGURES = {}


@pytest.fixture(scope="module", autouse=True)
def _record_figures():
    yield
    if not FIGURES or os.environ.get("SPHSOLVER_NO_RESULTS"):
        return
    RESULTS.mkdir(parents=True, exist_ok=True)
    path = RESULTS / "test_figures.json"
    old = {}
    if path.exists():
        try:
            old = json.loads(path.read_text())
        except ValueError:
            old = {}
    old.update(FIGURES)
    path.write_text(json.dumps(old, indent=2, sort_keys=True, default=str) + "\n")


def record(key, result):
    FIGURES[key] = {k: v for k, v in result.items() if k != "message"}
    print(f"{key}: " + ", ".join(f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}"
                                 for k, v in FIGURES[key].items()
                                 if k in ("error", "resolution", "run_time", "steps")))


# ------------------------------------------------------------- scene contract
@pytest.mark.parametrize("build", ["diffusion_box", "spinup", "taylor_green"])
def test_validation_scene_contract(build):
    """The Scene contract (sphsolver.scenes.scene): wall row at depth 0 + ghosts at dx, 2 dx; unit normals into the fluid;
    fluid lattice at spacing dx, >= dx/2 from every wall surface; h = 2.5 dx."""
    from sphsolver.scenes.diffusion_box import diffusion_box
    from sphsolver.scenes.spinup import spinup
    from sphsolver.scenes.taylor_green import taylor_green

    sc = {"diffusion_box": lambda: diffusion_box(20), "spinup": lambda: spinup(12),
          "taylor_green": lambda: taylor_green(20)}[build]()
    dx = sc.dx
    assert sc.h == pytest.approx(2.5 * dx)
    x, y = sc.fluid_x, sc.fluid_y
    d2 = (x[:, None] - x[None, :]) ** 2 + (y[:, None] - y[None, :]) ** 2
    np.fill_diagonal(d2, np.inf)
    assert np.sqrt(d2.min()) == pytest.approx(dx)
    for body in sc.bodies:
        b = body.boundary
        assert np.allclose(np.hypot(b.nx, b.ny), 1.0)
        wall = b.depth == 0
        assert wall.any() and (b.depth <= 2 * dx * math.sqrt(2) + 1e-12).all()
        # height of every fluid particle above the wall surface of each wall particle
        # it is close to (within 1.5 dx): >= dx/2, i.e. in front of the wall
        hx = x[:, None] - b.x[None, wall]
        hy = y[:, None] - b.y[None, wall]
        near = np.hypot(hx, hy) < 1.5 * dx
        height = hx * b.nx[None, wall] + hy * b.ny[None, wall]
        assert (height[near] >= 0.5 * dx - 1e-9).all()
        # rows at 0, dx, 2 dx (box corners: the depth along the diagonal normal instead)
        straight = np.isclose(np.maximum(abs(b.nx), abs(b.ny)), 1.0) | (build == "spinup")
        assert sorted(set(np.round(b.depth[straight] / dx, 9))) == [0, 1, 2]


# ------------------------------------------------------- start-up channel flows
@pytest.mark.parametrize("scheme", ["recoupled", "standard"])
@pytest.mark.parametrize("kind", ["poiseuille", "couette"])
def test_startup_channel(kind, scheme):
    """20 rows across; measured max error <= 0.3 % of the peak velocity (both schemes)."""
    r = val.run_channel(kind, scheme, n_across=20, times=(0.02, 0.05, 0.1, 0.2, 1.0))
    record(f"{kind}_{scheme}", r)
    assert len(r["max_error"]) == 5
    for t, e in zip(r["times"], r["max_error"]):
        assert e <= 0.02, f"{kind}/{scheme}: max error {e:.3%} of the peak at t = {t} s"
    assert r["max_abs_v"] < 1e-3  # the flow stays parallel


# ------------------------------------------------------------------ Taylor-Green
@pytest.fixture(scope="module")
def taylor_green():
    return {s: val.run_taylor_green(s, n=30, Re=20.0) for s in ("recoupled", "standard")}


def test_taylor_green_decay_rate(taylor_green):
    """Decay rate of E over one decay time: recoupled within 2 % (measured 0.5 %)."""
    rec, std = taylor_green["recoupled"], taylor_green["standard"]
    record("taylor_green_recoupled", rec)
    record("taylor_green_standard", std)
    print(f"Taylor-Green decay-rate error, n = 30, Re = 20: recoupled {rec['error']:.3%}, "
          f"standard {std['error']:.3%}")
    assert abs(rec["energy_ratio"] - math.exp(-1.0)) < 0.02  # one decay time was run
    assert rec["error"] <= 0.02
    # the standard scheme is reported beside it (measured 0.8 %); loose bound only
    assert std["error"] <= 0.05


def test_taylor_green_re100_runs_three_decay_times_with_fickian_shifting():
    """Re 100, 25 x 25, to t = 2 with the fickian shifting (the paper's stops at t = 0.144).

    Bounds from the full runs (results/validation/analytical.md): the rate
    error over t = 0.5-2 is 1.45 % at 25 per side, 0.44 % at 50 and falls
    below the 2 % target; the L2 velocity error at t = 1 is 1.33 % at 25
    (first order: 0.54 % at 50, 0.28 % at 100).  2 % leaves a third of margin.
    """
    r = val.run_taylor_green_long("recoupled", n=25, Re=100.0, shifting_form="fickian")
    record("taylor_green_re100_fickian", r)
    assert r["error"] <= 0.02
    assert r["l2_error"] <= 0.02
    assert abs(r["energy_ratio"] - math.exp(r["decay_rate_exact"] * 2.0)) < 0.05 * r["energy_ratio"]


# ----------------------------------------------------------------- diffusion box
def test_diffusion_step_error():
    """Centred step, 80 particles across: max |C - C_exact| <= 1 % (measured 0.8 %).

    The error is first order in dx (1.6 % at 40 across): the insulated walls
    take the Shepard mean of the fluid's C, which delays the decay of the
    slowest mode as if the box were ~0.8 dx longer at each end.
    """
    r = val.run_diffusion(n=80, times=(0.005, 0.01, 0.02, 0.05))
    record("diffusion_n80", r)
    assert r["max_speed"] == 0.0  # the box fluid stays at rest
    assert r["error"] <= 0.01


@pytest.fixture(scope="module")
def diffusion_drift():
    return {n: val.run_diffusion(n=n, times=(0.01, 0.05), x_step=0.25) for n in (20, 40, 80)}


def test_diffusion_drift_shrinks_with_resolution(diffusion_drift):
    """Default (corrected, non-conservative) Laplacian: total C drifts, less at finer dx.

    Step at Lx/4 (a centred step conserves C by symmetry).  Measured relative
    drift at t = 0.05: 5.4e-3, 3.0e-3, 1.6e-3 at 20, 40, 80 across (first order).
    """
    d = {n: abs(r["final_drift"]) for n, r in diffusion_drift.items()}
    for n, r in diffusion_drift.items():
        record(f"diffusion_drift_n{n}", r)
    print("total-concentration drift:", {n: f"{v:.2e}" for n, v in d.items()})
    assert d[20] > 1e-4  # the drift is real, not round-off
    assert d[80] < d[40] < d[20]
    assert d[80] < 0.75 * d[40] and d[40] < 0.75 * d[20]


def test_diffusion_conservative_laplacian_conserves():
    """SolverOptions(conservative_diffusion=True): total C conserved to 1e-10 (relative)."""
    r = val.run_diffusion(n=40, times=(0.01, 0.05), conservative=True, x_step=0.25)
    record("diffusion_conservative_n40", r)
    assert max(abs(x) for x in r["drift"]) <= 1e-10


# ---------------------------------------------------------------------- spin-up
@pytest.fixture(scope="module")
def spinup():
    return {s: val.run_spinup(s, n_radius=12, Re=5.0, times=(0.5, 1.0))
            for s in ("recoupled", "standard")}


@pytest.mark.parametrize("scheme", ["recoupled", "standard"])
def test_spinup_solid_body_rotation(spinup, scheme):
    """At t = R^2/(2 nu) and R^2/nu: |u - omega x r| <= 1 % of omega R (measured <= 0.07 %);
    every particle stays inside the container at every step (r < R)."""
    r = spinup[scheme]
    record(f"spinup_{scheme}", r)
    for t, e in zip(r["times"], r["max_error"]):
        assert e <= 0.01, f"{scheme}: |u - omega x r| = {e:.3%} of omega R at t = {t} R^2/nu"
    assert r["max_radius"] < 1.0
    assert r["max_radius"] < r["max_radius_start"] + 0.5 / 12  # stays off the wall


def test_spinup_recoupled_mean_density(spinup):
    """Eq. 24 as printed compressed a rotating fluid by +2.3 % after R^2/nu; with the
    convective term and the volume constraint the mean density holds."""
    assert abs(spinup["recoupled"]["mean_density_drift"][-1]) < 0.01


# --------------------------------------------------------------- pressure noise
@pytest.fixture(scope="module")
def noise():
    return {s: val.run_pressure_noise(s, n_radius=12, Re=10.0) for s in ("recoupled", "standard")}


def test_pressure_noise_recoupled_smoother(noise):
    """Impulsively started container: noise(standard) / noise(recoupled) > 5 (measured 16).

    Metric (validation.pressure_noise): RMS of p minus its quadratic
    moving-least-squares fit over the kernel support, over rho0 (omega R)^2,
    averaged over t omega = 0.1, 0.2, 0.5, 1.
    """
    rec, std = noise["recoupled"], noise["standard"]
    record("pressure_noise_recoupled", rec)
    record("pressure_noise_standard", std)
    ratio = std["error"] / rec["error"]
    FIGURES["pressure_noise_ratio"] = ratio
    print(f"pressure noise: standard {std['error']:.3e}, recoupled {rec['error']:.3e}, "
          f"ratio {ratio:.1f}")
    assert ratio > 5.0
    # smoother at every sampled time, not only on average
    assert all(s > 2.0 * r for s, r in zip(std["noise"], rec["noise"]))


def test_pressure_noise_metric_ignores_smooth_fields():
    """The metric is ~0 for a quadratic field and O(1) for a checkerboard."""
    n = 20
    dx = 1.0 / n
    k = np.arange(n)
    X, Y = np.meshgrid((k + 0.5) * dx, (k + 0.5) * dx)
    I, J = np.meshgrid(k, k)
    x, y = X.ravel(), Y.ravel()
    args = (x, y)
    kw = dict(h=2.5 * dx, lo=(0.0, 0.0), hi=(1.0, 1.0))
    smooth = 1.0 + x + 2 * y + 3 * x * x - x * y + 0.5 * y * y
    assert val.pressure_noise(*args, smooth, **kw) < 1e-10
    chequer = ((I + J) % 2 * 2.0 - 1.0).ravel()
    assert val.pressure_noise(*args, chequer, **kw) > 0.3


# ------------------------------------------------------------------- divergence
def test_unstable_setting_raises_simulation_diverged():
    """beta_t = 3 (three times the acoustic limit): the watchdog stops the run quickly."""
    r = val.run_divergence(beta_t=3.0, n=20, max_steps=200)
    record("divergence", r)
    assert r["diverged"], "no SimulationDiverged within 200 steps"
    assert isinstance(r["step"], int) and 1 <= r["step"] <= 200
    assert r["step"] == r["steps"]
    assert isinstance(r["time"], float) and r["time"] > 0.0
    assert isinstance(r["particle"], int) and 0 <= r["particle"] < 400
    assert len(r["position"]) == 2 and all(math.isfinite(c) for c in r["position"])
    assert isinstance(r["reason"], str) and r["reason"]
    assert str(r["step"]) in r["message"] and r["reason"] in r["message"]
