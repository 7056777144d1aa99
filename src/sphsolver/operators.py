"""Corrected SPH operators over the CSR neighbour list (paper eqs. 4-9).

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

# relative determinant below which a correction matrix counts as singular
SINGULAR_TOL = 1e-6


@nb.njit(cache=True, parallel=True)
def correction_tensors(nf, start, nbr, rx, ry, r, gx, gy, V):
    """Bonet-Lok matrix B (eq. 6) and Fatehi-Manzari Laplacian tensor B^ (eq. 9).

    B_i  = -[ sum_j V_j r_ij (x) dW_ij ]^-1, so that the corrected gradient
           (eq. 4) is exact for linear fields.
    B^_i is the symmetric tensor that makes eq. 8 exact for quadratic fields:
        B^_ab F_abcd = -delta_cd,
        F_abcd = sum V r e_a dW_b e_c e_d + (sum V e_a dW_b e_k) B_kl (sum V r_c r_d dW_l).
    (Derived by inserting a quadratic into eq. 8 with the corrected gradient;
    equivalent to paper eq. 9 up to the index naming.)
    Returns B as (nf, 4) = [B11, B12, B21, B22] and B^ as (nf, 3) = [B11, B12, B22].
    """
    B = np.empty((nf, 4))
    Bh = np.empty((nf, 3))
    for i in nb.prange(nf):
        m11 = m12 = m21 = m22 = 0.0
        # A_ab,k = sum V e_a dW_b e_k  stored for (a, b) in 11,12,21,22 and k
        A = np.zeros((4, 2))
        # C_cd,l = sum V r_c r_d dW_l for cd in 11,12,22
        Cm = np.zeros((3, 2))
        # G_ab,cd = sum V r e_a dW_b e_c e_d
        G = np.zeros((4, 3))
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            vj = V[j]
            x_ = rx[k]
            y_ = ry[k]
            rr = r[k]
            if rr <= 0.0:
                continue
            inv = 1.0 / rr
            ex = x_ * inv
            ey = y_ * inv
            wx = vj * gx[k]
            wy = vj * gy[k]
            m11 += x_ * wx
            m12 += x_ * wy
            m21 += y_ * wx
            m22 += y_ * wy
            e = (ex, ey)
            w = (wx, wy)
            ee = (ex * ex, ex * ey, ey * ey)
            rrr = (x_ * x_, x_ * y_, y_ * y_)
            for a in range(2):
                for b in range(2):
                    ab = 2 * a + b
                    eadb = e[a] * w[b]
                    A[ab, 0] += eadb * ex
                    A[ab, 1] += eadb * ey
                    for cd in range(3):
                        G[ab, cd] += rr * eadb * ee[cd]
            for cd in range(3):
                Cm[cd, 0] += rrr[cd] * wx
                Cm[cd, 1] += rrr[cd] * wy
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
        B[i, 0] = b11
        B[i, 1] = b12
        B[i, 2] = b21
        B[i, 3] = b22
        # F_ab,cd = G_ab,cd + A_ab,k B_kl C_cd,l
        F = np.empty((4, 3))
        for ab in range(4):
            for cd in range(3):
                s = G[ab, cd]
                s += A[ab, 0] * (b11 * Cm[cd, 0] + b12 * Cm[cd, 1])
                s += A[ab, 1] * (b21 * Cm[cd, 0] + b22 * Cm[cd, 1])
                F[ab, cd] = s
        # unknowns (Bh11, Bh12, Bh22): row cd, columns F_11, F_12 + F_21, F_22
        a11 = F[0, 0]; a12 = F[1, 0] + F[2, 0]; a13 = F[3, 0]
        a21 = F[0, 1]; a22 = F[1, 1] + F[2, 1]; a23 = F[3, 1]
        a31 = F[0, 2]; a32 = F[1, 2] + F[2, 2]; a33 = F[3, 2]
        d3 = (a11 * (a22 * a33 - a23 * a32) - a12 * (a21 * a33 - a23 * a31)
              + a13 * (a21 * a32 - a22 * a31))
        sc3 = (abs(a11) + abs(a22) + abs(a33)) / 3.0
        if sc3 > 0.0 and abs(d3) > SINGULAR_TOL * sc3 * sc3 * sc3:
            # Cramer's rule, right side (-1, 0, -1)
            r1, r2, r3 = -1.0, 0.0, -1.0
            x1 = (r1 * (a22 * a33 - a23 * a32) - a12 * (r2 * a33 - a23 * r3)
                  + a13 * (r2 * a32 - a22 * r3)) / d3
            x2 = (a11 * (r2 * a33 - a23 * r3) - r1 * (a21 * a33 - a23 * a31)
                  + a13 * (a21 * r3 - r2 * a31)) / d3
            x3 = (a11 * (a22 * r3 - r2 * a32) - a12 * (a21 * r3 - r2 * a31)
                  + r1 * (a21 * a32 - a22 * a31)) / d3
            Bh[i, 0] = x1
            Bh[i, 1] = x2
            Bh[i, 2] = x3
        else:
            Bh[i, 0] = 1.0
            Bh[i, 1] = 0.0
            Bh[i, 2] = 1.0
    return B, Bh


@nb.njit(cache=True, parallel=True)
def gradient(nf, start, nbr, gx, gy, V, B, f):
    """Corrected gradient (eq. 4) of each row of f (shape (nfield, n)).

    grad f_i = sum_j V_j (f_j - f_i) B_i . dW_ij.  Returns (nfield, nf, 2).
    Pass B = identity rows for the uncorrected form.
    """
    nfield = f.shape[0]
    out = np.zeros((nfield, nf, 2))
    for i in nb.prange(nf):
        # field loop inside the neighbour loop: each neighbour's data is loaded
        # once for all fields (measured 1.4x faster for four fields)
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            vj = V[j]
            for q in range(nfield):
                df = vj * (f[q, j] - f[q, i])
                out[q, i, 0] += df * gx[k]
                out[q, i, 1] += df * gy[k]
        b11 = B[i, 0]; b12 = B[i, 1]; b21 = B[i, 2]; b22 = B[i, 3]
        for q in range(nfield):
            sx = out[q, i, 0]
            sy = out[q, i, 1]
            out[q, i, 0] = b11 * sx + b12 * sy
            out[q, i, 1] = b21 * sx + b22 * sy
    return out


@nb.njit(cache=True, parallel=True)
def divergence(nf, start, nbr, gx, gy, V, B, u, v):
    """Corrected divergence (eq. 5): div F_i = sum_j V_j (F_j - F_i) . (B_i . dW_ij)."""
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


@nb.njit(cache=True, parallel=True)
def laplacian(nf, start, nbr, rx, ry, r, gx, gy, V, Bh, f, grad):
    """Fatehi-Manzari Laplacian (eq. 8) of each row of f, given its corrected gradient.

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


@nb.njit(cache=True, parallel=True)
def laplacian_conservative(nf, start, nbr, rx, ry, r, gx, gy, m, rho, f):
    """Pairwise antisymmetric Laplacian over fluid-fluid pairs (insulated walls).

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
    """B rows for the uncorrected gradient."""
    B = np.zeros((nf, 4))
    B[:, 0] = 1.0
    B[:, 3] = 1.0
    return B
