"""Corrected SPH operators over the CSR neighbour list (paper eqs. 4-9) [SSF2014].

The gradient and divergence carry the Bonet-Lok correction [BL1999] (exact for
linear fields), the Laplacian is Fatehi and Manzari's [FM2011] (exact for
quadratic fields); the uncorrected [B1985], [MFZ1997] and the conservative
[CM1999] Laplacians are kept for comparison and for insulated walls.

Notation: r_ij = r_i - r_j, e_ij = r_ij / |r_ij|, dW = grad_i W_ij, V_j the
volume of particle j.  All loops run over the fluid rows i < nfluid in
parallel; each row's sum has a fixed order, so results are independent of the
thread count.

Fallbacks (never NaN or inf): where the moment matrix of eq. 6 or the 3x3
system of eq. 9 is singular or near-singular (isolated particle, support on one
side or on a line) the correction is replaced by the identity, i.e. the operator
falls back to its uncorrected form at that particle.
"""


import math

import numba as nb
import numpy as np

from .kernel import wendland_w_f

# relative determinant below which a correction matrix counts as singular
SINGULAR_TOL = 1e-6

# LLVM may reorder and fuse the pair sums (about 1.5x faster); no finite-math
# assumption, so the singular-matrix tests and NaN propagation are unchanged.
# A row's sum still has one fixed order per build: results do not depend on
# the thread count, but can differ in the last bits from one CPU to another.
FASTMATH = {"reassoc", "contract", "arcp", "nsz"}
# The fused gradient/Laplacian pass is compiled without fastmath: with either
# "reassoc" or "contract" its results differed in the last bits between a fresh
# compile and the same code loaded from Numba's cache (measured: 1.6e-14
# relative after 200 mixer steps), and the chaotic mixing flow turned that into
# D differing by up to 0.3 % between two runs of the same Table 1 case.  It
# costs ~5 % of a step (0.62 -> 0.65 us per particle-step, one thread).
# Why (the generated code, 2026-12-21, AMD EPYC with AVX2): LLVM vectorises the
# fastmath pair loops (corrections: 326 packed to 576 scalar arithmetic
# instructions) but not this one (33 packed, 355 scalar), whose sums must keep
# their order.  A reduced one-field gradient + Laplacian loop ran at 4.5 ns per
# pair with fastmath against 5.6-8.9 without (two runs, the cores shared with
# other jobs); splitting the sums into four fixed lanes by hand did not make
# LLVM vectorise it (9-12 ns).  Issue 12's faster step needs this pass
# vectorised in a fixed order.
FASTMATH_ORDERED = False


def correction_tensors(nf, start, nbr, rx, ry, r, gx, gy, V, limit=np.inf):
    """Bonet-Lok matrix B (eq. 6) [BL1999] and Fatehi-Manzari Laplacian tensor B^ (eq. 9) [FM2011].

    B_i  = -[ sum_j V_j r_ij (x) dW_ij ]^-1, so that the corrected gradient
           (eq. 4) is exact for linear fields.
    B^_i is the symmetric tensor that makes eq. 8 exact for quadratic fields:
        B^_ab F_abcd = -delta_cd,
        F_abcd = sum V r e_a dW_b e_c e_d + (sum V e_a dW_b e_k) B_kl (sum V r_c r_d dW_l).
    (Derived by inserting a quadratic into eq. 8 with the corrected gradient;
    equivalent to paper eq. 9 [SSF2014, eq. 9] up to the index naming.)
    Returns B as (nf, 4) = [B11, B12, B21, B22] and B^ as (nf, 3) = [B11, B12, B22].
    limit: the conditioning bound of :func:`corrections` (default: none).
    """
    B, Bh, _, _ = corrections(nf, start, nbr, rx, ry, r, np.zeros_like(r), gx, gy, V, limit)
    return B, Bh


@nb.njit(cache=True, inline="always")
def _blend_weight(value, limit):
    """0 up to limit, 1 from 4 limit on, linear in between (the conditioning bound)."""
    if not value > limit:
        return 0.0
    return min((value - limit) / (3.0 * limit), 1.0)


