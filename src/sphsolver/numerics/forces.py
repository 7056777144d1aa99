"""Fluid force on a rigid body from the stress on its surface (paper eqs. 39-41) [SSF2014, eq. 41].

    F = closed integral over the body surface of T . n dA,
    T = -p I + mu (grad u + grad u^T)        (eq. 41, mu = rho0 nu),

n the unit normal pointing out of the body (into the fluid).  The integral is
split into its pressure part (-p n) and its viscous part (mu (G + G^T) n).
With a bulk viscosity zeta (SolverOptions.bulk_viscosity = zeta / rho0) the
stress gains zeta (div u) I [LL1987, section 15], and p in the pressure part is
the mechanical pressure p - zeta div u: the quantity whose gradient the
momentum equation takes (schemes._pressure_correction), so that the force on
the body is the one the fluid feels.  div u at an element is the Shepard mean
of the solver's own div V^n (Simulation.velocity_divergence) over the fluid
the element sees, as the solver carries it to its wall particles: the trace
of the one-sided G_e below is not accurate enough for it (with zeta = 300 nu,
SPHERIC test 6 at Re 100, its truncation error turned the mean C_D from +2.0
to -0.5 at 9,604 particles).

Discretisation (the choice this module makes, and why)
------------------------------------------------------
The surface is a set of elements (points r_e with normal n_e and length ds_e)
in the body's reference pose; :func:`polygon_surface` puts them where the
body's wall-row particles (depth 0) are, i.e. at spacing dx along each face,
with the trapezoidal rule: weight dx inside a face and dx/2 at each end, and
every corner in BOTH of its faces (once with each face's normal).  Each face
then integrates exactly to its length (a wall-row particle weighted dx
would count a side-1 square face as 1 +- dx, depending on which face owns the
corner points, i.e. a +-5 % error of the pressure drag at dx = 0.05).
:func:`boundary_surface` gives the generic alternative (depth-0 particles,
ds = dx) for bodies without straight faces.

At time t the elements are moved with the body (its Motion), and each takes
its values from the fluid it sees, with the solver's own rules: a fluid
particle f within the support radius h of r_e is used if it lies in front of
the element, (r_f - r_e) . n_e > -tol (tol = h / 5, as in the neighbour list).

* pressure ("shepard", the default): the wall pressure of the solver's
  boundary condition (eq. 37 [SSF2014, eq. 37], ``boundaries.boundary_pressure``)
      p_e = sum_f [p_f + rho_f (g - a_e) . (r_e - r_f)] W_ef / sum_f W_ef,
  i.e. the wall pressure the fluid next to the wall is actually driven by
  (dp/dn = rho (g - a) . n; with SolverOptions.viscous_wall_pressure g - a_e
  gains the fluid's nu lap u_f, as the solver's walls do).  "linear": first-order moving-least-squares
  extrapolation of the fluid pressure to r_e (exact for linear pressure fields;
  kept for comparison, it is noisier).
* velocity gradient: the corrected gradient (eq. 4) [BL1999] at r_e over the visible
  fluid alone, with the no-slip wall value u_e = rigid-body velocity at r_e:
      G_e = sum_f V_f (u_f - u_e) (x) (B_e grad_e W_ef),
      B_e = -[sum_f V_f r_ef (x) grad_e W_ef]^-1,
  exact for linear velocity fields although the support is one-sided.

Why not momentum exchange?  Summing "the force of the fluid on the boundary
particles" pair by pair is the surface integral only for a pairwise
antisymmetric (conservative) momentum equation.  This solver's momentum
equation uses the corrected, non-conservative gradient
grad p_i = sum_j V_j (p_j - p_i) B_i grad W_ij, whose boundary-pair part is
the share of the pressure GRADIENT that the ghosts carry, not the wall
pressure times area: in a uniform pressure field it is zero (where the
surface integral of a closed face is p L), and in a uniform gradient it is
~ h x perimeter x grad p instead of the body's volume x grad p.  So the force
is evaluated on the surface instead.

The pairwise alternative (:func:`pairwise_force`, issue 14) is kept beside it
for comparison: the fluid-on-body-particle forces of a conservative momentum
equation, summed pair by pair over the fluid and the body's wall and ghost
particles (with the values the solver's boundary conditions give them), i.e.
the momentum-exchange force of codes whose momentum equation is symmetric.

Drag: D = -F . e with e the direction of motion (+x for test 6), so that a
body pushing through fluid has D > 0; C_D = D / (0.5 rho0 U^2 L) (eq. 39
[SSF2014, eq. 39]; the paper writes |F_x|, which would hide the sign).
"""

