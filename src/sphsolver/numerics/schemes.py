"""The two time-integration schemes behind one step interface (paper section 4) [SSF2014].

Both use the same corrected operators, wall treatment and shifting, so that -
as in the paper - they differ only in how the pressure is computed.

``standard`` (eqs. 14-17) [SSF2014, eq. 14]:
    rho^{n+1} = rho^n (1 - dt <div V>^n),  p^{n+1} = p0 + c^2 (rho^{n+1} - rho0)
    V^{n+1}   = V^n + dt (g + nu lap V)^n - dt (grad p / rho)^{n+1}
``recoupled`` (eqs. 18-27) [SSF2014, eq. 24], [FM2012]:
    V*        = V^n + dt (g + nu lap V)^n                                  (20-21)
    rho^{n+1} = rho^n / (1 + dt (<div V*> - dt <lap p / rho + d_i u_j d_j u_i>^n))  (24)
    V^{n+1}   = V* - dt (grad p / rho)^{n+1}                                (25)
The pressure-Laplacian term of eq. 24 (div(grad p / rho) ~ lap p / rho)
re-couples pressure and velocity and damps the checkerboard pressure noise of
the standard scheme.  The convective term d_i u_j d_j u_i is this project's
addition (see :func:`convective_correction`); SolverOptions(convective_divergence=False)
drops it, as printed in the paper.  In both: r^{n+1} = r^n + dt V^{n+1} (26) and
C^{n+1} = C^n + dt alpha lap C^n (17, 27).

The density update is written once, as a list of terms
-------------------------------------------------------
Each :class:`DensityTerm` is one function of the quantities the step already
has (:class:`DensityInputs`) that returns a rate in 1/s, and belongs to one of
two parts of the update:

    RATE      R: the volumetric strain rate, -(1/rho) D rho / Dt (div V, ...)
    COUPLING  P: the re-coupling terms of eq. 24, which enter as R - dt P

A scheme's :class:`DensityUpdate` lists its terms (each part is summed in list
order, left to right) and its ``combine``: the standard scheme's explicit
rho^n (1 - dt R) or the re-coupled scheme's implicit rho^n / (1 + dt (R - dt P)).
A new term is one function and one entry, as delta-SPH density diffusion
[MC2009] is (:func:`density_diffusion`, switched on by the step context's
``density_diffusion`` = delta > 0):

    DENSITY_DIFFUSION = DensityTerm("density_diffusion", RATE, density_diffusion,
                                    flag="density_diffusion")
    STANDARD_DENSITY = DensityUpdate((VELOCITY_DIVERGENCE, DENSITY_DIFFUSION), explicit_update)

Each step function takes the Simulation's step context ``ctx``
(:class:`sphsolver.numerics.simulation._Context`: neighbour list, volumes, B, B^, E
already computed for the current positions), the state and
``extra``: scalar fields (rows, boundary values filled) whose gradient and
Laplacian the step should compute in the same pass (the concentration), and
``conservative``: fields that need only the conservative Laplacian.  It
returns the new fluid velocity, density and pressure, the gradients that
shifting needs, the extra fields' gradients and Laplacians, the
conservative Laplacians, and the viscous acceleration nu lap V^n that the
wall pressure used (None unless SolverOptions.viscous_wall_pressure).
"""

from dataclasses import dataclass

import numpy as np

from . import boundaries as bc
from . import operators as op
from . import options
from . import viscous


def _grad_lap(ctx, s, fields, conservative):
    """Corrected gradient (eq. 4) [BL1999] and Laplacian (eq. 8) [FM2011] of the
    rows of ``fields``; conservative Laplacian [CM1999] of ``conservative``; and,
    for the RKC viscous step, the Laplacian's pair coefficients and the bound on
    its norm with the walls inside (None without it)."""
    nl, nf = ctx.nl, ctx.nf
    fc = np.stack(conservative) if conservative else np.empty((0, s.u.size))
    store = {}
    if ctx.chebyshev:
        store = dict(coefficients=np.empty(nl.start[nf]), weights=viscous.norm_weights(ctx),
                     row_bounds=np.empty(nf))
    grads, laps, lapc = op.gradient_laplacian(nf, nl.start, nl.j, nl.rx, nl.ry, nl.r,
                                              nl.gx, nl.gy, ctx.V, ctx.B, ctx.Bh, ctx.E,
                                              fields, s.m, s.rho, fc, **store)
    rkc = ((store["coefficients"], float(store["row_bounds"].max(initial=0.0)))
           if store else None)
    return grads, laps, lapc, rkc


