"""Scene files: a closed chamber, its bodies and the initial concentration as data.

A scene file (YAML, read with ``yaml.safe_load`` only) describes a mixer such
as the paper's (section 7; docs/geometry.md) in units of the
blade length L::

    name: circular
    physics: {L: 0.00035, nu: 1.0e-6, rho0: 1000.0, density_variation: 0.01, sc: 1000.0}
    chamber: {type: circle, centre: [0, 0], radius: 1.2}
    bodies:
      - {name: blade_left,  type: blade, centre: [-0.5, 0], length: 1, width: 0.111, phase_deg: 0}
      - {name: blade_right, type: blade, centre: [0.5, 0],  length: 1, width: 0.111, phase_deg: 90}
    concentration:
      - {type: half_plane, normal: [0, 1], offset: 0, value: 1}

Keys (every mapping refuses unknown keys):

* ``physics``: L [m], nu [m^2/s], rho0 [kg/m^3], sc (nu / alpha), and the
  sound speed as either ``density_variation`` delta (default 0.01: c0 from the
  pressures the scene makes, :mod:`sphsolver.numerics.soundspeed`) or ``mach`` (tip
  speed / c0, which wins when given).  All optional (defaults: the paper's values).
* ``chamber``: ``{type: circle, centre, radius}``, ``{type: twin_circles,
  centre, hub_separation, fillet, area}`` (r solved so that the filleted
  area equals ``area``) or ``{type: polygon, centre, vertices}`` (vertices
  relative to centre).
* ``bodies``: each ``{type: blade|rectangle|circle|polygon, name, centre,
  phase_deg, force}`` plus its shape (``length, width`` / ``radius`` /
  ``vertices`` relative to centre, turned by phase_deg) and at most one motion:
  ``omega_factor`` (times the scene's omega = 2 Re nu / L^2), ``omega``
  [rad/s] (0 = fixed) or ``velocity_history: {t: [s], u: [m/s], v: [m/s]}``
  (a translation).  A body with none of them is *driven*: the k-th driven
  body in file order turns at +omega for co-rotation and at (-1)^k omega for
  counter-rotation (the second blade flips), see :func:`omega_factors`.
* ``concentration``: regions applied in order over a background of 0:
  ``{type: half_plane, normal, offset, value}`` (n . x > offset, n
  normalised) or ``{type: box, lo, hi, value}``.  Leave it out for a scene
  without concentration transport.

Errors raise :class:`SceneError` naming the key path (``bodies[1].centre``).
Besides the JSON schema (:data:`SCHEMA`) the geometry is checked: zero area,
bodies outside the chamber or within 2 dx of its wall, bodies that come within
2 dx of each other during one revolution (360 samples with the motions'
relative phases, for both rotation senses when driven bodies exist), and a
concentration field without contrast.
"""

import copy
import math

import jsonschema
import numpy as np
import yaml

from ..errors import UserError
from ..numerics.motion import Fixed, Rotation, Translation
from .geometry import (Circle, Polygon, Rectangle, TwinCircles, fill_lattice,
                       lattice_spacing, polygon_area, polygon_distance, segments_cross)

# mach None: c0 from the pressures the scene makes, at density variation
# delta (sphsolver.numerics.soundspeed); an explicit mach wins.
DEFAULT_PHYSICS = {"L": 0.00035, "nu": 1.0e-6, "rho0": 1000.0, "mach": None,
                   "density_variation": 0.01, "sc": 1000.0}
DEFAULT_PARTICLES = 6200
DEFAULT_RE = 3.94
ROTATIONS = ("co", "counter")
REVOLUTION_SAMPLES = 360
MIN_GAP_DX = 2.0          # bodies and walls must stay >= 2 dx apart
CIRCLE_SIDES = 128        # polygon standing in for a circular body in gap checks

CHAMBER_TYPES = ("circle", "twin_circles", "polygon")
BODY_TYPES = ("blade", "rectangle", "circle", "polygon")
REGION_TYPES = ("half_plane", "box")
MOTION_KEYS = ("omega_factor", "omega", "velocity_history")

