"""Implicit viscous step: backward Euler on the corrected Laplacian (eq. 8).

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
"""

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


def system_matrix(ctx, scale):
    """A = I - scale L_eff (CSR), assembled in one Numba pass (operators.implicit_viscous_matrix),
    and wall(c) = L_fb c, the boundary particles' part of L for wall values c."""
    nl, nf = ctx.nl, ctx.nf
    start = nl.start
    m = int(start[nf])
    a = op.laplacian_coefficients(nf, start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy, ctx.V,
                                  ctx.B, ctx.Bh, ctx.E)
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
