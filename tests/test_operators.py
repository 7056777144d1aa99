"""Corrected SPH operators (paper eqs. 4-9): consistency, fallbacks, convergence.

Particle sets (all in the unit square, all particles fluid, so the square's edge
is a *free* edge where the kernel support is truncated):

* ``jittered``: lattice points ((k + 1/2) dx, (l + 1/2) dx), dx = 1/50, each
  coordinate moved by U(-0.3, 0.3) dx; V = dx^2, h = 2.5 dx (as in the solver).
* ``random``: 2,500 uniformly random points, V = 1/2500, h = 4 x mean spacing
  (= 0.08).  With h = 3.5 x spacing a few interior particles in voids have
  |B^| ~ 1e4 and Laplacian round-off ~1e-9; 4 x keeps every interior
  particle's B and B^ well-conditioned (|B^| < 1e3 on the seeds used).

Regions, with d the distance to the square's edge: "interior" (full support)
d >= h; "edge" d < h but not within h of two edges; "corner" within h of two
edges.

Error measures: gradient |g - a| / |a|; divergence |div - tr A| / max(|tr A|,
max |A|); Laplacian |L - L_exact| / max(|L_exact|, max |H_ab|) with H the
Hessian of the quadratic.
"""

import numba
import numpy as np
import pytest

from sphsolver.numerics import neighbours
from sphsolver.numerics import operators as op

SEEDS = [0, 1, 2]
ARRANGEMENTS = [(kind, seed) for kind in ("jittered", "random") for seed in SEEDS]
BH_WELL = 100.0  # |B^| above this counts as an ill-conditioned B^ system


# ---------------------------------------------------------------- particle sets
def lattice(nx, jitter, seed):
    dx = 1.0 / nx
    g = (np.arange(nx) + 0.5) * dx
    X, Y = np.meshgrid(g, g, indexing="ij")
    x, y = X.ravel(), Y.ravel()
    if jitter:
        rng = np.random.default_rng(seed)
        x = x + rng.uniform(-jitter, jitter, x.size) * dx
        y = y + rng.uniform(-jitter, jitter, y.size) * dx
    return x, y, dx


class Setup:
    def __init__(self, x, y, h, V, lo=(0.0, 0.0), hi=(1.0, 1.0)):
        self.x, self.y, self.h, self.V = x, y, h, V
        self.n = x.size
        self.nl = nl = neighbours.build(x, y, h, lo, hi)
        self.B, self.Bh = op.correction_tensors(self.n, nl.start, nl.j, nl.rx, nl.ry, nl.r,
                                                nl.gx, nl.gy, V)
        dxe = np.minimum(x - lo[0], hi[0] - x)
        dye = np.minimum(y - lo[1], hi[1] - y)
        d = np.minimum(dxe, dye)
        self.interior = d >= h
        self.corner = (dxe < h) & (dye < h)
        self.edge = (d < h) & ~self.corner
        self.bh = np.abs(self.Bh).max(axis=1)

    def grad(self, f, B=None):
        nl = self.nl
        return op.gradient(self.n, nl.start, nl.j, nl.gx, nl.gy, self.V,
                           self.B if B is None else B, np.atleast_2d(f))

    def div(self, u, v, B=None):
        nl = self.nl
        return op.divergence(self.n, nl.start, nl.j, nl.gx, nl.gy, self.V,
                             self.B if B is None else B, u, v)

    def lap(self, f):
        nl = self.nl
        f = np.atleast_2d(f)
        g = self.grad(f)
        return op.laplacian(self.n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy,
                            self.V, self.Bh, f, g)

    def lap_brookshaw(self, f):
        nl = self.nl
        return op.laplacian_uncorrected(self.n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx,
                                        nl.gy, self.V, np.atleast_2d(f))


_CACHE = {}