@nb.njit(cache=True, parallel=True, fastmath=FASTMATH)
def corrections(nf, start, nbr, rx, ry, r, w, gx, gy, V, limit=np.inf):
    """B and B^ of :func:`correction_tensors`, E_i = sum_j c_ij e_ij and the
    shifting vector R_i = sum_j V_j r_ij W_ij (eq. 29, see :mod:`.shifting`).
    [BL1999], [FM2011], [SSF2014, eq. 29]

    c_ij = V_j B^_i : (e_ij (x) dW_ij) is the pair coefficient of the Laplacian
    (eq. 8), so E_i = B^_i : A_i with A_abk = sum_j V_j e_a dW_b e_k; E lets
    :func:`gradient_laplacian` compute the Laplacian in the gradient's pass.
    One pass over the pairs with scalar accumulators; the symmetric parts of
    the (a, b) index pairs are summed directly (B^ is symmetric).

    limit: the conditioning bound K > 1 (the solver passes SolverOptions.condition_limit,
    which is validated there; see options.CONDITION_LIMIT; default inf: none): B -> (1 - t) B + t I
    with t = clip((kappa(B) - K) / 3K, 0, 1), and B^ likewise with its largest
    eigenvalue in place of kappa (t = 1 where B^ is not positive definite);
    B^ is solved with the bounded B, and E follows the bounded B^.  Where
    t = 0 nothing changes, bit for bit.
    """
    B = np.empty((nf, 4))
    Bh = np.empty((nf, 3))
    E = np.empty((nf, 2))
    R = np.empty((nf, 2))
    for i in nb.prange(nf):
        m11 = m12 = m21 = m22 = 0.0
        rsx = rsy = 0.0
        # A_ab,k for ab = 11, (12 + 21), 22 and k = x, y
        a1x = a1y = asx = asy = a2x = a2y = 0.0
        # C_cd,l = sum V r_c r_d dW_l for cd = 11, 12, 22
        c1x = c1y = csx = csy = c2x = c2y = 0.0
        # G_ab,cd = sum V r e_a dW_b e_c e_d, ab as for A
        g11 = g1s = g12 = gs1 = gss = gs2 = g21 = g2s = g22 = 0.0
        for k in range(start[i], start[i + 1]):
            rr = r[k]
            vj = V[nbr[k]]
            x_ = rx[k]
            y_ = ry[k]
            rsx += vj * w[k] * x_
            rsy += vj * w[k] * y_
            # a select, not a branch: lets LLVM vectorise (coincident pairs add 0)
            inv = 1.0 / rr if rr > 0.0 else 0.0
            ex = x_ * inv
            ey = y_ * inv
            wx = vj * gx[k]
            wy = vj * gy[k]
            m11 += x_ * wx
            m12 += x_ * wy
            m21 += y_ * wx
            m22 += y_ * wy
            e1 = ex * wx
            es = ex * wy + ey * wx
            e2 = ey * wy
            a1x += e1 * ex
            a1y += e1 * ey
            asx += es * ex
            asy += es * ey
            a2x += e2 * ex
            a2y += e2 * ey
            qxx = rr * ex * ex
            qxy = rr * ex * ey
            qyy = rr * ey * ey
            g11 += e1 * qxx
            g1s += e1 * qxy
            g12 += e1 * qyy
            gs1 += es * qxx
            gss += es * qxy
            gs2 += es * qyy
            g21 += e2 * qxx
            g2s += e2 * qxy
            g22 += e2 * qyy
            xx = x_ * x_
            xy = x_ * y_
            yy = y_ * y_
            c1x += xx * wx
            c1y += xx * wy
            csx += xy * wx
            csy += xy * wy
            c2x += yy * wx
            c2y += yy * wy
        # B = -M^-1
        det = m11 * m22 - m12 * m21
        scale = 0.5 * (abs(m11) + abs(m22))
        if abs(det) > SINGULAR_TOL * scale * scale and scale > 0.0:
            b11 = -m22 / det
            b12 = m12 / det
            b21 = m21 / det
            b22 = -m11 / det
        else:
            b11, b12, b21, b22 = 1.0, 0.0, 0.0, 1.0
        # condition number of B from its singular values (2x2, closed form)
        fro = b11 * b11 + b12 * b12 + b21 * b21 + b22 * b22
        detb = b11 * b22 - b12 * b21
        disc = math.sqrt(max(fro * fro - 4.0 * detb * detb, 0.0))
        # sigma_max^2 = (fro + disc) / 2 and sigma_max sigma_min = |det B|
        kappa = 0.5 * (fro + disc) / abs(detb) if detb != 0.0 else math.inf
        t = _blend_weight(kappa, limit)
        if t > 0.0:
            b11 = (1.0 - t) * b11 + t
            b12 = (1.0 - t) * b12
            b21 = (1.0 - t) * b21
            b22 = (1.0 - t) * b22 + t
        B[i, 0] = b11
        B[i, 1] = b12
        B[i, 2] = b21
        B[i, 3] = b22
        # F_ab,cd = G_ab,cd + A_ab,k B_kl C_cd,l; with (B C)_k,cd = B_kl C_cd,l
        p1x = b11 * c1x + b12 * c1y
        p1y = b21 * c1x + b22 * c1y
        psx = b11 * csx + b12 * csy
        psy = b21 * csx + b22 * csy
        p2x = b11 * c2x + b12 * c2y
        p2y = b21 * c2x + b22 * c2y
        # unknowns (Bh11, Bh12, Bh22): row cd, columns F_11, F_12 + F_21, F_22
        a11 = g11 + a1x * p1x + a1y * p1y
        a12 = gs1 + asx * p1x + asy * p1y
        a13 = g21 + a2x * p1x + a2y * p1y
        a21 = g1s + a1x * psx + a1y * psy
        a22 = gss + asx * psx + asy * psy
        a23 = g2s + a2x * psx + a2y * psy
        a31 = g12 + a1x * p2x + a1y * p2y
        a32 = gs2 + asx * p2x + asy * p2y
        a33 = g22 + a2x * p2x + a2y * p2y
        d3 = (a11 * (a22 * a33 - a23 * a32) - a12 * (a21 * a33 - a23 * a31)
              + a13 * (a21 * a32 - a22 * a31))
        sc3 = (abs(a11) + abs(a22) + abs(a33)) / 3.0
        if sc3 > 0.0 and abs(d3) > SINGULAR_TOL * sc3 * sc3 * sc3:
            # Cramer's rule, right side (-1, 0, -1)
            r1, r2, r3 = -1.0, 0.0, -1.0
            h11 = (r1 * (a22 * a33 - a23 * a32) - a12 * (r2 * a33 - a23 * r3)
                   + a13 * (r2 * a32 - a22 * r3)) / d3
            h12 = (a11 * (r2 * a33 - a23 * r3) - r1 * (a21 * a33 - a23 * a31)
                   + a13 * (a21 * r3 - r2 * a31)) / d3
            h22 = (a11 * (a22 * r3 - r2 * a32) - a12 * (a21 * r3 - r2 * a31)
                   + r1 * (a21 * a32 - a22 * a31)) / d3
        else:
            h11, h12, h22 = 1.0, 0.0, 1.0
        # eigenvalues of the symmetric B^
        mid = 0.5 * (h11 + h22)
        rad = math.sqrt(0.25 * (h11 - h22) * (h11 - h22) + h12 * h12)
        t = _blend_weight(mid + rad, limit)
        if mid - rad <= 0.0 and limit < math.inf:
            t = 1.0
        if t > 0.0:
            h11 = (1.0 - t) * h11 + t
            h12 = (1.0 - t) * h12
            h22 = (1.0 - t) * h22 + t
        Bh[i, 0] = h11
        Bh[i, 1] = h12
        Bh[i, 2] = h22
        E[i, 0] = h11 * a1x + h12 * asx + h22 * a2x
        E[i, 1] = h11 * a1y + h12 * asy + h22 * a2y
        R[i, 0] = rsx
        R[i, 1] = rsy
    return B, Bh, E, R