import math
from dataclasses import dataclass

import numba as nb
import numpy as np

from .kernel import wendland_dwdr, wendland_w

PRESSURE_MODES = {"shepard": 0, "linear": 1}


@dataclass
class Surface:
    """Surface elements of a body in its reference pose (t = 0)."""

    x: np.ndarray
    y: np.ndarray
    nx: np.ndarray   # unit normal out of the body (into the fluid)
    ny: np.ndarray
    ds: np.ndarray   # element length

    def __post_init__(self):
        for k in ("x", "y", "nx", "ny", "ds"):
            setattr(self, k, np.ascontiguousarray(getattr(self, k), np.float64))

    @property
    def size(self):
        return self.x.size


@dataclass
class BodyForce:
    """Force of the fluid on a body (per unit span), split into its two parts."""

    fx_p: float
    fy_p: float
    fx_v: float
    fy_v: float
    elements: dict = None   # per-element p, traction, ... if requested
    fx_b: float = 0.0       # the bulk stress's share of fx_p, fy_p (bulk viscosity; else 0)
    fy_b: float = 0.0

    @property
    def fx(self):
        return self.fx_p + self.fx_v

    @property
    def fy(self):
        return self.fy_p + self.fy_v


def polygon_surface(vertices, dx):
    """Elements along each edge of a solid polygon at spacing ~dx (trapezoidal weights).

    vertices: corners in any order; normals point out of the polygon.  Every
    edge gets round(length / dx) + 1 points including both corners; the end
    points weigh half a spacing, so each edge integrates exactly to its length.
    """
    V = np.asarray(vertices, float).reshape(-1, 2)
    area = 0.5 * np.sum(V[:, 0] * np.roll(V[:, 1], -1) - np.roll(V[:, 0], -1) * V[:, 1])
    if area < 0:
        V = V[::-1]
    out = []
    for i in range(len(V)):
        p0, p1 = V[i], V[(i + 1) % len(V)]
        L = float(np.hypot(*(p1 - p0)))
        n = max(1, int(round(L / dx)))
        s = np.linspace(0.0, 1.0, n + 1)
        pts = p0 + np.outer(s, p1 - p0)
        t = (p1 - p0) / L
        w = np.full(n + 1, L / n)
        w[0] = w[-1] = 0.5 * L / n
        out.append((pts[:, 0], pts[:, 1], np.full(n + 1, t[1]), np.full(n + 1, -t[0]), w))
    return Surface(*(np.concatenate([o[k] for o in out]) for k in range(5)))


def boundary_surface(boundary, dx):
    """Generic elements: the depth-0 (wall-row) particles of a BoundarySet, ds = dx."""
    k = np.abs(boundary.depth) < 1e-12 * max(dx, 1.0)
    return Surface(boundary.x[k], boundary.y[k], boundary.nx[k], boundary.ny[k],
                   np.full(int(k.sum()), float(dx)))