def _grad(ctx, fields):
    """Corrected gradient (eq. 4) [SSF2014, eq. 4], [BL1999]."""
    nl = ctx.nl
    return op.gradient(ctx.nf, nl.start, nl.j, nl.gx, nl.gy, ctx.V, ctx.B, fields)


def _boundary_velocity(ctx, u, v):
    """No-slip wall and ghost velocities (eq. 36) [LEE2008], [ADAMI2012]."""
    nl = ctx.nl
    bc.boundary_velocity(ctx.nf, nl.start, nl.j, nl.rx, nl.ry, nl.w, ctx.bnx, ctx.bny,
                         ctx.bdepth, ctx.bu, ctx.bv, ctx.bomega, u, v)


_NO_ACCEL = (np.empty(0), np.empty(0))


def _boundary_pressure(ctx, p, rho, accel=None):
    """Wall and ghost pressures, dp/dn = rho (g - a) . n [SSF2014, eq. 37], [ADAMI2012],
    plus mu lap u . n with SolverOptions.viscous_wall_pressure (boundaries module
    docstring): accel = (ax, ay), the fluid's nu lap u; None takes ctx.wall_accel
    (the last step's, None where the option is off: eq. 37 as printed)."""
    nl = ctx.nl
    if accel is None:
        accel = ctx.wall_accel
    fax, fay = _NO_ACCEL if accel is None else accel
    bc.boundary_pressure(ctx.nf, nl.start, nl.j, nl.rx, nl.ry, nl.w, ctx.bgax, ctx.bgay,
                         p, rho, ctx.p0, fax, fay)


def _wall_accel(ctx, lap_u, lap_v):
    """This step's nu lap V^n over all particles (zero on the boundary) for
    :func:`_boundary_pressure`, or None where the option is off."""
    if ctx.wall_accel is None:
        return None
    n = ctx.V.size
    ax = np.zeros(n)
    ay = np.zeros(n)
    ax[:ctx.nf] = ctx.nu * lap_u
    ay[:ctx.nf] = ctx.nu * lap_v
    return ax, ay


def _divergence(ctx, u, v):
    """Corrected divergence (eq. 5) [SSF2014, eq. 5], [BL1999]."""
    nl = ctx.nl
    return op.divergence(ctx.nf, nl.start, nl.j, nl.gx, nl.gy, ctx.V, ctx.B, u, v)


def _viscous_update(ctx, s, dt, lap_u, lap_v, rkc=None):
    """V* = V^n + dt (g + nu lap V^n) [SSF2014, eq. 20], Laplacian [FM2011];
    or, with ctx.implicit_viscous, (I - dt nu L) V* = V^n + dt g (sphsolver.numerics.viscous);
    or, with ctx.viscous_trbdf2, by TR-BDF2 (viscous.trbdf2_update);
    or, with ctx.chebyshev, by Runge-Kutta-Chebyshev stages (viscous.rkc_update)."""
    if ctx.chebyshev:
        us, vs, _ = viscous.rkc_update(ctx, s, dt, (lap_u, lap_v), *rkc)
        return us, vs
    if ctx.viscous_trbdf2:
        us, vs, _ = viscous.trbdf2_update(ctx, s, dt, ctx.viscous_rtol, (lap_u, lap_v),
                                          ctx.viscous_preconditioner, ctx.viscous_refresh)
        return us, vs
    if ctx.implicit_viscous:
        us, vs, _ = viscous.implicit_update(ctx, s, dt, ctx.viscous_rtol, ctx.viscous_theta,
                                            (lap_u, lap_v), ctx.viscous_preconditioner,
                                            ctx.viscous_refresh)
        return us, vs
    nf = ctx.nf
    us = s.u[:nf] + dt * (ctx.g[0] + ctx.nu * lap_u)
    vs = s.v[:nf] + dt * (ctx.g[1] + ctx.nu * lap_v)
    return us, vs


# ------------------------------------------------------------ density update
RATE = "rate"          # part R: volumetric strain rate, -(1/rho) D rho / Dt
COUPLING = "coupling"  # part P: re-coupling terms, entering as R - dt P (eq. 24)


