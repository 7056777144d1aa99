"""Cell-linked-list neighbour list vs a brute-force O(N^2) search.

The reference below is written independently of ``sphsolver.numerics.neighbours``:
minimum-image distances are taken as the shortest of the three images
(k = -1, 0, 1 periods) instead of ``round``; the kernel is evaluated with numpy.
Rules (module docstring of neighbours.py): pairs i != j with |r_ij| < h, no
boundary-boundary pairs, and a fluid-boundary pair (f, b) only if
(r_f - r_b) . n_b - d_b > -tol (default tol = h / 5).

Values are compared to 1e-14 of their natural scale: h for rx, ry, r;
W0 = 7 / (pi h^2) for w; W0 / h for gx, gy.
"""

import numba
import numpy as np
import pytest

from sphsolver.numerics import neighbours


# ---------------------------------------------------------------- reference
def w_np(r, h):
    q = r / h
    t = np.clip(1.0 - q, 0.0, None)
    return 7.0 / (np.pi * h * h) * t ** 4 * (4.0 * q + 1.0)


def dw_np(r, h):
    q = r / h
    t = np.clip(1.0 - q, 0.0, None)
    return -20.0 * 7.0 / (np.pi * h * h) * q * t ** 3 / h


def min_image(d, period):
    cands = np.stack([d - period, d, d + period])
    k = np.argmin(np.abs(cands), axis=0)
    return np.take_along_axis(cands, k[None], axis=0)[0]


def brute_force(x, y, h, lo, hi, periodic=(False, False), nfluid=None,
                bnx=None, bny=None, bdepth=None, tol=None):
    n = x.size
    nfluid = n if nfluid is None else nfluid
    tol = 0.2 * h if tol is None else tol
    rx = x[:, None] - x[None, :]
    ry = y[:, None] - y[None, :]
    if periodic[0]:
        rx = min_image(rx, hi[0] - lo[0])
    if periodic[1]:
        ry = min_image(ry, hi[1] - lo[1])
    r2 = rx * rx + ry * ry
    ok = r2 < h * h
    np.fill_diagonal(ok, False)
    isb = np.arange(n) >= nfluid
    ok &= ~(isb[:, None] & isb[None, :])
    if nfluid < n:
        nx_ = np.zeros(n)
        ny_ = np.zeros(n)
        d_ = np.zeros(n)
        nx_[nfluid:], ny_[nfluid:], d_[nfluid:] = bnx, bny, bdepth
        # i fluid, j boundary: r_f - r_b = r_ij
        h_fb = rx * nx_[None, :] + ry * ny_[None, :] - d_[None, :]
        # i boundary, j fluid: r_f - r_b = -r_ij
        h_bf = -(rx * nx_[:, None] + ry * ny_[:, None]) - d_[:, None]
        fb = ~isb[:, None] & isb[None, :]
        bf = isb[:, None] & ~isb[None, :]
        ok &= ~(fb & ~(h_fb > -tol))
        ok &= ~(bf & ~(h_bf > -tol))
    i, j = np.nonzero(ok)  # sorted by (i, j)
    rxk, ryk = rx[i, j], ry[i, j]
    r = np.sqrt(rxk * rxk + ryk * ryk)
    w = w_np(r, h)
    dw = dw_np(r, h)
    with np.errstate(invalid="ignore", divide="ignore"):
        gx = np.where(r > 0, dw * rxk / r, 0.0)
        gy = np.where(r > 0, dw * ryk / r, 0.0)
    return dict(i=i, j=j, rx=rxk, ry=ryk, r=r, w=w, gx=gx, gy=gy)


def flatten(nl, n):
    """CSR list as (i, j)-sorted arrays, after checking its structure."""
    assert nl.start.shape == (n + 1,)
    assert nl.start[0] == 0 and nl.start[-1] == nl.j.size
    assert np.all(np.diff(nl.start) >= 0)
    i = np.repeat(np.arange(n), np.diff(nl.start))
    order = np.lexsort((nl.j, i))
    out = dict(i=i[order], j=nl.j[order])
    for name in ("rx", "ry", "r", "w", "gx", "gy"):
        out[name] = getattr(nl, name)[order]
    return out


