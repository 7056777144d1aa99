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

    __slots__ = ("start", "j", "rx", "ry", "r", "w", "gx", "gy", "_store")

    def __init__(self, start, j, rx, ry, r, w, gx, gy):
        self._store = None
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


@nb.njit(cache=True, inline="always")
def _neighbour_cell(c, d, nc, periodic):
    """Index of the cell c + d along one axis, or -1 outside a non-periodic axis."""
    cc = c + d
    if periodic:
        if cc < 0:
            cc += nc
        elif cc >= nc:
            cc -= nc
    elif cc < 0 or cc >= nc:
        return -1
    return cc


@nb.njit(cache=True, inline="always")
def _min_image(rx, ry, px, py, periodic):
    if periodic[0]:
        if rx > 0.5 * px:
            rx -= px
        elif rx < -0.5 * px:
            rx += px
    if periodic[1]:
        if ry > 0.5 * py:
            ry -= py
        elif ry < -0.5 * py:
            ry += py
    return rx, ry


@nb.njit(cache=True, inline="always")
def _visible(i, j, rx, ry, nfluid, bnx, bny, bdepth, tol):
    """Fluid-boundary visibility (see module docstring); boundary-boundary never."""
    if i < nfluid and j < nfluid:
        return True
    if i >= nfluid and j >= nfluid:
        return False
    if i >= nfluid:
        b = i - nfluid
        height = -(rx * bnx[b] + ry * bny[b]) - bdepth[b]
    else:
        b = j - nfluid
        height = rx * bnx[b] + ry * bny[b] - bdepth[b]
    return height > -tol


@nb.njit(cache=True, parallel=True)
def _candidates(x, y, nfluid, bnx, bny, bdepth, lo, hi, periodic, h, tol, cap):
    """One search pass: up to cap neighbours per particle into fixed-width buffers."""
    n = x.size
    ncx, ncy, cell, cstart, order = _cells(x, y, lo, hi, h)
    px = hi[0] - lo[0]
    py = hi[1] - lo[1]
    h2 = h * h
    cnt = np.zeros(n, np.int64)
    buf = np.empty((n, cap), np.int64)
    for i in nb.prange(n):
        cx = cell[i] % ncx
        cy = cell[i] // ncx
        xi = x[i]
        yi = y[i]
        k = 0
        for dy in range(-1, 2):
            cyy = _neighbour_cell(cy, dy, ncy, periodic[1])
            if cyy < 0:
                continue
            for dx in range(-1, 2):
                cxx = _neighbour_cell(cx, dx, ncx, periodic[0])
                if cxx < 0:
                    continue
                c = cyy * ncx + cxx
                for m in range(cstart[c], cstart[c + 1]):
                    j = order[m]
                    if j == i:
                        continue
                    rx, ry = _min_image(xi - x[j], yi - y[j], px, py, periodic)
                    if rx * rx + ry * ry >= h2:
                        continue
                    if not _visible(i, j, rx, ry, nfluid, bnx, bny, bdepth, tol):
                        continue
                    if k < cap:
                        buf[i, k] = j
                    k += 1
        cnt[i] = k
    return cnt, buf


@nb.njit(cache=True, parallel=True)
def _compact(x, y, lo, hi, periodic, h, cnt, buf, start, jj, rxa, rya, ra, wa, gxa, gya):
    """Fill the CSR arrays (r_ij, |r_ij|, W_ij, grad_i W_ij) from the candidate buffers."""
    n = x.size
    px = hi[0] - lo[0]
    py = hi[1] - lo[1]
    for i in nb.prange(n):
        s0 = start[i]
        for k in range(cnt[i]):
            j = buf[i, k]
            rx, ry = _min_image(x[i] - x[j], y[i] - y[j], px, py, periodic)
            r = math.sqrt(rx * rx + ry * ry)
            q = s0 + k
            jj[q] = j
            rxa[q] = rx
            rya[q] = ry
            ra[q] = r
            wa[q] = wendland_w(r, h)
            if r > 0.0:
                dw = wendland_dwdr(r, h) / r
                gxa[q] = dw * rx
                gya[q] = dw * ry
            else:  # coincident particles: no direction, no force
                gxa[q] = 0.0
                gya[q] = 0.0


def build(x, y, h, lo, hi, periodic=(False, False), nfluid=None,
          bnx=None, bny=None, bdepth=None, tol=None, reuse=None):
    """Build the neighbour list of all particles within support radius h.

    x, y      : positions (fluid first, then boundary particles)
    lo, hi    : domain corners; cells span it, particles outside are put in the
                edge cells (periodic axes must hold wrapped positions)
    periodic  : per axis, minimum-image distances over the period hi - lo
    nfluid    : number of fluid particles (default: all are fluid)
    bnx, bny, bdepth : wall normal and depth of each boundary particle
    tol       : visibility tolerance (default h / 5)
    reuse     : a previous NeighbourList whose storage may be overwritten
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
    if np.any(per & ((hi - lo) < 3.0 * h)):
        raise ValueError("a periodic axis must be at least three support radii long")
    args = (np.asarray(bnx, np.float64), np.asarray(bny, np.float64),
            np.asarray(bdepth, np.float64), lo, hi, per, float(h), float(tol))
    cap = _CAP[0]
    while True:
        cnt, buf = _candidates(x, y, nfluid, *args, cap)
        kmax = int(cnt.max()) if n else 0
        if kmax <= cap:
            break
        cap = _CAP[0] = int(1.5 * kmax) + 1  # crowded particles: widen the buffer, redo
    start = np.zeros(n + 1, np.int64)
    np.cumsum(cnt, out=start[1:])
    m = int(start[-1])
    # reuse the previous step's arrays: fresh multi-MB allocations each step cost
    # as much as the search itself (page faults on first touch)
    arrays = _workspace(reuse, m)
    _compact(x, y, lo, hi, per, float(h), cnt, buf, start, *arrays)
    nl = NeighbourList(start, *(a[:m] for a in arrays))
    nl._store = arrays
    return nl


_CAP = [40]  # neighbour buffer width; grows on demand and stays grown


def _workspace(reuse, m):
    if reuse is not None and reuse._store is not None and reuse._store[0].size >= m:
        return reuse._store
    m = int(1.2 * m) + 16
    return (np.empty(m, np.int64),) + tuple(np.empty(m) for _ in range(6))