# keys each type needs / may have on top of "type"
CHAMBER_KEYS = {"circle": ({"radius"}, {"centre"}),
                "twin_circles": ({"hub_separation", "area"}, {"centre", "fillet"}),
                "polygon": ({"vertices"}, {"centre"})}
_BODY_COMMON = {"name", "centre", "phase_deg", "force", *MOTION_KEYS}
BODY_KEYS = {"blade": ({"centre", "length", "width"}, _BODY_COMMON),
             "rectangle": ({"centre", "length", "width"}, _BODY_COMMON),
             "circle": ({"centre", "radius"}, _BODY_COMMON),
             "polygon": ({"centre", "vertices"}, _BODY_COMMON)}
REGION_KEYS = {"half_plane": ({"normal", "value"}, {"offset"}),
               "box": ({"lo", "hi", "value"}, set())}

_NUM = {"type": "number"}
_POS = {"type": "number", "exclusiveMinimum": 0}
_VEC2 = {"type": "array", "items": _NUM, "minItems": 2, "maxItems": 2}
_VERTICES = {"type": "array", "items": _VEC2, "minItems": 3}
_NUMS = {"type": "array", "items": _NUM, "minItems": 2}


def _obj(properties, required=()):
    return {"type": "object", "additionalProperties": False,
            "properties": properties, "required": list(required)}


SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "sphsolver scene file (lengths in units of physics.L)",
    **_obj({
        "name": {"type": "string"},
        "description": {"type": "string"},
        "physics": _obj({"L": _POS, "nu": _POS, "rho0": _POS, "mach": _POS, "sc": _POS,
                         "density_variation": {"type": "number", "exclusiveMinimum": 0,
                                               "exclusiveMaximum": 1}}),
        "chamber": _obj({
            "type": {"enum": list(CHAMBER_TYPES)},
            "centre": _VEC2, "radius": _POS, "hub_separation": _POS,
            "fillet": {"type": "number", "minimum": 0}, "area": _POS, "vertices": _VERTICES,
        }, required=["type"]),
        "bodies": {"type": "array", "items": _obj({
            "type": {"enum": list(BODY_TYPES)},
            "name": {"type": "string"}, "centre": _VEC2,
            "length": _POS, "width": _POS, "radius": _POS, "vertices": _VERTICES,
            "phase_deg": _NUM, "force": {"type": "boolean"},
            "omega_factor": _NUM, "omega": _NUM,
            "velocity_history": _obj({"t": _NUMS, "u": _NUMS, "v": _NUMS},
                                     required=["t", "u", "v"]),
        }, required=["type"])},
        "concentration": {"type": "array", "minItems": 1, "items": _obj({
            "type": {"enum": list(REGION_TYPES)},
            "normal": _VEC2, "offset": _NUM, "lo": _VEC2, "hi": _VEC2, "value": _NUM,
        }, required=["type"])},
    }, required=["chamber", "bodies"]),
}


class SceneError(UserError, ValueError):
    """An invalid scene description; the message names the offending key path."""


# ---------------------------------------------------------------------------
# loading and schema
# ---------------------------------------------------------------------------

def key_path(parts):
    """('bodies', 1, 'centre') -> 'bodies[1].centre'."""
    s = ""
    for p in parts:
        s += f"[{p}]" if isinstance(p, int) else (f".{p}" if s else str(p))
    return s or "<top level>"


def _schema_message(err):
    path = list(err.absolute_path)
    where = key_path(path)
    if err.validator == "additionalProperties":
        allowed = sorted(err.schema.get("properties", {}))
        extra = sorted(set(err.instance) - set(allowed))
        return "; ".join(f"{key_path(path + [k])}: unknown key '{k}'; allowed keys: "
                         f"{', '.join(allowed)}" for k in extra)
    if err.validator == "enum":
        return (f"{where}: {err.instance!r} is not allowed; allowed values: "
                f"{', '.join(map(str, err.validator_value))}")
    if err.validator == "required":
        missing = [k for k in err.validator_value if k not in err.instance]
        return "; ".join(f"{key_path(path + [k])}: required key missing" for k in missing)
    if err.validator == "exclusiveMinimum":
        return f"{where}: must be > {err.validator_value} (got {err.instance!r})"
    if err.validator == "minimum":
        return f"{where}: must be >= {err.validator_value} (got {err.instance!r})"
    return f"{where}: {err.message}"


