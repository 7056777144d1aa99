"""Geometry of the mixer scenes (paper section 7, docs/geometry.md).

Fast checks (a few seconds): chamber areas, blade clearances over a revolution,
the initial fluid lattice and concentration, boundary-particle layout, and
the scene-file validation.
"""

import copy
import functools
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.optimize import minimize_scalar

from sphsolver.numerics.motion import Rotation
from sphsolver.scenes.geometry import (Circle, Polygon, TwinCircles, box_walls, circle_body,
                                       circle_wall, fill_lattice, polygon_body,
                                       polygon_distance, rectangle_body, rectangle_corners)
from sphsolver.scenes import build_mixer
from sphsolver.scenes.scenefile import SceneError, load_scene_file, read_scene_file

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "config" / "scenes"
W = 1.0 / 9.0                  # blade width / L (L/W = 9)
R_CIRCLE = 1.2                 # chamber radius / L (D/L = 2.4)
CASES = [(g, r) for g in ("circular", "twin") for r in ("co", "counter")]


@functools.lru_cache(maxsize=None)
def scene(geometry, rotation, particles=6200):
    return build_mixer(geometry, rotation, particles=particles)


def blade(sc, name):
    return next(b for b in sc.bodies if b.name == name)


def chamber_sdf(sc):
    """The chamber's sdf, in metres (rebuilt from the scene's parameters)."""
    p = sc.params
    if p["geometry"] == "circular":
        return Circle((0.0, 0.0), 0.5 * p["D"]).sdf
    return TwinCircles(p["hub_separation"], p["twin_radius"], p["fillet"]).sdf


# ---------------------------------------------------------------------------
# areas
# ---------------------------------------------------------------------------

def test_chamber_areas_agree():
    a_circ = scene("circular", "co").params["chamber_area"]
    a_twin = scene("twin", "co").params["chamber_area"]
    L = scene("circular", "co").params["L"]
    print(f"\nchamber areas / L^2: circular {a_circ / L**2:.6f}, twin {a_twin / L**2:.6f}")
    assert a_circ == pytest.approx(math.pi * (R_CIRCLE * L) ** 2, rel=1e-12)
    assert abs(a_twin / a_circ - 1.0) < 0.005


@pytest.mark.parametrize("fillet", [0.0, 0.1, 0.3])
def test_twin_area_formula_matches_quadrature(fillet):
    tw = TwinCircles.equal_area(math.pi * R_CIRCLE ** 2, 1.0, fillet)
    assert tw.area() == pytest.approx(math.pi * R_CIRCLE ** 2, rel=1e-12)
    h = 1.5e-3
    x = np.arange(-1.5, 1.5, h) + 0.5 * h
    y = np.arange(-1.0, 1.0, h) + 0.5 * h
    X, Y = np.meshgrid(x, y)
    quad = np.count_nonzero(tw.sdf(X, Y) > 0) * h * h
    assert quad == pytest.approx(tw.area(), rel=1e-4)
    # the outline lies on the zero level set of the sdf
    o = tw.outline(0.01)
    assert np.max(np.abs(tw.sdf(o[:, 0], o[:, 1]))) < 1e-12


def test_twin_dimensions_match_geometry_md():
    tw = TwinCircles.equal_area(math.pi * R_CIRCLE ** 2, 1.0, 0.0)
    assert tw.r == pytest.approx(0.935, abs=1e-3)
    assert tw.waist_half_height == pytest.approx(0.79, abs=1e-2)
    assert tw.width == pytest.approx(2.87, abs=1e-2)


# ---------------------------------------------------------------------------
# clearances over one revolution
# ---------------------------------------------------------------------------

def exact_blade_gap(rotation):
    """Smallest distance between the two blade rectangles (units of L), minimised
    over the phase angle: left at theta, right at 90 deg +- theta."""
    sign = 1.0 if rotation == "co" else -1.0

    def gap(th):
        return polygon_distance(rectangle_corners(-0.5, 0.0, 1.0, W, th),
                                rectangle_corners(0.5, 0.0, 1.0, W, 0.5 * math.pi + sign * th))

    th = np.linspace(0.0, 2.0 * math.pi, 361)
    k = int(np.argmin([gap(t) for t in th]))
    d = th[1] - th[0]
    return minimize_scalar(gap, bounds=(th[k] - d, th[k] + d), method="bounded",
                           options={"xatol": 1e-10}).fun


