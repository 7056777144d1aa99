"""The acoustic damper of an enclosure's longest sound waves (sphsolver.numerics.acoustic).

It damps each resolved box mode phi_mn = cos(m pi x / Lx) cos(n pi y / Ly)
at the damping ratio xi: a standing wave's acoustic energy decays at
2 xi c0 k more than without (an oscillator u'' + gamma u' + w^2 u = 0 loses
energy at gamma = 2 xi w on average over a period), and a divergence-free
flow, or a wave shorter than the cut-off, is left alone.

* Projection: on the cell-centred lattice the midpoint sums of the cosines
  are exactly orthogonal, so q of div V = cos(pi x / Lx) is
  rho0 (2 xi c0 k) (-1 / k^2) cos(pi x / Lx) to round-off.
* Standing wave p = eps rho0 c0^2 cos(2 pi x) in a periodic unit square
  (30 x 30 particles; the box mode (2, 0) of the unit box: its velocity
  vanishes at x = 0 and 1): the energy's extra decay rate against
  2 xi c0 k.  The damper sees the wave through the corrected divergence of
  the particles' velocity and acts through the corrected gradient of q,
  each resolving k h = 0.52 to a few per cent (the bulk viscosity's test
  measured 1.1 %); bound 5 %.
* The same wave between two no-slip walls (the channel scene): bound 10 %,
  as for the bulk viscosity.
* Taylor-Green vortex (divergence-free): energy within 0.1 % of the run without.
"""

import dataclasses
import math

import numpy as np
import pytest

from sphsolver.numerics.acoustic import BoxModes
from sphsolver.numerics.simulation import SolverOptions
from test_bulk_viscosity import (K, _channel_wave, _periodic_wave, _taylor_green_energy,
                                 _wave_energy_rate)


def _energy_rate(xi, scene, modes=5):
    return _wave_energy_rate(0.0, scene, acoustic_damping=xi, acoustic_modes=modes)


def test_projection_on_the_box_modes_is_exact_on_the_lattice():
    lx, ly, n, c0, xi, rho0 = 10.0, 5.0, 40, 40.0, 0.5, 1000.0
    dx = lx / n
    X, Y = np.meshgrid((np.arange(n) + 0.5) * dx, (np.arange(n // 2) + 0.5) * dx)
    x, y = X.ravel(), Y.ravel()
    modes = BoxModes.around(x, y, dx, c0, xi, 5)
    assert (modes.x0, modes.y0, modes.lx, modes.ly) == pytest.approx((0.0, 0.0, lx, ly))
    k = math.pi / lx
    div = np.cos(k * x) + 0.3 * np.cos(2 * math.pi * y / ly)   # modes (1, 0) and (0, 1)
    # q at points beyond the fluid too (the walls', after the fluid's): only
    # the first w.size points enter the projection
    xq, yq = np.append(x, [-0.3 * dx, 4.0]), np.append(y, [1.0, ly + 0.2 * dx])
    q = modes.pressure(xq, yq, np.full(x.size, dx * dx) * div, rho0)
    k01 = 2 * math.pi / ly
    exact = -rho0 * 2 * xi * c0 * (np.cos(k * xq) / k + 0.3 * np.cos(k01 * yq) / k01)
    assert np.max(np.abs(q - exact)) < 1e-9 * np.max(np.abs(exact))
    # (1, 0) and (5, 0) are the slowest and fastest of the modes with k <= 5 pi / 10
    assert modes.slowest == pytest.approx(2 * xi * c0 * k)
    assert modes.fastest == pytest.approx(2 * xi * c0 * math.pi / 2)


def test_mode_shorter_than_the_cut_off_is_not_projected():
    n, dx = 20, 0.05
    X, Y = np.meshgrid((np.arange(n) + 0.5) * dx, (np.arange(n) + 0.5) * dx)
    x, y = X.ravel(), Y.ravel()
    modes = BoxModes.around(x, y, dx, 10.0, 0.5, 1)    # only (1, 0) and (0, 1)
    assert modes.n_modes == 2
    q = modes.pressure(x, y, np.full(x.size, dx * dx) * np.cos(2 * math.pi * x), 1.0)
    assert np.max(np.abs(q)) < 1e-12


def test_damper_damps_a_standing_sound_wave_at_its_damping_ratio():
    xi, scene = 0.05, _periodic_wave()
    extra = _energy_rate(xi, scene) - _energy_rate(0.0, scene)
    assert extra == pytest.approx(2 * xi * scene.c0 * K, rel=0.05)


def test_damper_damps_a_sound_wave_between_walls():
    xi = 0.05
    scene, k = _channel_wave()
    extra = _energy_rate(xi, scene) - _energy_rate(0.0, scene)
    assert extra == pytest.approx(2 * xi * scene.c0 * k, rel=0.10)


def test_damper_leaves_a_wave_beyond_its_modes_alone():
    scene = _periodic_wave()
    assert _energy_rate(0.5, scene, modes=1) == pytest.approx(_energy_rate(0.0, scene),
                                                              abs=1e-3)


def test_damper_leaves_a_divergence_free_flow_alone():
    assert (_taylor_green_energy(0.0, acoustic_damping=1.0)
            == pytest.approx(_taylor_green_energy(0.0), rel=1e-3))


@pytest.mark.parametrize("key, value, message", [
    ("acoustic_damping", -0.1, "acoustic_damping: must be in \\[0, 2\\]"),
    ("acoustic_damping", 3.0, "acoustic_damping: must be in \\[0, 2\\]"),
    ("acoustic_modes", 0, "acoustic_modes: must be a whole number >= 1"),
    ("acoustic_modes", 2.5, "acoustic_modes: must be a whole number >= 1"),
])
def test_bad_damper_options_name_the_key(key, value, message):
    with pytest.raises(ValueError, match=message):
        dataclasses.replace(SolverOptions(), **{key: value}).validate()