@dataclass(frozen=True, eq=False)
class DensityInputs:
    """What a density term may use: the step context, the state, dt, and the
    quantities the scheme's operator pass has already computed.

    ctx            : the step context (:class:`sphsolver.numerics.simulation._Context`)
    s              : the state at t^n (all particles)
    dt             : the time step
    rho_n          : fluid density rho^n, (nf,)
    grad_u, grad_v : corrected gradients (eq. 4) of u^n and v^n, (nf, 2)
    lap_p          : Laplacian (eq. 8) of p^n, (nf,); None if the scheme has none
    u_star, v_star : predicted velocity V* (eqs. 20-21) over all particles,
                     boundary values filled; None if the scheme has none
    """

    ctx: object
    s: object
    dt: float
    rho_n: np.ndarray
    grad_u: np.ndarray
    grad_v: np.ndarray
    lap_p: np.ndarray = None
    u_star: np.ndarray = None
    v_star: np.ndarray = None


@dataclass(frozen=True)
class DensityTerm:
    """One term of the discrete continuity equation.

    name     : short name, as the step functions' docstrings list it
    part     : RATE or COUPLING (see the module docstring)
    evaluate : function(DensityInputs) -> (nf,) rate in 1/s; its docstring
               gives the formula and the source
    flag     : name of a boolean field of the step context that switches the
               term on; '' for a term that is always on
    """

    name: str
    part: str
    evaluate: object
    flag: str = ""

    def active(self, ctx):
        return not self.flag or bool(getattr(ctx, self.flag))


def velocity_divergence(q):
    """Corrected velocity divergence <div V>_i (eq. 5) [SSF2014, eq. 5], [BL1999].

    Of the predicted velocity V* where the scheme has one (re-coupled, eq. 23:
    sum_j V_j (V*_j - V*_i) . B_i grad_i W_ij on the old positions), else of
    V^n as the trace of its corrected gradient from the operator pass
    (standard, eq. 14): d_x u + d_y v.  Zero to round-off for a uniform or
    linear solenoidal velocity field wherever B exists.
    """
    if q.u_star is None:
        return q.grad_u[:, 0] + q.grad_v[:, 1]
    return _divergence(q.ctx, q.u_star, q.v_star)


def pressure_laplacian(q):
    """Re-coupling term lap p^n / rho^n [SSF2014, eq. 24], [FM2012].

    div(grad p / rho) ~ lap p / rho, with the Fatehi-Manzari Laplacian (eq. 8)
    [FM2011].  It couples the density update to the pressure and damps the
    checkerboard pressure noise of the standard scheme.  Zero for a linear
    (e.g. hydrostatic) pressure field.
    """
    return q.lap_p / q.rho_n


def density_diffusion(q):
    """delta-SPH density diffusion, -(delta h c0 / rho_i) D_i [MC2009], [AN2010]
    (operators.density_diffusion; SolverOptions.density_diffusion = delta).

    On fluid-wall pairs too: the wall and ghost densities follow the wall
    pressures of eq. 37 through eq. 15.  Zero for a linear density field, and
    sum_i V_i D_i = 0 over fluid-fluid pairs (it moves density, it makes none).
    """
    ctx, s, nf = q.ctx, q.s, q.ctx.nf
    nl = ctx.nl
    p = s.p.copy()
    _boundary_pressure(ctx, p, s.rho)
    rho = s.rho.copy()
    rho[nf:] = ctx.rho0 + (p[nf:] - ctx.p0) / ctx.c0 ** 2
    grad = op.gradient(nf, nl.start, nl.j, nl.gx, nl.gy, ctx.V, ctx.B, rho[None, :])[0]
    D = op.density_diffusion(nf, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy, ctx.V,
                             rho, grad)
    return -(ctx.density_diffusion * ctx.h * ctx.c0) * D / q.rho_n