def arrangement(kind, seed):
    key = (kind, seed)
    if key not in _CACHE:
        if kind == "jittered":
            x, y, dx = lattice(50, 0.3, seed)
            _CACHE[key] = Setup(x, y, 2.5 * dx, np.full(x.size, dx * dx))
        else:
            rng = np.random.default_rng(1000 + seed)
            n = 2500
            x, y = rng.uniform(0, 1, n), rng.uniform(0, 1, n)
            _CACHE[key] = Setup(x, y, 4.0 / np.sqrt(n), np.full(n, 1.0 / n))
    return _CACHE[key]


def quadratics(seed, k=4):
    """k random quadratics f = c + a.r + r.H.r / 2 (O(1) coefficients)."""
    rng = np.random.default_rng(500 + seed)
    return [(rng.normal(), rng.normal(size=2), rng.normal(size=3)) for _ in range(k)]


def quad_eval(c, a, H, x, y):
    return c + a[0] * x + a[1] * y + 0.5 * H[0] * x * x + H[1] * x * y + 0.5 * H[2] * y * y


# ---------------------------------------------------------------- first derivatives
@pytest.mark.parametrize("kind,seed", ARRANGEMENTS)
def test_corrected_gradient_exact_for_linear_fields(kind, seed):
    """Every particle, including edges and corners (truncated support)."""
    s = arrangement(kind, seed)
    assert s.edge.sum() > 100 and s.corner.sum() > 10 and s.interior.sum() > 1000
    fields = quadratics(seed)
    f = np.array([c + a[0] * s.x + a[1] * s.y for c, a, _ in fields])
    g = s.grad(f)
    for q, (c, a, _) in enumerate(fields):
        err = np.abs(g[q] - a).max(axis=1) / np.abs(a).max()
        assert err.max() < 1e-9, err.max()
        # one field at a time gives the same numbers as the batched call
        np.testing.assert_allclose(s.grad(f[q])[0], g[q], rtol=0, atol=1e-13 * np.abs(a).max())


@pytest.mark.parametrize("kind,seed", ARRANGEMENTS)
def test_corrected_divergence_exact_for_linear_fields(kind, seed):
    s = arrangement(kind, seed)
    rng = np.random.default_rng(700 + seed)
    for _ in range(4):
        A = rng.normal(size=(2, 2))
        b = rng.normal(size=2)
        u = b[0] + A[0, 0] * s.x + A[0, 1] * s.y
        v = b[1] + A[1, 0] * s.x + A[1, 1] * s.y
        div = s.div(u, v)
        ex = A[0, 0] + A[1, 1]
        err = np.abs(div - ex) / max(abs(ex), np.abs(A).max())
        assert err.max() < 1e-9, err.max()


# ---------------------------------------------------------------- Laplacian
@pytest.mark.parametrize("kind,seed", ARRANGEMENTS)
def test_corrected_laplacian_exact_for_quadratic_fields(kind, seed):
    """Fatehi-Manzari Laplacian (eq. 8) of random quadratics.

    Asserted to 1e-9 relative (see module docstring for the measure):
      * at every particle with full support (d >= h);
      * at every particle within h of a free edge but not within h of a corner,
        *whose B^ system is well-conditioned* (max |B^_ab| <= 100).
    The outermost particle row of a free edge (d < ~1 dx) is where the 3x3 system
    of eq. 9 passes through a singularity (on a regular lattice B^ = (-4.9, 0, -74)
    in the outermost row, ~(1, 0, 1.1) one row further in): there |B^| reaches
    1e2-1e6 and the round-off of the bracket is amplified by |B^|.  At *every*
    particle (corners and ill-conditioned ones included) the error is asserted to
    be <= 1e-10 max(1, |B^|), and test_laplacian_residual_is_roundoff shows with
    extended precision that the residual there is round-off, not a consistency
    error.  Corner figures are printed (run pytest -s).
    """
    s = arrangement(kind, seed)
    well = s.bh <= BH_WELL
    fields = quadratics(seed)
    f = np.array([quad_eval(c, a, H, s.x, s.y) for c, a, H in fields])
    L = s.lap(f)
    worst = dict(interior=0.0, edge=0.0, edge_ill=0.0, corner=0.0)
    for q, (c, a, H) in enumerate(fields):
        ex = H[0] + H[2]
        err = np.abs(L[q] - ex) / max(abs(ex), np.abs(H).max())
        assert np.all(np.isfinite(err))
        assert err[s.interior].max() < 1e-9, err[s.interior].max()
        assert err[s.edge & well].max() < 1e-9, err[s.edge & well].max()
        assert np.all(err <= 1e-10 * np.maximum(1.0, s.bh)), (err / np.maximum(1.0, s.bh)).max()
        worst["interior"] = max(worst["interior"], err[s.interior].max())
        worst["edge"] = max(worst["edge"], err[s.edge & well].max())
        worst["edge_ill"] = max(worst["edge_ill"], err[s.edge].max())
        worst["corner"] = max(worst["corner"], err[s.corner].max())
    # the exclusion is small and confined to the outermost rows
    d = np.minimum(np.minimum(s.x, 1 - s.x), np.minimum(s.y, 1 - s.y))
    assert (s.edge & ~well).sum() < 0.3 * s.edge.sum()
    assert np.all(d[~well] < 0.4 * s.h)
    print(f"\n[{kind} seed {seed}] lap quadratic max rel err: interior {worst['interior']:.2e}, "
          f"edge (|B^|<=100) {worst['edge']:.2e}, edge all {worst['edge_ill']:.2e}, "
          f"corner {worst['corner']:.2e}; edge particles with |B^|>100: "
          f"{(s.edge & ~well).sum()}/{s.edge.sum()}, max |B^| {s.bh.max():.2e}")