def check_against_brute_force(x, y, h, lo, hi, periodic=(False, False), nfluid=None,
                              bnx=None, bny=None, bdepth=None, tol=None, min_pairs=1):
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    n = x.size
    nl = neighbours.build(x, y, h, lo, hi, periodic, nfluid, bnx, bny, bdepth, tol)
    got = flatten(nl, n)
    ref = brute_force(x, y, h, np.asarray(lo, float), np.asarray(hi, float), periodic,
                      nfluid, bnx, bny, bdepth, tol)
    # same pair set
    assert got["i"].size == ref["i"].size, (got["i"].size, ref["i"].size)
    np.testing.assert_array_equal(got["i"], ref["i"])
    np.testing.assert_array_equal(got["j"], ref["j"])
    assert got["i"].size >= min_pairs
    # each row lists each neighbour once
    key = got["i"] * n + got["j"]
    assert np.unique(key).size == key.size
    # same values
    w0 = 7.0 / (np.pi * h * h)
    for name, scale in (("rx", h), ("ry", h), ("r", h), ("w", w0), ("gx", w0 / h), ("gy", w0 / h)):
        err = np.abs(got[name] - ref[name]).max(initial=0.0)
        assert err <= 1e-14 * scale, (name, err / scale)
    check_symmetry(got, n)
    return nl, got


def check_symmetry(got, n):
    """j in row i iff i in row j, with r_ji = -r_ij, w_ji = w_ij, grad_j W_ji = -grad_i W_ij."""
    key = got["i"] * n + got["j"]
    tkey = got["j"] * n + got["i"]
    order = np.argsort(key)
    pos = np.searchsorted(key[order], tkey)
    assert np.all(pos < key.size)
    partner = order[pos]
    np.testing.assert_array_equal(key[partner], tkey)
    assert np.all(got["rx"][partner] == -got["rx"])
    assert np.all(got["ry"][partner] == -got["ry"])
    assert np.all(got["r"][partner] == got["r"])
    assert np.all(got["w"][partner] == got["w"])
    assert np.all(got["gx"][partner] == -got["gx"])
    assert np.all(got["gy"][partner] == -got["gy"])


# ---------------------------------------------------------------- random sets
@pytest.mark.parametrize("seed", [0, 1, 2, 3])
@pytest.mark.parametrize("lo,hi,n,h", [
    ((0.0, 0.0), (1.0, 1.0), 1000, 0.08),       # aspect 1
    ((-0.3, 2.0), (0.7, 3.0), 800, 0.09),       # aspect 1, offset domain
    ((0.0, 0.0), (10.0, 1.0), 1000, 0.25),      # aspect 10
    ((0.0, 0.0), (1.0, 0.05), 800, 0.02),       # aspect 0.05, two cell rows
    ((0.0, 0.0), (1.0, 0.05), 400, 0.08),       # aspect 0.05, h > height: one cell row
    ((0.0, 0.0), (0.05, 1.0), 400, 0.02),       # aspect 20 (tall), two cell columns
])
def test_random_matches_brute_force(seed, lo, hi, n, h):
    rng = np.random.default_rng(seed)
    x = rng.uniform(lo[0], hi[0], n)
    y = rng.uniform(lo[1], hi[1], n)
    nl, got = check_against_brute_force(x, y, h, lo, hi, min_pairs=5 * n)
    assert nl.start[-1] == got["i"].size  # the CSR holds every brute-force pair once


@pytest.mark.parametrize("seed", [0, 1])
def test_particles_outside_domain_go_to_edge_cells(seed):
    rng = np.random.default_rng(seed)
    h = 0.1
    x = rng.uniform(-0.5, 1.5, 1200)
    y = rng.uniform(-0.3, 1.3, 1200)
    nl, got = check_against_brute_force(x, y, h, (0.0, 0.0), (1.0, 1.0), min_pairs=5000)
    assert nl.start[-1] == got["i"].size  # particles outside the box are not lost


