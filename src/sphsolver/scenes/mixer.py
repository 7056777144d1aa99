"""Two-blade mixers of the paper (section 7): circular and twin chambers.

The geometry is the project's documented default (docs/geometry.md):
blade length L = 0.00035 m, D/L = 2.4, L/W = 9; blade hubs at (-L/2, 0) and
(+L/2, 0), each blade spinning about its own midpoint; at t = 0 the left
blade is horizontal and the right one vertical; the left blade turns at
+omega (counter-clockwise), the right one at +omega ("co") or -omega
("counter"), with omega = 2 Re nu / L^2 (eq. 42, Re = L^2 omega / (2 nu)).
The twin chamber is the union of two circles centred on the hubs, the waist
cusps rounded by fillets, with the circle's area pi (1.2 L)^2.  C = 1 above
y = 0 and 0 below; alpha = nu / Sc.

Numerics: dx = sqrt(fluid area / particles), corrected for the particle-free
band dx/2 wide along the walls so that the lattice holds ~particles fluid
particles (geometry.lattice_spacing; the plain formula gives ~4.5 % fewer);
h = 2.5 dx
(sphsolver.scenes.scene.H_OVER_DX); c0 from the pressures the blades make
(sphsolver.numerics.soundspeed: inertia rho U^2 or the viscous pressure in the
narrowest tip-wall or blade-blade gap, over the density variation
``density_variation`` = 0.01), or tip speed / mach where a Mach number is
given; U is the tip speed omega L / 2.

Scene files.  ``build_mixer(scene_file=path)`` builds the scene described by
a YAML file (format: :mod:`sphsolver.scenes.scenefile`; config/scenes/circular.yaml
and twin.yaml are the two defaults as data).  ``geometry`` is then ignored
(the file's ``name`` labels the scene) and ``rotation`` selects nothing more
than the sense of the *driven* bodies, those without omega_factor, omega or
velocity_history: "co" turns all of them at +omega, "counter" flips every
second one (the second blade turns at -omega).  A body with an explicit
omega_factor keeps it (the file wins) and ``rotation`` then only labels the
case.  ``sc`` and the physics overrides below replace the file's values when
given.

Overrides (keyword arguments):

* geometry (only without a scene file; lengths in units of L):
  D_over_L (2.4), L_over_W (9), hub_separation (1), fillet (0.1, twin only),
  phase_left_deg (0), phase_right_deg (90);
* physics: L [m], nu [m^2/s], rho0 [kg/m^3], mach, density_variation;
* numerics: dx [m] (replaces the choice from ``particles``), h_over_dx (2.5),
  spin_up_rev (0: the blades start at full speed; > 0: Rotation.spin_up
  of that many revolution periods).
"""

import copy
import math

import numpy as np

from ..numerics.motion import Fixed
from ..numerics.soundspeed import SoundSpeed, sound_speed
from .geometry import TwinCircles, fill_lattice, polygon_area
from .scene import H_OVER_DX, Body, Scene, resolution_builder
from .scenefile import (DEFAULT_PHYSICS, SceneError, body_motion, body_reach, body_shape,
                        chamber_shape, check_geometry, check_schema, check_types,
                        initial_concentration, omega_factors, read_scene_file, with_defaults)

GEOMETRIES = ("circular", "twin")
ROTATIONS = ("co", "counter")

GEOMETRY_DEFAULTS = {"D_over_L": 2.4, "L_over_W": 9.0, "hub_separation": 1.0,
                     "fillet": 0.1, "outline": "circles",
                     "phase_left_deg": 0.0, "phase_right_deg": 90.0}
# Initial blade angles (left, right) [degrees] by name: the paper's left
# horizontal and right vertical, the two swapped, and both diagonal.
BLADE_PHASES = {"hv": (0.0, 90.0), "vh": (90.0, 0.0), "diagonal": (45.0, 135.0)}
# Twin outlines of equal area: the union of two circles with filleted waist
# cusps (docs/geometry.md), or a Cassini oval with the same waist / width ratio.
OUTLINES = ("circles", "cassini")
CASSINI_SIDES = 256
PHYSICS_KEYS = ("L", "nu", "rho0", "mach", "density_variation")
NUMERICS_DEFAULTS = {"dx": None, "h_over_dx": H_OVER_DX, "spin_up_rev": 0.0}