# ---------------------------------------------------------------- independent reference
def _ref_particle(s, i, f, dtype=np.longdouble):
    """B, B^, grad f and lap f at particle i from the paper's index form (section 2),
    in the given precision, from positions (not from the stored list)."""
    k0, k1 = s.nl.start[i], s.nl.start[i + 1]
    j = s.nl.j[k0:k1]
    x = s.x.astype(dtype)
    y = s.y.astype(dtype)
    h = dtype(s.h)
    rx = x[i] - x[j]
    ry = y[i] - y[j]
    r = np.sqrt(rx * rx + ry * ry)
    keep = r > 0
    j, rx, ry, r = j[keep], rx[keep], ry[keep], r[keep]
    q = r / h
    w0 = dtype(7) / (np.arccos(dtype(-1)) * h * h)  # pi in the working precision
    dwdr = dtype(-20) * w0 * q * (1 - q) ** 3 / h
    V = s.V.astype(dtype)[j]
    R = np.stack([rx, ry])             # r_ij
    E = R / r                          # e_ij
    D = dwdr / r * R                   # grad_i W_ij
    M = np.einsum("j,aj,bj->ab", V, R, D)
    det = M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]
    B = -np.array([[M[1, 1], -M[0, 1]], [-M[1, 0], M[0, 0]]]) / det
    fv = f(x, y)
    g = B @ np.einsum("j,j,bj->b", V, fv[j] - fv[i], D)
    A = np.einsum("j,aj,bj,kj->abk", V, E, E, D)
    C = np.einsum("j,lj,gj,dj->lgd", V, R, R, D)
    F = np.einsum("j,gj,aj,bj,dj->abgd", V, R, E, E, D) + np.einsum("abk,kl,lgd->abgd", A, B, C)
    idx = [(0, 0), (0, 1), (1, 1)]
    K = np.array([[F[0, 0, g_, d_], F[0, 1, g_, d_] + F[1, 0, g_, d_], F[1, 1, g_, d_]]
                  for g_, d_ in idx])
    rhs = np.array([-1, 0, -1], dtype=dtype)
    bh = _solve3(K, rhs)
    Bh = np.array([[bh[0], bh[1]], [bh[1], bh[2]]])
    br = (fv[i] - fv[j]) / r - (E[0] * g[0] + E[1] * g[1])
    L = np.einsum("ab,j,aj,bj,j->", Bh, 2 * V, E, D, br)
    return B, bh, g, L