def convective_correction(q):
    """d_i u_j d_j u_i = (d_x u)^2 + 2 d_y u d_x v + (d_y v)^2 (this project's addition).

    Eq. 23 predicts div V^{n+1} on the old positions; along the particle paths
    D(div V)/Dt also holds -d_i u_j d_j u_i, which in steady flow balances
    lap p / rho (rigid rotation u = omega x r: lap p / rho = 2 omega^2 and
    d_i u_j d_j u_i = -2 omega^2, so their sum vanishes).  Without it the
    density of a rotating fluid grows by 2 (omega dt)^2 every step (measured:
    +3 % mean density after 7 revolutions of the mixer).  In neither [SSF2014]
    nor [FM2012]; the step context's ``convective`` flag
    (SolverOptions.convective_divergence) switches it, and without it eq. 24
    is evaluated exactly as printed.  Zero for a uniform velocity field.
    """
    gu, gv = q.grad_u, q.grad_v
    return gu[:, 0] ** 2 + 2.0 * gu[:, 1] * gv[:, 0] + gv[:, 1] ** 2


def explicit_update(rho_n, dt, rate, coupling):
    """rho^{n+1} = rho^n (1 - dt R) [SSF2014, eq. 14]: the standard scheme."""
    if coupling is not None:
        raise ValueError("the explicit density update has no re-coupling part")
    return rho_n * (1.0 - dt * rate)


def recoupled_update(rho_n, dt, rate, coupling):
    """rho^{n+1} = rho^n / (1 + dt (R - dt P)) [SSF2014, eq. 24], [FM2012]."""
    return rho_n / (1.0 + dt * (rate - dt * coupling))


@dataclass(frozen=True)
class DensityUpdate:
    """A scheme's continuity equation: its terms and how their sums make rho^{n+1}.

    Each part (R: the RATE terms, P: the COUPLING terms) is summed over its
    active terms in list order, left to right (None if it has none), and
    ``combine(rho_n, dt, R, P)`` returns rho^{n+1}.
    """

    terms: tuple
    combine: object

    @property
    def names(self):
        return tuple(t.name for t in self.terms)

    def part_sum(self, q, part):
        total = None
        for term in self.terms:
            if term.part == part and term.active(q.ctx):
                value = term.evaluate(q)
                total = value if total is None else total + value
        return total

    def __call__(self, q):
        return self.combine(q.rho_n, q.dt, self.part_sum(q, RATE), self.part_sum(q, COUPLING))


VELOCITY_DIVERGENCE = DensityTerm("divergence", RATE, velocity_divergence)
PRESSURE_LAPLACIAN = DensityTerm("pressure_laplacian", COUPLING, pressure_laplacian)
CONVECTIVE_CORRECTION = DensityTerm("convective", COUPLING, convective_correction,
                                    flag="convective")
DENSITY_DIFFUSION = DensityTerm("density_diffusion", RATE, density_diffusion,
                                flag="density_diffusion")

STANDARD_DENSITY = DensityUpdate((VELOCITY_DIVERGENCE, DENSITY_DIFFUSION), explicit_update)
RECOUPLED_DENSITY = DensityUpdate((VELOCITY_DIVERGENCE, DENSITY_DIFFUSION, PRESSURE_LAPLACIAN,
                                   CONVECTIVE_CORRECTION), recoupled_update)
DENSITY_UPDATES = {"recoupled": RECOUPLED_DENSITY, "standard": STANDARD_DENSITY}


# ------------------------------------------------------------------- schemes
def step_recoupled(ctx, s, dt, extra=(), conservative=()):
    """Paper eqs. 18-27 [SSF2014], [FM2012].  s: state arrays (u, v, p, rho over all particles).

    Density terms: divergence, density_diffusion, pressure_laplacian, convective
    (RECOUPLED_DENSITY: rho^n / (1 + dt (div V* - dt (lap p / rho + d_i u_j d_j u_i))), eq. 24;
    density_diffusion only with SolverOptions.density_diffusion > 0).
    """
    nf = ctx.nf
    _boundary_velocity(ctx, s.u, s.v)
    _boundary_pressure(ctx, s.p, s.rho)
    fields = np.stack((s.u, s.v, s.p, *extra))
    grads, laps, lapc, rkc = _grad_lap(ctx, s, fields, conservative)
    us, vs = _viscous_update(ctx, s, dt, laps[0], laps[1], rkc)
    ufull = s.u.copy()
    vfull = s.v.copy()
    ufull[:nf] = us
    vfull[:nf] = vs
    _boundary_velocity(ctx, ufull, vfull)
    rho_new = RECOUPLED_DENSITY(DensityInputs(ctx, s, dt, s.rho[:nf], grads[0], grads[1],
                                              lap_p=laps[2], u_star=ufull, v_star=vfull))
    accel = _wall_accel(ctx, laps[0], laps[1])
    return (_pressure_correction(ctx, s, dt, us, vs, rho_new, grads, accel)
            + (grads[3:], laps[3:], lapc, accel))


