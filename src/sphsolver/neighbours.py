"""Cell-linked-list neighbour search producing one neighbour list per step.

The list is stored in CSR form: the neighbours of particle i are entries
``start[i]:start[i+1]`` of the arrays ``j, rx, ry, r, w, gx, gy`` where
``r_ij = r_i - r_j`` (minimum image on periodic axes), ``w = W_ij`` and
``(gx, gy) = grad_i W_ij``.  Every operator of a step gathers from this list, so
kernel values and gradients are evaluated once per step.

Each particle owns its full row (i sees j and j sees i), which makes every
operator a race-free gather that runs in parallel with a fixed summation order:
results do not depend on the number of threads.

Particles are ordered fluid first (indices < nfluid), then boundary particles.
Rows are built for fluid particles (all fluid neighbours plus the boundary
particles they can see) and for boundary particles (the fluid they can see);
boundary-boundary pairs are never needed.  A boundary particle b carries the
unit normal n_b of its wall (pointing into the fluid) and its depth d_b behind
the wall surface; fluid particle f sees b only if f lies in front of b's wall,
    (r_f - r_b) . n_b - d_b > -tol,
so that fluid on one face of a thin blade never interacts with the ghost
particles of the opposite face (paper section 5).
"""

import math

import numba as nb
import numpy as np

from .kernel import wendland_dwdr, wendland_w


class NeighbourList:
    """CSR neighbour list of one step (arrays only; built by :func:`build`)."""

    __slots__ = ("start", "j", "rx", "ry", "r", "w", "gx", "gy")

    def __init__(self, start, j, rx, ry, r, w, gx, gy):
        self.start, self.j = start, j
        self.rx, self.ry, self.r = rx, ry, r
        self.w, self.gx, self.gy = w, gx, gy

    @property
    def n_entries(self):
        return self.j.size


@nb.njit(cache=True)
def _cells(x, y, lo, hi, h):
    n = x.size
    ncx = max(1, int(math.floor((hi[0] - lo[0]) / h)))
    ncy = max(1, int(math.floor((hi[1] - lo[1]) / h)))
    csx = (hi[0] - lo[0]) / ncx
    csy = (hi[1] - lo[1]) / ncy
    cell = np.empty(n, np.int64)
    for i in range(n):
        cx = int(math.floor((x[i] - lo[0]) / csx))
        cy = int(math.floor((y[i] - lo[1]) / csy))
        cx = min(max(cx, 0), ncx - 1)
        cy = min(max(cy, 0), ncy - 1)
        cell[i] = cy * ncx + cx
    ncell = ncx * ncy
    count = np.zeros(ncell + 1, np.int64)
    for i in range(n):
        count[cell[i] + 1] += 1
    for c in range(ncell):
        count[c + 1] += count[c]
    fill = count[:-1].copy()
    order = np.empty(n, np.int64)
    for i in range(n):  # stable counting sort: deterministic order in a cell
        order[fill[cell[i]]] = i
        fill[cell[i]] += 1
    return ncx, ncy, cell, count, order


@nb.njit(cache=True)
def _axis_offsets(c, nc, periodic):
    """Neighbour cell indices along one axis (unique, wrapped if periodic)."""
    out = np.empty(3, np.int64)
    k = 0
    for d in (-1, 0, 1):
        cc = c + d
        if periodic:
            cc = cc % nc
        elif cc < 0 or cc >= nc:
            continue
        dup = False
        for m in range(k):
            if out[m] == cc:
                dup = True
        if not dup:
            out[k] = cc
            k += 1
    return out[:k]


@nb.njit(cache=True, inline="always")
def _pair(i, j, x, y, nfluid, bnx, bny, bdepth, period, periodic, h, tol):
    """Return (ok, rx, ry, r) for the ordered pair (i, j)."""
    if i == j:
        return False, 0.0, 0.0, 0.0
    if i >= nfluid and j >= nfluid:
        return False, 0.0, 0.0, 0.0
    rx = x[i] - x[j]
    ry = y[i] - y[j]
    if periodic[0]:
        rx -= period[0] * round(rx / period[0])
    if periodic[1]:
        ry -= period[1] * round(ry / period[1])
    r2 = rx * rx + ry * ry
    if r2 >= h * h:
        return False, 0.0, 0.0, 0.0
    if i >= nfluid or j >= nfluid:
        # visibility of the boundary particle b from the fluid particle f
        if i >= nfluid:
            b = i - nfluid
            height = -(rx * bnx[b] + ry * bny[b]) - bdepth[b]
        else:
            b = j - nfluid
            height = rx * bnx[b] + ry * bny[b] - bdepth[b]
        if height <= -tol:
            return False, 0.0, 0.0, 0.0
    return True, rx, ry, math.sqrt(r2)


