"""Simulation loop: state, adaptive time step (eq. 28), schemes, shifting, watchdog.

Python orchestrates; every per-particle loop is a Numba kernel.  A scene pays
only for the physics it declares: concentration transport (eq. 27) only if the
scene has a concentration field, gravity only if g != 0, shifting only if its
coefficient is > 0.
"""

import math
from dataclasses import asdict, dataclass, replace

import numba as nb
import numpy as np

from . import acoustic, neighbours
from . import operators as op
from . import schemes
from .boundaries import boundary_scalar, wall_clearance
from .kernel import wendland_w
from .motion import Fixed
from .options import SolverOptions  # noqa: F401  (re-exported: simulation.SolverOptions)
from .shifting import ANTI_CLUMPING, apply_shift, concentration_gradient, shift_vector
from .viscous import Preconditioner, ViscousSolveFailed


class SimulationDiverged(RuntimeError):
    """Raised by the watchdog: says when (step, time), where (particle, position), what."""

    def __init__(self, step, time, particle, position, reason):
        self.step, self.time, self.particle = step, time, particle
        self.position, self.reason = position, reason
        super().__init__(
            f"simulation diverged at step {step}, t = {time:.6g} s: {reason} "
            f"(fluid particle {particle} at x = {position[0]:.6g}, y = {position[1]:.6g})")


class _State:
    __slots__ = ("x", "y", "u", "v", "rho", "p", "C", "m")


BULK_LIMIT = 4.0   # dt <= beta_t BULK_LIMIT dx^2 / zeta (stable_dt)


@dataclass(frozen=True, eq=False)
class _Context:
    """Per-step quantities shared by the operators of one step (``Simulation._context``).

    Built once per step for the current positions and read by the schemes
    (:mod:`.schemes`), the boundary kernels and shifting; nothing changes it.
    n = nf + nb particles, fluid first; "boundary" arrays have one entry per
    boundary particle (wall row and ghost rows, in the scene's body order).
    """

    # particles and pairs
    nf: int                  # number of fluid particles (rows 0 .. nf-1)
    nl: "neighbours.NeighbourList"  # CSR pair list: start, j, rx, ry, r, w, gx, gy
    V: np.ndarray            # (n,) volumes m / rho (boundary: m / rho0)
    # operator corrections for the fluid rows [BL1999], [FM2011]
    B: np.ndarray            # (nf, 4) Bonet-Lok matrix (eq. 6), rows [B11, B12, B21, B22]
    Bh: np.ndarray           # (nf, 3) Laplacian tensor B^ (eq. 9), rows [B11, B12, B22]
    E: np.ndarray            # (nf, 2) E_i = sum_j c_ij e_ij (gradient term of eq. 8)
    R: np.ndarray            # (nf, 2) shifting vector sum_j V_j r_ij W_ij (eq. 29)
    # boundary particles at this step's time: rigid motion and geometry
    bu: np.ndarray           # (nb,) rigid-body velocity x at the particle
    bv: np.ndarray           # (nb,) rigid-body velocity y
    bomega: np.ndarray       # (nb,) angular velocity of the particle's body
    bgax: np.ndarray         # (nb,) g - a (body acceleration), x: wall pressure (eq. 37)
    bgay: np.ndarray         # (nb,) g - a, y
    bnx: np.ndarray          # (nb,) unit wall normal into the fluid, x
    bny: np.ndarray          # (nb,) unit wall normal, y
    bdepth: np.ndarray       # (nb,) depth behind the wall surface (0: wall row)
    # physics of the scene
    g: np.ndarray            # (2,) gravity
    nu: float                # kinematic viscosity
    c0: float                # speed of sound of the equation of state (eq. 15)
    rho0: float              # reference density
    p0: float                # background pressure
    # solver options the schemes read
    convective: bool         # recoupled: add d_i u_j d_j u_i to eq. 24 (convective_divergence)
    h: float = 0.0                  # kernel support radius
    density_diffusion: float = 0.0  # delta of delta-SPH (schemes.density_diffusion); 0: off
    bulk_viscosity: float = 0.0     # zeta / rho0 (schemes._pressure_correction); 0: off
    acoustic: object = None         # acoustic.BoxModes of the acoustic damper; None: off
    x: np.ndarray = None            # positions of all particles (the acoustic damper's modes)
    y: np.ndarray = None
    implicit_viscous: bool = False  # backward Euler / Crank-Nicolson predictor (viscous)
    viscous_rtol: float = 1e-10     # its GMRES tolerance
    viscous_theta: float = 1.0      # 1: backward Euler, 0.5: Crank-Nicolson
    viscous_trbdf2: bool = False    # the TR-BDF2 predictor (viscous.trbdf2_update)
    viscous_preconditioner: object = None  # its viscous.Preconditioner, kept by the Simulation
    viscous_refresh: bool = True    # refactorise it this step (particles re-ordered)
    chebyshev: bool = False         # the RKC viscous predictor (viscous.rkc_update)
    wall_accel: tuple = None        # (ax, ay) = nu lap V of the last step over all particles,
    #                                 for the wall pressure (viscous_wall_pressure); None: off


