"""Scenes: one module per scene, each a build function returning a Scene.

``SCENES`` registers them (name -> module and build function), so that
``python -m sphsolver`` lists them and a test can build each one.

* ``mixer``: the paper's two-blade circular and twin mixers (section 7,
  docs/geometry.md), or any scene file (:mod:`sphsolver.scenes.scenefile`).
* ``moving_square``: SPHERIC test 6 (section 6).
* ``channel``, ``taylor_green``, ``diffusion_box``, ``spinup``: the analytical
  validation flows.
"""

import importlib

from .mixer import build_mixer, mixer_description

# name -> module.  Each module has the same contract: build(resolution, **params)
# returning a Scene, RESOLUTION (what resolution counts), DEFAULT_RESOLUTION,
# SMALL_RESOLUTION (for smoke tests) and PARAMS (name -> description).
SCENES = ("mixer", "moving_square", "channel", "taylor_green", "diffusion_box", "spinup",
          "taylor_couette")


def scene_module(name):
    """The module of a registered scene."""
    if name not in SCENES:
        raise KeyError(f"scene {name!r} is not registered; allowed: {', '.join(SCENES)}")
    return importlib.import_module(f".{name}", __name__)


def scene_builder(name):
    """The build function of a registered scene: build(resolution, **params) -> Scene."""
    return scene_module(name).build


def scene_summary(name):
    """First line of the scene module's docstring."""
    return (scene_module(name).__doc__ or "").strip().splitlines()[0]


__all__ = ["SCENES", "build_mixer", "mixer_description", "scene_builder", "scene_module",
           "scene_summary"]
