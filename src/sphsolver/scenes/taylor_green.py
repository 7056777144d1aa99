"""Taylor-Green vortex in the periodic unit square (validation, no walls).

Exact solution (sphsolver.numerics.analytical), L = 1, b = -8 pi^2 nu, nu = U L / Re:

    u = -U e^{bt} cos(2 pi x) sin(2 pi y),   v = U e^{bt} sin(2 pi x) cos(2 pi y),
    p = p0 - rho0 (U^2 e^{2bt} / 4) (cos(4 pi x) + cos(4 pi y)),

so the kinetic energy decays as e^{2bt}.  The particles start on the lattice
(i + 1/2) dx with u, v and p of the exact solution at t = 0 (and the density
of the equation of state), so there is no start-up transient.

Parameter choices:
* Re = 20 by default, U = 1.  The customary SPH benchmark value Re = 100 is
  a parameter, but runs at Re = 100 stop after ~0.23 decay times (t ~ 0.145,
  the same at 30 and 60 particles per side, both schemes, with or without
  shifting): the particles follow the flow, and at the four hyperbolic
  stagnation points the lattice is compressed along one axis and stretched
  along the other by exp(integral of the strain rate 2 pi U e^{bt} dt); once
  that integral reaches ~0.95 the spacing along the stretched axis is ~h,
  the supports degenerate to lines and the density error exceeds 5 %.
  Shifting (eq. 29) cannot prevent it: R_i = sum_j V_j r_ij W_ij vanishes on
  any centrally symmetric arrangement, the stretched lattice included.  Over
  one decay time the integral is ~0.031 Re, so Re <= ~25 keeps the
  arrangement usable (Re = 20: stretch e^0.63 = 1.9).
* mach = U / c0 = 0.1: density variations ~ Ma^2 = 1 %, the usual WCSPH
  choice; the compressibility error of the decay rate is O(Ma^2).
* p0 = 0: the corrected gradient uses p_j - p_i, so a background pressure
  would not change the pressure force; it is kept as a parameter.
"""

import numpy as np

from .scene import H_OVER_DX, Scene, resolution_builder


def exact(x, y, t, U=1.0, Re=20.0, rho0=1.0, p0=0.0):
    """(u, v, p) of the exact solution at time t."""
    nu = U / Re
    b = -8.0 * np.pi ** 2 * nu
    e = np.exp(b * t)
    u = -U * e * np.cos(2 * np.pi * x) * np.sin(2 * np.pi * y)
    v = U * e * np.sin(2 * np.pi * x) * np.cos(2 * np.pi * y)
    p = p0 - rho0 * U * U * e * e / 4.0 * (np.cos(4 * np.pi * x) + np.cos(4 * np.pi * y))
    return u, v, p


def taylor_green(n=30, Re=20.0, U=1.0, mach=0.1, rho0=1.0, p0=0.0, h_over_dx=H_OVER_DX):
    """Periodic unit square with n x n particles; nu = U / Re (L = 1)."""
    dx = 1.0 / n
    xs = (np.arange(n) + 0.5) * dx
    X, Y = np.meshgrid(xs, xs)
    x, y = X.ravel(), Y.ravel()
    u, v, p = exact(x, y, 0.0, U, Re, rho0, p0)
    nu = U / Re
    return Scene(name="taylor_green", dx=dx, h=h_over_dx * dx, fluid_x=x, fluid_y=y,
                 bodies=[], rho0=rho0, c0=U / mach, nu=nu, lo=(0.0, 0.0), hi=(1.0, 1.0),
                 periodic=(True, True), fluid_u=u, fluid_v=v, fluid_p=p, p0=p0,
                 params=dict(n=n, Re=Re, U=U, nu=nu, mach=mach, L=1.0,
                             decay_rate=-16.0 * np.pi ** 2 * nu))


# --------------------------------------------------------------------------- scene contract
RESOLUTION = 'particles per side of the periodic unit square'
DEFAULT_RESOLUTION = 30
SMALL_RESOLUTION = 12
PARAMS = {
    'Re': 'Reynolds number U L / nu',
    'U': 'velocity amplitude',
    'mach': 'Mach number of U',
}
BUILDER, RESOLUTION_KEY = taylor_green, 'n'
build = resolution_builder(BUILDER, RESOLUTION_KEY, DEFAULT_RESOLUTION)