@nb.njit(cache=True, parallel=True, fastmath=FASTMATH)
def laplacian_e(nf, start, nbr, rx, ry, r, gx, gy, V, Bh):
    """E_i = sum_j c_ij e_ij for a given B^ (as :func:`corrections` returns it) [FM2011]."""
    E = np.zeros((nf, 2))
    for i in nb.prange(nf):
        h11 = Bh[i, 0]; h12 = Bh[i, 1]; h22 = Bh[i, 2]
        sx = 0.0
        sy = 0.0
        for k in range(start[i], start[i + 1]):
            rr = r[k]
            if rr <= 0.0:
                continue
            vj = V[nbr[k]]
            ex = rx[k] / rr
            ey = ry[k] / rr
            wx = vj * gx[k]
            wy = vj * gy[k]
            c = h11 * ex * wx + h12 * (ex * wy + ey * wx) + h22 * ey * wy
            sx += c * ex
            sy += c * ey
        E[i, 0] = sx
        E[i, 1] = sy
    return E


MAX_FUSED = 4  # fields that gradient_laplacian handles in one pass


def gradient_laplacian(nf, start, nbr, rx, ry, r, gx, gy, V, B, Bh, E, f, m, rho, fc,
                       coefficients=None, weights=None, row_bounds=None):
    """Corrected gradient (eq. 4) and Fatehi-Manzari Laplacian (eq. 8) in one pass.

    [SSF2014, eq. 4], [SSF2014, eq. 8], [BL1999], [FM2011]

    The Laplacian's gradient term is constant over j:
        lap f_i = 2 [ sum_j c_ij (f_i - f_j) / |r_ij| - E_i . grad f_i ],
    c_ij = V_j B^_i : (e_ij (x) dW_ij) and E_i from :func:`corrections`, so one
    pass over the pairs gives both (the same sums as :func:`gradient` then
    :func:`laplacian`, in another order).  f: (nfield, n), nfield <= 4; returns
    grad (nfield, nf, 2) and lap (nfield, nf), and the conservative Laplacian
    (:func:`laplacian_conservative` [CM1999], with masses m and densities rho)
    of the rows of fc (nc, n), nc <= 1, as lapc (nc, nf).

    ``coefficients``, an array of start[nf] if given, receives the pair
    coefficients a_k of :func:`laplacian_coefficients` (bit for bit the same),
    and ``row_bounds`` (nf) a bound on each row's absolute sum of the Laplacian
    with its walls, L_eff (eq. 8 with eq. 36 inside): a boundary j takes
    u_j = c_j - g_j sum_f W_jf u_f (boundaries.velocity_coupling), entries whose
    absolute values sum to weights[j] = g_j sum_f W_jf (weights: 1 for fluid j),
    so that by the triangle inequality
        sum_j |L_eff,ij| <= |sum_k a_k| + sum_k |a_k| weights[j],
    and max(row_bounds) >= ||L_eff||_inf >= rho(L_eff): what the
    Runge-Kutta-Chebyshev stages (sphsolver.numerics.viscous) need, for two loads and
    two multiply-adds per pair.
    """
    if not 1 <= f.shape[0] <= MAX_FUSED or fc.shape[0] > 1:
        raise ValueError(f"gradient_laplacian: 1-{MAX_FUSED} fields and at most one "
                         f"conservative field, got {f.shape[0]} and {fc.shape[0]}")
    grad = np.empty((f.shape[0], nf, 2))    # every entry is written
    lap = np.empty((f.shape[0], nf))
    lapc = np.empty((fc.shape[0], nf))
    store = (coefficients, weights, row_bounds)
    if all(x is None for x in store):
        a, wt, rows = np.empty(0), np.empty(0), np.empty(0)
    elif any(x is None for x in store):
        raise ValueError("gradient_laplacian: coefficients, weights and row_bounds go "
                         "together (all three or none)")
    else:
        a, wt, rows = store
        if (a.size, wt.size, rows.size) != (start[nf], f.shape[1], nf):
            raise ValueError(f"gradient_laplacian: coefficients, weights and row_bounds must "
                             f"hold {start[nf]}, {f.shape[1]} and {nf} values, got {a.size}, "
                             f"{wt.size} and {rows.size}")
    _gradient_laplacian(nf, start, nbr, rx, ry, r, gx, gy, V, B, Bh, E, f, m, rho, fc,
                        grad, lap, lapc, a, wt, rows)
    return grad, lap, lapc


