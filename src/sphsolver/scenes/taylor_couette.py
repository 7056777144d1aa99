"""Taylor-Couette flow: a disc turning inside a fixed ring (validation of torque and power).

A disc of radius r1 turns at omega (a smooth start over ``spin_up``) inside
a fixed ring of radius r2, both centred on the origin, with fluid in the gap.
The steady flow is u_theta = A r + B / r, A = -omega r1^2 / (r2^2 - r1^2),
B = omega r1^2 r2^2 / (r2^2 - r1^2), and the fluid's torque on the disc per
unit depth is

    T = -4 pi mu omega r1^2 r2^2 / (r2^2 - r1^2),

so the power the disc puts into the fluid, -T omega, equals the viscous
dissipation 2 mu e:e integrated over the gap (:func:`exact_torque`,
:func:`exact_velocity`).  Walls: the disc's rings at r1, r1 - dx, r1 - 2 dx
(``geometry.circle_body``) and the ring's at r2, r2 + dx, r2 + 2 dx
(``_walls.ring_walls``); fluid on the lattice between r1 + dx/2 and r2 - dx/2.
Re = omega r1 (r2 - r1) / nu; c0 = omega r1 / mach.
"""

import math

import numpy as np

from ..numerics.motion import Fixed, Rotation
from ._walls import ring_walls
from .geometry import circle_body
from .scene import H_OVER_DX, Body, Scene, resolution_builder


def exact_torque(mu, omega, r1, r2):
    """Steady torque of the fluid on the inner disc per unit depth (negative for omega > 0)."""
    return -4.0 * math.pi * mu * omega * r1 * r1 * r2 * r2 / (r2 * r2 - r1 * r1)


def exact_velocity(r, omega, r1, r2):
    """Steady azimuthal velocity u_theta(r) between the disc and the ring."""
    A = -omega * r1 * r1 / (r2 * r2 - r1 * r1)
    B = omega * r1 * r1 * r2 * r2 / (r2 * r2 - r1 * r1)
    return A * np.asarray(r) + B / np.asarray(r)


def taylor_couette(n_gap=12, r1=0.5, r2=1.0, omega=1.0, Re=1.0, mach=0.05, spin_up=0.5,
                   rho0=1.0, h_over_dx=H_OVER_DX):
    """n_gap particle spacings across the gap r2 - r1."""
    dx = (r2 - r1) / n_gap
    n = int(math.ceil(r2 / dx)) + 1
    k = (np.arange(-n, n + 1) + 0.5) * dx
    X, Y = np.meshgrid(k, k)
    r = np.hypot(X, Y)
    keep = (r >= r1 + 0.5 * dx * (1 - 1e-9)) & (r <= r2 - 0.5 * dx * (1 + 1e-9))
    nu = omega * r1 * (r2 - r1) / Re
    disc = Body("disc", circle_body(0.0, 0.0, r1, dx),
                Rotation(centre=(0.0, 0.0), omega=omega, spin_up=spin_up), force=True)
    ring = Body("ring", ring_walls(r2, dx), Fixed())
    margin = r2 + 4 * dx
    return Scene(name="taylor_couette", dx=dx, h=h_over_dx * dx, fluid_x=X[keep],
                 fluid_y=Y[keep], bodies=[disc, ring], rho0=rho0, c0=abs(omega) * r1 / mach,
                 nu=nu, lo=(-margin, -margin), hi=(margin, margin),
                 params=dict(n_gap=n_gap, r1=r1, r2=r2, omega=omega, Re=Re, nu=nu, mach=mach,
                             spin_up=spin_up, diffusion_time=(r2 - r1) ** 2 / nu))


# --------------------------------------------------------------------------- scene contract
RESOLUTION = "particles across the gap between disc and ring"
DEFAULT_RESOLUTION = 12
SMALL_RESOLUTION = 6
PARAMS = {
    'r1': 'radius of the turning disc',
    'r2': 'radius of the fixed ring',
    'omega': 'angular velocity of the disc',
    'Re': 'Reynolds number omega r1 (r2 - r1) / nu',
    'mach': 'Mach number of omega r1',
    'spin_up': "ramp time of the disc's speed",
}
BUILDER, RESOLUTION_KEY = taylor_couette, 'n_gap'
build = resolution_builder(BUILDER, RESOLUTION_KEY, DEFAULT_RESOLUTION)
