"""Spin-up of fluid in a rotating circular container (validation).

A container of radius R (centre at the origin) full of fluid at rest starts
to turn at constant omega at t = 0 (``motion.Rotation``, optionally with a
smooth ramp ``spin_up``).  The wall is three rings of particles at R, R + dx,
R + 2 dx (wall row and two ghost rows, ``_walls.ring_walls``), normals towards
the centre; the fluid is the Cartesian lattice of spacing dx (a node at the
centre) inside r <= R - dx/2.

Steady state: solid-body rotation u = omega k x r, p = p_c + rho omega^2 r^2 / 2.
The transient is the Bessel series u_theta(r, t) = omega r - sum_k c_k J1(j_k r / R)
exp(-j_k^2 nu t / R^2) (j_k the zeros of J1), whose slowest mode j_1 = 3.8317
decays as exp(-14.7 nu t / R^2): after t = R^2 / nu the transient is ~4e-7 of
omega R.

Parameter choices (defaults):
* R = 1, omega = 1 (units of R and 1/omega), Re = omega R^2 / nu = 10: the
  mixer cases of the paper run at Re of order 1-10; at Re = 10 the spin-up
  time R^2/nu = 10/omega is ~1.6 revolutions, so the run is short.
* mach = omega R / c0 = 0.1: the centrifugal pressure rise rho (omega R)^2 / 2
  gives density variations Ma^2 / 2 = 0.5 %.
* Known behaviour: with the recoupled scheme the mean density grows steadily
  in this rotating flow (about +2.3 % per R^2/nu at Re = 5, 12 spacings
  across R, +1.0 % at 24; the standard scheme +0.01 %): eq. 24 evaluates
  div V^{n+1} on the old positions, which in a rigid rotation leaves
  -dt lap p / rho = -2 dt omega^2 per step.  Long runs at Re >~ 10 reach the
  watchdog's 5 % density limit.
* spin_up = 0: an impulsive start (the wall jumps to omega R), which is also
  the pressure-noise case of the validation
  (``sphsolver.studies.validation.run_pressure_noise``).
"""

import numpy as np

from ..numerics.motion import Rotation
from ._walls import disc_fluid, ring_walls
from .scene import H_OVER_DX, Body, Scene, resolution_builder


def solid_body(x, y, omega=1.0, centre=(0.0, 0.0)):
    """Velocity (u, v) of solid-body rotation about centre."""
    return -omega * (np.asarray(y) - centre[1]), omega * (np.asarray(x) - centre[0])


def spinup(n_radius=15, R=1.0, omega=1.0, Re=10.0, mach=0.1, spin_up=0.0, rho0=1.0,
           p0=0.0, h_over_dx=H_OVER_DX):
    """Circular container with n_radius particle spacings across the radius.

    nu = omega R^2 / Re, c0 = omega R / mach, dx = R / n_radius.
    """
    dx = R / n_radius
    x, y = disc_fluid(R, dx)
    wall = Body("container", ring_walls(R, dx), Rotation(centre=(0.0, 0.0), omega=omega,
                                                        spin_up=spin_up))
    nu = omega * R * R / Re
    margin = R + 4 * dx
    return Scene(name="spinup", dx=dx, h=h_over_dx * dx, fluid_x=x, fluid_y=y,
                 bodies=[wall], rho0=rho0, c0=abs(omega) * R / mach, nu=nu, p0=p0,
                 lo=(-margin, -margin), hi=(margin, margin),
                 params=dict(n_radius=n_radius, R=R, omega=omega, Re=Re, nu=nu, mach=mach,
                             spin_up=spin_up, spinup_time=R * R / nu))


# --------------------------------------------------------------------------- scene contract
RESOLUTION = "particles across the container's radius"
DEFAULT_RESOLUTION = 15
SMALL_RESOLUTION = 6
PARAMS = {
    'Re': 'Reynolds number omega R^2 / nu',
    'omega': 'angular velocity of the wall',
    'spin_up': "ramp time of the wall's speed (0: impulsive start)",
    'mach': 'Mach number of omega R',
}
BUILDER, RESOLUTION_KEY = spinup, 'n_radius'
build = resolution_builder(BUILDER, RESOLUTION_KEY, DEFAULT_RESOLUTION)
