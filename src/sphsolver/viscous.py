"""Viscous steps without the viscous limit: backward Euler, and Runge-Kutta-Chebyshev.

The explicit predictor V* = V^n + dt (g + nu L V^n) (eqs. 20-21) is stable only
for dt <= beta_t dx^2 / nu (eq. 28), which at low Re costs far more steps than
the acoustic limit.  Backward Euler,

    (I - dt nu L) V* = V^n + dt g,

is unconditionally stable.  L is the Fatehi-Manzari Laplacian (eq. 8) [FM2011]
of the step's pair list, assembled as a sparse matrix in one Numba pass
(operators.laplacian_coefficients: the same sums the explicit pass applies;
operators.implicit_viscous_matrix: the CSR rows).
The no-slip walls enter the matrix, not as lagged values: the wall and ghost
velocities of eq. 36 are affine in the fluid's, u_b = c_b - g_b sum_f W_bf u_f
(boundaries.velocity_coupling), so L_fluid,boundary u_b = L_fb c + L_fb G u_f.
L is not symmetric: the system is solved by GMRES, warm-started from V^n, to
a relative residual ``rtol``, preconditioned by an incomplete LU factorisation
(SuperLU's spilu) that is refreshed whenever the particles are re-ordered
(every SolverOptions.reorder_every steps) and reused in between: measured on
the mixer at Re 0.01 (6,200 particles, 7.6x the explicit step), Jacobi needs
41 iterations (15 ms) per component, the ILU 4 (5 ms) after a 100 ms
factorisation.  Where the factorisation fails, Jacobi is used.  A solve that
does not converge raises :class:`ViscousSolveFailed` (the simulation's
watchdog turns it into SimulationDiverged).  Because the preconditioner is
reused, a run resumed from a checkpoint agrees with an uninterrupted one to
the solver tolerance, not bit for bit.

The second way (SolverOptions(viscous="rkc"), :func:`rkc_update`) stays
explicit: s Runge-Kutta-Chebyshev stages [VHS1980], [SSV1998], each one
evaluation of the Laplacian with its walls, are stable for dt up to
beta(s) / (nu rho(L)), beta(s) ~ 2 s^2, so s grows only as the square root of
the step over the explicit limit.  No matrix, no solve, no tolerance; it
resumes bit for bit (the spectral-radius estimate is in the checkpoint).
"""

import math
from dataclasses import replace

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import boundaries as bc
from . import operators as op

MAX_ITERATIONS = 200
ILU_DROP_TOL = 1e-4
ILU_FILL_FACTOR = 3.0


class Preconditioner:
    """The ILU of (I - theta dt nu L), kept between refreshes (see the module docstring)."""

    def __init__(self):
        self.operator = None
        self.factorisations = 0

    def get(self, A, refresh):
        if refresh or self.operator is None or self.operator.shape != A.shape:
            try:
                ilu = spla.spilu(A.tocsc(), drop_tol=ILU_DROP_TOL, fill_factor=ILU_FILL_FACTOR)
                self.operator = spla.LinearOperator(A.shape, ilu.solve)
            except RuntimeError:          # singular factor: Jacobi instead
                d = A.diagonal()
                self.operator = sp.diags(1.0 / np.where(d != 0.0, d, 1.0))
            self.factorisations += 1
        return self.operator


class ViscousSolveFailed(RuntimeError):
    """GMRES stopped above its tolerance: which component, iterations, residual, worst row."""

    def __init__(self, component, iterations, residual, row):
        self.component, self.iterations = component, iterations
        self.residual, self.row = residual, row
        super().__init__(f"implicit viscous solve for {component} did not converge: relative "
                         f"residual {residual:.3g} after {iterations} iterations")


def pair_coefficients(ctx):
    """The step's Laplacian (eq. 8) as pair coefficients (operators.laplacian_coefficients)."""
    nl = ctx.nl
    return op.laplacian_coefficients(ctx.nf, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy,
                                     ctx.V, ctx.B, ctx.Bh, ctx.E)


