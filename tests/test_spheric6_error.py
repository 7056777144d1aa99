"""The tools of the SPHERIC test 6 error budget (sphsolver.studies.spheric6_error).

* The potential-flow added mass of a square (sphsolver.studies.potential_flow): far
  from the walls it is the unbounded value, C_A = 1.51 on the area
  pi L^2 / 4, i.e. 1.186 rho L^2 (DNV-RP-C205, table A-1); the grid
  converges from below (measured: 1.9 % low at 20 cells per unit in a
  30 x 15 box), so the bound is (0.96, 1.005).  In the benchmark's box the
  grid error falls slowly, the convex corners making phi ~ r^(2/3): the
  observed order is 0.51 on 10, 20, 40 and 0.71 on 20, 40, 80 cells per
  unit; bound (0.4, 0.9), and the values must rise monotonically.
* The band split of the C_D error is checked on synthetic series whose parts
  are known: whole periods of 2 and 10 Hz in the window, a bias, a drift.
* The fit a + b Re^-1/2 recovers exact data.
* SolverOptions overrides name the key and the allowed values when wrong.
"""

import math

import numpy as np
import pytest
import xarray as xr

from sphsolver.numerics.options import SolverOptions, parse_overrides
from sphsolver.studies import potential_flow
from sphsolver.studies import spheric6_error as se

UNBOUNDED_SQUARE = 1.51 * math.pi / 4.0     # rho L^2


def test_added_mass_of_a_square_far_from_walls():
    m = potential_flow.added_mass_in_box(box=(30.0, 15.0), rect=(14.5, 15.5, 7.0, 8.0),
                                     cells_per_unit=20)
    assert 0.96 < m / UNBOUNDED_SQUARE < 1.005


def test_added_mass_in_the_benchmark_box_converges_as_the_corner_singularity_says():
    m, order, m_inf = se.square_added_mass(grids=(10, 20, 40))
    assert m[0] < m[1] < m[2] < m_inf
    assert 0.4 < order < 0.9
    # the box's walls add to the unbounded value (blockage 1/5)
    assert m_inf > UNBOUNDED_SQUARE


def test_added_mass_refuses_edges_off_the_grid():
    with pytest.raises(ValueError, match="on the grid"):
        potential_flow.added_mass_in_box(rect=(1.0, 2.01, 2.0, 3.0), cells_per_unit=10)


def _series(cd):
    t = np.arange(0.0, 8.5, 0.01)
    return t, xr.Dataset({"cd": ("time", cd(t))}, coords={"time": t})


def test_band_split_of_a_known_error():
    ref_value, bias, a_ac, a_noise = 2.0, 0.1, 0.3, 0.2
    t, ds = _series(lambda t: ref_value + bias + a_ac * np.sin(2 * np.pi * 2.0 * (t - 1.5))
                    + a_noise * np.sin(2 * np.pi * 10.0 * (t - 1.5)))
    ref = {"t": t, "cd": np.full(t.size, ref_value)}
    b = se.band_errors(ds, ref)
    assert b["mad_mean_only"] == pytest.approx(100 * bias / ref_value, rel=1e-9)
    # the detrending moves a line fitted to the sines (their projection on t) out of
    # the bands: 1 % of their RMS here
    assert b["rms_acoustic"] == pytest.approx(a_ac / math.sqrt(2), rel=0.02)
    assert b["rms_noise"] == pytest.approx(a_noise / math.sqrt(2), rel=0.02)
    assert b["mad_below_1hz"] == pytest.approx(100 * bias / ref_value, rel=0.05)

    def noise(t):
        return a_noise * np.sin(2 * np.pi * 10.0 * (t - 1.5))
    only_noise = se.band_errors(_series(lambda t: ref_value + noise(t))[1], ref)
    window = np.arange(1.5, 8.0, 0.01)
    assert only_noise["mad"] == pytest.approx(100 * np.mean(np.abs(noise(window))) / ref_value,
                                              rel=1e-9)
    assert only_noise["mad_without_noise"] < 0.01 * only_noise["mad"]
    assert only_noise["mad_without_acoustic"] == pytest.approx(only_noise["mad"], rel=0.01)
    # a drift is not periodic in the window: the linear trend keeps it out of the bands
    drift = se.band_errors(_series(lambda t: ref_value + 0.05 * (t - 1.5))[1], ref)
    assert drift["rms_acoustic"] < 1e-9 and drift["rms_noise"] < 1e-9
    assert drift["mad_without_acoustic"] == pytest.approx(drift["mad"], rel=1e-9)


def test_band_split_needs_the_whole_window():
    t, ds = _series(lambda t: np.ones_like(t))
    with pytest.raises(ValueError, match="does not cover the window"):
        se.band_errors(ds.isel(time=slice(0, 500)), {"t": t, "cd": np.ones(t.size)})


def test_potential_impulse_with_a_fixed_added_mass():
    """2 m_a U(t1), and a growing m(x) lowers it by (1/2) dm/dx int U^2 dt less the gain."""
    u1 = float(se.pulse_velocity(se.PULSE_END))
    assert se.potential_impulse(1.3) == pytest.approx(2 * 1.3 * u1, rel=1e-12)
    assert se.potential_impulse(1.3, dm_dx=-0.07) < se.potential_impulse(1.3)


def test_inviscid_limit_recovers_exact_data():
    re = np.array([150.0, 300.0, 1000.0])
    a, b = se.inviscid_limit(re, 2.6 + 4.4 / np.sqrt(re))
    assert a == pytest.approx(2.6, rel=1e-12)
    assert b == pytest.approx(4.4, rel=1e-12)


def test_pulse_impulse_needs_the_whole_pulse():
    t = np.linspace(0.0, 0.5, 51)
    with pytest.raises(ValueError, match="before the pulse ends"):
        se.pulse_impulse(t, np.ones_like(t))
    t = np.linspace(0.0, 1.0, 7)          # no sample at t1 = 0.8: the end is interpolated
    assert se.pulse_impulse(t, 2.0 * t) == pytest.approx(0.64, rel=1e-12)


def test_option_overrides():
    assert parse_overrides(["corrected=false", "beta_t=0.125", "scheme=standard"]) == dict(
        corrected=False, beta_t=0.125, scheme="standard")
    SolverOptions(**parse_overrides(["convective_divergence=0"])).validate()
    with pytest.raises(ValueError, match="key one of scheme, beta_t"):
        parse_overrides(["corected=false"])
    with pytest.raises(ValueError, match="allowed: true, 1, yes, on, false"):
        parse_overrides(["corrected=maybe"])
    with pytest.raises(ValueError, match="allowed: a number"):
        parse_overrides(["beta_t=fast"])