# ---------------------------------------------------------------- lattices on cell edges
@pytest.mark.parametrize("sub", [1, 2, 3, 4])
@pytest.mark.parametrize("lo,hi,h", [
    ((0.0, 0.0), (1.0, 1.0), 0.125),     # cell size exactly h (binary)
    ((0.0, 0.0), (1.0, 1.0), 0.1),       # cell size 0.1 (not exact in binary)
    ((-0.35, 0.2), (0.65, 0.7), 0.1),    # offset domain, 10 x 5 cells
    ((0.0, 0.0), (1.0, 1.0), 0.117),     # cell size 1/8 > h
])
def test_lattice_on_cell_edges(sub, lo, hi, h):
    """Lattice x = lo + k cs / sub: with sub = 1 every particle sits on a cell edge
    (spacing = cell size >= h: no pairs except where rounding puts two lattice
    points a few ulps closer than h); sub > 1 puts every sub-th particle on an
    edge, with pairs at r = h (up to rounding)."""
    ncx = int(np.floor((hi[0] - lo[0]) / h))
    ncy = int(np.floor((hi[1] - lo[1]) / h))
    csx = (hi[0] - lo[0]) / ncx
    csy = (hi[1] - lo[1]) / ncy
    gx = lo[0] + np.arange(ncx * sub + 1) * (csx / sub)
    gy = lo[1] + np.arange(ncy * sub + 1) * (csy / sub)
    X, Y = np.meshgrid(gx, gy, indexing="ij")
    nl, got = check_against_brute_force(X.ravel(), Y.ravel(), h, lo, hi, min_pairs=0)
    if sub == 1:
        assert np.all(got["r"] > h * (1.0 - 1e-14))
        if h == 0.125:  # binary: lattice exact, no pair at all
            assert nl.n_entries == 0
    else:
        assert nl.n_entries > X.size


def test_single_particle():
    nl, got = check_against_brute_force([0.3], [0.4], 0.1, (0, 0), (1, 1), min_pairs=0)
    assert nl.n_entries == 0
    np.testing.assert_array_equal(nl.start, [0, 0])


def test_particle_without_neighbours():
    rng = np.random.default_rng(5)
    x = np.concatenate([rng.uniform(0.0, 0.4, 300), [0.9]])
    y = np.concatenate([rng.uniform(0.0, 0.4, 300), [0.9]])
    nl, got = check_against_brute_force(x, y, 0.08, (0, 0), (1, 1), min_pairs=1000)
    lone = 300
    assert nl.start[lone + 1] - nl.start[lone] == 0
    assert lone not in set(nl.j.tolist())


def test_coincident_particles_have_zero_gradient():
    x = np.array([0.5, 0.5, 0.52])
    y = np.array([0.5, 0.5, 0.5])
    nl, got = check_against_brute_force(x, y, 0.1, (0, 0), (1, 1), min_pairs=6)
    zero = got["r"] == 0.0
    assert zero.sum() == 2
    assert np.all(got["gx"][zero] == 0.0) and np.all(got["gy"][zero] == 0.0)
    assert np.all(np.isfinite(got["gx"])) and np.all(np.isfinite(got["gy"]))


# ---------------------------------------------------------------- periodic
@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("periodic", [(True, False), (False, True), (True, True)])
@pytest.mark.parametrize("lo,hi,n,h", [
    ((0.0, 0.0), (1.0, 1.0), 1000, 0.08),
    ((-1.0, 0.5), (9.0, 1.5), 1000, 0.25),      # aspect 10
    ((0.0, 0.0), (1.0, 0.05), 600, 0.0125),     # aspect 0.05, height = 4 h
    ((0.0, 0.0), (0.25, 0.3), 300, 0.08),       # 3 x 3 cells: smallest periodic grid
    ((0.0, 0.0), (0.375, 0.5), 300, 0.125),     # period exactly 3 h and 4 h (binary)
])
def test_periodic_matches_minimum_image(seed, periodic, lo, hi, n, h):
    rng = np.random.default_rng(seed)
    x = rng.uniform(lo[0], hi[0], n)
    y = rng.uniform(lo[1], hi[1], n)
    # include particles exactly on lo (allowed wrapped coordinates are [lo, hi))
    x[:3] = lo[0]
    y[3:6] = lo[1]
    nl, got = check_against_brute_force(x, y, h, lo, hi, periodic, min_pairs=3 * n)
    # pairs across the periodic seam exist and use the minimum image
    for ax, name, period in ((0, "rx", hi[0] - lo[0]), (1, "ry", hi[1] - lo[1])):
        direct = (x if ax == 0 else y)[got["i"]] - (x if ax == 0 else y)[got["j"]]
        if periodic[ax]:
            assert np.any(np.abs(direct) > 0.5 * period)
            assert np.all(np.abs(got[name]) <= 0.5 * period)
        else:
            assert np.all(got[name] == direct)


def test_short_periodic_axis_is_refused():
    """The build refuses periodic axes shorter than 3 h (2 h in the first version)."""
    x = np.array([0.1, 0.2])
    y = np.array([0.1, 0.1])
    with pytest.raises(ValueError):
        neighbours.build(x, y, 0.3, (0, 0), (0.5, 1.0), (True, False))
    with pytest.raises(ValueError):
        neighbours.build(x, y, 0.3, (0, 0), (1.0, 0.5), (False, True))


