"""The sound speed from the pressures a scene makes (sphsolver.numerics.soundspeed)."""

import math
from pathlib import Path

import pytest

from sphsolver.numerics.soundspeed import sound_speed


def test_each_criterion_binds_where_its_pressure_is_largest():
    # inertia: U^2 = 1 beats nu U L / l^2 = 0.01 and g H = 0.5
    s = sound_speed(0.01, 1.0, nu=1e-3, body_length=1.0, gap=0.316, g=1.0, height=0.5)
    assert s.criterion == "inertia" and s.c0 == pytest.approx(10.0)
    # lubrication: nu U L / l^2 = 1e-3 * 2 * 1 / 0.01^2 = 20 > U^2 = 4
    s = sound_speed(0.01, 2.0, nu=1e-3, body_length=1.0, gap=0.01)
    assert s.criterion == "lubrication" and s.c0 == pytest.approx(math.sqrt(20.0 / 0.01))
    # hydrostatic: g H = 9.81 > U^2 = 1
    s = sound_speed(0.01, 1.0, g=-9.81, height=1.0)
    assert s.criterion == "hydrostatic" and s.c0 == pytest.approx(math.sqrt(981.0))
    assert s.pressures == {"inertia": 1.0, "lubrication": 0.0, "hydrostatic": 9.81}


def test_c0_scales_as_one_over_sqrt_delta():
    a, b = sound_speed(0.04, 1.0), sound_speed(0.01, 1.0)
    assert b.c0 / a.c0 == pytest.approx(2.0, rel=1e-14)


@pytest.mark.parametrize("kwargs, match", [
    (dict(delta=0.0, u_max=1.0), "density_variation"),
    (dict(delta=1.0, u_max=1.0), "allowed: a number in \\(0, 1\\)"),
    (dict(delta=0.01, u_max=0.0), "no pressure"),
    (dict(delta=0.01, u_max=1.0, gap=0.0), "gap > 0"),
])
def test_bad_input_is_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        sound_speed(**kwargs)


def test_mixer_tip_gap_binds_at_the_paper_re_and_inertia_at_high_re():
    """Lubrication / inertia = L^2 / (Re l^2) with l = 0.197 L: 6.5 at Re 3.94, < 1 above 26."""
    from sphsolver.scenes.mixer import build_mixer
    low = build_mixer("circular", "co", 3.94, particles=800)
    high = build_mixer("circular", "co", 50.0, particles=800)
    for sc, re in ((low, 3.94), (high, 50.0)):
        p = sc.params
        l, L, U = p["wall_gap_min"], p["L"], p["tip_speed"]
        assert p["c0_pressure_lubrication"] / U ** 2 == pytest.approx(L * L / (re * l * l),
                                                                     rel=1e-12)
    assert low.params["c0_criterion"] == "lubrication"
    assert high.params["c0_criterion"] == "inertia"
    assert high.c0 == pytest.approx(high.params["tip_speed"] / math.sqrt(0.01), rel=1e-12)


def test_an_explicit_mach_wins_and_delta_sets_c0(tmp_path):
    from sphsolver.scenes.mixer import build_mixer
    base = build_mixer("twin", "co", 3.94, particles=800)
    tight = build_mixer("twin", "co", 3.94, particles=800, density_variation=0.0025)
    assert tight.c0 == pytest.approx(2.0 * base.c0, rel=1e-12)
    given = build_mixer("twin", "co", 3.94, particles=800, mach=0.1, density_variation=0.0025)
    assert given.params["c0_criterion"] == "mach"
    assert given.c0 == pytest.approx(given.params["tip_speed"] / 0.1, rel=1e-12)
    # in a scene file too
    text = (Path(__file__).parents[1] / "config" / "scenes" / "twin.yaml").read_text()
    assert "density_variation: 0.01" in text
    text = text.replace("density_variation: 0.01", "mach: 0.05")
    f = tmp_path / "twin_mach.yaml"
    f.write_text(text)
    sc = build_mixer(scene_file=f, particles=800)
    assert sc.params["mach"] == pytest.approx(0.05, rel=1e-12)
