"""Viscous steps without the viscous limit: backward Euler, TR-BDF2, Runge-Kutta-Chebyshev.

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
the step over the explicit limit; rho(L) is bounded every step by ||L||_inf
(operators.gradient_laplacian's row bounds).  No matrix, no solve, no
tolerance, nothing to checkpoint: it resumes bit for bit.
"""

import math

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import boundaries as bc
from . import operators as op

MAX_ITERATIONS = 200
ILU_DROP_TOL = 1e-4
ILU_FILL_FACTOR = 3.0


class Preconditioner:
    """The ILU of (I - theta dt nu L) (TR-BDF2: I - (gamma / 2) dt nu L), kept between
    refreshes (see the module docstring)."""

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
    g = (bc.velocity_coupling(nf, start, nl.j, nl.rx, nl.ry, nl.w, ctx.bnx, ctx.bny,
                              ctx.bdepth)[0] if ctx.bnx.size else np.zeros(0))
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


def _system(ctx, s, scale, rtol, preconditioner, refresh):
    """A = I - scale L_eff with its preconditioner; returns (solve, walls):
    solve(name, b, x0) -> (x, GMRES iterations), raising ViscousSolveFailed;
    walls = (scale L_fb c_u, scale L_fb c_v), the no-slip walls' constant part
    of the right side (zeros without walls)."""
    A, wall = system_matrix(ctx, scale)
    M = (preconditioner or Preconditioner()).get(A, refresh)
    if ctx.bnx.size:
        walls = tuple(scale * wall(c) for c in wall_velocity_offsets(ctx, s.u.size))
    else:
        walls = (0.0, 0.0)

    def solve(name, b, x0):
        count = [0]

        def tick(_):
            count[0] += 1

        bnorm = float(np.linalg.norm(b))
        x, info = spla.gmres(A, b, x0=x0.copy(), rtol=rtol, atol=0.0, M=M, restart=50,
                             maxiter=MAX_ITERATIONS, callback=tick, callback_type="pr_norm")
        res = A @ x - b
        rel = float(np.linalg.norm(res)) / bnorm if bnorm > 0 else float(np.linalg.norm(res))
        if info != 0 or not np.all(np.isfinite(x)):
            raise ViscousSolveFailed(name, count[0], rel, int(np.argmax(np.abs(res))))
        return x, count[0]

    return solve, walls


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
    solve, walls = _system(ctx, s, theta * dt * ctx.nu, rtol, preconditioner, refresh)
    out, iters = [], []
    for k, (name, vel) in enumerate((("u", s.u), ("v", s.v))):
        b = vel[:nf] + dt * ctx.g[k] + walls[k]
        if theta < 1.0:
            b = b + ((1.0 - theta) * dt * ctx.nu) * lap[k]
        x, n = solve(name, b, vel[:nf])
        out.append(x)
        iters.append(n)
    return out[0], out[1], {"iterations_u": iters[0], "iterations_v": iters[1]}


# TR-BDF2 [BANK1985], [HS1996]: a trapezoidal stage to t + gamma dt, then BDF2
# through t, t + gamma dt and t + dt.  With gamma = 2 - sqrt 2 both stages
# solve with the same matrix, I - (gamma / 2) dt nu L, so one factorisation
# serves both.  Second order and L-stable: it damps the stiff modes of an
# impulsive start as backward Euler does, where Crank-Nicolson rings.  (Second
# order for the viscous sub-step: the walls' velocities and g are held at t^n
# over both stages, and the step as a whole is first order in any case, by the
# pressure correction that follows.)
TRBDF2_GAMMA = 2.0 - math.sqrt(2.0)


def trbdf2_update(ctx, s, dt, rtol, lap, preconditioner=None, refresh=True):
    """V* by TR-BDF2 (above), g and the walls held over the step:

        (I - a dt nu L) V^g = V^n + gamma dt g + a dt nu L V^n,          a = gamma / 2
        (I - a dt nu L) V*  = (V^g - (1 - gamma)^2 V^n) / (gamma (2 - gamma)) + a dt g

    lap = (L u^n, L v^n), the explicit pass's Laplacians.  Returns (us, vs,
    stats) as :func:`implicit_update`, the iterations of both stages summed.
    """
    nf = ctx.nf
    gam = TRBDF2_GAMMA
    a = 0.5 * gam                      # = (1 - gamma) / (2 - gamma)
    solve, walls = _system(ctx, s, a * dt * ctx.nu, rtol, preconditioner, refresh)
    out, iters = [], []
    for k, (name, vel) in enumerate((("u", s.u), ("v", s.v))):
        vn = vel[:nf]
        b = vn + gam * dt * ctx.g[k] + (a * dt * ctx.nu) * lap[k] + walls[k]
        vg, n1 = solve(f"{name} (TR stage)", b, vn)
        b = (vg - (1.0 - gam) ** 2 * vn) / (gam * (2.0 - gam)) + a * dt * ctx.g[k] + walls[k]
        x, n2 = solve(f"{name} (BDF2 stage)", b, vg)
        out.append(x)
        iters.append(n1 + n2)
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
# The stages cover dt nu times a bound on ||L||_inf (the row bounds of
# operators.gradient_laplacian), recomputed every step: an estimate of rho(L) by
# power iteration, refreshed every 500 steps with a safety factor of 1.25,
# was exceeded by the true rho within 5 steps of the mixer's flow (+19 %
# measured at Re 0.01, 800 particles) and let a run diverge.
RKC_DAMPING = 0.05
# ... and at most this much where the stages have slack (damping_for)
RKC_MAX_DAMPING = 1.0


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
    """The fewest stages whose stability interval covers z >= 0 (dt nu times a bound
    on rho(L): :func:`rkc_update`)."""
    if not (math.isfinite(z) and z >= 0.0):
        raise ValueError(f"RKC: dt nu ||L|| must be finite and >= 0, got {z}")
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