def system_matrix(ctx, scale):
    """A = I - scale L_eff (CSR), assembled in one Numba pass (operators.implicit_viscous_matrix),
    and wall(c) = L_fb c, the boundary particles' part of L for wall values c."""
    nl, nf = ctx.nl, ctx.nf
    start = nl.start
    m = int(start[nf])
    a = pair_coefficients(ctx)
    g = (bc.velocity_coupling(nf, start, nl.j, nl.rx, nl.ry, nl.w, ctx.bnx, ctx.bny, ctx.bdepth)
         if ctx.bnx.size else np.zeros(0))
    indptr, indices, data = op.implicit_viscous_matrix(nf, start, nl.j, a, g, nl.w, scale)
    A = sp.csr_matrix((data, indices, indptr), shape=(nf, nf))
    cols = nl.j[:m]
    at_wall = np.flatnonzero(cols >= nf)
    rows = np.searchsorted(start[:nf + 1], at_wall, side="right") - 1
    coeff, bidx = a[at_wall], cols[at_wall] - nf

    def wall(c):
        return np.bincount(rows, weights=coeff * c[bidx], minlength=nf)

    return A, wall


def wall_velocity_offsets(ctx, n):
    """c of u_b = c + G u_f: the wall and ghost velocities (eq. 36) for fluid at rest."""
    nl = ctx.nl
    u0 = np.zeros(n)
    v0 = np.zeros(n)
    bc.boundary_velocity(ctx.nf, nl.start, nl.j, nl.rx, nl.ry, nl.w, ctx.bnx, ctx.bny,
                         ctx.bdepth, ctx.bu, ctx.bv, ctx.bomega, u0, v0)
    return u0[ctx.nf:], v0[ctx.nf:]


def implicit_update(ctx, s, dt, rtol, theta=1.0, lap=None, preconditioner=None,
                    refresh=True):
    """V* from (I - theta dt nu L) V* = V^n + dt g + (1 - theta) dt nu L V^n.

    theta = 1: backward Euler (module docstring); 0.5: Crank-Nicolson, which
    needs lap = (L u^n, L v^n), the explicit pass's Laplacians.  Returns
    (us, vs, stats), stats the GMRES iterations of the u and v solves.
    preconditioner: a :class:`Preconditioner` to reuse (refactorised if
    ``refresh``); None factorises afresh.
    """
    nf = ctx.nf
    A, wall = system_matrix(ctx, theta * dt * ctx.nu)
    M = (preconditioner or Preconditioner()).get(A, refresh)
    out, iters = [], []
    walls = wall_velocity_offsets(ctx, s.u.size) if ctx.bnx.size else (None, None)
    lap = lap if theta < 1.0 else (None, None)
    for name, vel, gk, c, ln in (("u", s.u, ctx.g[0], walls[0], lap[0]),
                                 ("v", s.v, ctx.g[1], walls[1], lap[1])):
        b = vel[:nf] + dt * gk
        if c is not None:
            b = b + (theta * dt * ctx.nu) * wall(c)
        if ln is not None:
            b = b + ((1.0 - theta) * dt * ctx.nu) * ln
        count = [0]

        def tick(_, count=count):
            count[0] += 1

        bnorm = float(np.linalg.norm(b))
        x, info = spla.gmres(A, b, x0=vel[:nf].copy(), rtol=rtol, atol=0.0, M=M,
                             restart=50, maxiter=MAX_ITERATIONS, callback=tick,
                             callback_type="pr_norm")
        res = A @ x - b
        rel = float(np.linalg.norm(res)) / bnorm if bnorm > 0 else float(np.linalg.norm(res))
        if info != 0 or not np.all(np.isfinite(x)):
            raise ViscousSolveFailed(name, count[0], rel, int(np.argmax(np.abs(res))))
        out.append(x)
        iters.append(count[0])
    return out[0], out[1], {"iterations_u": iters[0], "iterations_v": iters[1]}