def check_schema(desc):
    """Validate against :data:`SCHEMA`; all violations in one SceneError."""
    validator = jsonschema.Draft202012Validator(SCHEMA)
    errors = sorted(validator.iter_errors(desc), key=lambda e: key_path(list(e.absolute_path)))
    if errors:
        raise SceneError("invalid scene: " + "; ".join(_schema_message(e) for e in errors))


def _check_type_keys(d, where, table, kind):
    required, optional = table[d["type"]]
    allowed = sorted({"type"} | required | optional)
    missing, extra = sorted(required - set(d)), sorted(set(d) - set(allowed))
    if missing:
        raise SceneError(f"{where}.{missing[0]}: required for {kind} type '{d['type']}'")
    if extra:
        raise SceneError(f"{where}.{extra[0]}: key not used by {kind} type '{d['type']}'; "
                         f"allowed keys for '{d['type']}': {', '.join(allowed)}")


def check_types(desc):
    """Type-dependent keys and consistency the schema does not express."""
    _check_type_keys(desc["chamber"], "chamber", CHAMBER_KEYS, "chamber")
    for i, b in enumerate(desc["bodies"]):
        where = f"bodies[{i}]"
        _check_type_keys(b, where, BODY_KEYS, "body")
        motions = [k for k in MOTION_KEYS if k in b]
        if len(motions) > 1:
            raise SceneError(f"{where}.{motions[1]}: give at most one of "
                             f"{', '.join(MOTION_KEYS)} (found {', '.join(motions)})")
        if "velocity_history" in b:
            h = b["velocity_history"]
            if not len(h["t"]) == len(h["u"]) == len(h["v"]):
                raise SceneError(f"{where}.velocity_history: t, u, v need equal lengths")
            if np.any(np.diff(h["t"]) <= 0):
                raise SceneError(f"{where}.velocity_history.t: must increase strictly")
    names = [b.get("name", f"body{i}") for i, b in enumerate(desc["bodies"])]
    for i, n in enumerate(names):
        if n in names[:i] or n == "chamber":
            raise SceneError(f"bodies[{i}].name: '{n}' is used twice (or is 'chamber')")
    for i, r in enumerate(desc.get("concentration", [])):
        where = f"concentration[{i}]"
        _check_type_keys(r, where, REGION_KEYS, "region")
        if r["type"] == "half_plane" and math.hypot(*r["normal"]) == 0.0:
            raise SceneError(f"{where}.normal: must not be the zero vector")
        if r["type"] == "box" and not all(a < b for a, b in zip(r["lo"], r["hi"])):
            raise SceneError(f"{where}.hi: must exceed lo in x and y")


def with_defaults(desc):
    """A copy with every optional key filled in (names, centres, phases, physics)."""
    d = copy.deepcopy(desc)
    d["physics"] = {**DEFAULT_PHYSICS, **d.get("physics", {})}
    d["chamber"].setdefault("centre", [0.0, 0.0])
    if d["chamber"]["type"] == "twin_circles":
        d["chamber"].setdefault("fillet", 0.0)
    for i, b in enumerate(d["bodies"]):
        b.setdefault("name", f"body{i}")
        b.setdefault("phase_deg", 0.0)
        b.setdefault("force", False)
    for r in d.get("concentration", []):
        if r["type"] == "half_plane":
            r.setdefault("offset", 0.0)
    return d


def read_scene_file(path):
    """The raw mapping of a YAML scene file (yaml.safe_load only, no checks)."""
    try:
        with open(path, encoding="utf-8") as f:
            desc = yaml.safe_load(f)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        what = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise SceneError(f"{path}: not valid YAML{where}: {what}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SceneError(f"{path}: cannot be read: {getattr(exc, 'strerror', None) or exc}; "
                         "allowed: a readable UTF-8 YAML scene file") from None
    if not isinstance(desc, dict):
        raise SceneError(f"<top level>: {path} must hold a mapping of scene keys")
    return desc