def measured_gaps(sc, samples=360):
    """Min blade-blade distance and min chamber sdf at blade particles over one
    revolution, from the wall rows of the scene's boundary particles (units of L)."""
    L, t_rev = sc.params["L"], sc.params["t_rev"]
    sdf = chamber_sdf(sc)
    bl, br = blade(sc, "blade_left"), blade(sc, "blade_right")
    pts = []
    for b in (bl, br):
        m = b.boundary.depth == 0.0
        pts.append((b.motion, b.boundary.x[m], b.boundary.y[m]))
    gap, wall = np.inf, np.inf
    for t in t_rev * np.arange(samples) / samples:
        (xa, ya), (xb, yb) = [m.apply(t, x, y)[:2] for m, x, y in pts]
        d = np.hypot(xa[:, None] - xb[None, :], ya[:, None] - yb[None, :])
        gap = min(gap, float(np.min(d)))
        wall = min(wall, float(np.min(sdf(np.r_[xa, xb], np.r_[ya, yb]))))
    return gap / L, wall / L


def exact_wall_gap(sc, samples=720):
    """Min chamber sdf over the blade outlines (densely sampled rectangles), units of L."""
    L, t_rev = sc.params["L"], sc.params["t_rev"]
    sdf = chamber_sdf(sc)
    out = np.inf
    for b in (blade(sc, "blade_left"), blade(sc, "blade_right")):
        P = Polygon(rectangle_corners(sc.params[f"{b.name}_x"], sc.params[f"{b.name}_y"], L,
                                      W * L, math.radians(sc.params[f"{b.name}_phase_deg"])))
        dense = np.vstack([P.vertices[i] + np.outer(np.linspace(0, 1, 100, endpoint=False),
                                                    P.vertices[(i + 1) % 4] - P.vertices[i])
                           for i in range(4)])
        for t in t_rev * np.arange(samples) / samples:
            x, y = b.motion.apply(t, dense[:, 0], dense[:, 1])[:2]
            out = min(out, float(np.min(sdf(x, y))))
    return out / L


@pytest.mark.parametrize("geometry,rotation", CASES)
def test_blades_keep_clear_over_a_revolution(geometry, rotation):
    sc = scene(geometry, rotation)
    gap, wall = measured_gaps(sc)
    exact = exact_blade_gap(rotation)
    wall_exact = exact_wall_gap(sc)
    print(f"\n{geometry}/{rotation}: blade gap {gap:.4f} L (exact {exact:.4f} L), "
          f"wall gap {wall:.4f} L (exact {wall_exact:.4f} L), "
          f"dx = {sc.params['dx'] / sc.params['L']:.4f} L")
    assert gap > 2 * sc.dx / sc.params["L"] and wall > 2 * sc.dx / sc.params["L"]
    assert abs(gap - exact) < 0.02
    assert abs(wall - wall_exact) < 0.02
    # geometry.md's figures: ~0.21 L co-rotating, ~0.44 L counter-rotating
    assert exact == pytest.approx(0.21 if rotation == "co" else 0.44, abs=0.01)
    if rotation == "co":   # corner-to-corner at 45 degrees: sqrt(2) (1/sqrt(2) - 1/2 - W/2)
        assert exact == pytest.approx(math.sqrt(2) * (1 / math.sqrt(2) - 0.5 - 0.5 * W), abs=1e-9)
    if geometry == "circular":   # tip corner at hypot(L/2, W/2) from the hub
        assert wall_exact == pytest.approx(R_CIRCLE - 0.5 - math.hypot(0.5, 0.5 * W), abs=1e-4)
    # the scene records the same clearances (validation sampled them too)
    assert sc.params["body_gap_min"] / sc.params["L"] == pytest.approx(exact, abs=0.005)


