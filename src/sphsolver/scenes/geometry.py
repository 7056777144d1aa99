"""Geometry helpers: boundary particles of walls and bodies, and the fluid lattice.

Pure numpy.  Everything here is scale-free (any consistent length unit).

Boundary particles follow the layout of the data contract (scenes.scene,
docs/contributing.md) and of the paper's section 5 (ghost particles after Lee et al. 2008): a wall row ON
the surface (depth 0) and two ghost rows at depth dx and 2 dx behind it, spaced
~dx along the wall, each particle carrying the unit normal of ITS wall,
pointing into the fluid.  The solver lets a fluid particle see a boundary
particle only if it lies in front of that particle's wall, so ghost rows of
adjacent faces may overlap (in the corners of a rectangle, in the core of a
thin blade) without the two faces seeing each other's ghosts.

Shapes (:class:`Circle`, :class:`Polygon`, :class:`Rectangle`,
:class:`TwinCircles`) provide a vectorised signed distance ``sdf(x, y)`` that
is positive in the FLUID: inside a chamber, outside a solid body.  The twin
chamber is the project's stand-in for the paper's Fig. 7 outline
(docs/geometry.md, "Adopted").

Fluid particles (:func:`fill_lattice`) sit on a square lattice of spacing dx
offset by half a spacing from the axes, so that a chamber symmetric about
y = 0 gets the same number of particles in its upper and lower halves (the
mixing index of eq. 43 is then exactly 1 at t = 0).
"""

import math

import numpy as np
from scipy.optimize import brentq

from .scene import BoundarySet

#: ghost-row depths in units of dx: the wall row and two ghost rows (section 5)
ROW_DEPTHS = (0, 1, 2)

#: a row of an outline wall keeps offset points whose |sdf + depth| is below this (x dx)
OUTLINE_TOLERANCE = 0.3

#: spacing of the dense polylines used while building outline walls (x dx)
DENSE_SPACING = 1.0 / 16.0


# ---------------------------------------------------------------------------
# small helpers
# ---------------------------------------------------------------------------

def _snap(v):
    """cos/sin of multiples of 90 degrees exactly (keeps lattices mirror-symmetric)."""
    for exact in (-1.0, 0.0, 1.0):
        if abs(v - exact) < 1e-14:
            return exact
    return v


def rotation_matrix(angle):
    """2x2 counter-clockwise rotation by angle [rad], exact at multiples of 90 deg."""
    c, s = _snap(math.cos(angle)), _snap(math.sin(angle))
    return np.array([[c, -s], [s, c]])


def _boundary(x, y, nx, ny, depth):
    x = np.asarray(x, float)
    return BoundarySet(x, np.asarray(y, float), np.asarray(nx, float),
                       np.asarray(ny, float), np.broadcast_to(depth, x.shape))


def _face_rows(p0, p1, n_in, dx, own_start, own_end):
    """Wall row and ghost rows behind the straight face p0 -> p1.

    n_in is the unit normal into the fluid; rows at depth k dx lie at
    -k dx n_in.  All rows span the whole face with round(length/dx) intervals;
    the end points of the depth-0 row are kept only where the face owns the
    corner (own_start, own_end), so that no corner gets two wall particles.
    """
    p0, p1, n_in = (np.asarray(a, float) for a in (p0, p1, n_in))
    n = max(1, int(round(np.linalg.norm(p1 - p0) / dx)))
    s = np.linspace(0.0, 1.0, n + 1)
    sets = []
    for k in ROW_DEPTHS:
        sk = s
        if k == 0:
            sk = s[(0 if own_start else 1):(n + 1 if own_end else n)]
        pts = p0 + np.outer(sk, p1 - p0) - k * dx * n_in
        sets.append(_boundary(pts[:, 0], pts[:, 1], np.full(sk.size, n_in[0]),
                              np.full(sk.size, n_in[1]), k * dx))
    return BoundarySet.concat(sets)


def ring(cx, cy, r, dx):
    """round(2 pi r / dx) points on a circle, the first at angle 0 (mirror-symmetric in y)."""
    n = max(3, int(round(2.0 * math.pi * r / dx)))
    th = 2.0 * math.pi * np.arange(n) / n
    return cx + r * np.cos(th), cy + r * np.sin(th), np.cos(th), np.sin(th)