def load_scene_file(path, particles=DEFAULT_PARTICLES, omega=None):
    """Read (yaml.safe_load), validate and default-fill a scene file.

    particles sets the spacing dx used by the 2 dx clearance checks; omega
    [rad/s] the scene's angular speed, needed only to phase bodies given in
    rad/s against bodies given by omega_factor (default: Re = 3.94).
    """
    return validate_scene(read_scene_file(path), particles=particles, omega=omega)


def validate_scene(desc, particles=DEFAULT_PARTICLES, omega=None, rotation=None, dx=None):
    """Schema, type and geometric checks; returns the default-filled description.

    rotation None checks both senses ("co" and "counter"); dx (in metres)
    overrides the spacing derived from particles.
    """
    check_schema(desc)
    check_types(desc)
    d = with_defaults(desc)
    check_geometry(d, particles=particles, omega=omega, rotation=rotation, dx=dx)
    return d


# ---------------------------------------------------------------------------
# shapes and motions from a (default-filled) description, in metres
# ---------------------------------------------------------------------------

def _vec(v, L):
    return (float(v[0]) * L, float(v[1]) * L)


def chamber_shape(ch, L):
    """The chamber as a geometry shape (fluid inside), lengths scaled by L."""
    c = _vec(ch.get("centre", (0.0, 0.0)), L)
    if ch["type"] == "circle":
        return Circle(c, ch["radius"] * L)
    if ch["type"] == "twin_circles":
        try:
            return TwinCircles.equal_area(ch["area"] * L * L, ch["hub_separation"] * L,
                                          ch.get("fillet", 0.0) * L, c)
        except ValueError:
            raise SceneError(f"chamber.area: {ch['area']:g} L^2 is too small for two "
                             f"overlapping circles {ch['hub_separation']:g} L apart "
                             f"(fillet {ch.get('fillet', 0.0):g} L)") from None
    V = np.asarray(ch["vertices"], float) * L + np.array(c)
    _check_polygon(V, "chamber.vertices", L)
    return Polygon(V)


def body_shape(b, L):
    """A body (fluid outside) in its pose at t = 0 (turned by phase_deg)."""
    c = _vec(b["centre"], L)
    angle = math.radians(b.get("phase_deg", 0.0))
    if b["type"] in ("blade", "rectangle"):
        return Rectangle(c, b["length"] * L, b["width"] * L, angle)
    if b["type"] == "circle":
        return Circle(c, b["radius"] * L, fluid_inside=False)
    ca, sa = math.cos(angle), math.sin(angle)
    V = np.asarray(b["vertices"], float) * L
    V = V @ np.array([[ca, sa], [-sa, ca]]) + np.array(c)
    return Polygon(V, fluid_inside=False)


def _check_polygon(V, where, L):
    if abs(polygon_area(V)) <= 1e-12 * L * L:
        raise SceneError(f"{where}: polygon has zero area")
    n = len(V)
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            if segments_cross(V[[i, (i + 1) % n]], V[[j, (j + 1) % n]]):
                raise SceneError(f"{where}: polygon edges {i} and {j} cross")


def omega_factors(bodies, rotation, speed_ratio=1.0):
    """Angular speed of each body as a multiple of the scene omega, or None.

    None marks a body with omega [rad/s] or a velocity_history.  Driven
    bodies (no motion key) alternate for counter-rotation: the k-th driven
    body gets +1 ("co") or (-1)^k ("counter"), and every second one turns
    ``speed_ratio`` times as fast (|omega2 / omega1|).  An explicit
    omega_factor in the file always wins.
    """
    if rotation not in ROTATIONS:
        raise SceneError(f"rotation: {rotation!r} is not allowed; allowed values: "
                         f"{', '.join(ROTATIONS)}")
    out, k = [], 0
    for b in bodies:
        if "omega_factor" in b:
            out.append(float(b["omega_factor"]))
        elif "omega" in b or "velocity_history" in b:
            out.append(None)
        else:
            sign = 1.0 if rotation == "co" or k % 2 == 0 else -1.0
            out.append(sign * (float(speed_ratio) if k % 2 else 1.0))
            k += 1
    return out