@nb.njit(cache=True)
def _surface_values(ex, ey, enx, eny, eu, ev, egx, egy, fx, fy, fu, fv, fp, frho, fV, fd,
                    fax, fay, h, tol, mode):
    """Per element: pressure, velocity gradient (dudx, dudy, dvdx, dvdy), #fluid seen,
    and the Shepard mean of the fluid's fd (div V).  fax, fay: the fluid's nu lap u
    in the wall pressure, or empty arrays for eq. 37 as printed (boundaries module
    docstring)."""
    viscous = fax.size > 0
    ne = ex.size
    nf = fx.size
    p = np.zeros(ne)
    d = np.zeros(ne)
    G = np.zeros((ne, 4))
    cnt = np.zeros(ne, np.int64)
    h2 = h * h
    for e in range(ne):
        sw = 0.0
        sp = 0.0
        sd = 0.0
        m11 = m12 = m21 = m22 = 0.0
        gu0 = gu1 = gv0 = gv1 = 0.0
        # linear MLS normal equations for (p, dp/dx, dp/dy) about r_e
        a00 = a01 = a02 = a11 = a12 = a22 = 0.0
        b0 = b1 = b2 = 0.0
        for f in range(nf):
            rx = ex[e] - fx[f]          # r_ef = r_e - r_f
            ry = ey[e] - fy[f]
            r2 = rx * rx + ry * ry
            if r2 >= h2:
                continue
            if -(rx * enx[e] + ry * eny[e]) <= -tol:   # fluid behind the element's face
                continue
            r = math.sqrt(r2)
            w = wendland_w(r, h)
            cnt[e] += 1
            sw += w
            if viscous:
                sp += (fp[f] + frho[f] * ((egx[e] + fax[f]) * rx + (egy[e] + fay[f]) * ry)) * w
            else:
                sp += (fp[f] + frho[f] * (egx[e] * rx + egy[e] * ry)) * w
            sd += fd[f] * w
            dx_ = -rx
            dy_ = -ry
            a00 += w
            a01 += w * dx_
            a02 += w * dy_
            a11 += w * dx_ * dx_
            a12 += w * dx_ * dy_
            a22 += w * dy_ * dy_
            b0 += w * fp[f]
            b1 += w * fp[f] * dx_
            b2 += w * fp[f] * dy_
            if r > 0.0:
                dw = wendland_dwdr(r, h) / r
                wx = fV[f] * dw * rx
                wy = fV[f] * dw * ry
                m11 += rx * wx
                m12 += rx * wy
                m21 += ry * wx
                m22 += ry * wy
                du = fu[f] - eu[e]
                dv = fv[f] - ev[e]
                gu0 += du * wx
                gu1 += du * wy
                gv0 += dv * wx
                gv1 += dv * wy
        if cnt[e] == 0:
            continue
        pe = sp / sw
        d[e] = sd / sw
        if mode == 1:
            det3 = (a00 * (a11 * a22 - a12 * a12) - a01 * (a01 * a22 - a12 * a02)
                    + a02 * (a01 * a12 - a11 * a02))
            sc = a00 * a11 * a22
            if sc > 0.0 and abs(det3) > 1e-8 * sc:
                pe = (b0 * (a11 * a22 - a12 * a12) - a01 * (b1 * a22 - a12 * b2)
                      + a02 * (b1 * a12 - a11 * b2)) / det3
        p[e] = pe
        det = m11 * m22 - m12 * m21
        scale = 0.5 * (abs(m11) + abs(m22))
        if scale > 0.0 and abs(det) > 1e-6 * scale * scale:
            b11 = -m22 / det
            b12 = m12 / det
            b21 = m21 / det
            b22 = -m11 / det
        else:
            b11, b12, b21, b22 = 1.0, 0.0, 0.0, 1.0
        G[e, 0] = b11 * gu0 + b12 * gu1
        G[e, 1] = b21 * gu0 + b22 * gu1
        G[e, 2] = b11 * gv0 + b12 * gv1
        G[e, 3] = b21 * gv0 + b22 * gv1
    return p, G, cnt, d


@nb.njit(cache=True)
def _wall_shear_fit(ex, ey, enx, eny, fx, fy, fw, h, tol):
    """dw/dn at each wall element from the fluid in front of it within h.

    w: the fluid's tangential velocity relative to the wall (fw = (wx, wy) per
    fluid particle); (n, t): a fluid particle's coordinates along the
    element's normal and tangent, in units of h.  The weighted least-squares
    fit w = a n + b n^2 + c n t + d t^2 (zero on the wall: no slip) gives
    a = dw/dn, second-order accurate; the t^2 term takes up the wall's
    curvature (on a curved wall the fluid beside the normal is further from
    the wall than n says, by ~ t^2 / 2R).  Returns (a, number of fluid seen).
    """
    ne = ex.size
    a = np.zeros(ne)
    cnt = np.zeros(ne, np.int64)
    h2 = h * h
    phi = np.empty(4)
    for e in range(ne):
        tx, ty = -eny[e], enx[e]
        M = np.zeros((4, 4))
        rhs = np.zeros(4)
        for f in range(fx.size):
            dx_ = fx[f] - ex[e]
            dy_ = fy[f] - ey[e]
            r2 = dx_ * dx_ + dy_ * dy_
            n = dx_ * enx[e] + dy_ * eny[e]
            if r2 >= h2 or n <= tol:
                continue
            wgt = wendland_w(math.sqrt(r2), h)
            cnt[e] += 1
            n /= h
            t = (dx_ * tx + dy_ * ty) / h
            phi[0] = n
            phi[1] = n * n
            phi[2] = n * t
            phi[3] = t * t
            wt = fw[f, 0] * tx + fw[f, 1] * ty
            for i in range(4):
                rhs[i] += wgt * phi[i] * wt
                for j in range(4):
                    M[i, j] += wgt * phi[i] * phi[j]
        if cnt[e] >= 6 and abs(np.linalg.det(M)) > 1e-10 * M[0, 0] * M[1, 1] * M[2, 2] * M[3, 3]:
            a[e] = np.linalg.solve(M, rhs)[0] / h
    return a, cnt