@nb.njit(cache=True)
def _watch(nf, x, y, u, v, rho, p, C, rho0, tol, lo, hi, periodic):
    """First offending fluid particle and a code (0: fine, 1: NaN, 2: left domain, 3: density).

    C may be empty (no concentration field).
    """
    for i in range(nf):
        if not (math.isfinite(x[i]) and math.isfinite(y[i]) and math.isfinite(u[i])
                and math.isfinite(v[i]) and math.isfinite(rho[i]) and math.isfinite(p[i])):
            return i, 1
    for i in range(C.size if C.size < nf else nf):
        if not math.isfinite(C[i]):
            return i, 1
    for i in range(nf):
        if (not periodic[0] and (x[i] < lo[0] or x[i] > hi[0])) or \
           (not periodic[1] and (y[i] < lo[1] or y[i] > hi[1])):
            return i, 2
    worst = -1
    err = tol
    for i in range(nf):
        e = abs(rho[i] / rho0 - 1.0)
        if e > err:
            err = e
            worst = i
    if worst >= 0:
        return worst, 3
    return -1, 0


@nb.njit(cache=True)
def _crossed_wall(nf, start, nbr, rx, ry, r, bnx, bny, bdepth, near, limit):
    """First fluid particle that lies behind every wall surface around it.

    Over the visible wall-row particles (depth 0) in the support of fluid
    particle f, height = (r_f - r_b) . n_b; f has crossed a wall if it is within
    ``near`` (= dx) of one of them and the largest height is below -limit.
    Taking the largest keeps fluid beside a convex corner (behind the plane of
    one face, in front of the other) from counting as a crossing; a particle that
    has gone through a wall by less than the visibility tolerance is always
    within dx of some wall particle.  Visibility is symmetric, so the wall rows'
    lists (a few per cent of the pairs) hold every such pair.
    """
    best = np.full(nf, -1e300)
    close = np.zeros(nf, np.bool_)
    for b in range(bnx.size):
        if bdepth[b] != 0.0:
            continue
        i = nf + b
        for k in range(start[i], start[i + 1]):
            f = nbr[k]
            close[f] = close[f] or r[k] < near
            best[f] = max(best[f], -(rx[k] * bnx[b] + ry[k] * bny[b]))
    for f in range(nf):
        if close[f] and best[f] < -limit:
            return f
    return -1


@nb.njit(cache=True)
def _max_speed(n, u, v):
    """max_i |(u_i, v_i)| over the first n entries (0 for none; NaN if any is NaN,
    as numpy's max): exact in any order."""
    s2 = 0.0
    for i in range(n):
        q = u[i] * u[i] + v[i] * v[i]
        if q > s2 or q != q:
            s2 = q
    return math.sqrt(s2)


