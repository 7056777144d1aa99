"""Bulk viscosity as an acoustic damper (SolverOptions.bulk_viscosity, schemes._pressure_correction).

A Stokes fluid with a second viscosity zeta has the stress zeta (div u) I
besides the shear stress [LL1987, section 15]; it damps a standing sound wave
of wavenumber k at the amplitude rate (zeta / rho0) k^2 / 2, i.e. its
acoustic energy at zeta k^2 / rho0 more than without [LL1987, section 79],
and it does nothing to a divergence-free flow.

* Standing wave p = eps rho0 c0^2 cos(k x) in a periodic unit square
  (30 x 30 particles, 30 per wavelength, k h = 0.52; rho0 = 1000, so that a
  lost or doubled rho0 shows): the energy's decay
  rate with zeta = 0.05 minus the rate with zeta = 0 (which holds the
  shear viscosity's and the scheme's own damping) against zeta k^2.  The
  corrected gradient of the corrected divergence resolves the mode to a few
  per cent at k h = 0.52 (measured: 1.1 % below); bound 5 %.
* The same wave between two no-slip walls (the channel scene, 20 rows
  across, the wave along it): the walls take div V by Shepard interpolation;
  the extra rate is 0.946 of zeta k^2 (measured); bound 10 %.
* Taylor-Green vortex (divergence-free): its kinetic-energy decay with
  zeta = 10 nu stays within 1 % of the run without (measured: 0.32 %).
* The explicit bulk term adds dt <= beta_t 4 dx^2 / zeta to eq. 28 (stable at
  zeta dt / dx^2 = 2.45, diverging at 3.7 in SPHERIC test 6).
"""

import dataclasses
import math

import numpy as np
import pytest

from sphsolver.numerics.simulation import BULK_LIMIT, Simulation, SolverOptions
from sphsolver.scenes.channel import channel
from sphsolver.scenes.scene import H_OVER_DX, Scene
from sphsolver.scenes.taylor_green import taylor_green

K = 2.0 * math.pi


def _periodic_wave(n=30, c0=10.0, nu=1e-3, eps=1e-3, rho0=1000.0):
    dx = 1.0 / n
    xs = (np.arange(n) + 0.5) * dx
    X, Y = np.meshgrid(xs, xs)
    x, y = X.ravel(), Y.ravel()
    return Scene(name="standing_wave", dx=dx, h=H_OVER_DX * dx, fluid_x=x, fluid_y=y,
                 bodies=[], rho0=rho0, c0=c0, nu=nu, lo=(0.0, 0.0), hi=(1.0, 1.0),
                 periodic=(True, True), fluid_p=eps * rho0 * c0 ** 2 * np.cos(K * x), p0=0.0)


def _channel_wave(columns=30, c0=10.0, eps=1e-3, rho0=1000.0):
    """Wave number 2 pi / (channel length); returns the scene and k."""
    sc = channel(n_across=20, L=1.0, nu=1e-3, force=1e-3, columns=columns, rho0=rho0)
    k = 2.0 * math.pi / (columns * sc.dx)
    return dataclasses.replace(sc, c0=c0, g=(0.0, 0.0),
                               fluid_p=eps * rho0 * c0 ** 2 * np.cos(k * sc.fluid_x)), k


def _wave_energy_rate(zeta, scene=None, t_end=1.0, **options):
    """Decay rate of a sound wave's acoustic energy over t in [0.1, t_end] (1/s), no
    shifting, bulk viscosity zeta / rho0 = zeta and the other SolverOptions given."""
    scene = scene or _periodic_wave()
    c0, rho0 = scene.c0, scene.rho0
    sim = Simulation(scene, SolverOptions(shifting=0.0, bulk_viscosity=zeta, **options))
    times = np.linspace(0.1, t_end, 10)
    energy = []
    for t in times:
        sim.run_until(t)
        f = sim.fluid()
        energy.append(np.sum(f["rho"] * (f["u"] ** 2 + f["v"] ** 2)
                             + f["p"] ** 2 / (rho0 * c0 ** 2)))
    return -np.polyfit(times, np.log(energy), 1)[0]


def test_bulk_viscosity_damps_a_standing_sound_wave_at_the_stokes_rate():
    zeta = 0.05
    extra = _wave_energy_rate(zeta) - _wave_energy_rate(0.0)
    assert extra == pytest.approx(zeta * K ** 2, rel=0.05)


def test_bulk_viscosity_damps_a_sound_wave_between_walls():
    zeta = 0.05
    scene, k = _channel_wave()
    extra = _wave_energy_rate(zeta, scene) - _wave_energy_rate(0.0, scene)
    assert extra == pytest.approx(zeta * k ** 2, rel=0.10)


def _taylor_green_energy(zeta, t_end=0.2, **options):
    sim = Simulation(taylor_green(n=24, Re=20.0), SolverOptions(shifting=0.0,
                                                                 bulk_viscosity=zeta, **options))
    sim.run_until(t_end)
    return sim.diagnostics()["kinetic_energy"]


def test_bulk_viscosity_leaves_a_divergence_free_flow_alone():
    nu = 1.0 / 20.0
    assert _taylor_green_energy(10 * nu) == pytest.approx(_taylor_green_energy(0.0), rel=0.01)


def test_bulk_viscosity_limits_the_time_step():
    scene = taylor_green(n=24, Re=20.0)
    sim = Simulation(scene, SolverOptions(bulk_viscosity=10.0))
    assert sim.stable_dt() == pytest.approx(0.25 * BULK_LIMIT * scene.dx ** 2 / 10.0, rel=1e-12)
    with pytest.raises(ValueError, match="bulk_viscosity: must be >= 0"):
        SolverOptions(bulk_viscosity=-1.0).validate()


def test_dissipation_includes_the_bulk_stress():
    """viscous_dissipation adds sum_i V_i rho0 zeta (div V_i)^2, the work of the bulk
    stress that the body forces include (the mixer's energy balance); rho0 = 1000
    shows a lost or doubled rho0."""
    zeta = 0.05
    sim = Simulation(_periodic_wave(), SolverOptions(shifting=0.0, bulk_viscosity=zeta))
    for _ in range(5):
        sim.step()
    with_bulk = sim.viscous_dissipation()
    s, nf = sim.s, sim.nf
    div = sim.velocity_divergence()
    bulk = sim.scene.rho0 * zeta * np.sum(s.m[:nf] / s.rho[:nf] * div ** 2)
    assert bulk > 0.0
    sim.opt = dataclasses.replace(sim.opt, bulk_viscosity=0.0)
    assert with_bulk - sim.viscous_dissipation() == pytest.approx(bulk, rel=1e-9)
