"""Plane channel between two walls, periodic along x: start-up Poiseuille and Couette flow.

Analytical solutions (Morris, Fox & Zhu 1997): ``sphsolver.numerics.analytical``.
Walls at y = 0 and y = L: a wall row on each surface and two ghost rows behind
it; fluid rows at y = dx, 2 dx, ..., L - dx.
"""

import numpy as np

from ..numerics.motion import Fixed, Translation
from .scene import H_OVER_DX, Body, BoundarySet, Scene, resolution_builder


def _wall(xs, y0, normal_y, dx):
    rows = []
    for k in range(3):
        y = np.full(xs.size, y0 - normal_y * k * dx)
        rows.append(BoundarySet(xs, y, np.zeros(xs.size), np.full(xs.size, float(normal_y)),
                                np.full(xs.size, k * dx)))
    return BoundarySet.concat(rows)


def channel(n_across=20, L=1e-3, nu=1e-6, force=1e-4, u_wall=0.0, columns=10,
            mach=0.1, rho0=1000.0, h_over_dx=H_OVER_DX):
    """Channel of width L with ``n_across`` fluid rows.

    force > 0: start-up Poiseuille flow driven by a body force along x;
    u_wall > 0: start-up Couette flow, the upper wall moving at u_wall from t = 0.
    """
    dx = L / (n_across + 1)
    xs = (np.arange(columns) + 0.5) * dx
    ys = np.arange(1, n_across + 1) * dx
    X, Y = np.meshgrid(xs, ys)
    u_ref = max(force * L * L / (8 * nu), abs(u_wall))
    lower = Body("lower_wall", _wall(xs, 0.0, +1, dx), Fixed())
    upper_motion = Fixed() if u_wall == 0 else Translation(t=[0.0, 1.0], u=[u_wall, u_wall],
                                                           v=[0.0, 0.0])
    upper = Body("upper_wall", _wall(xs, L, -1, dx), upper_motion)
    margin = 3 * dx
    return Scene(name="poiseuille" if force else "couette", dx=dx, h=h_over_dx * dx,
                 fluid_x=X.ravel(), fluid_y=Y.ravel(), bodies=[lower, upper], rho0=rho0,
                 c0=u_ref / mach, nu=nu, lo=(0.0, -margin), hi=(columns * dx, L + margin),
                 periodic=(True, False), g=(force, 0.0),
                 params=dict(L=L, nu=nu, force=force, u_wall=u_wall, n_across=n_across))


# --------------------------------------------------------------------------- scene contract
RESOLUTION = 'fluid particles across the channel'
DEFAULT_RESOLUTION = 20
SMALL_RESOLUTION = 10
PARAMS = {
    'L': 'channel width [m]',
    'nu': 'kinematic viscosity [m2 s-1]',
    'force': 'body force per unit mass along x (Poiseuille) [m s-2]',
    'u_wall': 'speed of the upper wall (Couette) [m s-1]',
    'mach': 'Mach number of the peak speed',
}
BUILDER, RESOLUTION_KEY = channel, 'n_across'
build = resolution_builder(BUILDER, RESOLUTION_KEY, DEFAULT_RESOLUTION)
