"""Scenes: one module per scene, each a function returning a Scene.

* :func:`build_mixer` (``mixer``): the paper's two-blade circular and twin
  mixers (section 7, /work/shared/docs/geometry.md), or any scene file
  (:mod:`sphsolver.scenefile`).
"""

from .mixer import build_mixer, mixer_description

__all__ = ["build_mixer", "mixer_description"]
