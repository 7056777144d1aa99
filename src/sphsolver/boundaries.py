"""Wall and ghost particle values (paper section 5, eqs. 35-38) [SSF2014].

Boundary particles (a wall row on the surface and two ghost rows behind it, as
in Lee et al. 2008 [LEE2008]) take their values from the fluid they see, by
Shepard interpolation over the visible fluid (the values at the boundary
particle's own position, in the manner of Adami, Hu & Adams 2012 [ADAMI2012],
so that corners and curved or moving walls need no special case):

* velocity, no-slip [SSF2014, eq. 36]: the fluid's deviation from the wall's rigid motion is
  extrapolated linearly through the wall surface,
      u_b = U(r_b) - (d_b / ybar) (u~ - U(rbar)),
  d_b the particle's depth, ybar the Shepard mean height of the visible fluid
  above the surface, rbar its mean position; the wall row (d_b = 0) carries
  the wall velocity exactly and a linear shear profile is continued exactly.
  The ratio is capped at EXTRAPOLATION_CAP for robustness (Morris et al. 1997
  [MFZ1997] cap it likewise).
* pressure, eq. 37 / 38 [SSF2014, eq. 37], [ADAMI2012]:
  p_b = sum_f [p_f + rho_f (g - a_b) . (r_b - r_f)] W / sum W,
  i.e. dp/dn = rho (g - a) . n (no normal acceleration of the fluid relative
  to the wall, the condition of [FM2012]), which is dp/dn = 0 for fixed walls,
  walls in uniform motion and thin blades rotating at constant omega.
* concentration, eq. 35 [SSF2014, eq. 35]: C_b = sum_f C_f W / sum W
  (insulated wall, dC/dn = 0).
A boundary particle that sees no fluid keeps U(r_b), p0 and C = 0; no fluid
sees it either (visibility is symmetric), so its values are never used.
"""

import numba as nb
import numpy as np

EXTRAPOLATION_CAP = 1.5


@nb.njit(cache=True, parallel=True)
def boundary_velocity(nf, start, nbr, rx, ry, w, bnx, bny, bdepth, ub, vb, omb, u, v):
    """Fill u[nf:], v[nf:] from the fluid (no-slip extrapolation) [LEE2008], [MFZ1997]."""
    nb_ = bnx.size
    for b in nb.prange(nb_):
        i = nf + b
        s = 0.0
        su = 0.0
        sv = 0.0
        sx = 0.0
        sy = 0.0
        sh = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            wk = w[k]
            s += wk
            su += u[j] * wk
            sv += v[j] * wk
            sx += rx[k] * wk          # r_b - r_f
            sy += ry[k] * wk
            sh += (-(rx[k] * bnx[b] + ry[k] * bny[b]) - bdepth[b]) * wk
        if s <= 0.0:
            u[i] = ub[b]
            v[i] = vb[b]
            continue
        ut = su / s
        vt = sv / s
        # rigid velocity at the mean fluid position rbar = r_b - (sx, sy)/s
        dxm = -sx / s
        dym = -sy / s
        ur = ub[b] - omb[b] * dym
        vr = vb[b] + omb[b] * dxm
        ybar = sh / s
        d = bdepth[b]
        if d <= 0.0:
            ratio = 0.0
        elif ybar > d / EXTRAPOLATION_CAP:
            ratio = d / ybar
        else:
            ratio = EXTRAPOLATION_CAP
        u[i] = ub[b] - ratio * (ut - ur)
        v[i] = vb[b] - ratio * (vt - vr)


@nb.njit(cache=True, parallel=True)
def velocity_coupling(nf, start, nbr, rx, ry, w, bnx, bny, bdepth):
    """g_b = ratio_b / sum_f W_bf of :func:`boundary_velocity`, per boundary particle.

    boundary_velocity is affine in the fluid velocities: u_b = c_b - g_b sum_f W_bf u_f,
    with c_b its value for fluid at rest; the implicit viscous step
    (sphsolver.viscous) uses g_b to put the no-slip walls into its matrix.
    """
    nb_ = bnx.size
    g = np.zeros(nb_)
    for b in nb.prange(nb_):
        i = nf + b
        s = 0.0
        sh = 0.0
        for k in range(start[i], start[i + 1]):
            wk = w[k]
            s += wk
            sh += (-(rx[k] * bnx[b] + ry[k] * bny[b]) - bdepth[b]) * wk
        if s <= 0.0:
            continue
        ybar = sh / s
        d = bdepth[b]
        if d <= 0.0:
            ratio = 0.0
        elif ybar > d / EXTRAPOLATION_CAP:
            ratio = d / ybar
        else:
            ratio = EXTRAPOLATION_CAP
        g[b] = ratio / s
    return g


@nb.njit(cache=True, parallel=True)
def boundary_pressure(nf, start, nbr, rx, ry, w, gax, gay, p, rho, p0):
    """Fill p[nf:] from the fluid: p_b = sum [p_f + rho_f (g - a_b).(r_b - r_f)] W / sum W.

    [SSF2014, eq. 37], [ADAMI2012]

    gax, gay: g - a_b per boundary particle.
    """
    nb_ = gax.size
    for b in nb.prange(nb_):
        i = nf + b
        s = 0.0
        sp = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            wk = w[k]
            s += wk
            sp += (p[j] + rho[j] * (gax[b] * rx[k] + gay[b] * ry[k])) * wk
        p[i] = sp / s if s > 0.0 else p0


@nb.njit(cache=True, parallel=True)
def boundary_scalar(nf, nb_, start, nbr, w, f):
    """Fill f[nf:] by Shepard interpolation of the fluid (zero normal gradient).

    [SSF2014, eq. 35]
    """
    for b in nb.prange(nb_):
        i = nf + b
        s = 0.0
        sf = 0.0
        for k in range(start[i], start[i + 1]):
            wk = w[k]
            s += wk
            sf += f[nbr[k]] * wk
        f[i] = sf / s if s > 0.0 else 0.0
