"""Wendland C2 kernel [W1995] in 2-D with support radius h (paper eq. 3) [SSF2014, eq. 3].

    W(r, h) = W0 (1 - q)^4 (4 q + 1),  q = r / h < 1,   W0 = 7 / (pi h^2)

The gradient with respect to r_i of W(r_i - r_j) is
    grad_i W_ij = dW/dr * r_ij / |r_ij|,  dW/dr = -20 W0 q (1 - q)^3 / h,
with r_ij = r_i - r_j (it points from j to i and dW/dr < 0).  The neighbour
list stores grad_i W_ij = F(r) r_ij with F = (dW/dr) / r = -20 W0 (1 - q)^3 / h^2,
which needs no division and is finite at r = 0.
"""

import math

import numba as nb

INV_PI = 1.0 / math.pi


@nb.njit(cache=True, inline="always")
def wendland_w(r, h):
    """Kernel value W(r, h) [SSF2014, eq. 3], [W1995]."""
    q = r / h
    if q >= 1.0:
        return 0.0
    w0 = 7.0 * INV_PI / (h * h)
    t = 1.0 - q
    return w0 * t * t * t * t * (4.0 * q + 1.0)


@nb.njit(cache=True, inline="always")
def wendland_dwdr(r, h):
    """Radial derivative dW/dr (<= 0) [W1995]."""
    q = r / h
    if q >= 1.0:
        return 0.0
    w0 = 7.0 * INV_PI / (h * h)
    t = 1.0 - q
    return -20.0 * w0 * q * t * t * t / h


@nb.njit(cache=True, inline="always")
def wendland_w_f(r, inv_h, w0):
    """W and F = (dW/dr) / r for r < h, given 1/h and W0 = 7 / (pi h^2)."""
    q = r * inv_h
    t = 1.0 - q
    t3 = t * t * t
    return w0 * t3 * t * (4.0 * q + 1.0), -20.0 * w0 * t3 * inv_h * inv_h