def wall_shear_stress(sim, body, surface):
    """Viscous shear stress mu dw/dn on each surface element (second order).

    w is the fluid velocity relative to the body's rigid motion, tangential to
    the element; at a no-slip wall the viscous traction is mu (dw/dn) t (the
    normal viscous stress vanishes there).  The linear corrected gradient of
    :func:`body_force` is first order at a wall, where the fluid lies on one
    side only: on Taylor-Couette flow it gives the torque 10 % low at 12
    particles across the gap and 5 % at 24 (tests/test_torque.py has this
    fit's figures).  Returns (tau, tx, ty): the stress and the unit tangent.
    """
    sc = sim.scene
    k = _body_index(sc, body)
    b = sc.bodies[k]
    ex, ey, _, _, _, _ = b.motion.apply(sim.t, surface.x, surface.y)
    enx, eny = b.motion.rotate_vectors(sim.t, surface.nx, surface.ny)
    s, nf = sim.s, sim.nf
    cx, cy, vx, vy, _, _, _, om, _ = b.motion.state(sim.t)
    fx, fy = s.x[:nf], s.y[:nf]
    fw = np.column_stack([s.u[:nf] - (vx - om * (fy - cy)), s.v[:nf] - (vy + om * (fx - cx))])
    enx, eny = np.ascontiguousarray(enx, float), np.ascontiguousarray(eny, float)
    a, _ = _wall_shear_fit(np.ascontiguousarray(ex, float), np.ascontiguousarray(ey, float),
                           enx, eny, fx, fy, fw, float(sc.h), 0.0)
    return sc.rho0 * sc.nu * a, -eny, enx


def _body_index(scene, body):
    if isinstance(body, (int, np.integer)):
        return int(body)
    for k, b in enumerate(scene.bodies):
        if b is body or b.name == body:
            return k
    raise ValueError(f"no body {body!r} in scene {scene.name!r}")


def force_bodies(scene):
    """Indices of the bodies marked force=True."""
    return [k for k, b in enumerate(scene.bodies) if b.force]