def test_periodic_axis_of_exactly_three_h_is_refused():
    """L = 3.0 * h rounds to floor(L / h) = 2 cells: with fewer than three cells the
    periodic -1/0/+1 cell loop would visit a cell twice and list pairs twice, so the
    search refuses such an axis instead."""
    h = 0.05056378869683274
    L = 3.0 * h  # L / h == 2.9999999999999996 in floating point
    rng = np.random.default_rng(0)
    x = rng.uniform(0.0, L, 60)
    y = rng.uniform(0.0, 1.0, 60)
    with pytest.raises(ValueError, match="three support radii"):
        neighbours.build(x, y, h, (0.0, 0.0), (L, 1.0), (True, False))
    # one ulp longer: three cells, and the list matches the brute force
    L3 = np.nextafter(3.0 * h, 1.0) * (1 + 1e-12)
    check_against_brute_force(x * L3 / L, y, h, (0.0, 0.0), (L3, 1.0), (True, False))


# ---------------------------------------------------------------- boundary particles
def walls_and_blade(dx, h, seed):
    """Fluid in [0, 1]^2 around a thin horizontal blade at y = 0.5, x in [0.3, 0.7];
    wall rows at depth 0, dx, 2 dx behind the four box walls (normals into the box)
    and on both faces of the blade (normals away from the blade)."""
    rng = np.random.default_rng(seed)
    # fluid: jittered lattice, keep >= dx/2 from walls and from the blade surfaces
    g = np.arange(0.5 * dx, 1.0, dx)
    X, Y = np.meshgrid(g, g, indexing="ij")
    fx = X.ravel() + rng.uniform(-0.3, 0.3, X.size) * dx
    fy = Y.ravel() + rng.uniform(-0.3, 0.3, X.size) * dx
    gap = 0.25 * dx  # half thickness of the particle-free blade interior
    keep = ~((fx > 0.3 - 0.5 * dx) & (fx < 0.7 + 0.5 * dx) & (np.abs(fy - 0.5) < gap + 0.5 * dx))
    fx, fy = fx[keep], fy[keep]
    bx, by, nx, ny, dd, lab = [], [], [], [], [], []
    s = np.arange(-2 * dx, 1.0 + 2.01 * dx, dx)
    for k in range(3):
        d = k * dx
        # bottom wall y = 0 (normal +y), top y = 1 (-y), left x = 0 (+x), right x = 1 (-x)
        for px, py, nnx, nny in ((s, np.full_like(s, -d), 0.0, 1.0),
                                 (s, np.full_like(s, 1.0 + d), 0.0, -1.0),
                                 (np.full_like(s, -d), s, 1.0, 0.0),
                                 (np.full_like(s, 1.0 + d), s, -1.0, 0.0)):
            bx.append(px); by.append(py)
            nx.append(np.full(px.size, nnx)); ny.append(np.full(px.size, nny))
            dd.append(np.full(px.size, d))
            lab.append(np.zeros(px.size, int))
        # blade faces at y = 0.5 +- gap; ghosts lie inside/behind the face
        sb = np.arange(0.3, 0.7 + 1e-9, dx)
        for sign in (1.0, -1.0):
            bx.append(sb)
            by.append(np.full(sb.size, 0.5 + sign * (gap - d)))
            nx.append(np.zeros(sb.size)); ny.append(np.full(sb.size, sign))
            dd.append(np.full(sb.size, d))
            lab.append(np.full(sb.size, 1 if sign > 0 else 2))
    cat = lambda a: np.concatenate(a)  # noqa: E731
    bx, by, nx, ny, dd, lab = cat(bx), cat(by), cat(nx), cat(ny), cat(dd), cat(lab)
    x = np.concatenate([fx, bx])
    y = np.concatenate([fy, by])
    return x, y, fx.size, nx, ny, dd, lab