def stage_operator(ctx, s, a):
    """(cur, prev, mu, nu_, c) -> mu cur + nu_ prev + c F(cur), F(V) = g + nu L V with
    L of eq. 8 (the step's pair coefficients ``a``) and the wall and ghost
    velocities of eq. 36 refilled from cur: one stage of :func:`chebyshev_stages`
    in one pass (operators.rkc_stage).  cur, prev: (u, v) of the fluid."""
    nf = ctx.nf
    nl = ctx.nl
    uf = s.u.copy()
    vf = s.v.copy()
    gx, gy = float(ctx.g[0]), float(ctx.g[1])

    def stage(cur, prev, mu, nu_, c):
        uf[:nf] = cur[0]
        vf[:nf] = cur[1]
        bc.boundary_velocity(nf, nl.start, nl.j, nl.rx, nl.ry, nl.w, ctx.bnx, ctx.bny,
                             ctx.bdepth, ctx.bu, ctx.bv, ctx.bomega, uf, vf)
        return op.rkc_stage(nf, nl.start, nl.j, a, uf, vf, prev[0], prev[1], mu, nu_, c,
                            gx, gy, ctx.nu)
    return stage


def linear_stage(rate):
    """The stage of :func:`chebyshev_stages` for any rate(Y) (a tuple of arrays)."""
    def stage(cur, prev, mu, nu_, c):
        return tuple(mu * x + nu_ * p + c * f for x, p, f in zip(cur, prev, rate(cur)))
    return stage


def norm_weights(ctx):
    """Per particle, the absolute row sum of its velocity in terms of the fluid's:
    1 for fluid, g_b sum_f W_bf for a wall or ghost particle b (its no-slip value
    of eq. 36, u_b = c_b - g_b sum_f W_bf u_f; boundaries.velocity_coupling).
    The weights of operators.gradient_laplacian's bound on ||L_eff||_inf."""
    nl, nf = ctx.nl, ctx.nf
    w = np.ones(nf + ctx.bnx.size)
    if ctx.bnx.size:
        g, wsum = bc.velocity_coupling(nf, nl.start, nl.j, nl.rx, nl.ry, nl.w, ctx.bnx,
                                       ctx.bny, ctx.bdepth)
        w[nf:] = g * wsum
    return w


def chebyshev_stages(y0, f0, stage, dt, nstage, damping=None):
    """Y_s of the s-stage first-order RKC method for dY/dt = F(Y) [VHS1980]:

    Y_0 = y0,  Y_1 = Y_0 + (w1 / w0) dt f0  (f0 = F(y0)),
    Y_j = mu_j Y_{j-1} + nu_j Y_{j-2} + mu~_j dt F(Y_{j-1}),  j = 2..s,
    mu_j = 2 w0 T_{j-1} / T_j,  nu_j = -T_{j-2} / T_j,  mu~_j = 2 w1 T_{j-1} / T_j
    (T_j = T_j(w0); mu_j + nu_j = 1).  For F(Y) = lambda Y this is
    R_s(dt lambda) y0 with R_s(z) = T_s(w0 + w1 z) / T_s(w0).  y0 and f0 are
    tuples of arrays (the velocity components); stage(Y_{j-1}, Y_{j-2}, mu_j,
    nu_j, mu~_j dt) returns Y_j (:func:`stage_operator`, :func:`linear_stage`).
    """
    w0, w1, T = chebyshev_coefficients(nstage, damping)
    prev = y0
    cur = tuple(y + (w1 / w0) * dt * f for y, f in zip(y0, f0))
    for j in range(2, nstage + 1):
        mu, nu_, mt = 2.0 * w0 * T[j - 1] / T[j], -T[j - 2] / T[j], 2.0 * w1 * T[j - 1] / T[j]
        prev, cur = cur, stage(cur, prev, mu, nu_, mt * dt)
    return cur


def rkc_update(ctx, s, dt, lap, a, bound):
    """V* by :func:`chebyshev_stages` for dV/dt = F(V) = g + nu L V (eqs. 20-21 with
    the Laplacian of eq. 8, walls of eq. 36 at t^n), with the fewest stages whose
    interval covers dt nu ``bound`` (>= ||L_eff||_inf >= rho(L_eff)).  lap, a,
    bound: (L u^n, L v^n), the pair coefficients of L and the bound, all from the
    scheme's operator pass (operators.gradient_laplacian), so F(V^n) costs
    nothing and the later stages apply the coefficients.  Returns (us, vs, stages).
    """
    nf = ctx.nf
    z = dt * ctx.nu * bound
    nstage = stages_for(z)
    g = ctx.g
    f0 = (g[0] + ctx.nu * lap[0], g[1] + ctx.nu * lap[1])
    us, vs = chebyshev_stages((s.u[:nf], s.v[:nf]), f0, stage_operator(ctx, s, a), dt, nstage,
                              damping_for(nstage, z))
    return us, vs, nstage
