"""The two time-integration schemes behind one step interface (paper section 4).

Both use the same corrected operators, wall treatment and shifting, so that -
as in the paper - they differ only in how the pressure is computed.

``standard`` (eqs. 14-17):
    rho^{n+1} = rho^n (1 - dt <div V>^n),  p^{n+1} = p0 + c^2 (rho^{n+1} - rho0)
    V^{n+1}   = V^n + dt (g + nu lap V)^n - dt (grad p / rho)^{n+1}
``recoupled`` (eqs. 18-27, Fatehi & Manzari 2011):
    V*        = V^n + dt (g + nu lap V)^n                                  (20-21)
    rho^{n+1} = rho^n / (1 + dt (<div V*> - dt <lap p / rho + d_i u_j d_j u_i>^n))  (24)
    V^{n+1}   = V* - dt (grad p / rho)^{n+1}                                (25)
The pressure-Laplacian term of eq. 24 (div(grad p / rho) ~ lap p / rho)
re-couples pressure and velocity and damps the checkerboard pressure noise of
the standard scheme.  The convective term d_i u_j d_j u_i is this project's
addition (see step_recoupled); SolverOptions(convective_divergence=False)
drops it, as printed in the paper.  In both: r^{n+1} = r^n + dt V^{n+1} (26) and
C^{n+1} = C^n + dt alpha lap C^n (17, 27).

Each function takes the Simulation's step context ``ctx`` (neighbour list,
volumes, B, B^, E already computed for the current positions), the state and
``extra``: scalar fields (rows, boundary values filled) whose gradient and
Laplacian the step should compute in the same pass (the concentration), and
``conservative``: fields that need only the conservative Laplacian.  It
returns the new fluid velocity, density and pressure, the gradients that
shifting needs, the extra fields' gradients and Laplacians, and the
conservative Laplacians.
"""

import numpy as np

from . import boundaries as bc
from . import operators as op


def _grad_lap(ctx, s, fields, conservative):
    nl = ctx.nl
    fc = np.stack(conservative) if conservative else np.empty((0, s.u.size))
    return op.gradient_laplacian(ctx.nf, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy,
                                 ctx.V, ctx.B, ctx.Bh, ctx.E, fields, s.m, s.rho, fc)


def _grad(ctx, fields):
    nl = ctx.nl
    return op.gradient(ctx.nf, nl.start, nl.j, nl.gx, nl.gy, ctx.V, ctx.B, fields)


def _boundary_velocity(ctx, u, v):
    nl = ctx.nl
    bc.boundary_velocity(ctx.nf, nl.start, nl.j, nl.rx, nl.ry, nl.w, ctx.bnx, ctx.bny,
                         ctx.bdepth, ctx.bu, ctx.bv, ctx.bomega, u, v)


def _boundary_pressure(ctx, p, rho):
    nl = ctx.nl
    bc.boundary_pressure(ctx.nf, nl.start, nl.j, nl.rx, nl.ry, nl.w, ctx.bgax, ctx.bgay,
                         p, rho, ctx.p0)


def _divergence(ctx, u, v):
    nl = ctx.nl
    return op.divergence(ctx.nf, nl.start, nl.j, nl.gx, nl.gy, ctx.V, ctx.B, u, v)


def _viscous_update(ctx, s, dt, lap_u, lap_v):
    nf = ctx.nf
    us = s.u[:nf] + dt * (ctx.g[0] + ctx.nu * lap_u)
    vs = s.v[:nf] + dt * (ctx.g[1] + ctx.nu * lap_v)
    return us, vs


def step_recoupled(ctx, s, dt, extra=(), conservative=()):
    """Paper eqs. 18-27.  s: state arrays (u, v, p, rho over all particles)."""
    nf = ctx.nf
    _boundary_velocity(ctx, s.u, s.v)
    _boundary_pressure(ctx, s.p, s.rho)
    fields = np.stack((s.u, s.v, s.p, *extra))
    grads, laps, lapc = _grad_lap(ctx, s, fields, conservative)
    us, vs = _viscous_update(ctx, s, dt, laps[0], laps[1])
    ufull = s.u.copy()
    vfull = s.v.copy()
    ufull[:nf] = us
    vfull[:nf] = vs
    _boundary_velocity(ctx, ufull, vfull)
    div_star = _divergence(ctx, ufull, vfull)
    rho_n = s.rho[:nf]
    # eq. 23 predicts div V^{n+1} on the old positions; along the particle paths
    # D(div V)/Dt also holds -d_i u_j d_j u_i, which in steady flow balances
    # lap p / rho (rigid rotation: both 2 omega^2).  Without it the density of a
    # rotating fluid grows by 2 (omega dt)^2 every step (measured: +3 % mean
    # density after 7 revolutions of the mixer).  ctx.convective = False gives
    # eq. 24 exactly as printed.
    pdiv = laps[2] / rho_n
    if ctx.convective:
        gu, gv = grads[0], grads[1]
        pdiv = pdiv + (gu[:, 0] ** 2 + 2.0 * gu[:, 1] * gv[:, 0] + gv[:, 1] ** 2)
    rho_new = rho_n / (1.0 + dt * (div_star - dt * pdiv))
    return (_pressure_correction(ctx, s, dt, us, vs, rho_new, grads)
            + (grads[3:], laps[3:], lapc))


def step_standard(ctx, s, dt, extra=(), conservative=()):
    """Paper eqs. 14-17."""
    _boundary_velocity(ctx, s.u, s.v)
    fields = np.stack((s.u, s.v, *extra))
    grads, laps, lapc = _grad_lap(ctx, s, fields, conservative)
    # corrected divergence (eq. 5) = trace of the corrected velocity gradient
    div = grads[0][:, 0] + grads[1][:, 1]
    us, vs = _viscous_update(ctx, s, dt, laps[0], laps[1])
    rho_new = s.rho[:ctx.nf] * (1.0 - dt * div)
    return (_pressure_correction(ctx, s, dt, us, vs, rho_new, grads)
            + (grads[2:], laps[2:], lapc))


def _pressure_correction(ctx, s, dt, us, vs, rho_new, grads):
    """Shared tail: p^{n+1} from eq. 15, V^{n+1} = V* - dt grad p^{n+1} / rho^{n+1}."""
    nf = ctx.nf
    p_new = s.p.copy()
    p_new[:nf] = ctx.p0 + ctx.c0 ** 2 * (rho_new - ctx.rho0)
    rho_full = s.rho.copy()
    rho_full[:nf] = rho_new
    _boundary_pressure(ctx, p_new, rho_full)
    gp = _grad(ctx, p_new[None, :])[0]
    u_new = us - dt * gp[:, 0] / rho_new
    v_new = vs - dt * gp[:, 1] / rho_new
    return u_new, v_new, rho_new, p_new[:nf], grads[0], grads[1], gp


SCHEMES = {"recoupled": step_recoupled, "standard": step_standard}