def _solve3(K, b):
    """Gaussian elimination with partial pivoting (works for longdouble)."""
    K = K.copy()
    b = b.copy()
    for c in range(3):
        p = c + int(np.argmax(np.abs(K[c:, c])))
        K[[c, p]] = K[[p, c]]
        b[[c, p]] = b[[p, c]]
        for rr in range(c + 1, 3):
            m = K[rr, c] / K[c, c]
            K[rr] -= m * K[c]
            b[rr] -= m * b[c]
    out = np.zeros(3, dtype=K.dtype)
    for c in (2, 1, 0):
        out[c] = (b[c] - K[c, c + 1:] @ out[c + 1:]) / K[c, c]
    return out


@pytest.mark.parametrize("kind", ["jittered", "random"])
def test_operators_match_reference_implementation(kind):
    """B, B^, gradient and Laplacian of a non-polynomial field agree with an
    independent numpy implementation of the paper's index form (extended
    precision) at interior, edge and corner particles."""
    s = arrangement(kind, 0)

    def f(x, y):
        return np.sin(2 * x) * np.cos(3 * y) + x * x * y

    fv = f(s.x, s.y)
    g = s.grad(fv)[0]
    L = s.lap(fv)[0]
    rng = np.random.default_rng(3)
    picks = np.concatenate([rng.choice(np.nonzero(m)[0], 8, replace=False)
                            for m in (s.interior, s.edge, s.corner)])
    for i in picks:
        B, bh, gr, Lr = _ref_particle(s, i, f)
        amp = max(1.0, float(np.abs(bh).max()))
        np.testing.assert_allclose(s.B[i], B.ravel().astype(float), rtol=0, atol=1e-12 * np.abs(B).max())
        np.testing.assert_allclose(s.Bh[i], bh.astype(float), rtol=0, atol=1e-12 * amp * amp)
        np.testing.assert_allclose(g[i], gr.astype(float), rtol=0, atol=1e-11)
        assert abs(L[i] - float(Lr)) <= 1e-10 * amp * max(1.0, abs(float(Lr))), (i, L[i], Lr)


def test_laplacian_residual_is_roundoff():
    """At the particle with the largest quadratic-Laplacian error (an
    ill-conditioned outermost-row particle), the same formulas in extended
    precision (numpy longdouble, 64-bit mantissa) are exact to far better than
    the float64 result: the float64 residual is round-off amplified by |B^|."""
    if np.finfo(np.longdouble).eps > 1e-18:
        pytest.skip("longdouble is not extended precision on this platform")
    s = arrangement("jittered", 2)
    c, a, H = quadratics(2)[0]
    f = quad_eval(c, a, H, s.x, s.y)
    L = s.lap(f)[0]
    ex = H[0] + H[2]
    scale = max(abs(ex), np.abs(H).max())
    err = np.abs(L - ex) / scale
    i = int(np.argmax(err))
    _, bh, _, Lr = _ref_particle(s, i, lambda x, y: quad_eval(c, a, H, x, y))
    err_ld = abs(float(Lr - ex)) / scale
    print(f"\nworst particle {i}: |B^| {s.bh[i]:.2e}, float64 err {err[i]:.2e}, "
          f"longdouble err {err_ld:.2e}")
    assert s.bh[i] > BH_WELL
    assert err_ld < 1e-2 * err[i]  # 11 more mantissa bits: ~1/2048 expected
    assert err_ld < 1e-11


# ---------------------------------------------------------------- uncorrected forms fail
def test_uncorrected_forms_are_not_exact():
    """On the jittered set the uncorrected gradient/divergence (B = I) and the
    Brookshaw Laplacian are inconsistent even with full support: the tests above
    would detect that."""
    s = arrangement("jittered", 0)
    I = op.identity_B(s.n)
    c, a, H = quadratics(0)[0]
    lin = c + a[0] * s.x + a[1] * s.y
    g = s.grad(lin, B=I)[0]
    eg = np.abs(g - a).max(axis=1) / np.abs(a).max()
    div = s.div(lin, 2.0 * lin, B=I)
    ex = a[0] + 2.0 * a[1]
    ed = np.abs(div - ex) / max(abs(ex), 2 * np.abs(a).max())
    quad = quad_eval(c, a, H, s.x, s.y)
    Lb = s.lap_brookshaw(quad)[0]
    el = np.abs(Lb - (H[0] + H[2])) / max(abs(H[0] + H[2]), np.abs(H).max())
    m = s.interior
    print(f"\nuncorrected on jittered (interior max): grad {eg[m].max():.3g}, "
          f"div {ed[m].max():.3g}, Brookshaw lap {el[m].max():.3g}")
    assert eg[m].max() > 1e-3
    assert ed[m].max() > 1e-3
    assert el[m].max() > 1e-3
    # and the truncated support makes them far worse at the edge
    assert eg[s.edge].max() > 0.1 and el[s.edge].max() > 1.0