def test_blade_motions():
    co, counter = scene("circular", "co"), scene("circular", "counter")
    w = co.params["omega"]
    assert w == pytest.approx(2 * 3.94 * 1e-6 / 0.00035 ** 2)
    for sc, sign in ((co, 1.0), (counter, -1.0)):
        bl, br = blade(sc, "blade_left"), blade(sc, "blade_right")
        assert isinstance(bl.motion, Rotation) and isinstance(br.motion, Rotation)
        assert bl.motion.centre == pytest.approx((-0.5 * 0.00035, 0.0))
        assert br.motion.centre == pytest.approx((0.5 * 0.00035, 0.0))
        assert bl.motion.omega == pytest.approx(w) and br.motion.omega == pytest.approx(sign * w)
    # c0 from the viscous pressure in the tip-wall gap (sphsolver.numerics.soundspeed):
    # c0^2 = nu U L / l^2 / delta, l = R - 0.5 L - |tip corner| from the hub
    L, U, W = 0.00035, w * 0.00035 / 2, 1 / 9
    gap = (R_CIRCLE - 0.5 - math.hypot(0.5, 0.5 * W)) * L
    assert co.params["c0_criterion"] == "lubrication"
    assert co.c0 == pytest.approx(math.sqrt(1e-6 * U * L / gap ** 2 / 0.01), rel=2e-3)
    assert co.h == pytest.approx(2.5 * co.dx)
    assert co.alpha == pytest.approx(1e-6 / 1000)


# ---------------------------------------------------------------------------
# the initial fluid
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("geometry", ["circular", "twin"])
def test_initial_fluid(geometry):
    sc = scene(geometry, "co")
    x, y = sc.fluid_x, sc.fluid_y
    print(f"\n{geometry}: {sc.n_fluid} fluid particles (6200 requested), "
          f"{sc.n_boundary} boundary particles "
          f"({', '.join(f'{b.name} {b.boundary.size}' for b in sc.bodies)}), "
          f"dx = {sc.params['dx'] / sc.params['L']:.5f} L")
    assert np.all(chamber_sdf(sc)(x, y) >= 0.5 * sc.dx * (1 - 1e-9))
    for name in ("blade_left", "blade_right"):
        p = sc.params
        body = Polygon(rectangle_corners(p[f"{name}_x"], p[f"{name}_y"], p["L"], p["W"],
                                         math.radians(p[f"{name}_phase_deg"])), fluid_inside=False)
        assert np.all(body.sdf(x, y) >= 0.5 * sc.dx * (1 - 1e-9))
    assert abs(sc.n_fluid / 6200 - 1) < 0.03
    # mirror symmetry about y = 0 (half-offset lattice, symmetric chamber and blades)
    a = np.lexsort((y, x))
    b = np.lexsort((-y, x))
    assert np.array_equal(x[a], x[b]) and np.array_equal(y[a], -y[b])
    assert not np.any(y == 0.0)
    # concentration and mixing index (eq. 43) at t = 0
    C = sc.fluid_C
    assert np.array_equal(C, (y > 0).astype(float))
    assert np.array_equal(sc.labels["half"], (y > 0).astype(int))
    Cm = C.mean()
    D = math.sqrt(np.mean(((C - Cm) / Cm) ** 2))
    assert abs(D - 1.0) < 1e-12


def test_fill_lattice_is_half_offset():
    dx = 0.1
    x, y = fill_lattice(Circle((0, 0), 1.0).sdf, [Circle((0.3, 0), 0.2, False).sdf], dx,
                        (-1, 1, -1, 1))
    assert np.allclose(np.mod(x / dx, 1.0), 0.5) and np.allclose(np.mod(y / dx, 1.0), 0.5)
    assert np.all(np.hypot(x, y) <= 1.0 - 0.5 * dx) and np.all(np.hypot(x - 0.3, y) >= 0.25)


# ---------------------------------------------------------------------------
# boundary particles
# ---------------------------------------------------------------------------

def _check_rows(b, dx, geometric_depth):
    assert np.allclose(np.hypot(b.nx, b.ny), 1.0, atol=1e-12)
    k = b.depth / dx
    assert np.all(np.abs(k - np.round(k)) < 0.3) and set(np.round(k).astype(int)) <= {0, 1, 2}
    assert np.all(np.abs(geometric_depth - b.depth) < 0.3 * dx)


def _face_depth(b, corners):
    """Depth of each particle behind the plane of its own face (normal = its normal)."""
    h = np.max(corners @ np.vstack([b.nx, b.ny]), axis=0)       # face offset along n
    return h - (b.x * b.nx + b.y * b.ny)