@nb.njit(cache=True, parallel=True, fastmath=FASTMATH_ORDERED)
def _gradient_laplacian(nf, start, nbr, rx, ry, r, gx, gy, V, B, Bh, E, f, m, rho, fc,
                        grad, lap, lapc, a, wt, rows):
    # scalar accumulators for up to four fields: twice as fast as summing
    # into the output arrays (the field count is loop-invariant, so its
    # branches cost nothing)
    nfield = f.shape[0]
    nc = fc.shape[0]
    store = rows.size > 0      # asked for (a may still be empty: no pairs)
    for i in nb.prange(nf):
        h11 = Bh[i, 0]; h12 = Bh[i, 1]; h22 = Bh[i, 2]
        q1 = E[i, 0] * B[i, 0] + E[i, 1] * B[i, 2]     # B_i^T E_i, for the coefficients
        q2 = E[i, 0] * B[i, 1] + E[i, 1] * B[i, 3]
        adiag = aoff = 0.0
        s0x = s0y = s0l = s1x = s1y = s1l = s2x = s2y = s2l = s3x = s3y = s3l = sc = 0.0
        f0 = f[0, i]
        f1 = f[1, i] if nfield > 1 else 0.0
        f2 = f[2, i] if nfield > 2 else 0.0
        f3 = f[3, i] if nfield > 3 else 0.0
        fci = fc[0, i] if nc else 0.0
        rhoi = rho[i]
        for k in range(start[i], start[i + 1]):
            rr = r[k]
            j = nbr[k]
            vj = V[j]
            # a select, not a branch: lets LLVM vectorise (coincident pairs add 0)
            inv = 1.0 / rr if rr > 0.0 else 0.0
            ex = rx[k] * inv
            ey = ry[k] * inv
            wx = vj * gx[k]
            wy = vj * gy[k]
            cinv = (h11 * ex * wx + h12 * (ex * wy + ey * wx) + h22 * ey * wy) * inv
            if store:
                ak = -2.0 * (cinv + q1 * wx + q2 * wy)
                a[k] = ak
                adiag += ak
                aoff += abs(ak) * wt[j]
            d = f[0, j] - f0
            s0x += d * wx
            s0y += d * wy
            s0l -= cinv * d
            if nfield > 1:
                d = f[1, j] - f1
                s1x += d * wx
                s1y += d * wy
                s1l -= cinv * d
            if nfield > 2:
                d = f[2, j] - f2
                s2x += d * wx
                s2y += d * wy
                s2l -= cinv * d
            if nfield > 3:
                d = f[3, j] - f3
                s3x += d * wx
                s3y += d * wy
                s3l -= cinv * d
            if nc and j < nf:
                # conservative form: 4 m_j / (rho_i + rho_j) (r . dW) / r^2 (f_i - f_j)
                c = 4.0 * m[j] / (rhoi + rho[j]) * (rx[k] * gx[k] + ry[k] * gy[k]) * inv * inv
                sc += c * (fci - fc[0, j])
        b11 = B[i, 0]; b12 = B[i, 1]; b21 = B[i, 2]; b22 = B[i, 3]
        e1 = E[i, 0]; e2 = E[i, 1]
        for q in range(nfield):
            if q == 0:
                sx, sy, sl = s0x, s0y, s0l
            elif q == 1:
                sx, sy, sl = s1x, s1y, s1l
            elif q == 2:
                sx, sy, sl = s2x, s2y, s2l
            else:
                sx, sy, sl = s3x, s3y, s3l
            gfx = b11 * sx + b12 * sy
            gfy = b21 * sx + b22 * sy
            grad[q, i, 0] = gfx
            grad[q, i, 1] = gfy
            lap[q, i] = 2.0 * (sl - (e1 * gfx + e2 * gfy))
        if nc:
            lapc[0, i] = sc
        if store:
            rows[i] = abs(adiag) + aoff


