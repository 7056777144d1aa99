"""Particle shifting: the paper's form (eqs. 29-34) and a Fickian form.

[SSF2014, eq. 29], [XSL2009], [LIND2012], [SKILLEN2013], [SUN2017]

**paper** (eqs. 29-34 as printed, after Xu, Stansby & Laurence 2009): after
each step every fluid particle moves by

    dr_i = eps R_i,   R_i = sum_j V_j r_ij W_ij   (zero on a uniform arrangement),

which pushes particles away from crowded regions.  The displacement is per
step, so the shifting per unit time grows as 1/dt, and R_i vanishes on any
centrally symmetric arrangement, a lattice stretched along one axis included
(scenes/taylor_green.py).

**fickian** (Lind et al. 2012, with the U dt scaling of Skillen et al. 2013,
who take each particle's own speed, here the largest speed as in Sun et al.
2017's delta-plus shifting, whose anti-clumping term it also takes; walls only):

    dr_i = -A h U dt grad C_i,
    grad C_i = sum_j V_j [1 + R (W_ij / W(dx))^4] grad_i W_ij,   R = 0.2,

with h the support radius and U the largest fluid or body speed of the step.
C_i = sum_j V_j W_ij is the particle concentration.  The displacement per
unit time, A h U grad C, does not depend on dt.  Both forms vanish on an
exactly symmetric arrangement; what differs is how fast they undo a
departure from it.  Measured on the Taylor-Green vortex at Re 100 with
50 x 50 particles: the paper's form (eps 0.05) stops at t = 0.144; the
fickian form runs to t = 2 at A = 0.5, 1, 2 and 4, and stops at t = 0.142
at A = 0.25.  Without the anti-clumping term A = 2 still runs and A = 0.25
still stops, so the size of the shift per unit time is what matters.  That
rate, relative to dx, grows as A h U / dx^2 (as 1/dx at fixed h/dx), so
finer runs have more margin.  The ghost and wall particles are in the sums,
so a wall pushes the fluid away as a fluid neighbour would.  There is no
cap on |dr|: in the mixer's first step (1,500 particles, the lattice cut by
the walls) the fickian shift reaches 0.24 dx, the paper's 0.01 dx.

Both forms correct the fields by a first-order Taylor expansion to the new
position: dV = dr . grad V, dp = dr . grad p, drho = dp / c^2, dC = dr . grad C.
"""

import numba as nb
import numpy as np

ANTI_CLUMPING = 0.2   # R of [SUN2017] (Monaghan's tensile-correction form, exponent 4)


@nb.njit(cache=True, parallel=True)
def shift_vector(nf, start, nbr, rx, ry, w, V):
    """R_i = sum_j V_j r_ij W_ij for the fluid particles; returns (nf, 2) [SSF2014, eq. 29]."""
    out = np.zeros((nf, 2))
    for i in nb.prange(nf):
        sx = 0.0
        sy = 0.0
        for k in range(start[i], start[i + 1]):
            vw = V[nbr[k]] * w[k]
            sx += vw * rx[k]
            sy += vw * ry[k]
        out[i, 0] = sx
        out[i, 1] = sy
    return out


@nb.njit(cache=True, parallel=True)
def concentration_gradient(nf, start, nbr, w, gx, gy, V, w_dx, anti_clumping):
    """grad C_i = sum_j V_j [1 + R (W_ij / W(dx))^4] grad_i W_ij; (nf, 2) [LIND2012], [SUN2017]."""
    out = np.zeros((nf, 2))
    inv = 1.0 / w_dx
    for i in nb.prange(nf):
        sx = 0.0
        sy = 0.0
        for k in range(start[i], start[i + 1]):
            q = w[k] * inv
            q2 = q * q
            c = V[nbr[k]] * (1.0 + anti_clumping * q2 * q2)
            sx += c * gx[k]
            sy += c * gy[k]
        out[i, 0] = sx
        out[i, 1] = sy
    return out


@nb.njit(cache=True)
def apply_shift(dr, x, y, u, v, p, rho, C, gu, gv, gp, gC, c0):
    """Shift the fluid by dr (nf, 2) and Taylor-correct its fields (eqs. 29-34) [XSL2009].

    All arrays hold the fluid rows only.  C and gC may be empty (no
    concentration, or a conservative one that is not corrected).
    """
    inv_c2 = 1.0 / (c0 * c0)
    corr_C = C.size > 0
    for i in range(x.size):
        dx = dr[i, 0]
        dy = dr[i, 1]
        x[i] += dx
        y[i] += dy
        u[i] += dx * gu[i, 0] + dy * gu[i, 1]
        v[i] += dx * gv[i, 0] + dy * gv[i, 1]
        dp = dx * gp[i, 0] + dy * gp[i, 1]
        p[i] += dp
        rho[i] += dp * inv_c2
        if corr_C:
            C[i] += dx * gC[i, 0] + dy * gC[i, 1]
