"""Torque, power and the energy balance on Taylor-Couette flow (a disc turning in a fixed ring).

Steady torque of the fluid on the disc per unit depth:
T = -4 pi mu omega r1^2 r2^2 / (r2^2 - r1^2); the power the disc puts in,
-T omega, equals the viscous dissipation, the integral of 2 mu e:e.
12 particles across the gap, 1.3 diffusion times (r2 - r1)^2 / nu: the
velocity is then within 0.1 % of the steady profile (measured).
"""

import numpy as np
import pytest

from sphsolver.numerics import forces
from sphsolver.numerics.simulation import Simulation, SolverOptions
from sphsolver.scenes.taylor_couette import exact_torque, exact_velocity, taylor_couette

R1, R2, OMEGA = 0.5, 1.0, 1.0


@pytest.fixture(scope="module")
def steady():
    sc = taylor_couette(12, r1=R1, r2=R2, omega=OMEGA, Re=1.0)
    sim = Simulation(sc, SolverOptions())
    sim.run_until(1.3 * sc.params["diffusion_time"])
    return sim


def test_flow_is_the_steady_couette_profile(steady):
    f = steady.fluid()
    r = np.hypot(f["x"], f["y"])
    ut = (-f["u"] * f["y"] + f["v"] * f["x"]) / r
    assert np.max(np.abs(ut - exact_velocity(r, OMEGA, R1, R2))) < 2e-3 * OMEGA * R1


def test_torque_within_two_percent(steady):
    """The second-order wall shear (measured 0.5 % low at 8, 12 and 16 across the gap)."""
    mu = steady.scene.rho0 * steady.scene.nu
    tp, tv = forces.body_torque(steady, "disc", shear="fit")
    assert abs(tp) < 1e-3 * abs(tv)       # no pressure torque on a circle
    assert (tp + tv) / exact_torque(mu, OMEGA, R1, R2) == pytest.approx(1.0, abs=0.02)


def test_linear_shear_is_first_order_low(steady):
    """The C_D path (linear corrected gradient at the wall): 10 % low here, 5 % at 24 across."""
    mu = steady.scene.rho0 * steady.scene.nu
    ratio = sum(forces.body_torque(steady, "disc")) / exact_torque(mu, OMEGA, R1, R2)
    assert 0.85 < ratio < 0.95


def test_power_in_equals_dissipation(steady):
    """-T omega = particle sum of 2 mu e:e + the wall layers, within 2 %."""
    power = -sum(forces.body_torque(steady, "disc", shear="fit")) * OMEGA
    layers = sum(forces.wall_layer_dissipation(steady, k, shear="fit") for k in (0, 1))
    assert (steady.viscous_dissipation() + layers) / power == pytest.approx(1.0, abs=0.02)
    # without the wall layers the particle sum misses ~12 % (first order in dx)
    assert 0.8 < steady.viscous_dissipation() / power < 0.95


def test_shear_method_is_checked(steady):
    with pytest.raises(ValueError, match="allowed: linear, fit"):
        forces.body_torque(steady, "disc", shear="quadratic")