# ---------------------------------------------------------------------------
# boundary particles
# ---------------------------------------------------------------------------

def circle_wall(cx, cy, R, dx):
    """Circular chamber wall (fluid inside): rings of radius R, R + dx, R + 2 dx.

    Normals point to the centre, i.e. into the fluid.
    """
    sets = []
    for k in ROW_DEPTHS:
        x, y, ex, ey = ring(cx, cy, R + k * dx, dx)
        sets.append(_boundary(x, y, -ex, -ey, k * dx))
    return BoundarySet.concat(sets)


def circle_body(cx, cy, R, dx):
    """Solid circular body (fluid outside): rings of radius R, R - dx, R - 2 dx.

    Rings that would have a radius below dx/4 are left out.
    """
    sets = []
    for k in ROW_DEPTHS:
        r = R - k * dx
        if r < 0.25 * dx:
            continue
        x, y, ex, ey = ring(cx, cy, r, dx)
        sets.append(_boundary(x, y, ex, ey, k * dx))
    return BoundarySet.concat(sets)


def rectangle_corners(cx, cy, length, width, angle):
    """Counter-clockwise corners of a rectangle whose length axis is at `angle`.

    Order: (-l/2,-w/2), (+l/2,-w/2), (+l/2,+w/2), (-l/2,+w/2) in body axes, so
    edges 0 and 2 are the two long ("length") faces.
    """
    a, b = 0.5 * length, 0.5 * width
    local = np.array([[-a, -b], [a, -b], [a, b], [-a, b]])
    return local @ rotation_matrix(angle).T + np.array([cx, cy])


def rectangle_body(cx, cy, length, width, angle, dx):
    """Solid rectangle (a blade or a square; fluid outside), section 5.

    For each face, rows at depth 0, dx, 2 dx inside the solid, each spanning the
    face's full length.  The depth-0 corner points belong to the two length
    faces (the long faces of a blade), normals +-(body y axis); the two width
    faces (blade tips) own no corner.  Ghost rows of adjacent faces overlap in
    the corners, and in a blade of width ~4 dx the ghost rows of the two long
    faces overlap in its core; the solver's visibility rule keeps them apart.
    """
    P = rectangle_corners(cx, cy, length, width, angle)
    sets = []
    for i in range(4):
        p0, p1 = P[i], P[(i + 1) % 4]
        t = (p1 - p0) / np.linalg.norm(p1 - p0)
        n_out = np.array([t[1], -t[0]])          # right of a ccw edge = outward
        owns = i % 2 == 0                         # length faces own the corners
        sets.append(_face_rows(p0, p1, n_out, dx, owns, owns))
    return BoundarySet.concat(sets)


def polygon_body(vertices, dx):
    """Solid polygon (fluid outside): per edge, rows at depth 0, dx, 2 dx inside.

    Each edge's depth-0 row owns its start vertex.  Ghost points that fall
    outside the solid (behind an acute corner) are dropped.
    """
    shape = Polygon(vertices, fluid_inside=False)
    P = shape.vertices
    sets = []
    for i in range(len(P)):
        p0, p1 = P[i], P[(i + 1) % len(P)]
        t = (p1 - p0) / np.linalg.norm(p1 - p0)
        sets.append(_face_rows(p0, p1, np.array([t[1], -t[0]]), dx, True, False))
    b = BoundarySet.concat(sets)
    keep = shape.sdf(b.x, b.y) <= 0.01 * dx
    return BoundarySet(b.x[keep], b.y[keep], b.nx[keep], b.ny[keep], b.depth[keep])