@nb.njit(cache=True)
def _fluid_volume(nf, m, rho):
    vol = 0.0
    for i in range(nf):
        vol += m[i] / rho[i]
    return vol


@nb.njit(cache=True)
def _rescale_volume(nf, m, rho, p, volume0, p0, c0, rho0):
    """rho *= sum(m / rho) / volume0 and p from the equation of state (eq. 15).

    volume0 from _fluid_volume (the same sum), so a state at its initial
    volume is left bit-for-bit unchanged.
    """
    f = _fluid_volume(nf, m, rho) / volume0
    c2 = c0 * c0
    for i in range(nf):
        rho[i] *= f
        p[i] = p0 + c2 * (rho[i] - rho0)


class Simulation:
    """One scene advanced in time by the chosen scheme."""

    def __init__(self, scene, options=None):
        self.scene = scene
        self.opt = (options or SolverOptions()).validate()
        self.step_fn = schemes.SCHEMES[self.opt.scheme]
        sc = scene
        nf, nbnd = sc.n_fluid, sc.n_boundary
        self.nf, self.nb = nf, nbnd
        n = nf + nbnd
        s = self.s = _State()
        bset = [b.boundary for b in sc.bodies]
        s.x = np.concatenate([sc.fluid_x] + [b.x for b in bset])
        s.y = np.concatenate([sc.fluid_y] + [b.y for b in bset])
        s.u = np.zeros(n)
        s.v = np.zeros(n)
        s.u[:nf] = sc.fluid_u
        s.v[:nf] = sc.fluid_v
        s.p = np.full(n, float(sc.p0))
        s.p[:nf] = sc.fluid_p
        s.rho = sc.rho0 + (s.p - sc.p0) / sc.c0 ** 2
        s.m = np.full(n, sc.rho0 * sc.dx ** 2)
        s.C = None
        if sc.has_concentration:
            s.C = np.zeros(n)
            s.C[:nf] = sc.fluid_C
        self.ids = np.arange(nf)
        self._volume0 = _fluid_volume(nf, s.m, s.rho)
        # boundary reference data (constant) and its body index
        self._bref = [(b.boundary.x, b.boundary.y, b.boundary.nx, b.boundary.ny) for b in sc.bodies]
        self.bdepth = np.concatenate([b.depth for b in bset]) if bset else np.zeros(0)
        self._nl = None  # last neighbour list
        self._preconditioner = Preconditioner()   # implicit viscous step
        self.clearance_acted = 0   # particle-steps the wall clearance limited (diagnostic)
        # placed state of the boundary particles; bodies at rest are placed once
        self._bstate = np.zeros((9, nbnd))
        self._placed = False
        self._fixed = {k for k, b in enumerate(sc.bodies) if isinstance(b.motion, Fixed)}
        self.search = neighbours.NeighbourSearch(sc.h, sc.lo, sc.hi, sc.periodic, nf,
                                                 skin=self.opt.skin * sc.h)
        self.t = 0.0
        self.nstep = 0
        self.dt = 0.0
        self.lo = np.asarray(sc.lo, float)
        self.hi = np.asarray(sc.hi, float)
        self.periodic = np.array(sc.periodic, np.bool_)
        self.g = np.asarray(sc.g, float)
        self.h = sc.h
        # the last step's nu lap V, for the wall pressure (SolverOptions.viscous_wall_pressure)
        self.wall_accel = (np.zeros(n), np.zeros(n)) if self.opt.viscous_wall_pressure else None
        # the box whose sound the acoustic damper damps: the one the fluid fills at t = 0
        self.acoustic = None
        if self.opt.acoustic_damping > 0.0:
            self.acoustic = acoustic.BoxModes.around(sc.fluid_x, sc.fluid_y, sc.dx, sc.c0,
                                                     self.opt.acoustic_damping,
                                                     self.opt.acoustic_modes)
        if len(sc.bodies) and np.any(self.bdepth < -1e-12):
            raise ValueError("boundary depth must be >= 0")

    # ------------------------------------------------------------------ bodies
    def _place_bodies(self, t):
        """Boundary positions, normals, rigid velocities and g - a at time t."""
        nf = self.nf
        if not self.nb:
            z = np.zeros(0)
            return z, z, z, z, z, z, z
        out = self._bstate  # rows x, y, u, v, ax, ay, nx, ny, omega
        off = 0
        for k, (body, (xr, yr, nxr, nyr)) in enumerate(zip(self.scene.bodies, self._bref)):
            n = xr.size
            if k in self._fixed and self._placed:  # walls at rest: already in place
                off += n
                continue
            body.motion.place(t, xr, yr, nxr, nyr, out[:, off:off + n])
            off += n
        self._placed = True
        self.s.x[nf:] = out[0]
        self.s.y[nf:] = out[1]
        return out[2], out[3], self.g[0] - out[4], self.g[1] - out[5], out[6], out[7], out[8]

    # ------------------------------------------------------------- time step
    def stable_dt(self):
        """Eq. 28 with dmin = initial spacing dx (see README, 'time step'), and
        dt <= beta_t BULK_LIMIT dx^2 / (zeta / rho0) with a bulk viscosity."""
        sc = self.scene
        d = sc.dx
        vmax = _max_speed(self.nf, self.s.u, self.s.v)
        if self.nb:
            vmax = max(vmax, self._body_speed())
        lim = [d / (sc.c0 + vmax)]
        gmag = float(np.hypot(*self.g))
        if gmag > 0:
            lim.append(math.sqrt(d / gmag))
        if sc.has_concentration and sc.alpha > 0:
            lim.append(d * d / sc.alpha)
        viscous = d * d / sc.nu if sc.nu > 0 else math.inf
        # the implicit (BE/CN, TR-BDF2) and the RKC viscous steps have no viscous limit; auto
        # takes the RKC one where that limit would be the smallest
        self._mode = self.opt.viscous
        if self._mode == "auto":
            self._mode = "rkc" if viscous < min(lim) else "explicit"
        if self._mode == "explicit":
            lim.append(viscous)
        if self.opt.bulk_viscosity > 0:
            # explicit in every viscous mode; its operator (gradient of the
            # divergence, each over the support h) is softer than the Laplacian:
            # measured in SPHERIC test 6 (9,604 particles), stable at
            # zeta dt / dx^2 = 2.45 and diverging at 3.7, so beta_t 4 dx^2 / zeta
            # (1.0 at beta_t = 0.25) keeps a margin of 2.5
            lim.append(BULK_LIMIT * d * d / self.opt.bulk_viscosity)
        return self.opt.beta_t * min(lim)

    def viscous_mode(self):
        """This step's viscous predictor: explicit, implicit, trbdf2 or rkc (``auto``: as
        stable_dt decided for the current state)."""
        if self.opt.viscous != "auto":
            return self.opt.viscous
        if not hasattr(self, "_mode"):
            self.stable_dt()
        return self._mode

    def _viscous_context(self):
        """The step context's fields that select the viscous predictor."""
        mode = self.viscous_mode()
        return dict(implicit_viscous=mode == "implicit", viscous_trbdf2=mode == "trbdf2",
                    chebyshev=mode == "rkc")

    def _body_speed(self):
        if not hasattr(self, "_bspeed"):
            self._bspeed = 0.0
        return self._bspeed

    # ------------------------------------------------------------------ step
    def _context(self):
        s, nf = self.s, self.nf
        bu, bv, gax, gay, bnx, bny, bom = self._place_bodies(self.t)
        if bu.size:
            self._bspeed = _max_speed(bu.size, bu, bv)
        self._bn = (bnx, bny)
        nl = self.search.update(s.x, s.y, bnx, bny, self.bdepth)
        self._nl = nl
        V = s.m / s.rho
        V[nf:] = s.m[nf:] / self.scene.rho0
        if self.opt.corrected:
            B, Bh, E, R = op.corrections(nf, nl.start, nl.j, nl.rx, nl.ry,
                                         nl.r, nl.w, nl.gx, nl.gy, V, self.opt.condition_limit)
        else:
            B = op.identity_B(nf)
            Bh = np.zeros((nf, 3))
            Bh[:, 0] = 1.0
            Bh[:, 2] = 1.0
            E = op.laplacian_e(nf, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy, V, Bh)
            R = shift_vector(nf, nl.start, nl.j, nl.rx, nl.ry, nl.w, V)
        sc = self.scene
        return _Context(nf=nf, nl=nl, V=V, B=B, Bh=Bh, E=E, R=R,
                        bu=bu, bv=bv, bomega=bom, bgax=gax, bgay=gay, bnx=bnx, bny=bny,
                        bdepth=self.bdepth, g=self.g, nu=sc.nu, c0=sc.c0, rho0=sc.rho0,
                        p0=sc.p0, convective=self.opt.convective_divergence,
                        h=sc.h, density_diffusion=self.opt.density_diffusion,
                        bulk_viscosity=self.opt.bulk_viscosity,
                        acoustic=self.acoustic, x=s.x, y=s.y,
                        **self._viscous_context(),
                        viscous_rtol=self.opt.viscous_rtol,
                        viscous_theta=self.opt.viscous_theta,
                        viscous_preconditioner=self._preconditioner,
                        viscous_refresh=self.nstep % self.opt.reorder_every == 0,
                        wall_accel=self.wall_accel)

    def _concentration_boundary(self, ctx):
        """Wall and ghost C from the fluid: insulated walls, dC/dn = 0 (eq. 35)."""
        nl = ctx.nl
        boundary_scalar(self.nf, self.nb, nl.start, nl.j, nl.w, self.s.C)

    def step(self, dt=None):
        """Advance one step; dt defaults to the adaptive step of eq. 28."""
        if self.nstep % self.opt.reorder_every == 0:
            self._reorder()
        s, nf, sc = self.s, self.nf, self.scene
        ctx = self._context()
        if dt is None:
            dt = self.stable_dt()
            mode = self._viscous_context()   # auto may switch with this dt
            if any(getattr(ctx, k) != v for k, v in mode.items()):
                ctx = replace(ctx, **mode)
        # the concentration's gradient and Laplacian (eq. 27), or its
        # conservative Laplacian, ride along in the scheme's operator pass
        has_C = s.C is not None
        fused = has_C and not self.opt.conservative_diffusion
        if fused:
            self._concentration_boundary(ctx)
        try:
            u, v, rho, p, gu, gv, gp, gx_, lx_, lc_, accel = self.step_fn(
                ctx, s, dt, (s.C,) if fused else (), (s.C,) if has_C and not fused else ())
        except ViscousSolveFailed as err:   # the watchdog's form: when, where, what
            i = err.row
            raise SimulationDiverged(self.nstep, self.t, int(self.ids[i]),
                                     (float(s.x[i]), float(s.y[i])), str(err)) from None
        s.u[:nf], s.v[:nf], s.rho[:nf], s.p[:nf] = u, v, rho, p
        self._grad_v = (gu, gv)   # kept for diagnostics (viscous_dissipation)
        if accel is not None:
            self.wall_accel = accel
        if has_C:
            gC, lapC = (gx_[0], lx_[0]) if fused else (None, lc_[0])
            s.C[:nf] += dt * (sc.alpha * lapC)
        s.x[:nf] += dt * u
        s.y[:nf] += dt * v
        if self.opt.wall_clearance > 0.0 and self.nb:
            self._hold_clearance(ctx, dt, u, v)
        if self.opt.shifting > 0.0:
            none = np.empty(0)
            apply_shift(self._shift(ctx, dt, u, v), s.x[:nf], s.y[:nf], s.u[:nf], s.v[:nf],
                        s.p[:nf], s.rho[:nf], s.C[:nf] if fused else none, gu, gv, gp,
                        gC if fused else np.empty((0, 2)), sc.c0)
        if self.opt.volume_constraint:
            self._hold_volume()
        self._wrap()
        self.t += dt
        self.nstep += 1
        self.dt = dt
        self._watchdog()

    def _shift(self, ctx, dt, u, v):
        """The shifting displacement (nf, 2) of the configured form (shifting)."""
        if self.opt.shifting_form == "paper":
            return self.opt.shifting * ctx.R
        nl, sc = ctx.nl, self.scene
        grad_c = concentration_gradient(ctx.nf, nl.start, nl.j, nl.w, nl.gx, nl.gy, ctx.V,
                                        wendland_w(sc.dx, sc.h), ANTI_CLUMPING)
        speed = max(float(np.sqrt(np.max(u * u + v * v))) if u.size else 0.0, self._body_speed())
        return (-self.opt.fickian_a * sc.h * speed * dt) * grad_c

    def run_until(self, t_end, callback=None):
        """Step until t_end (the last step is shortened to land on it)."""
        while self.t < t_end * (1.0 - 1e-12):
            dt = min(self.stable_dt(), t_end - self.t)
            self.step(dt)
            if callback is not None:
                callback(self)

    # --------------------------------------------------------------- helpers
    def _hold_volume(self):
        """Rescale the fluid density so that sum m/rho keeps its initial value.

        The corrected divergence (eq. 5) is consistent but not conservative, so
        the density integrated by the continuity equation drifts from the one
        the particle arrangement implies (measured in the mixer: +1.2 % mean
        density per revolution for both schemes).  In a closed or periodic
        domain with rigid bodies the fluid volume is constant, which fixes the
        mean density; local density differences are left as they are.
        """
        sc = self.scene
        _rescale_volume(self.nf, self.s.m, self.s.rho, self.s.p, self._volume0, sc.p0, sc.c0,
                        sc.rho0)

    def _hold_clearance(self, ctx, dt, u, v):
        """No approach below wall_clearance x dx of a wall (boundaries.wall_clearance)."""
        nl = ctx.nl
        dx, dy, acted = wall_clearance(self.nf, nl.start, nl.j, nl.rx, nl.ry, nl.r, ctx.bnx,
                                       ctx.bny, ctx.bdepth, ctx.bu, ctx.bv, u, v, dt,
                                       self.opt.wall_clearance * self.scene.dx)
        if acted:
            self.s.x[:self.nf] += dx
            self.s.y[:self.nf] += dy
        self.clearance_acted += acted

    def _wrap(self):
        s, nf = self.s, self.nf
        for ax, arr in ((0, s.x), (1, s.y)):
            if self.periodic[ax]:
                L = self.hi[ax] - self.lo[ax]
                arr[:nf] = self.lo[ax] + np.mod(arr[:nf] - self.lo[ax], L)

    def _reorder(self):
        """Sort fluid particles by cell (memory locality); self.ids keeps their identity."""
        s, nf = self.s, self.nf
        cx = np.floor((s.x[:nf] - self.lo[0]) / self.h).astype(np.int64)
        cy = np.floor((s.y[:nf] - self.lo[1]) / self.h).astype(np.int64)
        perm = np.lexsort((cx, cy))
        self._preconditioner.operator = None   # its rows follow the old order
        for k in ("x", "y", "u", "v", "rho", "p", "m"):
            a = getattr(s, k)
            a[:nf] = a[:nf][perm]
        if s.C is not None:
            s.C[:nf] = s.C[:nf][perm]
        for a in self.wall_accel or ():
            a[:nf] = a[:nf][perm]
        self.ids = self.ids[perm]

    def _watchdog(self):
        s, nf = self.s, self.nf
        i, code = _watch(nf, s.x, s.y, s.u, s.v, s.rho, s.p,
                         s.C if s.C is not None else np.empty(0), self.scene.rho0,
                         self.opt.max_density_error, self.lo, self.hi, self.periodic)
        if code == 0 and self.nb and self._nl is not None:
            # positions moved since the list was built: still a valid test, as a
            # particle moves far less than dx per step
            nl = self._nl
            i = _crossed_wall(nf, nl.start, nl.j, nl.rx, nl.ry, nl.r, self._bn[0], self._bn[1],
                              self.bdepth, self.scene.dx, 0.25 * self.scene.dx)
            code = 4 if i >= 0 else 0
        if code:
            what = {1: "non-finite value (NaN or inf)",
                    2: "particle left the domain",
                    3: f"density error |rho/rho0 - 1| = {abs(s.rho[i] / self.scene.rho0 - 1):.3g} "
                       f"above {self.opt.max_density_error:g}",
                    4: "particle crossed a wall (behind the surface of its nearest wall particle)"
                    }[code]
            raise SimulationDiverged(self.nstep, self.t, int(self.ids[i]),
                                     (float(s.x[i]), float(s.y[i])), what)

    # -------------------------------------------------------------- outputs
    def fluid(self):
        """Fluid arrays in the scene's original particle order."""
        s, nf = self.s, self.nf
        inv = np.empty(nf, np.int64)
        inv[self.ids] = np.arange(nf)
        out = {k: getattr(s, k)[:nf][inv].copy() for k in ("x", "y", "u", "v", "p", "rho")}
        if s.C is not None:
            out["C"] = s.C[:nf][inv].copy()
        return out

    def diagnostics(self):
        s, nf = self.s, self.nf
        d = {"kinetic_energy": float(0.5 * np.sum(s.m[:nf] * (s.u[:nf] ** 2 + s.v[:nf] ** 2))),
             "max_density_error": float(np.max(np.abs(s.rho[:nf] / self.scene.rho0 - 1.0)))}
        if s.C is not None:
            d["total_concentration"] = float(np.sum(s.m[:nf] * s.C[:nf]) / self.scene.rho0)
        return d

    def velocity_divergence(self):
        """div V^n of the last step per fluid particle, in sim.s order (not
        fluid()'s): the trace of its corrected velocity gradient (eq. 4), taken at
        the step's start, i.e. the div V^n of the bulk stress
        (schemes._pressure_correction).  Zeros before the first step and right
        after a restore.
        """
        if not hasattr(self, "_grad_v"):
            return np.zeros(self.nf)
        gu, gv = self._grad_v
        return gu[:, 0] + gv[:, 1]

    def viscous_divergence(self):
        """D_i = div (L V) per fluid particle (sim.s order), for the current state:
        the corrected divergence (eq. 5) of the viscous predictor's increment
        (eqs. 20-21, L the Laplacian of eq. 8), whose wall and ghost values the
        no-slip rule (eq. 36) sets, as the re-coupled step sets those of V*.

        In incompressible flow div (nu lap u) = 0 in the fluid, but the wall
        holds the increment at its own velocity, so next to a no-slip wall D is
        a layer whose integral across it is the wall value of (lap u) . n, the
        normal pressure gradient mu (lap u) . n of the continuum, independent of
        dx (tests/test_wall_viscous_layer.py).  A diagnostic (issue 14); the
        step does not call it.
        """
        s, nf = self.s, self.nf
        ctx = self._context()
        u, v = s.u.copy(), s.v.copy()
        schemes._boundary_velocity(ctx, u, v)
        _, laps, _, _ = schemes._grad_lap(ctx, s, np.stack((u, v)), ())
        us, vs = u.copy(), v.copy()
        us[:nf] += laps[0]
        vs[:nf] += laps[1]
        schemes._boundary_velocity(ctx, us, vs)
        return (schemes._divergence(ctx, us, vs) - schemes._divergence(ctx, u, v))[:nf]

    def viscous_dissipation(self):
        """Viscous dissipation rate of the fluid, sum_i V_i (2 mu e:e + zeta (div V)^2)
        (W per unit depth).

        e the strain-rate tensor from the corrected velocity gradient (eq. 4) of
        the last step, taken at its start; zeta = rho0 bulk_viscosity, whose
        stress the body forces include (forces.body_force): a diagnostic for the
        energy balance (power in through the bodies = dissipation, in a flow
        that repeats).  0 before the first step.
        """
        if not hasattr(self, "_grad_v"):
            return 0.0
        gu, gv = self._grad_v
        s, nf = self.s, self.nf
        ee2 = 2.0 * gu[:, 0] ** 2 + 2.0 * gv[:, 1] ** 2 + (gu[:, 1] + gv[:, 0]) ** 2
        mu = self.scene.rho0 * self.scene.nu
        V = s.m[:nf] / s.rho[:nf]
        out = mu * np.sum(V * ee2)
        if self.opt.bulk_viscosity > 0.0:
            zeta = self.scene.rho0 * self.opt.bulk_viscosity
            out += zeta * np.sum(V * (gu[:, 0] + gv[:, 1]) ** 2)
        return float(out)

    def checkpoint(self):
        """Everything needed to continue bit-for-bit (plain arrays, for np.savez)."""
        s, nf = self.s, self.nf
        d = {k: getattr(s, k)[:nf].copy() for k in ("x", "y", "u", "v", "rho", "p", "m")}
        if s.C is not None:
            d["C"] = s.C[:nf].copy()
        d["ids"] = self.ids.copy()
        d["t"] = np.float64(self.t)
        d["nstep"] = np.int64(self.nstep)
        d["dt"] = np.float64(self.dt)
        d["boundary_p"] = s.p[nf:].copy()
        # the body speed of the last step enters the next stable_dt (eq. 28)
        d["body_speed"] = np.float64(self._body_speed())
        d["clearance_acted"] = np.int64(self.clearance_acted)
        if self.wall_accel is not None:
            d["wall_accel_x"], d["wall_accel_y"] = (a.copy() for a in self.wall_accel)
        d.update(self.search.state())
        return d

    def restore(self, d):
        s, nf = self.s, self.nf
        if d["x"].size != nf:
            raise ValueError(f"checkpoint has {d['x'].size} fluid particles, scene has {nf}")
        for k in ("x", "y", "u", "v", "rho", "p", "m"):
            getattr(s, k)[:nf] = d[k]
        if s.C is not None:
            s.C[:nf] = d["C"]
        s.p[nf:] = d["boundary_p"]
        self.ids = np.asarray(d["ids"], np.int64).copy()
        self.t = float(d["t"])
        self.nstep = int(d["nstep"])
        self.dt = float(d["dt"])
        self._bspeed = float(d.get("body_speed", 0.0))
        self.clearance_acted = int(d.get("clearance_acted", 0))
        if self.wall_accel is not None:
            if "wall_accel_x" not in d:
                raise ValueError("checkpoint has no wall_accel: made without "
                                 "viscous_wall_pressure, which this run has")
            self.wall_accel = (np.asarray(d["wall_accel_x"], float).copy(),
                               np.asarray(d["wall_accel_y"], float).copy())
            if self.wall_accel[0].size != s.x.size:
                raise ValueError(f"checkpoint's wall_accel has {self.wall_accel[0].size} "
                                 f"entries, the scene {s.x.size} particles")
        self.search.set_state(d)
        self.__dict__.pop("_grad_v", None)   # the last step's gradients: not this state's

    def options_dict(self):
        return asdict(self.opt)