def body_force(sim, body, surface=None, pressure="shepard", elements=False,
               bulk_viscosity=None):
    """Force of the fluid on one body of a Simulation at its current time sim.t.

    body    : index, name or Body of sim.scene
    surface : Surface in the body's reference pose (default: its wall-row
              particles, ds = dx; pass :func:`polygon_surface` for polygons)
    pressure: "shepard" (eq. 37, default) or "linear" (see module docstring)
    elements: also return per-element values (x, y, p, p_bulk = zeta div u,
              traction, fluid count)
    bulk_viscosity: zeta / rho0 of the bulk stress (module docstring); default
              the run's SolverOptions.bulk_viscosity (0 for most scenes)

    Uses only the public state: fluid positions, velocities, pressure, density
    and mass (sim.s, the first sim.nf entries), the scene, sim.t, sim.opt,
    sim.velocity_divergence() and sim.wall_accel (the last step's nu lap u, with
    SolverOptions.viscous_wall_pressure).
    """
    if pressure not in PRESSURE_MODES:
        raise ValueError(f"pressure: unknown value {pressure!r}; allowed: "
                         f"{', '.join(PRESSURE_MODES)}")
    sc = sim.scene
    k = _body_index(sc, body)
    b = sc.bodies[k]
    if surface is None:
        surface = boundary_surface(b.boundary, sc.dx)
    t = sim.t
    ex, ey, eu, ev, eax, eay = b.motion.apply(t, surface.x, surface.y)
    enx, eny = b.motion.rotate_vectors(t, surface.nx, surface.ny)
    g = np.asarray(sc.g, float)
    s, nf = sim.s, sim.nf
    fx, fy = s.x[:nf], s.y[:nf]
    h = sc.h
    # fluid near the body only (bounding box of the elements + h)
    near = ((fx > ex.min() - h) & (fx < ex.max() + h) & (fy > ey.min() - h)
            & (fy < ey.max() + h))
    idx = np.nonzero(near)[0]
    rho = s.rho[:nf][idx]
    if bulk_viscosity is None:
        bulk_viscosity = sim.opt.bulk_viscosity
    div = sim.velocity_divergence()[idx] if bulk_viscosity > 0.0 else np.zeros(idx.size)
    # the wall pressure's viscous term, as the solver's last step had it
    fax, fay = ((a[:nf][idx] for a in sim.wall_accel) if sim.wall_accel is not None
                else (np.empty(0), np.empty(0)))
    p, G, cnt, div_e = _surface_values(
        np.ascontiguousarray(ex), np.ascontiguousarray(ey), np.ascontiguousarray(enx),
        np.ascontiguousarray(eny), np.ascontiguousarray(eu, float) * np.ones_like(ex),
        np.ascontiguousarray(ev, float) * np.ones_like(ex),
        np.ascontiguousarray(g[0] - eax) * np.ones_like(ex),
        np.ascontiguousarray(g[1] - eay) * np.ones_like(ex),
        fx[idx], fy[idx], s.u[:nf][idx], s.v[:nf][idx], s.p[:nf][idx], rho,
        s.m[:nf][idx] / rho, div, fax, fay, float(h), 0.2 * float(h), PRESSURE_MODES[pressure])
    p = p - sc.p0 * (cnt > 0)     # gauge: a uniform p0 exerts no net force on a closed body
    p_bulk = sc.rho0 * bulk_viscosity * div_e
    mu = sc.rho0 * sc.nu
    ds = surface.ds
    tpx = -(p - p_bulk) * enx
    tpy = -(p - p_bulk) * eny
    sxx = 2.0 * G[:, 0]
    sxy = G[:, 1] + G[:, 2]
    syy = 2.0 * G[:, 3]
    tvx = mu * (sxx * enx + sxy * eny)
    tvy = mu * (sxy * enx + syy * eny)
    out = BodyForce(float(np.sum(tpx * ds)), float(np.sum(tpy * ds)),
                    float(np.sum(tvx * ds)), float(np.sum(tvy * ds)),
                    fx_b=float(np.sum(p_bulk * enx * ds)), fy_b=float(np.sum(p_bulk * eny * ds)))
    if elements:
        out.elements = dict(x=ex, y=ey, nx=enx, ny=eny, ds=ds, p=p, p_bulk=p_bulk, grad_u=G,
                            traction_p=np.column_stack([tpx, tpy]),
                            traction_v=np.column_stack([tvx, tvy]), n_fluid=cnt)
    return out


SHEAR_METHODS = ("linear", "fit")