def step_standard(ctx, s, dt, extra=(), conservative=()):
    """Paper eqs. 14-17 [SSF2014, eq. 14].

    Density terms: divergence, density_diffusion
    (STANDARD_DENSITY: rho^n (1 - dt div V^n), eq. 14; density_diffusion only with
    SolverOptions.density_diffusion > 0).
    """
    _boundary_velocity(ctx, s.u, s.v)
    fields = np.stack((s.u, s.v, *extra))
    grads, laps, lapc, rkc = _grad_lap(ctx, s, fields, conservative)
    us, vs = _viscous_update(ctx, s, dt, laps[0], laps[1], rkc)
    rho_new = STANDARD_DENSITY(DensityInputs(ctx, s, dt, s.rho[:ctx.nf], grads[0], grads[1]))
    accel = _wall_accel(ctx, laps[0], laps[1])
    return (_pressure_correction(ctx, s, dt, us, vs, rho_new, grads, accel)
            + (grads[2:], laps[2:], lapc, accel))


def _pressure_correction(ctx, s, dt, us, vs, rho_new, grads, accel=None):
    """Shared tail: p^{n+1} from eq. 15, V^{n+1} = V* - dt grad p^{n+1} / rho^{n+1}.

    [SSF2014, eq. 15], [SSF2014, eq. 25].  With a bulk viscosity zeta
    (ctx.bulk_viscosity = zeta / rho0 > 0) the gradient is that of
    p^{n+1} - zeta div V^n, i.e. the bulk stress zeta (div V) I of a Newtonian
    fluid with a second viscosity [LL1987, section 15]: zero for incompressible
    flow, it damps sound, a standing wave of wavenumber k at the amplitude
    rate (zeta / rho0) k^2 / 2 [LL1987, section 79].  div V^n is the trace of
    the step's corrected velocity gradient, carried to the walls by Shepard
    interpolation (zero normal gradient).  Explicit and lagged: stable_dt adds
    dt <= beta_t BULK_LIMIT dx^2 / (zeta / rho0), and the re-coupling term of
    eq. 24 leaves the bulk stress out.  With the acoustic damper
    (ctx.acoustic, sphsolver.numerics.acoustic) its pressure q of div V^n,
    evaluated at every particle's position, joins the gradient in the same way.
    accel: this step's nu lap V^n for the
    wall pressure (:func:`_boundary_pressure`), or None.
    """
    nf = ctx.nf
    p_new = s.p.copy()
    p_new[:nf] = ctx.p0 + ctx.c0 ** 2 * (rho_new - ctx.rho0)
    rho_full = s.rho.copy()
    rho_full[:nf] = rho_new
    _boundary_pressure(ctx, p_new, rho_full, accel)
    p_grad = p_new
    if ctx.bulk_viscosity > 0.0 or ctx.acoustic is not None:
        div = np.zeros(s.u.size)
        div[:nf] = grads[0][:, 0] + grads[1][:, 1]
    if ctx.bulk_viscosity > 0.0:
        nl = ctx.nl
        bc.boundary_scalar(nf, div.size - nf, nl.start, nl.j, nl.w, div)
        p_grad = p_grad - ctx.rho0 * ctx.bulk_viscosity * div
    if ctx.acoustic is not None:
        p_grad = p_grad + ctx.acoustic.pressure(ctx.x, ctx.y, ctx.V[:nf] * div[:nf], ctx.rho0)
    gp = _grad(ctx, p_grad[None, :])[0]
    u_new = us - dt * gp[:, 0] / rho_new
    v_new = vs - dt * gp[:, 1] / rho_new
    return u_new, v_new, rho_new, p_new[:nf], grads[0], grads[1], gp


SCHEMES = {"recoupled": step_recoupled, "standard": step_standard}
assert SCHEMES.keys() == options.SCHEMES.keys(), "sphsolver.numerics.options.SCHEMES lists the schemes"