# ----------------------------------------------------- Runge-Kutta-Chebyshev
# First-order damped Runge-Kutta-Chebyshev [VHS1980], [SSV1998]: s explicit
# stages of dV/dt = g + nu L V (walls of eq. 36 at t^n, as the explicit
# predictor has them) whose stability interval [-beta(s), 0] grows as
# beta ~ (2 - 4 eps / 3) s^2, so a step dt needs s ~ sqrt(dt nu rho(L) / 2)
# Laplacian evaluations instead of dt / (beta_t dx^2 / nu) explicit steps.
# L is the Fatehi-Manzari Laplacian of eq. 8; its spectrum is real and
# negative to the precision of eigs in the mixer (largest |lambda| dx^2 =
# 4.13, Gershgorin bound 5.9: measured at Re 0.01 with 6,200 particles), so a
# small damping eps suffices.  s = 1 is the explicit predictor itself.
RKC_DAMPING = 0.05
# ... and at most this much where the stages have slack (damping_for)
RKC_MAX_DAMPING = 1.0
# the stages cover RKC_SAFETY x dt nu rho, rho estimated by power iteration:
# the estimate approaches rho from below and the particles move until its
# next refresh
RKC_SAFETY = 1.25
POWER_ITERATIONS = 20
# steps between two estimates (20 power iterations cost about 20 stages)
RADIUS_EVERY = 500


def chebyshev_coefficients(s, damping=None):
    """w0, w1 and T_j(w0), j = 0..s, of the s-stage first-order RKC method [VHS1980].

    R_s(z) = T_s(w0 + w1 z) / T_s(w0), w0 = 1 + eps / s^2 and
    w1 = T_s(w0) / T_s'(w0), so that R_s(z) = 1 + z + O(z^2).
    """
    w0 = 1.0 + (RKC_DAMPING if damping is None else damping) / (s * s)
    T = [1.0, w0]
    U = [1.0, 2.0 * w0]            # Chebyshev polynomials of the second kind: T_s' = s U_{s-1}
    for _ in range(2, s + 1):
        T.append(2.0 * w0 * T[-1] - T[-2])
        U.append(2.0 * w0 * U[-1] - U[-2])
    w1 = T[s] / (s * U[s - 1])
    return w0, w1, T[:s + 1]


def stability_interval(s, damping=None):
    """beta(s): the s-stage method is stable for dt lambda in [-beta(s), 0]."""
    w0, w1, _ = chebyshev_coefficients(s, damping)
    return (1.0 + w0) / w1


def stages_for(z, damping=None):
    """The fewest stages whose stability interval covers z = dt nu rho(L) (>= 0)."""
    if not (math.isfinite(z) and z >= 0.0):
        raise ValueError(f"RKC: dt nu rho(L) must be finite and >= 0, got {z}")
    eps = RKC_DAMPING if damping is None else damping
    # beta(s) ~ (2 - 4 eps / 3) s^2 from below: start just under that root
    s = max(1, int(math.sqrt(z / (2.0 - 4.0 * eps / 3.0))) - 1)
    while s > 1 and stability_interval(s - 1, damping) >= z:
        s -= 1
    while stability_interval(s, damping) < z:
        s += 1
    return s


def damping_for(s, z, largest=RKC_MAX_DAMPING):
    """The largest damping eps in [RKC_DAMPING, largest] whose s-stage interval still
    covers z: the stages' slack spent on damping the stiffest modes
    (|R_s| <= 1 / T_s(w0) inside the interval), at no extra cost."""
    lo, hi = RKC_DAMPING, largest
    if stability_interval(s, hi) >= z:
        return hi
    for _ in range(40):            # bisection: beta(s, eps) falls as eps grows
        mid = 0.5 * (lo + hi)
        if stability_interval(s, mid) >= z:
            lo = mid
        else:
            hi = mid
    return lo


def laplacian_operator(ctx, s, a):
    """(u, v) -> nu-free velocity Laplacian (eq. 8) of fluid (u, v), with the wall
    and ghost velocities of eq. 36 filled from them: the pair coefficients ``a``
    of the step applied (operators.laplacian_apply) to one work array."""
    nf = ctx.nf
    nl = ctx.nl
    uf = s.u.copy()
    vf = s.v.copy()

    def lap(u, v):
        uf[:nf] = u
        vf[:nf] = v
        bc.boundary_velocity(nf, nl.start, nl.j, nl.rx, nl.ry, nl.w, ctx.bnx, ctx.bny,
                             ctx.bdepth, ctx.bu, ctx.bv, ctx.bomega, uf, vf)
        return op.laplacian_apply(nf, nl.start, nl.j, a, uf, vf)
    return lap


