"""The scene contract: every registered scene builds from a resolution and runs two steps."""

import inspect

import numpy as np
import pytest

from sphsolver.numerics.simulation import Simulation, SolverOptions
from sphsolver.scenes import SCENES, scene_builder, scene_module
from sphsolver.scenes.scene import Scene


@pytest.mark.parametrize("name", SCENES)
def test_scene_builds_and_steps(name):
    scene = scene_builder(name)(scene_module(name).SMALL_RESOLUTION)
    assert isinstance(scene, Scene) and scene.n_fluid > 0
    sim = Simulation(scene, SolverOptions())
    sim.step()
    sim.step()
    assert sim.nstep == 2 and sim.t > 0
    f = sim.fluid()
    for k in ("x", "y", "u", "v", "p", "rho"):
        assert np.all(np.isfinite(f[k])), k


@pytest.mark.parametrize("name", SCENES)
def test_scene_contract_matches_its_builder(name):
    """PARAMS names real parameters; DEFAULT_RESOLUTION is the builder's own default."""
    m = scene_module(name)
    sig = inspect.signature(m.BUILDER)
    takes_more = any(q.kind is q.VAR_KEYWORD for q in sig.parameters.values())
    for p in m.PARAMS:   # a builder with **overrides checks those names itself
        assert p in sig.parameters or takes_more, f"{name}.PARAMS: {p!r} is not a parameter"
    assert sig.parameters[m.RESOLUTION_KEY].default == m.DEFAULT_RESOLUTION
    assert m.SMALL_RESOLUTION < m.DEFAULT_RESOLUTION and m.RESOLUTION


def test_unknown_scene_names_the_registered_ones():
    with pytest.raises(KeyError, match="allowed: mixer, moving_square"):
        scene_builder("mixr")


@pytest.mark.parametrize("rotation, ratio", [("counter", 2.0), ("co", 0.5)])
def test_speed_ratio_turns_the_second_blade_faster(rotation, ratio):
    """omega2 = +-ratio omega1; at a given Mach the faster blade's tip speed sets c0."""
    from sphsolver.scenes.mixer import build_mixer
    base = build_mixer("twin", rotation, 3.94, particles=800, hub_separation=1.3, mach=0.1)
    sc = build_mixer("twin", rotation, 3.94, particles=800, speed_ratio=ratio,
                     hub_separation=1.3, mach=0.1)
    w1, w2 = sc.params["blade_left_omega"], sc.params["blade_right_omega"]
    assert w1 == base.params["blade_left_omega"]
    assert w2 == pytest.approx((1 if rotation == "co" else -1) * ratio * w1, rel=1e-12)
    assert sc.c0 == pytest.approx(base.c0 * max(1.0, ratio), rel=1e-12)


def test_unequal_speeds_at_the_paper_hub_spacing_collide():
    """Hubs L apart: the swept discs touch, so blades at different speeds meet."""
    from sphsolver.scenes.scenefile import SceneError
    from sphsolver.scenes.mixer import build_mixer
    with pytest.raises(SceneError, match="collide"):
        build_mixer("twin", "co", 3.94, particles=800, speed_ratio=0.5)