def body_torque(sim, body, centre=None, surface=None, pressure="shepard", shear="linear"):
    """Torque of the fluid on a body about ``centre`` (per unit span, N m / m = N).

    The surface-stress integral of :func:`body_force` (eqs. 39-41):
    T = sum_e ((x_e - x_c) t_y - (y_e - y_c) t_x) ds_e with t the pressure plus
    viscous traction of element e.  shear="linear": the viscous traction of
    :func:`body_force` (the corrected linear gradient, as for C_D); "fit": the
    second-order wall shear of :func:`wall_shear_stress`.  Measured: on
    Taylor-Couette flow (12 particles across the gap) "linear" gives the torque
    10 % low and "fit" within 1 %; on the mixer's blades (6,200 particles)
    "linear" is 2 % and "fit" 21 % below the power the energy balance asks for
    (the dissipation), so the studies use "linear".  The difference is the
    normal viscous stress on the blades' long faces, which "fit" leaves out:
    zero at a rigid no-slip wall in incompressible flow, it is 27-31 % of the
    linear blade torque (3,100-6,200 particles; 29 % at half the Mach
    number), an error of the one-sided gradient that falls slowly with dx
    (order ~0.4) (README, "Torque,
    power and energy").  ``centre`` defaults to the body's centre of motion at
    sim.t (a blade's hub).  Returns (pressure part, viscous part).
    """
    if shear not in SHEAR_METHODS:
        raise ValueError(f"shear: {shear!r} is not allowed; allowed: {', '.join(SHEAR_METHODS)}")
    sc = sim.scene
    k = _body_index(sc, body)
    if centre is None:
        centre = sc.bodies[k].motion.state(sim.t)[:2]
    if surface is None:
        surface = boundary_surface(sc.bodies[k].boundary, sc.dx)
    e = body_force(sim, k, surface, pressure, elements=True).elements
    if shear == "fit":
        tau, tx, ty = wall_shear_stress(sim, k, surface)
        tv = np.column_stack([tau * tx, tau * ty])
    else:
        tv = e["traction_v"]
    rx, ry = e["x"] - centre[0], e["y"] - centre[1]
    tp = e["traction_p"]
    return (float(np.sum((rx * tp[:, 1] - ry * tp[:, 0]) * e["ds"])),
            float(np.sum((rx * tv[:, 1] - ry * tv[:, 0]) * e["ds"])))


def wall_layer_dissipation(sim, body, surface=None, shear="linear"):
    """Dissipation in the particle-free layer along a body's wall (W per unit depth).

    Fluid particles start dx/2 from a wall, so the particle sum of
    :meth:`Simulation.viscous_dissipation` leaves out a layer dx/2 wide where
    the shear is largest.  In it the dissipation density is tau_w^2 / mu (the
    wall shear stress of :func:`wall_shear_stress`), so the layer adds
    sum_e ds_e (dx / 2) tau_e^2 / mu.  Measured on Taylor-Couette flow at 8, 12
    and 16 particles across the gap: the particle sum alone is 18, 12 and 10 %
    below the power the disc puts in; with the layer the balance closes to
    +1.2, +0.3 and -0.5 % with shear="fit".  shear="linear" takes the shear
    from the viscous traction of :func:`body_force`.
    """
    sc = sim.scene
    k = _body_index(sc, body)
    if surface is None:
        surface = boundary_surface(sc.bodies[k].boundary, sc.dx)
    if shear == "fit":
        tau, _, _ = wall_shear_stress(sim, k, surface)
    else:
        e = body_force(sim, k, surface, elements=True).elements
        tau = -e["traction_v"][:, 0] * e["ny"] + e["traction_v"][:, 1] * e["nx"]
    return float(np.sum(surface.ds * 0.5 * sc.dx * tau * tau) / (sc.rho0 * sc.nu))


@nb.njit(cache=True)
def _pair_sums(nf, start, nbr, rx, ry, r, gx, gy, m, rho, p, u, v, p0, mu, eta2):
    """Sums over the fluid rows' body entries: pressure and viscous pair forces on the body."""
    fpx = fpy = fvx = fvy = 0.0
    for i in range(nf):
        pi = (p[i] - p0) / (rho[i] * rho[i])
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            if j < nf:
                continue
            mm = m[i] * m[j]
            c = mm * (pi + (p[j] - p0) / (rho[j] * rho[j]))
            fpx += c * gx[k]
            fpy += c * gy[k]
            cv = mm * 2.0 * mu / (rho[i] * rho[j]) * (rx[k] * gx[k] + ry[k] * gy[k]) / (
                r[k] * r[k] + eta2)
            fvx -= cv * (u[i] - u[j])
            fvy -= cv * (v[i] - v[j])
    return fpx, fpy, fvx, fvy


