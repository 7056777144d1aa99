"""The artificial sound speed chosen from the pressures a scene can make.

A weakly compressible fluid departs from rho0 by |rho/rho0 - 1| ~ p / (rho0 c0^2)
(eq. 15), so the smallest c0 that keeps that below a bound delta is set by the
largest pressure (per unit density) the scene can produce [MFZ1997, sec. 2.3]:

    c0^2 = max(U^2, nu U L_b / l^2, |g| H) / delta

* inertia      U^2: dynamic pressure of the fastest fluid or body [MFZ1997, eq. 2.7];
* lubrication  nu U L_b / l^2: viscous pressure in the narrowest gap l that a
  body of length L_b sweeps past at speed U (Reynolds' lubrication scaling;
  [MFZ1997]'s viscous criterion nu U / L is its open-flow form, l = L_b = L);
* hydrostatic  |g| H: the weight of a column of height H [MFZ1997, eq. 2.8].

Measured in the mixer (3,100 particles, Re 3.94): the tip-wall gap l = 0.197 L
gives 6.5 rho U^2, the largest pressure there is 5.9 rho U^2, and the density
error after the spin-up is 6.6 / 1.9 / 0.55 % at c0 = 10 / 20 / 40 U, i.e.
delta = 6.5 / 1.6 / 0.41 % by this formula (README, "Sound speed").
"""

import math
from dataclasses import dataclass

CRITERIA = ("inertia", "lubrication", "hydrostatic")


@dataclass(frozen=True)
class SoundSpeed:
    """c0 [m/s], the criterion that binds, the bound delta and each criterion's
    pressure per unit density [m^2/s^2] (``pressures``, keyed by CRITERIA)."""

    c0: float
    criterion: str
    delta: float
    pressures: dict

    def attrs(self):
        """Flat scalars for a scene's params (and so for the NetCDF attributes)."""
        return {"c0": self.c0, "c0_criterion": self.criterion, "density_variation": self.delta,
                **{f"c0_pressure_{k}": v for k, v in self.pressures.items()}}

    def __str__(self):
        p = ", ".join(f"{k} {v:.4g}" for k, v in self.pressures.items())
        return (f"c0 = {self.c0:.4g} m/s from the {self.criterion} criterion at "
                f"delta = {self.delta:g} (p/rho [m2/s2]: {p})")


def sound_speed(delta, u_max, nu=0.0, body_length=0.0, gap=math.inf, g=0.0, height=0.0):
    """c0^2 = max(U^2, nu U L_b / l^2, |g| H) / delta (see the module docstring).

    delta       : allowed density variation |rho/rho0 - 1|, 0 < delta < 1
    u_max       : largest fluid or body speed U [m/s]
    nu          : kinematic viscosity [m^2/s]
    body_length : length L_b of the body that sweeps past the gap [m]
    gap         : narrowest gap l between a moving body and a wall or another body [m]
    g, height   : |g| [m/s^2] and the height H of the fluid column [m]
    """
    if not 0.0 < delta < 1.0:
        raise ValueError(f"density_variation (delta): {delta!r} is not allowed; "
                         f"allowed: a number in (0, 1)")
    if not (u_max >= 0.0 and nu >= 0.0 and body_length >= 0.0 and gap > 0.0
            and height >= 0.0):
        raise ValueError("sound_speed: speeds, lengths and nu must be >= 0 and the gap > 0")
    lub = nu * u_max * body_length / gap ** 2 if math.isfinite(gap) else 0.0
    pressures = {"inertia": u_max ** 2, "lubrication": lub, "hydrostatic": abs(g) * height}
    criterion = max(CRITERIA, key=lambda k: pressures[k])
    if pressures[criterion] <= 0.0:
        raise ValueError("sound_speed: the scene makes no pressure (U, g H and the "
                         "viscous gap pressure are all zero); give c0 or a Mach number")
    return SoundSpeed(math.sqrt(pressures[criterion] / delta), criterion, float(delta),
                      pressures)