# ---------------------------------------------------------------- singular cases
def _singular_sets():
    h = 0.1
    line_x = 0.2 + np.arange(12) * 0.03
    ang = np.deg2rad(33.0)
    t = np.arange(12) * 0.03
    return {
        "isolated": (np.array([0.5]), np.array([0.5]), h),
        "isolated_in_set": (np.array([0.1, 0.12, 0.9]), np.array([0.1, 0.1, 0.9]), h),
        "two": (np.array([0.5, 0.54]), np.array([0.5, 0.52]), h),
        "horizontal_line": (line_x, np.full(12, 0.5), h),
        "oblique_line": (0.2 + t * np.cos(ang), 0.2 + t * np.sin(ang), h),
        "coincident": (np.array([0.5, 0.5, 0.5]), np.array([0.5, 0.5, 0.5]), h),
    }


@pytest.mark.parametrize("name", list(_singular_sets()))
def test_singular_cases_fall_back_to_identity(name):
    x, y, h = _singular_sets()[name]
    n = x.size
    V = np.full(n, 0.03 ** 2)
    s = Setup(x, y, h, V)
    assert np.all(np.isfinite(s.B)) and np.all(np.isfinite(s.Bh))
    np.testing.assert_array_equal(s.B, op.identity_B(n))
    np.testing.assert_array_equal(s.Bh, np.tile([1.0, 0.0, 1.0], (n, 1)))
    f = np.array([1.0 + 2 * x - y + x * y, np.sin(5 * x)])
    g = s.grad(f)
    L = s.lap(f)
    Lb = s.lap_brookshaw(f)
    div = s.div(f[0], f[1])
    nl = s.nl
    Lc = op.laplacian_conservative(n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy,
                                   V, np.ones(n), f)
    for arr in (g, L, Lb, div, Lc):
        assert np.all(np.isfinite(arr))
    # identity fallback = uncorrected form
    np.testing.assert_array_equal(g, s.grad(f, B=op.identity_B(n)))
    if name.startswith("isolated") or name == "coincident":
        iso = np.diff(nl.start) == 0
        if name == "coincident":
            iso = np.ones(n, bool)  # neighbours at r = 0 carry no gradient
        assert np.all(g[:, iso] == 0.0) and np.all(L[:, iso] == 0.0) and np.all(div[iso] == 0.0)


# ---------------------------------------------------------------- convergence
def _convergence(jitter, seed=0, nxs=(20, 40, 80)):
    rows = []
    for nx in nxs:
        x, y, dx = lattice(nx, jitter, seed)
        s = Setup(x, y, 2.5 * dx, np.full(x.size, dx * dx))
        f = np.sin(2 * x) * np.cos(3 * y)
        ex = -13.0 * f
        m = s.interior
        e = np.abs(s.lap(f)[0] - ex)[m]
        eb = np.abs(s.lap_brookshaw(f)[0] - ex)[m]
        rows.append((dx, e.max(), np.sqrt(np.mean(e ** 2)), eb.max()))
    rows = np.array(rows)
    order = np.polyfit(np.log(rows[:, 0]), np.log(rows[:, 1]), 1)[0]
    order_rms = np.polyfit(np.log(rows[:, 0]), np.log(rows[:, 2]), 1)[0]
    order_b = np.polyfit(np.log(rows[:, 0]), np.log(rows[:, 3]), 1)[0]
    return rows, order, order_rms, order_b