class SpectralRadius:
    """rho(L) of the velocity Laplacian with its walls, by power iteration.

    Estimated at the first RKC step and again at the first RKC step at least
    RADIUS_EVERY steps after the last estimate (the Simulation says which step
    it is, ``now``), from a fixed start vector, so that runs are reproducible;
    the value and its step are kept in checkpoints.
    """

    def __init__(self):
        self.value = None
        self.step = None     # the step of the last estimate
        self.now = 0         # the current step, set by the Simulation

    def due(self):
        return self.value is None or self.step is None or self.now - self.step >= RADIUS_EVERY

    def get(self, ctx, s, a):
        if self.due():
            self.value = self.estimate(ctx, s, a)
            self.step = self.now
        return self.value

    @staticmethod
    def estimate(ctx, s, a=None, iterations=POWER_ITERATIONS):
        """rho(L) for the step's pair coefficients ``a`` (computed if None), walls at rest."""
        nb = ctx.bu.size
        still = replace(ctx, bu=np.zeros(nb), bv=np.zeros(nb), bomega=np.zeros(nb))
        lap = laplacian_operator(still, s, pair_coefficients(ctx) if a is None else a)
        x = np.random.default_rng(0).standard_normal((2, ctx.nf))
        radius = 0.0
        for _ in range(iterations):
            norm = np.linalg.norm(x)
            if not norm > 0.0:         # L x = 0: no coupling at all
                return 0.0
            x /= norm
            x = np.stack(lap(x[0], x[1]))
            radius = float(np.linalg.norm(x))
        return radius


def chebyshev_stages(y0, f0, rate, dt, nstage, damping=None):
    """Y_s of the s-stage first-order RKC method for dY/dt = rate(Y) [VHS1980]:

    Y_0 = y0,  Y_1 = Y_0 + (w1 / w0) dt f0  (f0 = rate(y0)),
    Y_j = mu_j Y_{j-1} + nu_j Y_{j-2} + mu~_j dt rate(Y_{j-1}),  j = 2..s,
    mu_j = 2 w0 T_{j-1} / T_j,  nu_j = -T_{j-2} / T_j,  mu~_j = 2 w1 T_{j-1} / T_j
    (T_j = T_j(w0); mu_j + nu_j = 1).  For rate(Y) = lambda Y this is
    R_s(dt lambda) y0 with R_s(z) = T_s(w0 + w1 z) / T_s(w0).  y0, f0 and what
    rate returns are tuples of arrays (the velocity components).
    """
    w0, w1, T = chebyshev_coefficients(nstage, damping)
    prev = y0
    cur = tuple(y + (w1 / w0) * dt * f for y, f in zip(y0, f0))
    for j in range(2, nstage + 1):
        mu, nu_, mt = 2.0 * w0 * T[j - 1] / T[j], -T[j - 2] / T[j], 2.0 * w1 * T[j - 1] / T[j]
        f = rate(cur)
        prev, cur = cur, tuple(mu * c + nu_ * p + (mt * dt) * fk for c, p, fk in zip(cur, prev, f))
    return cur


def rkc_update(ctx, s, dt, lap, radius, a=None):
    """V* by :func:`chebyshev_stages` for dV/dt = F(V) = g + nu L V (eqs. 20-21 with
    the Laplacian of eq. 8, walls of eq. 36 at t^n), with the fewest stages that
    cover RKC_SAFETY x dt nu rho(L).  lap: (L u^n, L v^n) from the scheme's
    operator pass (F(V^n) costs nothing); radius: the Simulation's
    :class:`SpectralRadius` (re-estimated when due); a: the step's pair
    coefficients of L, as the scheme's operator pass stored them (computed if
    None); the later stages apply them.  Returns (us, vs, stages).
    """
    nf = ctx.nf
    a = pair_coefficients(ctx) if a is None else a
    z = RKC_SAFETY * dt * ctx.nu * radius.get(ctx, s, a)
    nstage = stages_for(z)
    g = ctx.g
    laplacian = laplacian_operator(ctx, s, a)

    def rate(vel):
        lu, lv = laplacian(vel[0], vel[1])
        return g[0] + ctx.nu * lu, g[1] + ctx.nu * lv

    f0 = (g[0] + ctx.nu * lap[0], g[1] + ctx.nu * lap[1])
    us, vs = chebyshev_stages((s.u[:nf], s.v[:nf]), f0, rate, dt, nstage,
                              damping_for(nstage, z))
    return us, vs, nstage