@nb.njit(cache=True, parallel=True, fastmath=FASTMATH)
def gradient(nf, start, nbr, gx, gy, V, B, f):
    """Corrected gradient (eq. 4) of each row of f (shape (nfield, n)) [SSF2014, eq. 4], [BL1999].

    grad f_i = sum_j V_j (f_j - f_i) B_i . dW_ij.  Returns (nfield, nf, 2).
    Pass B = identity rows for the uncorrected form.
    """
    nfield = f.shape[0]
    out = np.empty((nfield, nf, 2))
    for i in nb.prange(nf):
        b11 = B[i, 0]; b12 = B[i, 1]; b21 = B[i, 2]; b22 = B[i, 3]
        for q in range(nfield):
            sx = 0.0
            sy = 0.0
            fi = f[q, i]
            for k in range(start[i], start[i + 1]):
                df = V[nbr[k]] * (f[q, nbr[k]] - fi)
                sx += df * gx[k]
                sy += df * gy[k]
            out[q, i, 0] = b11 * sx + b12 * sy
            out[q, i, 1] = b21 * sx + b22 * sy
    return out


@nb.njit(cache=True, parallel=True, fastmath=FASTMATH)
def divergence(nf, start, nbr, gx, gy, V, B, u, v):
    """Corrected divergence (eq. 5): div F_i = sum_j V_j (F_j - F_i) . (B_i . dW_ij).

    [SSF2014, eq. 5], [BL1999]
    """
    out = np.zeros(nf)
    for i in nb.prange(nf):
        b11 = B[i, 0]; b12 = B[i, 1]; b21 = B[i, 2]; b22 = B[i, 3]
        s = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            cx = b11 * gx[k] + b12 * gy[k]
            cy = b21 * gx[k] + b22 * gy[k]
            s += V[j] * ((u[j] - u[i]) * cx + (v[j] - v[i]) * cy)
        out[i] = s
    return out


