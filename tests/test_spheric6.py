"""SPHERIC test 6 (moving square) on a coarse lattice against the benchmark reference.

Coarse case: Re = 50, ~3,000 fluid particles (dx = L/8, 3,136 particles),
recoupled scheme, c0 = 20, to t = 4 s (about 35 s here on one thread, plus
the JIT compilation).  Re = 50 rather than 150: at L/dx = 8 the Re = 150 case
is dominated by the pressure fluctuations shed at the square's sharp corners
(MAD ~100-120 % over [1.5, 4], which a C_D of 0 would also give), while at
Re = 50 the coarse case is a meaningful check.

Bounds, from the resolution study (recoupled, c0 = 20; MAD over t in [1.5, 4]
of the interval-averaged C_D against the 0.1 s-smoothed reference, in % of
the reference mean; definitions in ``sphsolver.studies.spheric6``):

    Re    L/dx  particles   MAD [1.5,4]  mean C_D / ref   fast noise (0.1 s)
    50      8     3,136        37.0        2.61 / 2.36    0.50
    50     20    19,600        26.9        2.60 / 2.36    0.20
    150     8     3,136       119          2.46 / 1.75    0.88
    150    10     4,900        74          2.08 / 1.75    0.76
    150    14     9,604        52          2.05 / 1.75    0.50
    150    20    19,600        45          1.89 / 1.75    0.55

(full window [1.5, 8]: results/validation/spheric6_table.md).  Those
figures are of the paper's shifting; with the fickian form, the study's
default since it was measured on the Re 100 front (results/spheric6_shifting/),
the coarse case gives MAD 32.7 %, fast noise 0.34, the peak 12.0 at t = 0.591 s,
mean 1.06 x the reference.  The bound
MAD < 50 % sits above the coarse value (37 %; 32.7 % with the fickian form) with room for the run-to-run
spread of this unsteady flow under small perturbations (c0 = 19.9 or
beta_t = 0.24 instead of 20 and 0.25 give 38.2 and 42.2 %, fast noise up to 0.61)
and well below the 100 % of a vanishing or sign-flipped force.  The test also checks:

* C_D = 0 at t = 0 (fluid at rest, p = 0) and |C_D| < 0.05 for t <= 0.05
  (reference < 0.02);
* the rise during the acceleration pulse, t in [0.1, 0.35], dominated by the
  added mass and resolved even at L/dx = 8: MAD 6 % (10 % at L/dx = 20),
  bound 15 %;
* the peak: at t = 0.58 (reference 0.561) within 0.04 s; its height 12.8
  (reference 9.80; 11.8 at L/dx = 20), bound (1, 1.5) x reference: the
  overshoot is mostly first order in dx, not the weakly compressible start
  (the pulse's pressure impulse exceeds potential flow by about 6.4 dx, as if
  the square were 1.08 dx larger, still at c0 = 80; README, "the start pulse,
  against potential flow");
* the mean over [1.5, 4] within (0.9, 1.3) x the reference mean (1.11);
* the fast noise (RMS of C_D minus its 0.1 s moving average) below 0.8 (0.50;
  0.34 with the fickian form), and the noise of issue 14's definition (a
  0.5 s moving average, whose residual keeps the 2-7 Hz band in) below 1.2 (0.74;
  0.66 and 0.73 with the perturbations above; measured on an AMD EPYC host,
  where the same run gives MAD 33.2 %: the flow is chaotic, so another CPU's
  last bits move the figures by a few per cent);
* the viscous part within 30 % of the reference (0.42 vs 0.46).
"""


from pathlib import Path

import numpy as np
import pytest

from sphsolver.studies import spheric6 as s6

REFERENCE = s6.DEFAULT_REFERENCE
RE = 50.0
MAD_BOUND = 50.0
REF_FILE = REFERENCE / "Force_Re050.dat"



def test_reference_ships_with_the_package():
    """The benchmark's four files are in the package (no folder beside the checkout)."""
    for name in ("Force_Re050.dat", "Force_Re100.dat", "Force_Re150.dat", "Motion_Body.dat"):
        assert (REFERENCE / name).stat().st_size > 50_000


@pytest.fixture(scope="module")
def coarse():
    ds = s6.run_case(re=RE, scheme="recoupled", particles=3000, t_end=4.0, c0=20.0)
    return ds, s6.read_reference(REFERENCE, RE)


def test_reference_loader_skips_tecplot_headers():
    for re, nrow in ((50, 2670), (100, 2667), (150, 2667)):
        r = s6.read_reference(REFERENCE, re)
        assert r["t"].size == nrow
        assert r["t"][0] == pytest.approx(0.003)
        assert np.all(np.diff(r["t"]) > 0)
    r = s6.read_reference(REFERENCE, 150)
    k = np.argmax(r["cd"])
    assert r["cd"][k] == pytest.approx(8.58, abs=0.01)
    assert r["t"][k] == pytest.approx(0.561, abs=0.002)


def test_completes(coarse):
    ds, _ = coarse
    assert ds.attrs["status"] == "complete"
    assert ds["time"].values[-1] == pytest.approx(4.0, abs=0.01)


def test_zero_at_start(coarse):
    ds, _ = coarse
    t, cd = ds["time"].values, ds["cd"].values
    assert abs(cd[0]) < 1e-12 and t[0] == 0.0
    assert np.all(np.abs(cd[t <= 0.05]) < 0.05)


def test_mad_against_reference(coarse):
    ds, ref = coarse
    mad = s6.mad_percent(ds["time"].values, ds["cd"].values, ref, (1.5, 4.0))
    assert mad < MAD_BOUND