@pytest.mark.parametrize("jitter,min_order", [(0.0, 1.8), (0.3, 0.8)])
def test_laplacian_convergence(jitter, min_order):
    """f = sin(2x) cos(3y) on [0,1]^2, |lap f| <= 13; max error over particles at
    least h from the edge, dx = 1/20, 1/40, 1/80, h = 2.5 dx; order = least-squares
    slope of log(error) vs log(dx).  Jittered lattice: seed 0."""
    rows, order, order_rms, order_b = _convergence(jitter)
    print(f"\njitter {jitter}: dx, corrected max err, corrected rms err, Brookshaw max err")
    for dx, e, erms, eb in rows:
        print(f"  1/{1 / dx:.0f}  {e:.3e}  {erms:.3e}  {eb:.3e}")
    print(f"  observed order: corrected max {order:.2f}, rms {order_rms:.2f}; "
          f"Brookshaw max {order_b:.2f}")
    assert order >= min_order
    assert np.all(rows[:, 1] < rows[:, 3])  # corrected beats Brookshaw at every resolution
    if jitter:
        assert order_b < 0.0  # Brookshaw diverges on a disordered set at fixed h/dx


# ---------------------------------------------------------------- conservation
@pytest.mark.parametrize("seed", [0, 1])
def test_conservative_laplacian_conserves_sum(seed):
    rng = np.random.default_rng(900 + seed)
    nf, nbnd = 1500, 300
    x = rng.uniform(0, 1, nf + nbnd)
    y = rng.uniform(0, 1, nf + nbnd)
    h = 0.07
    nl = neighbours.build(x, y, h, (0, 0), (1, 1), nfluid=nf,
                          bnx=np.zeros(nbnd), bny=np.ones(nbnd), bdepth=np.zeros(nbnd),
                          tol=10.0)  # every boundary particle visible: must still be ignored
    assert np.any(nl.j[: nl.start[nf]] >= nf)
    m = rng.uniform(0.5, 1.5, nf + nbnd) / nf
    rho = 1000.0 * rng.uniform(0.98, 1.02, nf + nbnd)
    f = rng.normal(size=(2, nf + nbnd))
    f[1] = np.sin(7 * x) + 3.0
    L = op.laplacian_conservative(nf, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy,
                                  m, rho, f)
    for q in range(2):
        total = np.sum(m[:nf] * L[q])
        scale = np.sum(np.abs(m[:nf] * L[q]))
        assert scale > 0
        assert abs(total) <= 1e-12 * scale, abs(total) / scale
    # boundary values do not enter (insulated walls)
    f2 = f.copy()
    f2[:, nf:] = rng.normal(size=(2, nbnd)) * 100
    L2 = op.laplacian_conservative(nf, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy,
                                   m, rho, f2)
    np.testing.assert_array_equal(L, L2)


# ---------------------------------------------------------------- threads
def test_operators_do_not_depend_on_thread_count():
    x, y, dx = lattice(40, 0.3, 4)
    V = np.full(x.size, dx * dx)
    f = np.array([np.sin(3 * x) * y, np.cos(2 * y)])
    old = numba.get_num_threads()
    out = []
    try:
        for nt in (1, numba.config.NUMBA_NUM_THREADS):
            numba.set_num_threads(nt)
            s = Setup(x, y, 2.5 * dx, V)
            out.append((s.B, s.Bh, s.grad(f), s.lap(f), s.div(f[0], f[1]), s.lap_brookshaw(f)))
    finally:
        numba.set_num_threads(old)
    for a, b in zip(*out):
        np.testing.assert_array_equal(a, b)