# The two operators below recompute the pair geometry from the positions instead
# of loading it from the neighbour list (issue 12: flops against memory traffic,
# measured by benchmarks/operators.py).  Non-periodic domains only (no minimum
# image): for the benchmark, not called by the solver.
@nb.njit(cache=True, inline="always")
def _pair_gradient(x, y, i, j, inv_h, w0):
    """grad_i W_ij = F(|r_ij|) r_ij from the positions, as neighbours._fill stores it."""
    rx = x[i] - x[j]
    ry = y[i] - y[j]
    _, f = wendland_w_f(math.sqrt(rx * rx + ry * ry), inv_h, w0)
    return f * rx, f * ry


@nb.njit(cache=True, parallel=True, fastmath=FASTMATH)
def gradient_recomputed(nf, start, nbr, x, y, h, V, B, f):
    """:func:`gradient` (eq. 4) with grad W recomputed per pair from x, y [BL1999].

    The geometry is recomputed for every field (nfield times per pair): the
    benchmark times one field; a fused several-field pass would share it."""
    nfield = f.shape[0]
    out = np.empty((nfield, nf, 2))
    inv_h = 1.0 / h
    w0 = 7.0 / (math.pi * h * h)
    for i in nb.prange(nf):
        b11 = B[i, 0]; b12 = B[i, 1]; b21 = B[i, 2]; b22 = B[i, 3]
        for q in range(nfield):
            sx = 0.0
            sy = 0.0
            fi = f[q, i]
            for k in range(start[i], start[i + 1]):
                j = nbr[k]
                gxk, gyk = _pair_gradient(x, y, i, j, inv_h, w0)
                df = V[j] * (f[q, j] - fi)
                sx += df * gxk
                sy += df * gyk
            out[q, i, 0] = b11 * sx + b12 * sy
            out[q, i, 1] = b21 * sx + b22 * sy
    return out


@nb.njit(cache=True, parallel=True, fastmath=FASTMATH)
def divergence_recomputed(nf, start, nbr, x, y, h, V, B, u, v):
    """:func:`divergence` (eq. 5) with grad W recomputed per pair from x, y [BL1999]."""
    out = np.zeros(nf)
    inv_h = 1.0 / h
    w0 = 7.0 / (math.pi * h * h)
    for i in nb.prange(nf):
        b11 = B[i, 0]; b12 = B[i, 1]; b21 = B[i, 2]; b22 = B[i, 3]
        s = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            gxk, gyk = _pair_gradient(x, y, i, j, inv_h, w0)
            cx = b11 * gxk + b12 * gyk
            cy = b21 * gxk + b22 * gyk
            s += V[j] * ((u[j] - u[i]) * cx + (v[j] - v[i]) * cy)
        out[i] = s
    return out


@nb.njit(cache=True, parallel=True, fastmath=FASTMATH)
def laplacian(nf, start, nbr, rx, ry, r, gx, gy, V, Bh, f, grad):
    """Fatehi-Manzari Laplacian (eq. 8) of each row of f, given its corrected gradient.

    [SSF2014, eq. 8], [FM2011]

    lap f_i = B^_i : sum_j 2 V_j e_ij (x) dW_ij ( (f_i - f_j)/|r_ij| - e_ij . grad f_i )
    Exact for quadratic fields on any arrangement where B and B^ exist;
    second-order convergent on smooth fields.  Returns (nfield, nf).
    """
    nfield = f.shape[0]
    out = np.zeros((nfield, nf))
    for i in nb.prange(nf):
        h11 = Bh[i, 0]; h12 = Bh[i, 1]; h22 = Bh[i, 2]
        # field loop inside: the pair coefficient is computed once for all
        # fields (measured 8x faster than one neighbour pass per field)
        for k in range(start[i], start[i + 1]):
            rr = r[k]
            if rr <= 0.0:
                continue
            j = nbr[k]
            inv = 1.0 / rr
            ex = rx[k] * inv
            ey = ry[k] * inv
            # B^ : (e (x) dW) with B^ symmetric
            c = V[j] * (h11 * ex * gx[k] + h12 * (ex * gy[k] + ey * gx[k]) + h22 * ey * gy[k])
            for q in range(nfield):
                out[q, i] += c * ((f[q, i] - f[q, j]) * inv
                                  - (ex * grad[q, i, 0] + ey * grad[q, i, 1]))
        for q in range(nfield):
            out[q, i] *= 2.0
    return out