def box_walls(xmin, xmax, ymin, ymax, dx, corners="extend"):
    """Closed rectangular box (fluid inside), with one of two corner rules.

    corners="extend" (SPHERIC test 6): bottom and top walls (normals +y, -y)
    run on through the concave corners by 2 dx, so that the 3 x 2 corner
    blocks are filled and belong to them; the side walls (normals +x, -x) span
    ymin..ymax only, without the corner points.

    corners="diagonal" (the closed boxes of the validation scenes, whose
    fluid sits on the lattice (i + 1/2) dx): the wall and ghost particles lie
    on the lattice xmin + k dx, ymin + l dx, the walls span the fluid only, and
    the 3 x 3 block at each corner carries the diagonal normal of that corner
    and the depth of its projection on it, so that every fluid particle sees
    it.  The side lengths must be multiples of dx.
    """
    if corners == "diagonal":
        return _box_walls_diagonal(xmin, xmax, ymin, ymax, dx)
    if corners != "extend":
        raise ValueError(f"corners: {corners!r} is not allowed; allowed: extend, diagonal")
    nx_ = max(1, int(round((xmax - xmin) / dx)))
    ny_ = max(1, int(round((ymax - ymin) / dx)))
    xs = np.concatenate([xmin - dx * np.array([2.0, 1.0]),
                         np.linspace(xmin, xmax, nx_ + 1),
                         xmax + dx * np.array([1.0, 2.0])])
    ys = np.linspace(ymin, ymax, ny_ + 1)[1:-1]
    sets = []
    for k in ROW_DEPTHS:
        d = k * dx
        one_x, one_y = np.ones(xs.size), np.ones(ys.size)
        sets += [_boundary(xs, (ymin - d) * one_x, 0 * one_x, one_x, d),
                 _boundary(xs, (ymax + d) * one_x, 0 * one_x, -one_x, d),
                 _boundary((xmin - d) * one_y, ys, one_y, 0 * one_y, d),
                 _boundary((xmax + d) * one_y, ys, -one_y, 0 * one_y, d)]
    return BoundarySet.concat(sets)


def _box_walls_diagonal(x0, x1, y0, y1, dx):
    Lx, Ly = x1 - x0, y1 - y0
    nx_ = int(round(Lx / dx))
    ny_ = int(round(Ly / dx))
    if abs(nx_ * dx - Lx) > 1e-9 * Lx or abs(ny_ * dx - Ly) > 1e-9 * Ly:
        raise ValueError("box_walls: the side lengths must be multiples of dx")
    pts = []  # (x, y, nx, ny, depth)
    for d in ROW_DEPTHS:
        # bottom and top: along the fluid span (corners excluded)
        xs = x0 + np.arange(1, nx_) * dx
        for yw, ny in ((y0 - d * dx, 1.0), (y1 + d * dx, -1.0)):
            pts.append((xs, np.full(xs.size, yw), np.zeros(xs.size), np.full(xs.size, ny),
                        np.full(xs.size, d * dx)))
        ys = y0 + np.arange(1, ny_) * dx
        for xw, nx in ((x0 - d * dx, 1.0), (x1 + d * dx, -1.0)):
            pts.append((np.full(ys.size, xw), ys, np.full(ys.size, nx), np.zeros(ys.size),
                        np.full(ys.size, d * dx)))
    s = 1.0 / np.sqrt(2.0)
    for cx, cy, sx, sy in ((x0, y0, 1, 1), (x1, y0, -1, 1), (x0, y1, 1, -1), (x1, y1, -1, -1)):
        for a in ROW_DEPTHS:
            for b in ROW_DEPTHS:
                x = cx - sx * a * dx
                y = cy - sy * b * dx
                pts.append((np.array([x]), np.array([y]), np.array([sx * s]),
                            np.array([sy * s]), np.array([(a + b) * dx * s])))
    return BoundarySet(*(np.concatenate([p[k] for p in pts]) for k in range(5)))


# ---------------------------------------------------------------------------
# outline walls (closed chambers given by an sdf and a counter-clockwise curve)
# ---------------------------------------------------------------------------

