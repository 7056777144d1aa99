"""Wendland C2 kernel (paper eq. 3): normalisation, moments, derivative, support.

W(r, h) = 7 / (pi h^2) (1 - q)^4 (4 q + 1) for q = r / h < 1, 0 otherwise.
The kernel functions are tested directly (``sphsolver.numerics.kernel``) and through the
gradient that ``neighbours.build`` stores for every pair (gx, gy = grad_i W_ij).
"""

import math

import numpy as np
import pytest
from scipy import integrate

from sphsolver.numerics import neighbours
from sphsolver.numerics.kernel import wendland_dwdr, wendland_w

HS = [0.013, 0.1, 1.0, 2.5]


def W(r, h):
    return wendland_w(float(r), float(h))


def dW(r, h):
    return wendland_dwdr(float(r), float(h))


def polar_rule(h, nr=12, nt=64):
    """Tensor rule on the disc of radius h: Gauss-Legendre in r (exact for the
    degree-6 radial integrands used here), trapezoid in theta (exact for
    trigonometric polynomials of degree < nt).  Returns (x, y, weights)."""
    t, wt = np.polynomial.legendre.leggauss(nr)
    r = 0.5 * h * (t + 1.0)
    wr = 0.5 * h * wt * r  # includes the Jacobian r
    th = 2.0 * np.pi * np.arange(nt) / nt
    R, T = np.meshgrid(r, th, indexing="ij")
    Wt = np.outer(wr, np.full(nt, 2.0 * np.pi / nt))
    return R * np.cos(T), R * np.sin(T), Wt


@pytest.mark.parametrize("h", HS)
def test_normalisation_scipy_quad(h):
    val, _ = integrate.quad(lambda r: W(r, h) * 2.0 * math.pi * r, 0.0, h,
                            epsabs=0.0, epsrel=1e-13, limit=200)
    assert abs(val - 1.0) < 1e-8


@pytest.mark.parametrize("h", HS)
def test_normalisation_and_moments_polar_rule(h):
    x, y, wq = polar_rule(h)
    r = np.hypot(x, y)
    w = np.vectorize(W)(r, h)
    zeroth = np.sum(wq * w)
    assert abs(zeroth - 1.0) < 1e-8
    # first moment vanishes (relative to the natural scale h)
    assert abs(np.sum(wq * x * w)) < 1e-8 * h
    assert abs(np.sum(wq * y * w)) < 1e-8 * h
    # second moment: int r^2 W dA = 2 pi W0 h^4 int_0^1 q^3 (1-q)^4 (4q+1) dq = 5 h^2 / 36
    second = np.sum(wq * r * r * w)
    assert abs(second - 5.0 * h * h / 36.0) < 1e-8 * h * h


@pytest.mark.parametrize("h", HS)
def test_first_moment_scipy_dblquad_off_centre(h):
    """First moment about the kernel centre by Cartesian dblquad, centre off the origin."""
    x0, y0 = 0.37 * h, -1.3 * h

    def lim_lo(x):
        return y0 - math.sqrt(max(h * h - (x - x0) ** 2, 0.0))

    def lim_hi(x):
        return y0 + math.sqrt(max(h * h - (x - x0) ** 2, 0.0))

    def mom(a):
        f = (lambda yy, xx: (xx - x0) * W(math.hypot(xx - x0, yy - y0), h)) if a == 0 else \
            (lambda yy, xx: (yy - y0) * W(math.hypot(xx - x0, yy - y0), h))
        return integrate.dblquad(f, x0 - h, x0 + h, lim_lo, lim_hi, epsabs=1e-12 * h, epsrel=1e-12)[0]

    def zeroth():
        return integrate.dblquad(lambda yy, xx: W(math.hypot(xx - x0, yy - y0), h),
                                 x0 - h, x0 + h, lim_lo, lim_hi, epsabs=1e-13, epsrel=1e-12)[0]

    assert abs(zeroth() - 1.0) < 1e-8
    assert abs(mom(0)) < 1e-8 * h
    assert abs(mom(1)) < 1e-8 * h