# ---------------------------------------------------------------- fused pass of the solver
@pytest.mark.parametrize("kind", ["jittered", "random"])
def test_fused_gradient_laplacian_matches_separate_passes(kind):
    """The solver's one-pass gradient + Laplacian (+ conservative Laplacian) is
    the same sum as gradient, laplacian and laplacian_conservative in another
    order: equal to round-off amplified by |B^| (the E-vector form moves the
    gradient term out of the pair sum), and exact for quadratics itself."""
    s = arrangement(kind, 1)
    nl = s.nl
    c, a, H = quadratics(1)[0]
    fields = np.array([quad_eval(c, a, H, s.x, s.y), np.sin(3 * s.x) * s.y,
                       np.cos(2 * s.y) + s.x, s.x * s.y])
    m = s.V * 1000.0
    rho = np.full(s.n, 1000.0)
    B, Bh, E, R = op.corrections(s.n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.w, nl.gx, nl.gy, s.V)
    np.testing.assert_array_equal(B, s.B)
    np.testing.assert_array_equal(Bh, s.Bh)
    # E for a given B^ (the solver's uncorrected mode passes B^ = I)
    np.testing.assert_allclose(op.laplacian_e(s.n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx,
                                              nl.gy, s.V, Bh), E, rtol=0,
                               atol=1e-12 * np.abs(E).max())
    for nfield in (1, 3, 4):
        f = fields[:nfield].copy()
        g, L, Lc = op.gradient_laplacian(s.n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy,
                                         s.V, B, Bh, E, f, m, rho, fields[3:4].copy())
        g_ref = s.grad(f)
        L_ref = s.lap(f)
        Lc_ref = op.laplacian_conservative(s.n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx,
                                           nl.gy, m, rho, fields[3:4].copy())
        amp = np.maximum(1.0, s.bh)
        np.testing.assert_allclose(g, g_ref, rtol=0, atol=1e-12 * np.abs(g_ref).max())
        assert np.all(np.abs(L - L_ref) <= 1e-11 * amp * max(1.0, np.abs(L_ref).max()))
        np.testing.assert_allclose(Lc, Lc_ref, rtol=1e-12, atol=1e-12 * np.abs(Lc_ref).max())
    exact = H[0] + H[2]
    well = s.interior | (s.bh < BH_WELL)
    g, L, _ = op.gradient_laplacian(s.n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy,
                                    s.V, B, Bh, E, fields[:1].copy(), m, rho, np.empty((0, s.n)))
    assert np.max(np.abs(L[0][well] - exact)) <= 1e-8 * max(abs(exact), np.abs(H).max())
    # shifting vector R_i = sum V_j r_ij W_ij (eq. 29)
    Rref = np.zeros((s.n, 2))
    rows = np.repeat(np.arange(s.n), np.diff(nl.start))
    np.add.at(Rref, rows, (s.V[nl.j] * nl.w)[:, None] * np.c_[nl.rx, nl.ry])
    np.testing.assert_allclose(R, Rref, rtol=0, atol=1e-13 * np.abs(Rref).max())
    with pytest.raises(ValueError, match="1-4 fields"):
        op.gradient_laplacian(s.n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy, s.V, B, Bh,
                              E, np.zeros((5, s.n)), m, rho, np.empty((0, s.n)))


# ---------------------------------------------------------------- conditioning bound
def _bounded(s, limit):
    nl = s.nl
    return op.corrections(s.n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.w, nl.gx, nl.gy, s.V,
                          limit)


def _kappa(B):
    M = B.reshape(-1, 2, 2)
    sv = np.linalg.svd(M, compute_uv=False)
    return sv[:, 0] / sv[:, 1]


def test_conditioning_bound_leaves_full_supports_untouched_bit_for_bit():
    s = arrangement("jittered", 0)
    B0, Bh0, E0, R0 = _bounded(s, np.inf)
    B, Bh, E, R = _bounded(s, 5.0)
    m = s.interior
    assert _kappa(B0[m]).max() < 5.0
    for a, b in ((B, B0), (Bh, Bh0), (E, E0), (R, R0)):
        np.testing.assert_array_equal(a[m], b[m])