def test_acceleration_phase(coarse):
    ds, ref = coarse
    t, cd = ds["time"].values, ds["cd"].values
    assert s6.mad_percent(t, cd, ref, (0.1, 0.35)) < 15.0
    w = (t > 0.3) & (t < 0.9)
    k = np.argmax(cd[w])
    assert abs(t[w][k] - 0.561) < 0.04
    peak_ref = ref["cd"].max()            # 9.80 at t = 0.561
    assert peak_ref < cd[w][k] < 1.5 * peak_ref


def test_mean_and_noise(coarse):
    ds, ref = coarse
    m = s6.metrics(ds, ref, (1.5, 4.0))
    assert 0.9 < m["mean_cd"] / m["mean_cd_reference"] < 1.3
    assert m["noise_fast"] < 0.8
    assert m["noise"] < 1.2
    assert m["mean_cd_viscous"] == pytest.approx(m["mean_cd_viscous_reference"], rel=0.3)


def test_metrics_without_the_bulk_stress():
    """The *_no_bulk metrics are those of C_D - cd_bulk, and only where there is a bulk share."""
    import xarray as xr
    ref = s6.read_reference(re=100.0)
    t = np.arange(0.0, 8.0 + 1e-9, 0.01)
    cd_ref = np.interp(t, ref["t"], ref["cd"])
    bulk = 0.05 * np.sin(2.0 * np.pi * 7.0 * t)          # a 7 Hz share, as the bulk stress adds
    cd = cd_ref + 0.1 + bulk
    ds = xr.Dataset({k: ("time", v) for k, v in dict(cd=cd, cd_pressure=cd, cd_viscous=0 * t,
                                                       cd_bulk=bulk).items()},
                    coords={"time": t})
    m = s6.metrics(ds, ref)
    assert m["mad_no_bulk_percent"] == s6.mad_percent(t, cd - bulk, ref)
    assert m["noise_no_bulk"] == s6.noise(t, cd - bulk)
    assert m["noise_no_bulk"] < m["noise"]
    w = (t >= 1.5) & (t <= 8.0)
    assert m["mean_cd_no_bulk"] == pytest.approx(np.mean(cd_ref[w]) + 0.1, rel=1e-12)
    assert "noise_no_bulk" not in s6.metrics(ds.assign(cd_bulk=0.0 * ds["cd_bulk"]), ref)


def test_motion_file_matches_gaussian_fit():
    from sphsolver.scenes.moving_square import moving_square
    fit = moving_square(particles=1000).bodies[1].motion
    tab = moving_square(particles=1000, motion_file=REFERENCE / "Motion_Body.dat").bodies[1].motion
    for t in (0.3, 0.526, 1.0, 4.0, 8.0):
        assert tab.state(t)[2] == pytest.approx(fit.state(t)[2], abs=2e-4)   # velocity
        assert tab.state(t)[0] == pytest.approx(fit.state(t)[0], abs=2e-4)   # centre x


def test_run_file_reads_like_a_data_sheet(coarse):
    from test_mixer_case import assert_data_sheet
    ds, _ = coarse
    assert_data_sheet(ds)
    assert "t_final [s]" in ds.attrs["parameter_units"]


def test_report_script_uses_the_shipped_reference(tmp_path):
    """spheric6_report.py needs no --reference-dir: the package holds the data."""
    import subprocess
    import sys
    root = Path(__file__).resolve().parents[1]
    run = root / "results" / "validation" / "spheric6_Re050_recoupled.nc"
    r = subprocess.run([sys.executable, str(root / "workflow" / "scripts" / "spheric6_report.py"),
                        "--inputs", str(run), "--output-dir", str(tmp_path)],
                       capture_output=True, text=True, timeout=300, cwd=root)
    assert r.returncode == 0, r.stderr
    assert "| 50 | recoupled |" in (tmp_path / "spheric6_table.md").read_text()


def test_box_mode_share_of_the_noise():
    """Two sines, one at the box's fundamental f1 = 2 Hz and one at 20 Hz: the moving
    average (51 samples, W = 0.51 s) leaves (1 - sinc(f W)) of each, so the share is
    that of their residual powers; the Hann window's leakage outside f1 +- 35 % is
    below 0.5 %."""
    t = np.arange(0.0, 8.0, 0.01) + 0.005
    a, b = 0.2, 0.1
    cd = 2.0 + a * np.sin(2 * np.pi * 2.0 * t) + b * np.sin(2 * np.pi * 20.0 * t)
    ra, rb = a * (1 - np.sinc(2.0 * 0.51)), b * (1 - np.sinc(20.0 * 0.51))
    share = s6.box_mode_share(t, cd, 2.0)
    assert share == pytest.approx(ra ** 2 / (ra ** 2 + rb ** 2), abs=0.005)
    assert s6.box_mode_share(t, cd, 5.0) < 0.01


def test_noise_band_shares():
    """Three sines, at 6, 15 and 30 Hz: the shares are those of their residual powers
    (1 - sinc(f W)) a, one per band of NOISE_BANDS (0-10, 10-20, 20-40 Hz), none above
    40 Hz; they sum to 1 (the bands cover the spectrum)."""
    t = np.arange(0.0, 8.0, 0.01) + 0.005
    amp = {6.0: 0.1, 15.0: 0.2, 30.0: 0.05}
    cd = 2.0 + sum(a * np.sin(2 * np.pi * f * t) for f, a in amp.items())
    res = [(a * (1 - np.sinc(f * 0.51))) ** 2 for f, a in amp.items()]
    shares = s6.noise_band_shares(t, cd)
    assert len(shares) == len(s6.noise_share_keys()) == 4
    assert sum(shares) == pytest.approx(1.0, abs=1e-12)
    assert shares[:3] == pytest.approx([r / sum(res) for r in res], abs=0.005)
    assert shares[3] < 0.005
