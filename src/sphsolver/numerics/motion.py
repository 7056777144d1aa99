"""Prescribed rigid-body motions (paper section 5: walls and moving blades).

A motion maps a body's reference coordinates (its pose at t = 0) to world
coordinates at time t.  Every motion is rigid: a translation of the reference
centre plus a rotation about it,

    r(t) = c(t) + R(theta(t)) (r_ref - c0),
    u(t) = c'(t) + theta'(t) k x (r - c(t)),
    a(t) = c''(t) + theta''(t) k x (r - c) - theta'(t)^2 (r - c),

so that ghost particles carry the rigid-body velocity at their own position.
"""

import abc
from dataclasses import dataclass, field

import numpy as np

from .boundaries import rigid_pose


class Motion(abc.ABC):
    """Rigid motion: subclasses give centre(t), theta(t) and their derivatives."""

    centre0 = (0.0, 0.0)

    @abc.abstractmethod
    def state(self, t):
        """Return (cx, cy, vx, vy, ax, ay, theta, omega, alpha) at time t."""

    def apply(self, t, xr, yr):
        """World positions, velocities and accelerations of reference points."""
        cx, cy, vx, vy, ax, ay, th, om, al = self.state(t)
        c, s = np.cos(th), np.sin(th)
        dx0 = xr - self.centre0[0]
        dy0 = yr - self.centre0[1]
        rx = c * dx0 - s * dy0
        ry = s * dx0 + c * dy0
        x = cx + rx
        y = cy + ry
        u = vx - om * ry
        v = vy + om * rx
        acx = ax - al * ry - om * om * rx
        acy = ay + al * rx - om * om * ry
        return x, y, u, v, acx, acy

    def place(self, t, xr, yr, nxr, nyr, out):
        """Positions, velocities, accelerations, rotated normals and omega of
        reference points at time t into out (9, n): what the solver needs each step."""
        cx, cy, vx, vy, ax, ay, th, om, al = self.state(t)
        rigid_pose(float(cx), float(cy), float(vx), float(vy), float(ax), float(ay),
                   float(np.cos(th)), float(np.sin(th)), float(om), float(al),
                   float(self.centre0[0]), float(self.centre0[1]), xr, yr, nxr, nyr, out)

    def rotate_vectors(self, t, nx, ny):
        th = self.state(t)[6]
        c, s = np.cos(th), np.sin(th)
        return c * nx - s * ny, s * nx + c * ny


@dataclass
class Fixed(Motion):
    """A wall at rest."""

    def state(self, t):
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0

    def apply(self, t, xr, yr):
        z = np.zeros_like(xr)
        return xr.copy(), yr.copy(), z, z.copy(), z.copy(), z.copy()

    def place(self, t, xr, yr, nxr, nyr, out):
        out[0], out[1], out[6], out[7] = xr, yr, nxr, nyr
        out[2:6] = 0.0
        out[8] = 0.0


@dataclass
class Rotation(Motion):
    """Rotation about a fixed centre.

    omega: constant angular velocity [rad/s] (positive counter-clockwise), or
    spin_up: if > 0, omega ramps smoothly as omega (1 - cos(pi t / spin_up)) / 2
    for t < spin_up (a start without an infinite angular acceleration).
    The reference pose is the pose at t = 0; phase is the body's angle then
    (already built into its reference coordinates).
    """

    centre: tuple = (0.0, 0.0)
    omega: float = 0.0
    spin_up: float = 0.0

    def __post_init__(self):
        self.centre0 = tuple(self.centre)

    def state(self, t):
        w, T = self.omega, self.spin_up
        if T > 0.0 and t < T:
            om = 0.5 * w * (1.0 - np.cos(np.pi * t / T))
            al = 0.5 * w * np.pi / T * np.sin(np.pi * t / T)
            th = 0.5 * w * (t - T / np.pi * np.sin(np.pi * t / T))
        else:
            om, al = w, 0.0
            th = w * (t - 0.5 * T)
        return self.centre[0], self.centre[1], 0.0, 0.0, 0.0, 0.0, th, om, al


@dataclass
class Translation(Motion):
    """Translation along a velocity history given as a table (t, u, v).

    The displacement is the exact integral of the piecewise-linear velocity;
    the acceleration is its piecewise-constant slope.
    """

    t: np.ndarray = field(default_factory=lambda: np.zeros(2))
    u: np.ndarray = field(default_factory=lambda: np.zeros(2))
    v: np.ndarray = field(default_factory=lambda: np.zeros(2))
    centre: tuple = (0.0, 0.0)

    def __post_init__(self):
        self.t = np.asarray(self.t, float)
        self.u = np.asarray(self.u, float)
        self.v = np.asarray(self.v, float)
        self.centre0 = tuple(self.centre)
        dt = np.diff(self.t)
        self._X = np.concatenate([[0.0], np.cumsum(0.5 * dt * (self.u[1:] + self.u[:-1]))])
        self._Y = np.concatenate([[0.0], np.cumsum(0.5 * dt * (self.v[1:] + self.v[:-1]))])

    def _eval(self, t, f, F):
        tt = self.t
        if t <= tt[0]:
            return F[0] + f[0] * (t - tt[0]), f[0], 0.0
        if t >= tt[-1]:
            return F[-1] + f[-1] * (t - tt[-1]), f[-1], 0.0
        k = int(np.searchsorted(tt, t, side="right") - 1)
        s = (f[k + 1] - f[k]) / (tt[k + 1] - tt[k])
        tau = t - tt[k]
        return F[k] + f[k] * tau + 0.5 * s * tau * tau, f[k] + s * tau, s

    def state(self, t):
        X, vx, ax = self._eval(t, self.u, self._X)
        Y, vy, ay = self._eval(t, self.v, self._Y)
        return (self.centre[0] + X, self.centre[1] + Y, vx, vy, ax, ay, 0.0, 0.0, 0.0)