def test_conditioning_bound_blends_b_towards_identity_with_kappa():
    """B -> (1 - t) B + t I, t = clip((kappa - K) / 3K, 0, 1) (options.CONDITION_LIMIT)."""
    # a particle whose neighbours lie mostly along one line: an anisotropic support
    rng = np.random.default_rng(3)
    h = 0.1
    x = np.concatenate([[0.5], 0.5 + np.linspace(-0.08, 0.08, 12), 0.5 + rng.uniform(-0.01, 0.01, 3)])
    y = np.concatenate([[0.5], np.full(12, 0.5), 0.5 + np.array([0.01, -0.008, 0.005])])
    s = Setup(x, y, h, np.full(x.size, 1e-4))
    B0, Bh0, _, _ = _bounded(s, np.inf)
    k0 = _kappa(B0)[0]
    assert k0 > 5.0, k0
    for K in (k0 / 2.0, k0 / 1.5, k0 / 5.0):
        B, _, _, _ = _bounded(s, K)
        t = min(max((k0 - K) / (3.0 * K), 0.0), 1.0)
        np.testing.assert_allclose(B[0], (1 - t) * B0[0] + t * np.array([1.0, 0, 0, 1.0]),
                                   rtol=1e-12, atol=1e-12 * np.abs(B0[0]).max())
    B, _, _, _ = _bounded(s, k0 / 4.5)       # kappa above 4 K: the uncorrected gradient
    np.testing.assert_array_equal(B[0], [1.0, 0.0, 0.0, 1.0])


def test_conditioning_bound_removes_an_indefinite_laplacian_tensor():
    """The outermost row of a free edge has B^ with a negative eigenvalue (the Laplacian
    would be anti-diffusive there): bounded, B^ is the identity and E follows it."""
    x, y, dx = lattice(30, 0.0, 0)
    s = Setup(x, y, 2.5 * dx, np.full(x.size, dx * dx))
    _, Bh0, _, _ = _bounded(s, np.inf)
    lo = 0.5 * (Bh0[:, 0] + Bh0[:, 2]) - np.sqrt(0.25 * (Bh0[:, 0] - Bh0[:, 2]) ** 2
                                                  + Bh0[:, 1] ** 2)
    bad = lo <= 0.0
    assert bad.sum() > 10 and not bad[s.interior].any()
    B, Bh, E, _ = _bounded(s, 5.0)
    np.testing.assert_array_equal(Bh[bad], np.tile([1.0, 0.0, 1.0], (bad.sum(), 1)))
    nl = s.nl
    E_of_Bh = op.laplacian_e(s.n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy, s.V, Bh)
    np.testing.assert_allclose(E[bad], E_of_Bh[bad], rtol=1e-12, atol=1e-9 * np.abs(E).max())
    assert np.all(np.isfinite(B)) and np.all(np.isfinite(E))


def test_solver_option_condition_limit_is_checked():
    from sphsolver.numerics.options import SolverOptions
    with pytest.raises(ValueError, match="condition_limit"):
        SolverOptions(condition_limit=1.0).validate()
    assert SolverOptions(condition_limit=np.inf).validate().condition_limit == np.inf


# ---------------------------------------------------------------- pair geometry recomputed
@pytest.mark.parametrize("kind", ["jittered", "random"])
def test_recomputed_pair_geometry_matches_the_stored_list(kind):
    """gradient_recomputed and divergence_recomputed (issue 12's benchmark of
    flops against memory traffic) recompute r_ij and grad W from the positions
    with neighbours._fill's formula: the same sums as gradient and divergence up
    to the round-off of the fused multiply-adds fastmath allows."""
    s = arrangement(kind, 0)
    nl = s.nl
    f = np.array([np.sin(3 * s.x) * s.y, np.cos(2 * s.y) + s.x])
    g0 = s.grad(f)
    g1 = op.gradient_recomputed(s.n, nl.start, nl.j, s.x, s.y, s.h, s.V, s.B, f)
    np.testing.assert_allclose(g1, g0, rtol=0, atol=1e-12 * np.abs(g0).max())
    d0 = s.div(f[0], f[1])
    d1 = op.divergence_recomputed(s.n, nl.start, nl.j, s.x, s.y, s.h, s.V, s.B, f[0], f[1])
    np.testing.assert_allclose(d1, d0, rtol=0, atol=1e-12 * np.abs(d0).max())
