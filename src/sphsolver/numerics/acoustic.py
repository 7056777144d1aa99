"""Damping of an enclosure's longest sound waves (SolverOptions.acoustic_damping; issue 14).

Why: in a closed box a weakly compressible fluid rings at the box's acoustic
modes, f_mn = (c0 / 2) sqrt((m / Lx)^2 + (n / Ly)^2), which the
incompressible flow it stands in for does not have.  In SPHERIC test 6
(Lx = 10, c0 = 40) the fundamental f_10 = 2 Hz holds 52-83 % of the C_D
noise (its power in 1.5-2.5 Hz over t in [1.5, 8] s, 41,209 particles,
zeta / rho0 = 3).  A local damper cannot reach it: a bulk viscosity zeta damps
a mode at the rate (zeta / rho0) k^2 / 2, 0.15 /s for k = pi / 10 at
zeta / rho0 = 3, and raising zeta biases the force (its stress zeta div V
acts near the body, ~1.3 % of C_D at zeta / rho0 = 3, c0 = 40).

What: the compressive part of the velocity, u_c = grad Phi with
lap Phi = div V (Helmholtz decomposition; zero normal derivative on the box
walls), is projected on the box's cosine modes phi_mn = cos(m pi x / Lx)
cos(n pi y / Ly), and each resolved mode (0 < k_mn <= k_max) is damped at its
own rate gamma_mn = 2 xi c0 k_mn, i.e. at the damping ratio xi of the
oscillator u'' + gamma u' + (c0 k)^2 u = 0:

    Phi_mn = -<div V, phi_mn> / (k_mn^2 <phi_mn, phi_mn>),
    a      = -grad q / rho,   q = rho0 sum_mn gamma_mn Phi_mn phi_mn,

with <f, g> = sum_i V_i f_i g_i over the fluid and the box norm
<phi_mn, phi_mn> = Lx Ly / (eps_m eps_n), eps_0 = 1, eps_{>0} = 2.  The
schemes add q to the pressure whose gradient they take
(schemes._pressure_correction), like the bulk stress.  It removes energy: by
parts (u . n = 0 on the box), sum_i V_i rho u_i . a_i = sum_i V_i q_i div_i =
-rho0 sum_mn gamma_mn k_mn^2 <phi_mn, phi_mn> Phi_mn^2 <= 0, up to the moving
body's flux term; and it leaves a divergence-free
velocity untouched, so the incompressible flow is not damped; what it does
touch is the weakly compressible flow's own div V = -(1/rho) D rho / Dt,
O(Ma^2), whose effect on C_D is measured (README, "SPHERIC test 6: damping
the box's sound").  Only modes of half-wavelength >= Lmax / modes are
damped (k_max = pi modes / Lmax): with the default 10, 47 modes of the
SPHERIC box up to 20 Hz at c0 = 40, none shorter than the square (5 modes:
14, up to 10 Hz; C_D noise at Re 100 0.151 with 5, 0.130 with 10).
The force on a body (sphsolver.numerics.forces) takes p, without q.

Measured (tests/test_acoustic_damping.py): a standing wave of k h = 0.52
loses energy at 0.990 (periodic box) and 0.952 (between no-slip walls) of
2 xi c0 k more than without; a Taylor-Green vortex's energy moves by 0.04 %
at xi = 1.

This is the Rayleigh damping of a structure's lowest modes, applied to the
acoustic modes of the enclosure [LL1987, section 79], with the compressive
part of the velocity taken by the Helmholtz decomposition; not a published
WCSPH term: this project's addition.
"""

import math

import numba as nb
import numpy as np


@nb.njit(cache=True)
def _cosine_table(t, t0, k, m):
    """C[j, i] = cos(j k (t_i - t0)), j < m, by cos((j + 1) a) = 2 cos a cos(j a) - cos((j - 1) a).

    One table per step serves the projection (the fluid's rows) and the
    evaluation (every particle); mode-major, so that each recurrence step
    runs over the particles in one vectorisable loop.
    """
    n = t.size
    C = np.empty((m, n))
    for i in range(n):
        C[0, i] = 1.0
    if m > 1:
        for i in range(n):
            C[1, i] = math.cos(k * (t[i] - t0))
        for j in range(2, m):
            for i in range(n):
                C[j, i] = 2.0 * C[1, i] * C[j - 1, i] - C[j - 2, i]
    return C