def body_motion(b, factor, omega, L, spin_up=0.0):
    """Motion object of a body (SI): Rotation about its centre, Translation or Fixed."""
    c = _vec(b["centre"], L)
    if "velocity_history" in b:
        h = b["velocity_history"]
        return Translation(t=h["t"], u=h["u"], v=h["v"], centre=c)
    w = factor * omega if factor is not None else float(b["omega"])
    if w == 0.0:
        return Fixed()
    return Rotation(centre=c, omega=w, spin_up=spin_up)


def body_reach(b, L):
    """Largest distance of a body's outline from its centre [m] (tip radius)."""
    if b["type"] in ("blade", "rectangle"):
        return 0.5 * b["length"] * L
    if b["type"] == "circle":
        return b["radius"] * L
    return float(np.max(np.hypot(*np.asarray(b["vertices"], float).T))) * L


def _outline_polygon(shape):
    if isinstance(shape, Circle):
        th = 2 * np.pi * np.arange(CIRCLE_SIDES) / CIRCLE_SIDES
        return np.column_stack([shape.centre[0] + shape.radius * np.cos(th),
                                shape.centre[1] + shape.radius * np.sin(th)])
    return shape.vertices


def _dense(P, spacing):
    out = []
    for i in range(len(P)):
        a, b = P[i], P[(i + 1) % len(P)]
        n = max(1, int(math.ceil(np.linalg.norm(b - a) / spacing)))
        out.append(a + np.outer(np.arange(n) / n, b - a))
    return np.vstack(out)


def sample_times(motions, samples=REVOLUTION_SAMPLES):
    """Times covering one revolution of the slowest rotating body (and every
    velocity history), `samples` of them; just t = 0 if nothing moves."""
    T = 0.0
    for m in motions:
        if isinstance(m, Rotation) and m.omega != 0.0:
            T = max(T, 2 * math.pi / abs(m.omega) + m.spin_up)
        elif isinstance(m, Translation):
            T = max(T, float(m.t[-1]))
    if T == 0.0:
        return np.zeros(1)
    return T * np.arange(samples) / samples


def revolution_gaps(chamber, shapes, motions, dx, samples=REVOLUTION_SAMPLES):
    """Smallest clearances over one revolution (all in metres).

    Returns (wall, pairs): wall[i] = (min chamber sdf over body i's outline,
    time); pairs[(i, j)] = (min distance between bodies i and j, time).
    """
    times = sample_times(motions, samples)
    polys = [_outline_polygon(s) for s in shapes]
    dense = [_dense(P, 0.25 * dx) for P in polys]
    wall = [(np.inf, 0.0)] * len(shapes)
    pairs = {(i, j): (np.inf, 0.0) for i in range(len(shapes)) for j in range(i + 1, len(shapes))}
    for t in times:
        now = [np.column_stack(m.apply(t, P[:, 0], P[:, 1])[:2]) for m, P in zip(motions, polys)]
        for i, (m, D) in enumerate(zip(motions, dense)):
            x, y = m.apply(t, D[:, 0], D[:, 1])[:2]
            g = float(np.min(chamber.sdf(x, y)))
            if g < wall[i][0]:
                wall[i] = (g, t)
        for (i, j), (g0, _) in pairs.items():
            g = polygon_distance(now[i], now[j])
            if g < g0:
                pairs[(i, j)] = (g, t)
    return wall, pairs


# ---------------------------------------------------------------------------
# geometric checks
# ---------------------------------------------------------------------------

def fluid_area(chamber, shapes):
    return chamber.area() - sum(s.area() for s in shapes)


def spacing(chamber, shapes, particles):
    """dx giving ~`particles` fluid particles (geometry.lattice_spacing).

    This is sqrt(fluid area / particles) corrected for the particle-free band
    of mean width dx/2 along every wall (docs/geometry.md: ~6,200 particles).
    """
    A = fluid_area(chamber, shapes)
    if A <= 0.0:
        raise SceneError("bodies: the bodies fill the whole chamber (no fluid area left)")
    return lattice_spacing(A, chamber.perimeter() + sum(s.perimeter() for s in shapes),
                           particles)