def resample_closed(points, spacing, values=None):
    """Points at equal arc length ~spacing along a closed polyline.

    The first output point is the first input point.  `values` (n, k) are
    interpolated linearly along with the points.  Returns points or
    (points, values).
    """
    P = np.asarray(points, float)
    Q = np.vstack([P, P[:1]])
    seg = np.hypot(*np.diff(Q, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    n = max(3, int(round(s[-1] / spacing)))
    st = s[-1] * np.arange(n) / n
    out = np.column_stack([np.interp(st, s, Q[:, j]) for j in range(2)])
    if values is None:
        return out
    V = np.asarray(values, float)
    V = np.vstack([V, V[:1]])
    return out, np.column_stack([np.interp(st, s, V[:, j]) for j in range(V.shape[1])])


def _offset_closed(P, d, spacing):
    """Offset a dense ccw polyline by d along its outward normal.

    Each vertex moves by d along the bisector of its two segment normals.
    Where the curve turns left by more than ~spacing/d (a convex corner of the
    fluid, where the offset opens up) the vertex is replaced by an arc of
    radius d around it (a round join: its points are exactly d from the
    corner).  Where the offset of a convex cusp of the wall folds over itself
    (a swallowtail) the caller removes the folded points with the sdf.
    Returns points and their outward normals.
    """
    T = np.roll(P, -1, axis=0) - P
    T /= np.hypot(T[:, 0], T[:, 1])[:, None]
    N = np.column_stack([T[:, 1], -T[:, 0]])             # segment i: P[i] -> P[i+1]
    Np = np.roll(N, 1, axis=0)                            # segment ending at P[i]
    turn = np.arctan2(Np[:, 0] * N[:, 1] - Np[:, 1] * N[:, 0], np.sum(Np * N, axis=1))
    njoin = np.where(turn > 0, np.ceil(turn * d / spacing), 0).astype(int)
    B = Np + N
    nb = np.hypot(B[:, 0], B[:, 1])
    B = np.where(nb[:, None] > 1e-12, B / np.maximum(nb, 1e-300)[:, None], N)  # U-turns
    if not np.any(njoin > 1):
        return P + d * B, B
    pts, nrm = [], []
    for i in range(len(P)):
        if njoin[i] <= 1:
            pts.append(P[i] + d * B[i])
            nrm.append(B[i])
            continue
        a = math.atan2(Np[i, 1], Np[i, 0]) + turn[i] * np.arange(njoin[i] + 1) / njoin[i]
        e = np.column_stack([np.cos(a), np.sin(a)])
        pts.extend(P[i] + d * e)
        nrm.extend(e)
    return np.array(pts), np.array(nrm)


def sdf_normals(sdf, x, y, dx, fallback=None):
    """Unit normals into the fluid from the central-difference gradient of the sdf.

    Where the gradient is degenerate (|grad| far from 1, at a kink of the sdf)
    the fallback normals (n, 2) are used if given.
    """
    e = 1e-3 * dx
    gx = (sdf(x + e, y) - sdf(x - e, y)) / (2 * e)
    gy = (sdf(x, y + e) - sdf(x, y - e)) / (2 * e)
    g = np.hypot(gx, gy)
    bad = (g < 0.5) | (g > 1.5)
    if fallback is not None and np.any(bad):
        gx, gy = np.where(bad, fallback[:, 0], gx), np.where(bad, fallback[:, 1], gy)
        g = np.hypot(gx, gy)
    return gx / g, gy / g


def _merge_crowded(P, N, min_spacing):
    """Merge runs of consecutive points closer than min_spacing into their mean.

    Behind a convex cusp the two trimmed branches of an offset row overlap a
    little (both stay within the sdf tolerance past their crossing point);
    their resampled points then crowd together.  Each crowded run becomes one
    point (the mean, so mirror-symmetric rows stay symmetric), leaving one
    slightly wider gap at the cusp instead.
    """
    n = len(P)
    close = np.hypot(*(np.roll(P, -1, axis=0) - P).T) < min_spacing   # link i -> i+1
    if not np.any(close) or np.all(close):
        return P, N
    first = int(np.argmin(close))                 # start after a non-crowded link
    order = (np.arange(n) + first + 1) % n
    groups, cur = [], [order[0]]
    for i in order[1:]:
        if close[cur[-1]]:
            cur.append(i)
        else:
            groups.append(cur)
            cur = [i]
    groups.append(cur)
    Pm = np.array([P[g].mean(axis=0) for g in groups])
    Nm = np.array([N[g].mean(axis=0) for g in groups])
    return Pm, Nm


def outline_wall(sdf, dx, curve):
    """Wall of a closed chamber (fluid inside) from its sdf and outline.

    curve: (n, 2) densely sampled closed polyline, counter-clockwise (fluid on
    the left).  The row at depth k dx is the resampled curve offset by k dx
    along its outward normal, keeping only points with |sdf + k dx| <
    0.3 dx (this drops the self-intersections of the offset behind convex
    cusps of the wall), then resampled to spacing ~dx (points crowding at a
    cusp, closer than dx/2, are merged).  Normals come from the
    numerical gradient of sdf (positive in the fluid), so they point into the
    fluid and, on ghost rows, towards the nearest wall point.
    """
    dense = DENSE_SPACING * dx
    base = resample_closed(curve, dense)
    sets = []
    for k in ROW_DEPTHS:
        d = k * dx
        pts, n_out = _offset_closed(base, d, dense)
        keep = np.abs(sdf(pts[:, 0], pts[:, 1]) + d) < OUTLINE_TOLERANCE * dx
        row, n_row = resample_closed(pts[keep], dx, -n_out[keep])
        row, n_row = _merge_crowded(row, n_row, 0.5 * dx)
        nx, ny = sdf_normals(sdf, row[:, 0], row[:, 1], dx, fallback=n_row)
        sets.append(_boundary(row[:, 0], row[:, 1], nx, ny, d))
    return BoundarySet.concat(sets)


# ---------------------------------------------------------------------------
# shapes: signed distances (positive in the fluid) and areas
# ---------------------------------------------------------------------------

class Circle:
    """Circle of given centre and radius; fluid inside (chamber) or outside (body)."""

    def __init__(self, centre, radius, fluid_inside=True):
        self.centre = (float(centre[0]), float(centre[1]))
        self.radius = float(radius)
        self.fluid_inside = bool(fluid_inside)

    def sdf(self, x, y):
        d = self.radius - np.hypot(np.asarray(x) - self.centre[0], np.asarray(y) - self.centre[1])
        return d if self.fluid_inside else -d

    def area(self):
        return math.pi * self.radius ** 2

    def perimeter(self):
        return 2.0 * math.pi * self.radius

    def outline(self, spacing):
        """Counter-clockwise polyline starting at angle 0."""
        x, y, _, _ = ring(*self.centre, self.radius, spacing)
        return np.column_stack([x, y])

    def bbox(self):
        (cx, cy), r = self.centre, self.radius
        return cx - r, cx + r, cy - r, cy + r

    def boundary(self, dx):
        if self.fluid_inside:
            return circle_wall(*self.centre, self.radius, dx)
        return circle_body(*self.centre, self.radius, dx)


def polygon_area(vertices):
    """Signed (shoelace) area: positive for counter-clockwise vertices."""
    x, y = np.asarray(vertices, float).T
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _segment_distance(px, py, a, b):
    """Distance from points (px, py) to the segment a-b."""
    ab = b - a
    t = ((px - a[0]) * ab[0] + (py - a[1]) * ab[1]) / float(ab @ ab)
    t = np.clip(t, 0.0, 1.0)
    return np.hypot(px - a[0] - t * ab[0], py - a[1] - t * ab[1])


class Polygon:
    """Simple polygon (vertices in either order, stored counter-clockwise)."""

    def __init__(self, vertices, fluid_inside=True):
        V = np.asarray(vertices, float).reshape(-1, 2)
        self.vertices = V if polygon_area(V) >= 0 else V[::-1].copy()
        self.fluid_inside = bool(fluid_inside)

    def inside_distance(self, x, y):
        """Signed distance, positive inside the polygon."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        V = self.vertices
        d = np.full(np.broadcast(x, y).shape, np.inf)
        inside = np.zeros(d.shape, bool)
        for i in range(len(V)):
            a, b = V[i], V[(i + 1) % len(V)]
            d = np.minimum(d, _segment_distance(x, y, a, b))
            crosses = (a[1] > y) != (b[1] > y)
            with np.errstate(divide="ignore", invalid="ignore"):
                xc = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            inside ^= crosses & (x < xc)
        return np.where(inside, d, -d)

    def sdf(self, x, y):
        d = self.inside_distance(x, y)
        return d if self.fluid_inside else -d

    def area(self):
        return abs(polygon_area(self.vertices))

    def perimeter(self):
        return float(np.sum(np.hypot(*(np.roll(self.vertices, -1, axis=0) - self.vertices).T)))

    def outline(self, spacing):
        """Counter-clockwise polyline through every vertex, edges subdivided."""
        V = self.vertices
        pts = []
        for i in range(len(V)):
            a, b = V[i], V[(i + 1) % len(V)]
            n = max(1, int(math.ceil(np.linalg.norm(b - a) / spacing)))
            pts.append(a + np.outer(np.arange(n) / n, b - a))
        return np.vstack(pts)

    def bbox(self):
        (x0, y0), (x1, y1) = self.vertices.min(axis=0), self.vertices.max(axis=0)
        return x0, x1, y0, y1

    def boundary(self, dx):
        if self.fluid_inside:
            return outline_wall(self.sdf, dx, self.outline(DENSE_SPACING * dx))
        return polygon_body(self.vertices, dx)


class Rectangle(Polygon):
    """Rectangle of given centre, length (along `angle`) and width; a solid by default.

    A blade of the mixer (section 7) is a Rectangle of length L and width W.
    """

    def __init__(self, centre, length, width, angle=0.0, fluid_inside=False):
        self.centre = (float(centre[0]), float(centre[1]))
        self.length, self.width, self.angle = float(length), float(width), float(angle)
        super().__init__(rectangle_corners(*self.centre, self.length, self.width, self.angle),
                         fluid_inside)

    def inside_distance(self, x, y):
        """Exact box distance in body axes (positive inside)."""
        R = rotation_matrix(self.angle)
        dx_, dy_ = np.asarray(x, float) - self.centre[0], np.asarray(y, float) - self.centre[1]
        qx = np.abs(R[0, 0] * dx_ + R[1, 0] * dy_) - 0.5 * self.length
        qy = np.abs(R[0, 1] * dx_ + R[1, 1] * dy_) - 0.5 * self.width
        outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
        return -(outside + np.minimum(np.maximum(qx, qy), 0.0))

    def area(self):
        return self.length * self.width

    def boundary(self, dx):
        if self.fluid_inside:
            return super().boundary(dx)
        return rectangle_body(*self.centre, self.length, self.width, self.angle, dx)


class TwinCircles:
    """Twin chamber: union of two circles of radius r whose centres (the blade
    hubs) are hub_separation apart on the x axis, the two cusps of the waist
    rounded by fillet circles of radius `fillet` tangent to both circles.

    The project's stand-in for the paper's Fig. 7 chamber (geometry.md,
    "Adopted"); fluid inside.  The filleted shape is the morphological closing
    of the union by a disc of radius fillet: with rho = r + fillet, the set of
    points at least `fillet` inside the union of the two rho-discs.  Its sdf is
    therefore (signed distance to the union of the rho-discs) - fillet, and the
    fillet circles are centred on the cusps (0, +-yf) of the rho-discs.
    """

    def __init__(self, hub_separation, r, fillet=0.0, centre=(0.0, 0.0)):
        self.s, self.r, self.f = float(hub_separation), float(r), float(fillet)
        self.centre = (float(centre[0]), float(centre[1]))
        if not (0.0 < 0.5 * self.s < self.r):
            raise ValueError("twin circles must overlap: need 0 < hub_separation < 2 r")
        if self.f < 0.0:
            raise ValueError("fillet radius must be >= 0")

    @classmethod
    def equal_area(cls, area, hub_separation, fillet=0.0, centre=(0.0, 0.0)):
        """Twin chamber whose filleted area equals `area` (brentq on r)."""
        s = float(hub_separation)
        r_hi = math.sqrt(area / math.pi)   # one disc alone already has this area
        r_lo = 0.5 * s * (1.0 + 1e-12)
        if r_hi <= r_lo or cls(s, r_lo, fillet).area() >= area:
            raise ValueError(f"area {area} is too small for two overlapping circles "
                             f"{s} apart with fillet {fillet}")
        r = brentq(lambda r: cls(s, r, fillet).area() - area, r_lo, r_hi, xtol=1e-14 * r_hi,
                   rtol=1e-14)
        return cls(s, r, fillet, centre)

    # geometry of the tangent points ------------------------------------------------
    @property
    def fillet_centre_y(self):
        """yf: the fillet circles are centred at (0, +-yf), at r + fillet from both hubs."""
        return math.sqrt((self.r + self.f) ** 2 - 0.25 * self.s ** 2)

    @property
    def waist_half_height(self):
        return self.fillet_centre_y - self.f

    @property
    def width(self):
        return self.s + 2.0 * self.r

    def _arcs(self):
        """Boundary arcs (centre x, centre y, radius, theta0, theta1), ccw, from (s/2 + r, 0)."""
        s, r, f, yf = self.s, self.r, self.f, self.fillet_centre_y
        beta = math.atan2(yf, 0.5 * s)
        arcs = [(0.5 * s, 0.0, r, 0.0, math.pi - beta),
                (0.0, yf, f, -beta, -(math.pi - beta)),
                (-0.5 * s, 0.0, r, beta, 2.0 * math.pi - beta),
                (0.0, -yf, f, math.pi - beta, beta),
                (0.5 * s, 0.0, r, -(math.pi - beta), 0.0)]
        return [a for a in arcs if a[2] > 0.0]

    def area(self):
        """Exact area by Green's theorem along the boundary arcs."""
        A = 0.0
        for a, b, rho, t0, t1 in self._arcs():
            A += 0.5 * (rho * rho * (t1 - t0) + a * rho * (math.sin(t1) - math.sin(t0))
                        - b * rho * (math.cos(t1) - math.cos(t0)))
        return A

    def perimeter(self):
        return sum(abs(t1 - t0) * rho for _, _, rho, t0, t1 in self._arcs())

    def outline(self, spacing):
        """Counter-clockwise polyline starting at the rightmost point (mirror-symmetric in y)."""
        pts = []
        for a, b, rho, t0, t1 in self._arcs():
            n = max(1, int(math.ceil(abs(t1 - t0) * rho / spacing)))
            th = t0 + (t1 - t0) * np.arange(n) / n
            pts.append(np.column_stack([a + rho * np.cos(th), b + rho * np.sin(th)]))
        return np.vstack(pts) + np.array(self.centre)

    def sdf(self, x, y):
        """Signed distance, positive inside (in the fluid)."""
        x = np.asarray(x, float) - self.centre[0]
        y = np.asarray(y, float) - self.centre[1]
        rho, h, yf = self.r + self.f, 0.5 * self.s, self.fillet_centre_y
        d1, d2 = np.hypot(x + h, y), np.hypot(x - h, y)
        with np.errstate(divide="ignore", invalid="ignore"):
            # radial projections; each disc's arc of the union boundary is on its own side of x = 0
            q1 = np.where(d1 > 0, -h + rho * (x + h) / d1, -h - rho)
            q2 = np.where(d2 > 0, h + rho * (x - h) / d2, h + rho)
        cand = np.minimum(np.where(q1 <= 0.0, np.abs(d1 - rho), np.inf),
                          np.where(q2 >= 0.0, np.abs(d2 - rho), np.inf))
        cand = np.minimum(cand, np.minimum(np.hypot(x, y - yf), np.hypot(x, y + yf)))
        inside = (d1 < rho) | (d2 < rho)
        return np.where(inside, cand, -cand) - self.f

    def bbox(self):
        cx, cy = self.centre
        return cx - 0.5 * self.width, cx + 0.5 * self.width, cy - self.r, cy + self.r

    def boundary(self, dx):
        return outline_wall(self.sdf, dx, self.outline(DENSE_SPACING * dx))


# ---------------------------------------------------------------------------
# fluid lattice and distances
# ---------------------------------------------------------------------------

def fill_lattice(chamber_sdf, bodies_sdfs, dx, bbox):
    """Fluid particles: lattice points ((i + 1/2) dx, (j + 1/2) dx) inside bbox
    (xmin, xmax, ymin, ymax) at least dx/2 from the chamber wall and from every
    body (sphsolver.scenes.scene), i.e. chamber_sdf >= dx/2 and body sdf >= dx/2.

    The half-spacing offset puts no particle on the axes, so a geometry
    symmetric about y = 0 gives a mirror-symmetric lattice.
    """
    xmin, xmax, ymin, ymax = bbox
    i = np.arange(math.floor(xmin / dx - 0.5), math.ceil(xmax / dx - 0.5) + 1)
    j = np.arange(math.floor(ymin / dx - 0.5), math.ceil(ymax / dx - 0.5) + 1)
    X, Y = np.meshgrid((i + 0.5) * dx, (j + 0.5) * dx)
    x, y = X.ravel(), Y.ravel()
    keep = chamber_sdf(x, y) >= 0.5 * dx
    for sdf in bodies_sdfs:
        keep &= sdf(x, y) >= 0.5 * dx
    return x[keep], y[keep]


def lattice_spacing(area, perimeter, particles):
    """Spacing dx for which fill_lattice gives ~`particles` points in a region.

    A lattice point survives only at >= dx/2 from every wall, and the first
    row sits on average dx from the wall, so a band of mean width dx/2 along
    the walls (total length `perimeter`) holds no particle:
        particles dx^2 = area - perimeter dx / 2.
    The plain sqrt(area / particles) would fall short by ~perimeter dx /
    (2 area), about 4.5 % for the paper's mixers at 6,200 particles.
    """
    b = 0.5 * perimeter
    return (-b + math.sqrt(b * b + 4.0 * particles * area)) / (2.0 * particles)


def _next(V):
    """The vertices shifted by one (V[i + 1], closing the polygon); cheaper than np.roll."""
    return np.concatenate([V[1:], V[:1]])


def segments_cross(P, Q):
    """True if any edge of closed polygon P meets (crosses or touches) any edge of Q.

    A two-point "polygon" is a single segment (both directions), so this also
    tests two segments against each other.
    """
    A, B = P[:, None, :], _next(P)[:, None, :]
    C, D = Q[None, :, :], _next(Q)[None, :, :]

    def orient(p, q, r):
        return ((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1])
                - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))

    def on_segment(p, q, r):      # r collinear with p-q: is it between them?
        return ((np.minimum(p[..., 0], q[..., 0]) <= r[..., 0])
                & (r[..., 0] <= np.maximum(p[..., 0], q[..., 0]))
                & (np.minimum(p[..., 1], q[..., 1]) <= r[..., 1])
                & (r[..., 1] <= np.maximum(p[..., 1], q[..., 1])))

    o1, o2 = orient(A, B, C), orient(A, B, D)
    o3, o4 = orient(C, D, A), orient(C, D, B)
    proper = (o1 * o2 < 0) & (o3 * o4 < 0)
    touch = (((o1 == 0) & on_segment(A, B, C)) | ((o2 == 0) & on_segment(A, B, D))
             | ((o3 == 0) & on_segment(C, D, A)) | ((o4 == 0) & on_segment(C, D, B)))
    return bool(np.any(proper | touch))


def _points_to_edges(X, Y):
    """Smallest distance from the points X (n, 2) to the edges of closed polygon Y."""
    A, B = Y, _next(Y)
    AB = B - A
    AX = X[:, None, :] - A[None, :, :]
    t = np.clip(np.sum(AX * AB[None], axis=2) / np.sum(AB * AB, axis=1)[None], 0.0, 1.0)
    return float(np.min(np.hypot(*(AX - t[..., None] * AB[None]).transpose(2, 0, 1))))


def _point_in_polygon(p, V):
    """Crossing-number test for one point (plain Python: fast for few vertices)."""
    x, y = float(p[0]), float(p[1])
    inside = False
    for (x0, y0), (x1, y1) in zip(V.tolist(), _next(V).tolist()):
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            inside = not inside
    return inside


def polygon_distance(P, Q):
    """Smallest distance between two closed polygons ((n, 2) vertex arrays); 0 if they meet."""
    P, Q = np.asarray(P, float), np.asarray(Q, float)
    if segments_cross(P, Q):
        return 0.0
    if _point_in_polygon(P[0], Q) or _point_in_polygon(Q[0], P):
        return 0.0
    return min(_points_to_edges(P, Q), _points_to_edges(Q, P))