@nb.njit(cache=True)
def _project(cx, cy, w, nb_of):
    """sum_i w_i cx[a, i] cy[b, i] over i < w.size (the fluid: the tables' first rows), b < nb_of[a].

    A fixed order of summation: reproducible.
    """
    out = np.zeros((cx.shape[0], cy.shape[0]))
    for i in range(w.size):
        for a in range(cx.shape[0]):
            f = w[i] * cx[a, i]
            for b in range(nb_of[a]):
                out[a, b] += f * cy[b, i]
    return out


@nb.njit(cache=True)
def _evaluate(cx, cy, coef, nb_of):
    """sum_{a, b < nb_of[a]} coef[a, b] cx[a, i] cy[b, i] at every point i."""
    out = np.empty(cx.shape[1])
    for i in range(out.size):
        acc = 0.0
        for a in range(cx.shape[0]):
            row = 0.0
            for b in range(nb_of[a]):
                row += coef[a, b] * cy[b, i]
            acc += cx[a, i] * row
        out[i] = acc
    return out


class BoxModes:
    """The damped cosine modes of the box [x0, x0 + lx] x [y0, y0 + ly].

    ratio: damping ratio xi of every mode; modes: the largest mode number
    along the box's longer side (half-wavelength >= max(lx, ly) / modes).
    """

    def __init__(self, x0, y0, lx, ly, c0, ratio, modes):
        if not (lx > 0 and ly > 0):
            raise ValueError(f"acoustic_damping: the box must have a positive size, got "
                             f"{lx} x {ly}")
        self.x0, self.y0, self.lx, self.ly = float(x0), float(y0), float(lx), float(ly)
        kmax = math.pi * modes / max(lx, ly)
        self.dkx, self.dky = math.pi / lx, math.pi / ly   # the modes' wavenumber steps
        self.kx = self.dkx * np.arange(int(modes * lx / max(lx, ly)) + 1)
        self.ky = self.dky * np.arange(int(modes * ly / max(lx, ly)) + 1)
        k2 = self.kx[:, None] ** 2 + self.ky[None, :] ** 2
        keep = (k2 > 0.0) & (k2 <= kmax ** 2 * (1 + 1e-12))
        eps_x = np.where(np.arange(self.kx.size) == 0, 1.0, 2.0)
        eps_y = np.where(np.arange(self.ky.size) == 0, 1.0, 2.0)
        norm = lx * ly / (eps_x[:, None] * eps_y[None, :])
        rate = 2.0 * ratio * c0 * np.sqrt(k2)
        # q = rho0 sum gamma Phi phi = sum coef_mn <div, phi_mn> phi_mn
        self.gain = np.where(keep, -rate / np.where(keep, k2 * norm, 1.0), 0.0)
        self.n_modes = int(keep.sum())
        # the damped modes of row a are b < _nb_of[a] (keep is a quarter disc);
        # the loops skip the rest, whose gain is zero
        self._nb_of = np.array([np.flatnonzero(r).max() + 1 if r.any() else 0 for r in keep],
                               dtype=np.int64)
        self.slowest = float(rate[keep].min()) if self.n_modes else 0.0
        self.fastest = float(rate[keep].max()) if self.n_modes else 0.0

    @classmethod
    def around(cls, x, y, dx, c0, ratio, modes):
        """The box the fluid lattice fills: its particles' extent plus dx / 2 on each side."""
        x0, y0 = float(np.min(x)) - dx / 2, float(np.min(y)) - dx / 2
        return cls(x0, y0, float(np.max(x)) + dx / 2 - x0, float(np.max(y)) + dx / 2 - y0,
                   c0, ratio, modes)

    def pressure(self, x, y, w, rho0):
        """q = rho0 sum_mn gamma_mn Phi_mn phi_mn at the points (x, y), of w = V div V.

        w: V_i div_i of the fluid, the first w.size points.  Per step: one
        cosine table for all points, the projection <div V, phi_mn> over the
        fluid's rows, q at every point.
        """
        cx = _cosine_table(np.ascontiguousarray(x), self.x0, self.dkx, self.kx.size)
        cy = _cosine_table(np.ascontiguousarray(y), self.y0, self.dky, self.ky.size)
        coef = self.gain * _project(cx, cy, np.ascontiguousarray(w), self._nb_of)
        return rho0 * _evaluate(cx, cy, coef, self._nb_of)