def initial_concentration(regions, x, y, L):
    """C at (x, y) [m]: background 0, then each region in order sets its value."""
    C = np.zeros_like(x)
    for r in regions:
        if r["type"] == "half_plane":
            n = np.asarray(r["normal"], float)
            n /= np.hypot(*n)
            inside = n[0] * x + n[1] * y > r.get("offset", 0.0) * L
        else:
            (x0, y0), (x1, y1) = (np.asarray(r["lo"]) * L, np.asarray(r["hi"]) * L)
            inside = (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)
        C = np.where(inside, float(r["value"]), C)
    return C


def check_geometry(d, particles=DEFAULT_PARTICLES, omega=None, rotation=None, dx=None,
                   speed_ratio=1.0):
    """Geometric sanity of a default-filled description; returns a report dict.

    Report: dx [m], chamber_area, fluid_area [m^2], and per rotation sense
    the smallest body-wall and body-body gaps [m] over one revolution.
    """
    L, nu = d["physics"]["L"], d["physics"]["nu"]
    if omega is None:
        omega = 2.0 * DEFAULT_RE * nu / L ** 2
    chamber = chamber_shape(d["chamber"], L)
    shapes = [body_shape(b, L) for b in d["bodies"]]
    for i, (b, s) in enumerate(zip(d["bodies"], shapes)):
        if b["type"] == "polygon":
            _check_polygon(s.vertices, f"bodies[{i}].vertices", L)
    if dx is None:
        dx = spacing(chamber, shapes, particles)
    report = {"dx": dx, "chamber_area": chamber.area(), "fluid_area": fluid_area(chamber, shapes)}
    for i, b in enumerate(d["bodies"]):
        if chamber.sdf(*_vec(b["centre"], L)) <= 0.0:
            raise SceneError(f"bodies[{i}].centre: body '{b['name']}' lies outside the chamber")
    for rot in ((rotation,) if rotation else ROTATIONS):
        motions = [body_motion(b, f, omega, L) for b, f in
                   zip(d["bodies"], omega_factors(d["bodies"], rot, speed_ratio))]
        wall, pairs = revolution_gaps(chamber, shapes, motions, dx)
        _raise_on_gaps(d["bodies"], wall, pairs, dx, L, rot)
        report[f"wall_gap_{rot}"] = min((g for g, _ in wall), default=math.inf)
        report[f"body_gap_{rot}"] = min((g for g, _ in pairs.values()), default=math.inf)
    _check_concentration(d, chamber, shapes, dx, L)
    return report


def _raise_on_gaps(bodies, wall, pairs, dx, L, rot):
    need = MIN_GAP_DX * dx
    for i, (g, t) in enumerate(wall):
        if g < need:
            what = "overlaps the chamber wall" if g <= 0 else \
                f"comes within {g / L:.3f} L of the chamber wall"
            raise SceneError(f"bodies[{i}].centre: body '{bodies[i]['name']}' {what} at "
                             f"t = {t:.4g} s ({rot}-rotation); clearance needed >= "
                             f"{MIN_GAP_DX:g} dx = {need / L:.3f} L")
    for (i, j), (g, t) in pairs.items():
        if g < need:
            what = "collide" if g <= 0 else f"come within {g / L:.3f} L of each other"
            raise SceneError(f"bodies[{j}]: bodies[{i}] ('{bodies[i]['name']}') and "
                             f"bodies[{j}] ('{bodies[j]['name']}') {what} at t = {t:.4g} s "
                             f"({rot}-rotation; check bodies[{j}].centre / .phase_deg); "
                             f"clearance needed >= {MIN_GAP_DX:g} dx = {need / L:.3f} L")


def _check_concentration(d, chamber, shapes, dx, L):
    x, y = fill_lattice(chamber.sdf, [s.sdf for s in shapes], dx, chamber.bbox())
    if x.size == 0:
        raise SceneError("chamber: no fluid particle fits between the walls at this spacing")
    if "concentration" not in d:
        return
    C = initial_concentration(d["concentration"], x, y, L)
    if np.ptp(C) == 0.0:
        raise SceneError(f"concentration: every fluid particle gets the same initial value "
                         f"{C[0]:g}; the regions must split the fluid")