@nb.njit(cache=True, parallel=True)
def laplacian_uncorrected(nf, start, nbr, rx, ry, r, gx, gy, V, f):
    """Brookshaw/Morris Laplacian: lap f_i = sum_j 2 V_j (f_i - f_j) (e_ij . dW_ij) / |r_ij|.

    [SSF2014, eq. 7], [B1985], [MFZ1997]

    Only consistent on a uniform arrangement with full support; for comparison.
    """
    nfield = f.shape[0]
    out = np.zeros((nfield, nf))
    for i in nb.prange(nf):
        for k in range(start[i], start[i + 1]):
            rr = r[k]
            if rr <= 0.0:
                continue
            j = nbr[k]
            c = 2.0 * V[j] * (rx[k] * gx[k] + ry[k] * gy[k]) / (rr * rr)
            for q in range(nfield):
                out[q, i] += c * (f[q, i] - f[q, j])
    return out


@nb.njit(cache=True, parallel=True, fastmath=FASTMATH)
def laplacian_conservative(nf, start, nbr, rx, ry, r, gx, gy, m, rho, f):
    """Pairwise antisymmetric Laplacian over fluid-fluid pairs (insulated walls) [CM1999].

    lap f_i = sum_{j fluid} 2 m_j / rho_ij (f_i - f_j) (r_ij . dW_ij) / |r_ij|^2,
    rho_ij = (rho_i + rho_j)/2.  Since m_i lap f_i is antisymmetric in (i, j),
    sum_i m_i f_i is conserved to round-off; omitting boundary particles gives
    zero flux through walls (dC/dn = 0, eq. 35).  First order near walls.
    """
    nfield = f.shape[0]
    out = np.zeros((nfield, nf))
    for i in nb.prange(nf):
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            rr = r[k]
            if j >= nf or rr <= 0.0:
                continue
            c = 4.0 * m[j] / (rho[i] + rho[j]) * (rx[k] * gx[k] + ry[k] * gy[k]) / (rr * rr)
            for q in range(nfield):
                out[q, i] += c * (f[q, i] - f[q, j])
    return out


def identity_B(nf):
    """B rows for the uncorrected gradient (B = I: plain SPH, no [BL1999] correction)."""
    B = np.zeros((nf, 4))
    B[:, 0] = 1.0
    B[:, 3] = 1.0
    return B


@nb.njit(cache=True, parallel=True)
def laplacian_coefficients(nf, start, nbr, rx, ry, r, gx, gy, V, B, Bh, E):
    """Pair coefficients a_k of the Fatehi-Manzari Laplacian (eq. 8) as a linear operator.

    [SSF2014, eq. 8], [FM2011]

    lap f_i = sum_k a_k (f_j - f_i) over the pairs k = (i, j) of fluid row i,
        a_k = -2 [ c_ij / |r_ij| + (B_i^T E_i) . V_j dW_ij ],
    the same sums as :func:`gradient_laplacian` (which applies them to one
    field), so that an implicit step (sphsolver.numerics.viscous) can assemble the
    matrix.  Returns a (start[nf],) array aligned with the fluid rows' pairs.
    """
    a = np.zeros(start[nf])
    for i in nb.prange(nf):
        h11 = Bh[i, 0]; h12 = Bh[i, 1]; h22 = Bh[i, 2]
        e1 = E[i, 0]; e2 = E[i, 1]
        q1 = e1 * B[i, 0] + e2 * B[i, 2]
        q2 = e1 * B[i, 1] + e2 * B[i, 3]
        for k in range(start[i], start[i + 1]):
            rr = r[k]
            inv = 1.0 / rr if rr > 0.0 else 0.0
            vj = V[nbr[k]]
            ex = rx[k] * inv
            ey = ry[k] * inv
            wx = vj * gx[k]
            wy = vj * gy[k]
            cinv = (h11 * ex * wx + h12 * (ex * wy + ey * wx) + h22 * ey * wy) * inv
            a[k] = -2.0 * (cinv + q1 * wx + q2 * wy)
    return a


@nb.njit(cache=True, parallel=True)
def rkc_stage(nf, start, nbr, a, u, v, pu, pv, mu, nu_, c, gx, gy, nu):
    """One Runge-Kutta-Chebyshev stage [VHS1980] of dV/dt = g + nu L V, L the
    Fatehi-Manzari Laplacian (eq. 8) as the pair coefficients ``a`` of
    :func:`laplacian_coefficients`, lap u_i = sum_k a_k (u_j - u_i):

        Y_j = mu Y_{j-1} + nu_ Y_{j-2} + c (g + nu L Y_{j-1})

    with Y_{j-1} = (u, v) (all particles: walls and ghosts filled) and
    Y_{j-2} = (pu, pv) (fluid).  Returns the fluid's two arrays of nf.  One load
    and two multiply-adds per pair, and the combination in the same pass (in the
    order of the numpy expression mu Y1 + nu_ Y0 + c F; the Laplacian's sum
    equals :func:`gradient_laplacian`'s to round-off).
    """
    ou = np.empty(nf)
    ov = np.empty(nf)
    for i in nb.prange(nf):
        ui = u[i]
        vi = v[i]
        su = 0.0
        sv = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            su += a[k] * (u[j] - ui)
            sv += a[k] * (v[j] - vi)
        ou[i] = mu * ui + nu_ * pu[i] + c * (gx + nu * su)
        ov[i] = mu * vi + nu_ * pv[i] + c * (gy + nu * sv)
    return ou, ov


