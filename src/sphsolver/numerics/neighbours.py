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

from .kernel import wendland_w_f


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
def _candidates(x, y, nfluid, lo, hi, periodic, hs, cap):
    """Search pass: neighbours within hs (cells of size hs) into fixed-width buffers.

    Boundary-boundary pairs are skipped; the support radius and visibility are
    applied by :func:`_accept` and :func:`_fill`, every step.
    """
    n = x.size
    ncx, ncy, cell, cstart, order = _cells(x, y, lo, hi, hs)
    px = hi[0] - lo[0]
    py = hi[1] - lo[1]
    h2 = hs * hs
    cnt = np.zeros(n, np.int64)
    buf = np.empty((n, cap), np.int32)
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
                    if j == i or (i >= nfluid and j >= nfluid):
                        continue
                    rx, ry = _min_image(xi - x[j], yi - y[j], px, py, periodic)
                    # branch-free (the distance test fails at random)
                    buf[i, min(k, cap - 1)] = j
                    k += rx * rx + ry * ry < h2
        cnt[i] = k
    return cnt, buf


@nb.njit(cache=True, parallel=True)
def _accept(x, y, nfluid, bnx, bny, bdepth, lo, hi, periodic, h, tol, cnt, buf, acc, start):
    """Per particle, the candidates within h and visible into acc; CSR offsets."""
    n = x.size
    px = hi[0] - lo[0]
    py = hi[1] - lo[1]
    h2 = h * h
    for i in nb.prange(n):
        k = 0
        for m in range(cnt[i]):
            j = buf[i, m]
            rx, ry = _min_image(x[i] - x[j], y[i] - y[j], px, py, periodic)
            ok = rx * rx + ry * ry < h2
            if i >= nfluid or j >= nfluid:
                ok = ok and _visible(i, j, rx, ry, nfluid, bnx, bny, bdepth, tol)
            # branch-free: a distance test that fails at random would mispredict
            acc[i, k] = j
            k += ok
        start[i + 1] = k
    for i in range(n):
        start[i + 1] += start[i]


@nb.njit(cache=True, parallel=True)
def _fill(x, y, lo, hi, periodic, h, acc, start, jj, rxa, rya, ra, wa, gxa, gya):
    """CSR arrays: r_ij, |r_ij|, W_ij and grad_i W_ij of the accepted pairs.

    A second pass over the accepted pairs only: without the branch on the
    distance it runs at twice the speed of one pass that tests and fills.
    """
    n = x.size
    px = hi[0] - lo[0]
    py = hi[1] - lo[1]
    inv_h = 1.0 / h
    w0 = 7.0 / (math.pi * h * h)
    for i in nb.prange(n):
        q = start[i]
        for m in range(start[i + 1] - q):
            j = acc[i, m]
            rx, ry = _min_image(x[i] - x[j], y[i] - y[j], px, py, periodic)
            r = math.sqrt(rx * rx + ry * ry)
            w, f = wendland_w_f(r, inv_h, w0)
            jj[q] = j
            rxa[q] = rx
            rya[q] = ry
            ra[q] = r
            wa[q] = w
            gxa[q] = f * rx   # zero for coincident particles: no direction, no force
            gya[q] = f * ry
            q += 1


@nb.njit(cache=True)
def _max_displacement(x, y, xr, yr, lo, hi, periodic):
    px = hi[0] - lo[0]
    py = hi[1] - lo[1]
    d2 = 0.0
    for i in range(x.size):
        rx, ry = _min_image(x[i] - xr[i], y[i] - yr[i], px, py, periodic)
        d2 = max(d2, rx * rx + ry * ry)
    return math.sqrt(d2)