def mixer_description(geometry="circular", **geometry_overrides):
    """The paper's mixer as a scene-file dict (lengths in units of L, geometry.md)."""
    if geometry not in GEOMETRIES:
        raise SceneError(f"geometry: {geometry!r} is not allowed; allowed values: "
                         f"{', '.join(GEOMETRIES)}")
    unknown = sorted(set(geometry_overrides) - set(GEOMETRY_DEFAULTS))
    if unknown:
        raise TypeError(f"unknown geometry override {unknown[0]!r}; allowed: "
                        f"{', '.join(GEOMETRY_DEFAULTS)}")
    g = {**GEOMETRY_DEFAULTS, **geometry_overrides}
    R, s = 0.5 * g["D_over_L"], g["hub_separation"]
    if g["outline"] not in OUTLINES:
        raise SceneError(f"outline: {g['outline']!r} is not allowed; allowed values: "
                         f"{', '.join(OUTLINES)}")
    if geometry == "circular":
        if g["outline"] != "circles":
            raise SceneError(f"outline: {g['outline']!r} applies to the twin chamber only; "
                             f"allowed with geometry circular: circles")
        chamber = {"type": "circle", "centre": [0.0, 0.0], "radius": R}
    else:
        chamber = {"type": "twin_circles", "centre": [0.0, 0.0], "hub_separation": s,
                   "fillet": g["fillet"], "area": math.pi * R * R}
        if g["outline"] == "cassini":
            twin = TwinCircles.equal_area(math.pi * R * R, s, g["fillet"])
            chamber = {"type": "polygon", "centre": [0.0, 0.0], "vertices": cassini_oval(
                math.pi * R * R, 2.0 * twin.waist_half_height / twin.width).tolist()}
    W = 1.0 / g["L_over_W"]
    bodies = [{"name": "blade_left", "type": "blade", "centre": [-0.5 * s, 0.0],
               "length": 1.0, "width": W, "phase_deg": g["phase_left_deg"]},
              {"name": "blade_right", "type": "blade", "centre": [0.5 * s, 0.0],
               "length": 1.0, "width": W, "phase_deg": g["phase_right_deg"]}]
    return {"name": geometry,
            "physics": {k: v for k, v in DEFAULT_PHYSICS.items() if v is not None},
            "chamber": chamber,
            "bodies": bodies,
            "concentration": [{"type": "half_plane", "normal": [0.0, 1.0], "offset": 0.0,
                               "value": 1.0}]}


def cassini_oval(area, waist_ratio, sides=CASSINI_SIDES):
    """Vertices (sides, 2) of the Cassini oval of the given area and waist/width ratio.

    (x^2 + y^2)^2 - 2 a^2 (x^2 - y^2) = b^4 - a^4 with foci (+-a, 0) and b/a = k:
    in polar form r^2 = a^2 (cos 2t + sqrt(k^4 - sin^2 2t)), half-width
    a sqrt(1 + k^2) on the x axis and waist half-height a sqrt(k^2 - 1) on the
    y axis; their ratio fixes k^2 = (1 + q^2) / (1 - q^2), and a is scaled to the
    area.  Indented (non-convex) top and bottom for k < sqrt(2), i.e. q < 1/sqrt(3).
    """
    if not 0.0 < waist_ratio < 1.0:
        raise SceneError(f"cassini outline: waist / width ratio {waist_ratio:g} must be in (0, 1)")
    k2 = (1.0 + waist_ratio ** 2) / (1.0 - waist_ratio ** 2)
    t = 2.0 * math.pi * np.arange(sides) / sides
    r = np.sqrt(np.cos(2 * t) + np.sqrt(k2 * k2 - np.sin(2 * t) ** 2))   # a = 1
    unit = np.column_stack([r * np.cos(t), r * np.sin(t)])
    return unit * math.sqrt(area / polygon_area(unit))


def _split_overrides(overrides, scene_file):
    geo = {k: v for k, v in overrides.items() if k in GEOMETRY_DEFAULTS}
    phys = {k: v for k, v in overrides.items() if k in PHYSICS_KEYS}
    num = {**NUMERICS_DEFAULTS, **{k: v for k, v in overrides.items() if k in NUMERICS_DEFAULTS}}
    unknown = sorted(set(overrides) - set(geo) - set(phys) - set(NUMERICS_DEFAULTS))
    if unknown:
        raise TypeError(f"build_mixer: unknown override {unknown[0]!r}; allowed: "
                        f"{', '.join([*GEOMETRY_DEFAULTS, *PHYSICS_KEYS, *NUMERICS_DEFAULTS])}")
    if geo and scene_file is not None:
        raise TypeError(f"build_mixer: geometry override {sorted(geo)[0]!r} cannot be "
                        f"combined with a scene file (edit the file instead)")
    return geo, phys, num