@nb.njit(cache=True, parallel=True)
def _build(x, y, nfluid, bnx, bny, bdepth, lo, hi, periodic, h, tol):
    n = x.size
    ncx, ncy, cell, cstart, order = _cells(x, y, lo, hi, h)
    period = hi - lo
    counts = np.zeros(n + 1, np.int64)
    for i in nb.prange(n):
        cx = cell[i] % ncx
        cy = cell[i] // ncx
        ox = _axis_offsets(cx, ncx, periodic[0])
        oy = _axis_offsets(cy, ncy, periodic[1])
        k = 0
        for a in range(oy.size):
            for b in range(ox.size):
                c = oy[a] * ncx + ox[b]
                for m in range(cstart[c], cstart[c + 1]):
                    ok, _, _, _ = _pair(i, order[m], x, y, nfluid, bnx, bny, bdepth,
                                        period, periodic, h, tol)
                    if ok:
                        k += 1
        counts[i + 1] = k
    for i in range(n):
        counts[i + 1] += counts[i]
    m_tot = counts[n]
    jj = np.empty(m_tot, np.int64)
    rxa = np.empty(m_tot)
    rya = np.empty(m_tot)
    ra = np.empty(m_tot)
    wa = np.empty(m_tot)
    gxa = np.empty(m_tot)
    gya = np.empty(m_tot)
    for i in nb.prange(n):
        cx = cell[i] % ncx
        cy = cell[i] // ncx
        ox = _axis_offsets(cx, ncx, periodic[0])
        oy = _axis_offsets(cy, ncy, periodic[1])
        k = counts[i]
        for a in range(oy.size):
            for b in range(ox.size):
                c = oy[a] * ncx + ox[b]
                for m in range(cstart[c], cstart[c + 1]):
                    j = order[m]
                    ok, rx, ry, r = _pair(i, j, x, y, nfluid, bnx, bny, bdepth,
                                          period, periodic, h, tol)
                    if ok:
                        jj[k] = j
                        rxa[k] = rx
                        rya[k] = ry
                        ra[k] = r
                        wa[k] = wendland_w(r, h)
                        dw = wendland_dwdr(r, h)
                        if r > 0.0:
                            gxa[k] = dw * rx / r
                            gya[k] = dw * ry / r
                        else:  # coincident particles: no direction, no force
                            gxa[k] = 0.0
                            gya[k] = 0.0
                        k += 1
    return counts, jj, rxa, rya, ra, wa, gxa, gya


def build(x, y, h, lo, hi, periodic=(False, False), nfluid=None,
          bnx=None, bny=None, bdepth=None, tol=None):
    """Build the neighbour list of all particles within support radius h.

    x, y      : positions (fluid first, then boundary particles)
    lo, hi    : domain corners; cells span it, particles outside are put in the
                edge cells (periodic axes must hold wrapped positions)
    periodic  : per axis, minimum-image distances over the period hi - lo
    nfluid    : number of fluid particles (default: all are fluid)
    bnx, bny, bdepth : wall normal and depth of each boundary particle
    tol       : visibility tolerance (default h / 5)
    """
    x = np.ascontiguousarray(x, np.float64)
    y = np.ascontiguousarray(y, np.float64)
    n = x.size
    if nfluid is None:
        nfluid = n
    nb_ = n - nfluid
    if bnx is None:
        bnx = np.zeros(nb_)
        bny = np.zeros(nb_)
        bdepth = np.zeros(nb_)
    if tol is None:
        tol = 0.2 * h
    lo = np.asarray(lo, np.float64)
    hi = np.asarray(hi, np.float64)
    per = np.array(periodic, np.bool_)
    if np.any(per & ((hi - lo) < 2.0 * h)):
        raise ValueError("a periodic axis must be at least two support radii long")
    out = _build(x, y, nfluid, np.asarray(bnx, np.float64), np.asarray(bny, np.float64),
                 np.asarray(bdepth, np.float64), lo, hi, per, float(h), float(tol))
    return NeighbourList(*out)