@pytest.mark.parametrize("seed", [0, 1])
@pytest.mark.parametrize("tol_h", [None, 0.0, 0.1, 0.5])
def test_boundary_visibility_matches_brute_force(seed, tol_h):
    dx = 1.0 / 30
    h = 2.5 * dx
    tol = None if tol_h is None else tol_h * h
    x, y, nf, nx, ny, dd, lab = walls_and_blade(dx, h, seed)
    n = x.size
    nl, got = check_against_brute_force(x, y, h, (-3 * dx, -3 * dx), (1 + 3 * dx, 1 + 3 * dx),
                                        nfluid=nf, bnx=nx, bny=ny, bdepth=dd, tol=tol,
                                        min_pairs=10 * nf)
    i, j = got["i"], got["j"]
    # no boundary-boundary pairs, boundary rows exist and see fluid only
    assert not np.any((i >= nf) & (j >= nf))
    assert np.any(i >= nf)
    # the visibility rule actually removed pairs: some fluid-boundary pairs within h are hidden
    rx = x[:nf, None] - x[None, nf:]
    ry = y[:nf, None] - y[None, nf:]
    within = (rx * rx + ry * ry) < h * h
    n_visible = np.sum((i < nf) & (j >= nf))
    assert n_visible < within.sum()
    if tol is not None and tol > 0.2 * h:
        return  # a loose tolerance (> dx here) lets fluid see the opposite face's ghosts
    # fluid above the blade never sees the particles of the lower face (and vice
    # versa), although some of them are within h; it does see its own face
    upper_face = np.nonzero(lab == 1)[0] + nf
    lower_face = np.nonzero(lab == 2)[0] + nf
    span = (x[:nf] > 0.3) & (x[:nf] < 0.7)  # fluid straight above / below the blade
    upper_fluid = np.nonzero(span & (y[:nf] > 0.5))[0]
    lower_fluid = np.nonzero(span & (y[:nf] < 0.5))[0]
    for fl, own, other in ((upper_fluid, upper_face, lower_face),
                           (lower_fluid, lower_face, upper_face)):
        d2 = (x[fl, None] - x[None, other]) ** 2 + (y[fl, None] - y[None, other]) ** 2
        assert np.any(d2 < h * h)
        assert not np.any(np.isin(i, fl) & np.isin(j, other))
        assert not np.any(np.isin(j, fl) & np.isin(i, other))
        assert np.any(np.isin(i, fl) & np.isin(j, own))
    assert n == nl.start.size - 1


def test_crowded_particles_beyond_initial_buffer_width():
    """More neighbours than the initial per-particle buffer: the list must still be complete."""
    rng = np.random.default_rng(7)
    x = np.concatenate([rng.uniform(0.45, 0.55, 400), rng.uniform(0, 1, 400)])
    y = np.concatenate([rng.uniform(0.45, 0.55, 400), rng.uniform(0, 1, 400)])
    nl, got = check_against_brute_force(x, y, 0.1, (0, 0), (1, 1), min_pairs=400 * 300)
    assert np.diff(nl.start).max() > 300


@pytest.mark.skipif(not hasattr(neighbours, "NeighbourSearch"), reason="no NeighbourSearch")
@pytest.mark.parametrize("skin_h", [0.0, 0.3])
def test_neighbour_search_with_skin_matches_brute_force_every_step(skin_h):
    """Verlet-skin search: particles drift; every step's list equals the brute force."""
    rng = np.random.default_rng(9)
    h = 0.075
    n = 600
    x = rng.uniform(0, 1, n)
    y = rng.uniform(0, 1, n)
    vx = rng.normal(size=n)
    vy = rng.normal(size=n)
    search = neighbours.NeighbourSearch(h, (0, 0), (1, 1), (True, True), skin=skin_h * h)
    steps = 8
    for _ in range(steps):
        nl = search.update(x, y)
        got = flatten(nl, n)
        ref = brute_force(x, y, h, np.zeros(2), np.ones(2), (True, True))
        np.testing.assert_array_equal(got["i"], ref["i"])
        np.testing.assert_array_equal(got["j"], ref["j"])
        w0 = 7.0 / (np.pi * h * h)
        for name, scale in (("rx", h), ("r", h), ("w", w0), ("gx", w0 / h), ("gy", w0 / h)):
            assert np.abs(got[name] - ref[name]).max() <= 1e-14 * scale
        x = (x + 0.03 * h * vx) % 1.0
        y = (y + 0.03 * h * vy) % 1.0
    if skin_h > 0:
        assert search.searches < steps
    else:
        assert search.searches == steps


def test_results_do_not_depend_on_thread_count():
    rng = np.random.default_rng(11)
    x = rng.uniform(0, 1, 3000)
    y = rng.uniform(0, 1, 3000)
    nthreads = numba.config.NUMBA_NUM_THREADS
    old = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        a = neighbours.build(x, y, 0.05, (0, 0), (1, 1), (True, False))
        numba.set_num_threads(nthreads)
        b = neighbours.build(x, y, 0.05, (0, 0), (1, 1), (True, False))
    finally:
        numba.set_num_threads(old)
    for name in ("start", "j", "rx", "ry", "r", "w", "gx", "gy"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