def _description(geometry, scene_file, geo, phys, sc):
    raw = read_scene_file(scene_file) if scene_file is not None else \
        mixer_description(geometry, **geo)
    raw = copy.deepcopy(raw)
    if phys or sc is not None:
        raw["physics"] = {**raw.get("physics", {}), **phys,
                          **({"sc": sc} if sc is not None else {})}
    check_schema(raw)
    check_types(raw)
    return with_defaults(raw)


def build_mixer(geometry="circular", rotation="co", re=3.94, sc=None, particles=6200,
                revolutions=15, scene_file=None, speed_ratio=1.0, **overrides):
    """Build a mixer Scene (paper section 7, geometry.md); see the module docstring.

    sc None takes the scene file's Sc (default 1000).  speed_ratio =
    |omega2 / omega1|: the second blade turns that many times as fast as the
    first, whose omega defines Re (eq. 42); the faster blade's tip speed sets
    c0.  Every number that defines the case goes into ``scene.params``.
    """
    if not speed_ratio > 0:
        raise SceneError(f"speed_ratio: {speed_ratio!r} is not allowed; allowed: a number > 0")
    if rotation not in ROTATIONS:
        raise SceneError(f"rotation: {rotation!r} is not allowed; allowed values: "
                         f"{', '.join(ROTATIONS)}")
    if not (re > 0 and particles > 0 and revolutions > 0):
        raise SceneError("re, particles and revolutions must be > 0")
    geo, phys, num = _split_overrides(overrides, scene_file)
    d = _description(geometry, scene_file, geo, phys, sc)
    P = d["physics"]
    L, nu = P["L"], P["nu"]
    omega = 2.0 * re * nu / L ** 2
    report = check_geometry(d, particles=particles, omega=omega, rotation=rotation,
                            dx=num["dx"], speed_ratio=speed_ratio)
    dx = report["dx"]
    h = num["h_over_dx"] * dx
    t_rev = 2.0 * math.pi / omega

    chamber = chamber_shape(d["chamber"], L)
    shapes = [body_shape(b, L) for b in d["bodies"]]
    factors = omega_factors(d["bodies"], rotation, speed_ratio)
    motions = [body_motion(b, f, omega, L, spin_up=num["spin_up_rev"] * t_rev)
               for b, f in zip(d["bodies"], factors)]
    bodies = [Body("chamber", chamber.boundary(dx))]
    bodies += [Body(b["name"], s.boundary(dx), m, force=b["force"])
               for b, s, m in zip(d["bodies"], shapes, motions)]

    x, y = fill_lattice(chamber.sdf, [s.sdf for s in shapes], dx, chamber.bbox())
    C = initial_concentration(d["concentration"], x, y, L) if "concentration" in d else None
    tip = _tip_speed(d["bodies"], motions, omega, L)
    c0 = _sound_speed(d, P, report, rotation, motions, tip)
    xmin, xmax, ymin, ymax = chamber.bbox()
    pad = 2.0 * dx + h
    label = d.get("name", geometry) if scene_file is not None else geometry
    scene = Scene(name=f"{label}-{rotation}-re{re:g}", dx=dx, h=h, fluid_x=x, fluid_y=y,
                  bodies=bodies, rho0=P["rho0"], c0=c0.c0, nu=nu,
                  lo=(xmin - pad, ymin - pad), hi=(xmax + pad, ymax + pad),
                  fluid_C=C, alpha=nu / P["sc"], labels={"half": (y > 0.0).astype(np.int64)})
    scene.params = _params(scene, d, chamber, report, motions, label, rotation, re, particles,
                           revolutions, omega, tip, num, scene_file)
    scene.params.update(c0.attrs())
    return scene


def _sound_speed(d, P, report, rotation, motions, tip):
    """c0 of the scene: tip / mach where mach is given, else the largest pressure
    the moving bodies make over density_variation (sphsolver.numerics.soundspeed) with
    l the narrowest tip-wall or body-body gap over a revolution and L_b the
    longest moving body (2 x its reach: the blade length)."""
    L = P["L"]
    if P["mach"] is not None:
        return SoundSpeed(tip / P["mach"], "mach", math.nan, {})
    moving = [b for b, m in zip(d["bodies"], motions) if not isinstance(m, Fixed)]
    gap = min(report[f"wall_gap_{rotation}"], report[f"body_gap_{rotation}"])
    length = max((2.0 * body_reach(b, L) for b in moving), default=0.0)
    return sound_speed(P["density_variation"], tip, nu=P["nu"], body_length=length, gap=gap)