@pytest.mark.parametrize("geometry", ["circular", "twin"])
def test_boundary_particles(geometry):
    sc = scene(geometry, "co")
    dx, p = sc.dx, sc.params
    ch = sc.bodies[0].boundary
    _check_rows(ch, dx, -chamber_sdf(sc)(ch.x, ch.y))
    # normals into the fluid: stepping along n increases the chamber sdf
    assert np.all(chamber_sdf(sc)(ch.x + 0.1 * dx * ch.nx, ch.y + 0.1 * dx * ch.ny)
                  > chamber_sdf(sc)(ch.x, ch.y))
    for name in ("blade_left", "blade_right"):
        b = blade(sc, name).boundary
        corners = rectangle_corners(p[f"{name}_x"], p[f"{name}_y"], p["L"], p["W"],
                                    math.radians(p[f"{name}_phase_deg"]))
        _check_rows(b, dx, _face_depth(b, corners))
        # each depth-0 corner point exists once
        m = b.depth == 0
        for c in corners:
            assert np.sum(np.hypot(b.x[m] - c[0], b.y[m] - c[1]) < 1e-9 * p["L"]) == 1
    # spacing along the wall rows ~dx
    for k in range(3):
        m = ch.depth == k * dx
        d = np.hypot(np.diff(np.r_[ch.x[m], ch.x[m][:1]]), np.diff(np.r_[ch.y[m], ch.y[m][:1]]))
        assert d.min() > 0.5 * dx and d.max() < 1.1 * dx


def test_other_walls():
    dx = 0.05
    c = circle_wall(0, 0, 1, dx)
    _check_rows(c, dx, np.hypot(c.x, c.y) - 1)
    assert c.size == sum(round(2 * math.pi * (1 + k * dx) / dx) for k in range(3))
    cb = circle_body(0, 0, 0.3, dx)
    _check_rows(cb, dx, 0.3 - np.hypot(cb.x, cb.y))
    bx = box_walls(0, 1, 0, 0.5, dx)
    _check_rows(bx, dx, _box_depth(bx))
    assert len({(round(x / dx, 6), round(y / dx, 6)) for x, y in zip(bx.x, bx.y)}) == bx.size
    pb = polygon_body([[0, 0], [0.4, 0], [0.2, 0.3]], dx)
    assert np.all(Polygon([[0, 0], [0.4, 0], [0.2, 0.3]], False).sdf(pb.x, pb.y) <= 0.01 * dx)
    sq = rectangle_body(0, 0, 0.3, 0.3, 0.3, dx)
    _check_rows(sq, dx, _face_depth(sq, rectangle_corners(0, 0, 0.3, 0.3, 0.3)))


def _box_depth(b):
    """Depth behind the box wall each particle belongs to (box [0,1] x [0,0.5])."""
    return np.where(b.ny > 0.5, -b.y, np.where(b.ny < -0.5, b.y - 0.5,
                    np.where(b.nx > 0.5, -b.x, b.x - 1.0)))


# ---------------------------------------------------------------------------
# scene files
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("geometry", ["circular", "twin"])
def test_scene_files_match_the_default_scenes(geometry):
    d = load_scene_file(SCENES / f"{geometry}.yaml")
    assert d["name"] == geometry
    for rotation in ("co", "counter"):
        a = scene(geometry, rotation)
        b = build_mixer(rotation=rotation, scene_file=SCENES / f"{geometry}.yaml")
        assert np.array_equal(a.fluid_x, b.fluid_x) and np.array_equal(a.fluid_y, b.fluid_y)
        for ba, bb in zip(a.bodies, b.bodies):
            assert ba.name == bb.name and np.array_equal(ba.boundary.x, bb.boundary.x)
            assert getattr(ba.motion, "omega", 0) == getattr(bb.motion, "omega", 0)
        assert {k: v for k, v in a.params.items() if k != "scene_file"} == \
               {k: v for k, v in b.params.items() if k != "scene_file"}


