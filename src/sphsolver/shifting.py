"""Particle shifting (paper eqs. 29-34, after Xu, Stansby & Laurence 2009).

After each step every fluid particle moves by dr_i = eps R_i with
    R_i = sum_j V_j r_ij W_ij        (zero on a uniform arrangement),
which pushes particles away from crowded regions.  The fields are corrected by
a first-order Taylor expansion to the new position:
    dV = dr . grad V,  dp = dr . grad p,  drho = dp / c^2,  dC = dr . grad C.
"""

import numba as nb
import numpy as np


@nb.njit(cache=True, parallel=True)
def shift_vector(nf, start, nbr, rx, ry, w, V):
    """R_i = sum_j V_j r_ij W_ij for the fluid particles; returns (nf, 2)."""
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


def taylor_correct(field, grad, dr):
    """field += dr . grad field (in place, first-order Taylor, eqs. 31-34)."""
    field += dr[:, 0] * grad[:, 0] + dr[:, 1] * grad[:, 1]