def _tip_speed(bodies, motions, omega, L):
    """Fastest body speed: |omega_i| x reach for rotations, max |u| for histories.

    For the paper's blades this is the tip speed omega L / 2.
    """
    speeds = []
    for b, m in zip(bodies, motions):
        if hasattr(m, "omega"):
            speeds.append(abs(m.omega) * body_reach(b, L))
        elif hasattr(m, "u"):
            speeds.append(float(np.max(np.hypot(m.u, m.v))))
    return max([s for s in speeds if s > 0.0], default=0.5 * omega * L)


def _params(scene, d, chamber, report, motions, label, rotation, re, particles, revolutions,
            omega, tip, num, scene_file):
    """Flat dict of scalars describing the case (NetCDF attributes)."""
    P, L = d["physics"], d["physics"]["L"]
    t_rev = 2.0 * math.pi / omega
    p = {"geometry": label, "rotation": rotation, "scene_file": str(scene_file or ""),
         "re": float(re), "sc": float(P["sc"]), "pe": float(re * P["sc"]),
         "omega": omega, "nu": P["nu"], "alpha": P["nu"] / P["sc"], "rho0": P["rho0"],
         "L": L, "D": 2.0 * math.sqrt(chamber.area() / math.pi),
         "dx": scene.dx, "h": scene.h, "h_over_dx": num["h_over_dx"],
         "mach": tip / scene.c0, "tip_speed": tip,
         "n_fluid": scene.n_fluid, "n_boundary": scene.n_boundary,
         "n_upper": int(np.sum(scene.fluid_y > 0)), "n_lower": int(np.sum(scene.fluid_y < 0)),
         "particles_requested": int(particles), "revolutions": float(revolutions),
         "t_rev": t_rev, "t_end": revolutions * t_rev, "spin_up": num["spin_up_rev"] * t_rev,
         "chamber_area": report["chamber_area"], "fluid_area": report["fluid_area"],
         "wall_gap_min": report[f"wall_gap_{rotation}"],
         "body_gap_min": report[f"body_gap_{rotation}"]}
    p["D_over_L"] = p["D"] / L
    ch = d["chamber"]
    if ch["type"] == "twin_circles":
        p.update(hub_separation=ch["hub_separation"] * L, fillet=ch["fillet"] * L,
                 twin_radius=chamber.r, twin_waist_half_height=chamber.waist_half_height,
                 twin_width=chamber.width)
    blades = [b for b in d["bodies"] if b["type"] in ("blade", "rectangle")]
    if blades:
        p.update(W=blades[0]["width"] * L, L_over_W=blades[0]["length"] / blades[0]["width"])
    if len(d["bodies"]) == 2 and "hub_separation" not in p:
        (x0, y0), (x1, y1) = d["bodies"][0]["centre"], d["bodies"][1]["centre"]
        p["hub_separation"] = math.hypot(x1 - x0, y1 - y0) * L
    rot = [m.omega for m in motions if hasattr(m, "omega")]
    if len(rot) == 2 and rot[0] != 0.0:
        p["omega_ratio"] = rot[1] / rot[0]
    for b, m in zip(d["bodies"], motions):
        n = b["name"]
        p[f"{n}_x"], p[f"{n}_y"] = b["centre"][0] * L, b["centre"][1] * L
        p[f"{n}_phase_deg"] = float(b["phase_deg"])
        p[f"{n}_omega"] = float(getattr(m, "omega", 0.0))
    if scene.fluid_C is not None:
        p["C_mean"] = float(np.mean(scene.fluid_C))
    return p


# --------------------------------------------------------------------------- scene contract
RESOLUTION = 'approximate number of fluid particles'
DEFAULT_RESOLUTION = 6200
SMALL_RESOLUTION = 800
PARAMS = {
    'geometry': 'circular | twin (ignored with scene_file)',
    'rotation': 'co | counter',
    're': 'Reynolds number L^2 omega / (2 nu)',
    'sc': 'Schmidt number nu / alpha',
    'revolutions': "revolutions the scene is built for (the blade motion's span)",
    'scene_file': 'a YAML scene file instead of geometry (sphsolver.scenes.scenefile)',
    'spin_up_rev': 'revolutions over which the blades reach full speed',
    'speed_ratio': '|omega2 / omega1| (the omega of the first blade sets Re)',
}
BUILDER, RESOLUTION_KEY = build_mixer, 'particles'
build = resolution_builder(BUILDER, RESOLUTION_KEY, DEFAULT_RESOLUTION)