def test_params_are_flat_scalars():
    p = scene("twin", "counter").params
    assert all(isinstance(v, (int, float, str)) for v in p.values())
    for k in ("geometry", "rotation", "re", "sc", "omega", "nu", "alpha", "L", "W", "D", "dx",
              "h", "c0", "n_fluid", "fillet", "blade_left_phase_deg", "blade_right_phase_deg"):
        assert k in p
    assert p["omega_ratio"] == -1.0 and p["D"] / p["L"] == pytest.approx(2.4)


def test_explicit_omega_factor_wins(tmp_path):
    d = read_scene_file(SCENES / "circular.yaml")
    d["bodies"][1]["omega_factor"] = 1.0
    f = tmp_path / "fixed_sense.yaml"
    f.write_text(yaml.safe_dump(d))
    sc = build_mixer(rotation="counter", scene_file=f, particles=1500)
    assert blade(sc, "blade_right").motion.omega == blade(sc, "blade_left").motion.omega > 0
    assert sc.params["rotation"] == "counter"


def _bad(mod, base="circular"):
    d = copy.deepcopy(read_scene_file(SCENES / f"{base}.yaml"))
    mod(d)
    return d


BAD_FILES = {
    "unknown key": (lambda d: d["bodies"][0].update(colour="red"), "circular",
                    ["bodies[0].colour", "allowed keys", "phase_deg"]),
    "unknown top-level key": (lambda d: d.update(gravity=1.0), "circular",
                              ["gravity", "allowed keys", "chamber"]),
    "unknown body type": (lambda d: d["bodies"][1].update(type="propeller"), "circular",
                          ["bodies[1].type", "blade, rectangle, circle, polygon"]),
    "unknown chamber type": (lambda d: d["chamber"].update(type="ellipse"), "circular",
                             ["chamber.type", "circle, twin_circles, polygon"]),
    "negative radius": (lambda d: d["chamber"].update(radius=-1.2), "circular",
                        ["chamber.radius"]),
    "blade outside the chamber": (lambda d: d["bodies"][1].update(centre=[3.0, 0.0]),
                                  "circular", ["bodies[1].centre", "outside"]),
    "blade through the wall": (lambda d: d["bodies"][1].update(centre=[0.9, 0.0]),
                               "twin", ["bodies[1].centre", "wall"]),
    "colliding blades": (lambda d: d["bodies"][1].update(phase_deg=0.0), "circular",
                         ["bodies[1]", "bodies[0]", "collide"]),
    "blades too close": (lambda d: d["bodies"][1].update(centre=[0.32, 0.0]), "circular",
                         ["bodies[1]", "come within"]),
    "zero area polygon": (lambda d: d.update(chamber={"type": "polygon", "vertices":
                                                      [[-2, 0], [0, 0], [2, 0]]}),
                          "circular", ["chamber.vertices", "zero area"]),
    "zero area twin": (lambda d: d["chamber"].update(area=0.0), "twin", ["chamber.area"]),
    "twin too small": (lambda d: d["chamber"].update(area=1.0), "twin", ["chamber.area"]),
    "wrong key for type": (lambda d: d["chamber"].update(area=4.5), "circular",
                           ["chamber.area", "allowed keys for 'circle'"]),
    "two motions": (lambda d: d["bodies"][0].update(omega=1.0, omega_factor=1.0), "circular",
                    ["bodies[0]", "at most one"]),
    "uniform concentration": (lambda d: d["concentration"][0].update(offset=5.0), "circular",
                              ["concentration"]),
    "bad region type": (lambda d: d["concentration"][0].update(type="blob"), "circular",
                        ["concentration[0].type", "half_plane, box"]),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_scene_files_are_refused(case, tmp_path):
    mod, base, words = BAD_FILES[case]
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(_bad(mod, base)))
    with pytest.raises(SceneError) as err:
        load_scene_file(f, particles=1500)
    for w in words:
        assert w in str(err.value), (case, str(err.value))


def test_scene_file_must_be_a_mapping(tmp_path):
    f = tmp_path / "list.yaml"
    f.write_text("- 1\n- 2\n")
    with pytest.raises(SceneError):
        load_scene_file(f)
    g = tmp_path / "python.yaml"      # safe_load refuses arbitrary objects
    g.write_text("!!python/object/apply:os.system ['true']\n")
    with pytest.raises(SceneError):
        load_scene_file(g)