@nb.njit(cache=True)
def implicit_viscous_matrix(nf, start, nbr, a, g, w, scale):
    """CSR of A = I - scale L_eff, L_eff = L_ff + L_fb G (sphsolver.numerics.viscous).

    a: the pair coefficients of :func:`laplacian_coefficients` (fluid rows);
    boundary particle b = nbr - nf takes u_b = c_b - g_b sum_f W_bf u_f
    (boundaries.velocity_coupling), so a fluid row's boundary pair (i, b)
    adds -a_ib g_b W_bf at column f for every fluid f in b's row.  One serial
    pass per row with a marker array; columns in order of first appearance.
    Returns indptr, indices, data.
    """
    marker = np.full(nf, -1, np.int64)
    count = np.zeros(nf + 1, np.int64)
    for i in range(nf):            # pass 1: the number of distinct columns per row
        n = 1
        marker[i] = i
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            if j < nf:
                if marker[j] != i:
                    marker[j] = i
                    n += 1
            else:
                for q in range(start[j], start[j + 1]):
                    f = nbr[q]
                    if marker[f] != i:
                        marker[f] = i
                        n += 1
        count[i + 1] = count[i] + n
    indices = np.empty(count[nf], np.int64)
    data = np.zeros(count[nf])
    slot = np.full(nf, -1, np.int64)
    for i in range(nf):            # pass 2: L_eff row i, then A = I - scale L_eff
        p0 = count[i]
        p = p0 + 1
        indices[p0] = i
        slot[i] = p0
        diag = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            diag -= a[k]
            if j < nf:
                if slot[j] < p0:
                    slot[j] = p
                    indices[p] = j
                    p += 1
                data[slot[j]] += a[k]
            else:
                cb = -a[k] * g[j - nf]
                for q in range(start[j], start[j + 1]):
                    f = nbr[q]
                    if slot[f] < p0:
                        slot[f] = p
                        indices[p] = f
                        p += 1
                    data[slot[f]] += cb * w[q]
        data[p0] += diag
        for q in range(p0, count[i + 1]):
            data[q] *= -scale
        data[p0] += 1.0
    return count, indices, data


@nb.njit(cache=True, parallel=True, fastmath=FASTMATH)
def density_diffusion(nf, start, nbr, rx, ry, r, gx, gy, V, rho, grad_rho):
    """delta-SPH diffusion sum D_i = sum_j psi_ij . dW_ij V_j [MC2009], [AN2010].

    psi_ij = 2 (rho_j - rho_i) (r_j - r_i) / |r_ij|^2 - (<grad rho>_i + <grad rho>_j),
    <grad rho> the corrected gradient (eq. 4), which Antuono et al. 2010 use
    renormalised in the same way.  Boundary particles j >= nf take rho[j]
    (the wall values the caller puts there) and <grad rho>_i in place of theirs.
    With dW parallel to r_ij each pair adds nothing for a linear field, and
    psi_ji . dW_ji = -psi_ij . dW_ij, so sum_i V_i D_i = 0 over fluid-fluid pairs.
    The continuity equation gains + delta h c0 D_i.  Returns (nf,).
    """
    out = np.zeros(nf)
    for i in nb.prange(nf):
        gix = grad_rho[i, 0]
        giy = grad_rho[i, 1]
        ri = rho[i]
        s = 0.0
        for k in range(start[i], start[i + 1]):
            rr = r[k]
            inv2 = 1.0 / (rr * rr) if rr > 0.0 else 0.0
            j = nbr[k]
            if j < nf:
                gsx = gix + grad_rho[j, 0]
                gsy = giy + grad_rho[j, 1]
            else:
                gsx = 2.0 * gix
                gsy = 2.0 * giy
            c = -2.0 * (rho[j] - ri) * inv2          # r_j - r_i = -r_ij
            psx = c * rx[k] - gsx
            psy = c * ry[k] - gsy
            s += V[j] * (psx * gx[k] + psy * gy[k])
        out[i] = s
    return out