@pytest.mark.parametrize("h", HS)
def test_gradient_moment_is_minus_identity(h):
    """int r_a d_b W dA = -delta_ab (integration by parts): dW/dr is consistent with W."""
    x, y, wq = polar_rule(h)
    r = np.hypot(x, y)
    dw = np.vectorize(dW)(r, h)
    gx, gy = dw * x / r, dw * y / r
    M = np.array([[np.sum(wq * x * gx), np.sum(wq * x * gy)],
                  [np.sum(wq * y * gx), np.sum(wq * y * gy)]])
    assert np.abs(M + np.eye(2)).max() < 1e-8


@pytest.mark.parametrize("h", HS)
def test_values_match_formula(h):
    w0 = 7.0 / (math.pi * h * h)
    assert abs(W(0.0, h) - w0) <= 1e-15 * w0
    assert dW(0.0, h) == 0.0
    for q in np.linspace(0.0, 0.999, 37):
        exact = w0 * (1 - q) ** 4 * (4 * q + 1)
        dexact = -20.0 * w0 * q * (1 - q) ** 3 / h
        assert abs(W(q * h, h) - exact) <= 1e-14 * w0
        assert abs(dW(q * h, h) - dexact) <= 1e-14 * w0 / h


@pytest.mark.parametrize("h", HS)
def test_dwdr_matches_central_difference(h):
    d = 1e-5 * h
    qs = np.linspace(0.02, 0.98, 49)
    for q in qs:
        r = q * h
        fd = (W(r + d, h) - W(r - d, h)) / (2.0 * d)
        an = dW(r, h)
        assert an < 0.0
        assert abs(fd - an) <= 1e-6 * abs(an), (q, fd, an)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_pair_gradient_from_neighbour_list_matches_central_difference(seed):
    """(gx, gy) of every entry equals d/dx_i, d/dy_i of W(|r_i - r_j|) by central differences."""
    rng = np.random.default_rng(seed)
    h = 0.1
    n = 300
    x = rng.uniform(0.0, 1.0, n)
    y = rng.uniform(0.0, 1.0, n)
    nl = neighbours.build(x, y, h, (0.0, 0.0), (1.0, 1.0))
    i = np.repeat(np.arange(n), np.diff(nl.start))
    j = nl.j
    assert j.size > 1000
    d = 1e-6 * h
    checked = 0
    for k in range(j.size):
        rx = x[i[k]] - x[j[k]]
        ry = y[i[k]] - y[j[k]]
        r = math.hypot(rx, ry)
        if not 0.02 * h < r < 0.98 * h:
            continue
        fx = (W(math.hypot(rx + d, ry), h) - W(math.hypot(rx - d, ry), h)) / (2 * d)
        fy = (W(math.hypot(rx, ry + d), h) - W(math.hypot(rx, ry - d), h)) / (2 * d)
        g = math.hypot(nl.gx[k], nl.gy[k])
        assert abs(nl.gx[k] - fx) <= 1e-6 * g
        assert abs(nl.gy[k] - fy) <= 1e-6 * g
        # grad_i W_ij points from i towards j (dW/dr < 0, r_ij = r_i - r_j)
        assert nl.gx[k] * rx + nl.gy[k] * ry < 0.0
        checked += 1
    assert checked > 1000


@pytest.mark.parametrize("h", HS)
def test_vanishes_at_and_beyond_support(h):
    for q in [1.0, 1.0 + 1e-15, 1.0 + 1e-9, 1.2, 2.0, 10.0, 1e6]:
        assert W(q * h, h) == 0.0
        assert dW(q * h, h) == 0.0
    w0 = 7.0 / (math.pi * h * h)
    # continuous approach to zero: W ~ 5 W0 eps^4, dW ~ -20 W0 eps^3 / h
    eps = 1e-3
    assert 0.0 < W((1 - eps) * h, h) < 6.0 * w0 * eps ** 4
    assert -21.0 * w0 * eps ** 3 / h < dW((1 - eps) * h, h) < 0.0


def test_pair_exactly_at_support_radius_is_excluded():
    h = 0.25  # exactly representable: r == h exactly
    x = np.array([0.0, 0.25, 0.0, 0.5])
    y = np.array([0.0, 0.0, 0.24999999999999997, 0.5])
    nl = neighbours.build(x, y, h, (0.0, 0.0), (1.0, 1.0))
    row0 = set(nl.j[nl.start[0]:nl.start[1]].tolist())
    assert row0 == {2}  # (0.25, 0) at r = h excluded, (0, h - ulp) included
    k = nl.start[0]
    assert nl.w[k] > 0.0 and nl.w[k] < 1e-50