def pairwise_force(sim, body):
    """Force of the fluid on one body as the sum of its pair forces, at sim.t.

    The pressure part of a symmetric (conservative) momentum equation and the
    viscous part of Morris et al. 1997 [MFZ1997], as the body's particles
    exert them on the fluid, reversed:
        F_p = sum_f sum_b m_f m_b ((p_f - p0) / rho_f^2 + (p_b - p0) / rho_b^2) grad_f W_fb,
        F_v = -sum_f sum_b m_f m_b 2 mu / (rho_f rho_b) (r_fb . grad_f W_fb)
              / (r_fb^2 + eta^2) (u_f - u_b),     eta = 0.1 h,
    with the body's wall and ghost particles placed at sim.t and given the
    solver's wall pressure (eq. 37, with its viscous term where the run has
    SolverOptions.viscous_wall_pressure), no-slip velocity (eq. 36) and the density
    of eq. 15.  m_b = rho0 dx^2, halved for the wall row: it sits on the
    surface, so only its inner half-cell is body (with the full mass the unit
    pressure on one face of the test square reads 1.67 instead of 1).  The gauge p0 drops out for a closed body in a uniform
    pressure; subtracting it keeps the truncation of the sums from turning
    the background pressure into a force.  A comparison with
    :func:`body_force`, not the solver's own momentum balance (module
    docstring).  It leaves a bulk viscosity's stress out (body_force has it).
    """
    from . import boundaries, neighbours
    sc = sim.scene
    k = _body_index(sc, body)
    b = sc.bodies[k]
    t = sim.t
    bs = b.boundary
    bx, by, bu, bv, bax, bay = b.motion.apply(t, bs.x, bs.y)
    bnx, bny = b.motion.rotate_vectors(t, bs.nx, bs.ny)
    omega = np.full(bs.x.size, float(b.motion.state(t)[7]))
    s = sim.s
    h = sc.h
    # the fluid near the body only (bounding box of its particles + h), as body_force
    fx, fy = s.x[:sim.nf], s.y[:sim.nf]
    idx = np.nonzero((fx > bx.min() - h) & (fx < bx.max() + h) & (fy > by.min() - h)
                     & (fy < by.max() + h))[0]
    nf = idx.size
    x = np.concatenate([fx[idx], bx])
    y = np.concatenate([fy[idx], by])
    nl = neighbours.build(x, y, h, sc.lo, sc.hi, sc.periodic, nf, bnx, bny, bs.depth)
    g = np.asarray(sc.g, float)
    p = np.concatenate([s.p[idx], np.zeros(bs.x.size)])
    rho = np.concatenate([s.rho[idx], np.zeros(bs.x.size)])
    accel = ((np.concatenate([a[:sim.nf][idx], np.zeros(bs.x.size)]) for a in sim.wall_accel)
             if sim.wall_accel is not None else (np.empty(0), np.empty(0)))
    boundaries.boundary_pressure(nf, nl.start, nl.j, nl.rx, nl.ry, nl.w,
                                 np.ascontiguousarray(g[0] - bax * np.ones_like(bx)),
                                 np.ascontiguousarray(g[1] - bay * np.ones_like(bx)),
                                 p, rho, sc.p0, *accel)
    rho[nf:] = sc.rho0 + (p[nf:] - sc.p0) / sc.c0 ** 2
    u = np.concatenate([s.u[idx], np.zeros(bs.x.size)])
    v = np.concatenate([s.v[idx], np.zeros(bs.x.size)])
    boundaries.boundary_velocity(nf, nl.start, nl.j, nl.rx, nl.ry, nl.w, bnx, bny, bs.depth,
                                 np.ascontiguousarray(bu * np.ones_like(bx)),
                                 np.ascontiguousarray(bv * np.ones_like(bx)), omega, u, v)
    # the wall row sits on the surface: only its inner half-cell is the body's
    m = np.concatenate([s.m[idx], sc.rho0 * sc.dx ** 2 * np.where(bs.depth == 0.0, 0.5, 1.0)])
    fpx, fpy, fvx, fvy = _pair_sums(nf, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy, m,
                                    rho, p, u, v, float(sc.p0), float(sc.rho0 * sc.nu),
                                    (0.1 * h) ** 2)
    return BodyForce(fpx, fpy, fvx, fvy)


def drag_coefficients(force, rho=1.0, U=1.0, L=1.0, direction=(1.0, 0.0)):
    """(C_D pressure, C_D viscous, C_D) with D = -F . direction (eq. 39, b = 1).

    [SSF2014, eq. 39]
    """
    ex, ey = direction
    q = 0.5 * rho * U * U * L
    cp = -(force.fx_p * ex + force.fy_p * ey) / q
    cv = -(force.fx_v * ex + force.fy_v * ey) / q
    return cp, cv, cp + cv