class NeighbourSearch:
    """Neighbour lists for a sequence of steps, with an optional Verlet skin.

    Candidates within h + skin are searched again only when some particle has
    moved more than skin / 2 since the last search (so no pair within h can be
    missed); every step filters them to the support radius and the visibility
    rule.  skin = 0 searches every step.
    """

    def __init__(self, h, lo, hi, periodic=(False, False), nfluid=None, skin=0.0, tol=None):
        self.h = float(h)
        self.skin = float(skin)
        self.lo = np.asarray(lo, np.float64)
        self.hi = np.asarray(hi, np.float64)
        self.per = np.array(periodic, np.bool_)
        # three cells at least along a periodic axis, or the -1/0/+1 cell
        # neighbours would repeat and list pairs twice
        ncell = np.floor((self.hi - self.lo) / (self.h + self.skin))
        if np.any(self.per & (ncell < 3)):
            raise ValueError("a periodic axis must be at least three support radii "
                             "(plus the Verlet skin) long")
        self.nfluid = nfluid
        self.tol = 0.2 * self.h if tol is None else float(tol)
        self.cap = 40
        self.searches = 0
        self._ref = None
        self._store = None
        self._acc = None

    def _search(self, x, y, nfluid):
        hs = self.h + self.skin
        while True:
            cnt, buf = _candidates(x, y, nfluid, self.lo, self.hi, self.per, hs, self.cap)
            kmax = int(cnt.max()) if x.size else 0
            if kmax <= self.cap:
                break
            self.cap = int(1.5 * kmax) + 1  # crowded particles: widen the buffer, redo
        self._cand = (cnt, buf)
        self._ref = (x.copy(), y.copy())
        self.searches += 1

    def state(self):
        """The Verlet candidates and the positions they were searched at (for checkpoints).

        A resumed run must filter the same candidates in the same order as an
        uninterrupted one, or its sums are taken in another order and differ
        in the last bits.
        """
        if self._ref is None:
            return {}
        cnt, buf = self._cand
        return {"search_cnt": cnt.copy(), "search_buf": buf.copy(),
                "search_ref_x": self._ref[0].copy(), "search_ref_y": self._ref[1].copy(),
                "search_cap": np.int64(self.cap)}

    def set_state(self, d):
        """Inverse of :meth:`state` (a checkpoint without it searches afresh)."""
        if "search_buf" not in d:
            self._ref = None
            return
        self._cand = (np.asarray(d["search_cnt"], np.int64).copy(),
                      np.ascontiguousarray(d["search_buf"], np.int32).copy())
        self._ref = (np.asarray(d["search_ref_x"], np.float64).copy(),
                     np.asarray(d["search_ref_y"], np.float64).copy())
        self.cap = int(d["search_cap"])

    def update(self, x, y, bnx=None, bny=None, bdepth=None):
        """Neighbour list for the current positions (fluid first, then boundary)."""
        x = np.ascontiguousarray(x, np.float64)
        y = np.ascontiguousarray(y, np.float64)
        n = x.size
        nfluid = n if self.nfluid is None else self.nfluid
        if bnx is None:
            bnx = bny = bdepth = np.zeros(n - nfluid)
        if (self._ref is None or self._ref[0].size != n or self.skin == 0.0
                or 2.0 * _max_displacement(x, y, *self._ref, self.lo, self.hi, self.per)
                > self.skin):
            self._search(x, y, nfluid)
        cnt, buf = self._cand
        if self._acc is None or self._acc.shape != buf.shape:
            self._acc = np.empty(buf.shape, np.int32)
        start = np.zeros(n + 1, np.int64)
        _accept(x, y, nfluid, np.asarray(bnx, np.float64), np.asarray(bny, np.float64),
                np.asarray(bdepth, np.float64), self.lo, self.hi, self.per, self.h, self.tol,
                cnt, buf, self._acc, start)
        m = int(start[-1])
        # reuse storage: fresh multi-MB arrays every step cost as much as the
        # search itself (page faults on first touch)
        if self._store is None or self._store[0].size < m:
            cap = int(1.2 * m) + 16
            self._store = (np.empty(cap, np.int32),) + tuple(np.empty(cap) for _ in range(6))
        _fill(x, y, self.lo, self.hi, self.per, self.h, self._acc, start, *self._store)
        return NeighbourList(start, *(a[:m] for a in self._store))


def build(x, y, h, lo, hi, periodic=(False, False), nfluid=None,
          bnx=None, bny=None, bdepth=None, tol=None):
    """Neighbour list of all particles within support radius h (a single search).

    x, y      : positions (fluid first, then boundary particles)
    lo, hi    : domain corners; cells span it, particles outside are put in the
                edge cells (periodic axes must hold wrapped positions)
    periodic  : per axis, minimum-image distances over the period hi - lo
    nfluid    : number of fluid particles (default: all are fluid)
    bnx, bny, bdepth : wall normal and depth of each boundary particle
    tol       : visibility tolerance (default h / 5)
    """
    return NeighbourSearch(h, lo, hi, periodic, nfluid, 0.0, tol).update(x, y, bnx, bny, bdepth)
