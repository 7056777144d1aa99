"""Scene container: fluid particles, boundary bodies and the physics a scene declares.

A scene is plain data.  Scene modules (``sphsolver.scenes.*``) build one from a
few parameters; the simulation only computes what the scene declares
(concentration transport only if ``fluid_C`` is given, gravity only if g != 0,
shifting only if ``shifting > 0``).
"""

from dataclasses import dataclass, field

import numpy as np

from ..numerics.motion import Fixed, Motion

# Support radius h / lattice spacing dx of every scene: ~19 neighbours, the
# smallest radius at which B and B^ stay well conditioned on disordered
# particles next to walls (README, "Choices the paper leaves open").
H_OVER_DX = 2.5


@dataclass
class BoundarySet:
    """Wall and ghost particles of one body in its reference pose (t = 0).

    x, y   : positions [m]
    nx, ny : unit normal of the wall the particle belongs to, pointing into the fluid
    depth  : distance behind the wall surface (0 for the wall row, dx, 2 dx for ghosts)
    """

    x: np.ndarray
    y: np.ndarray
    nx: np.ndarray
    ny: np.ndarray
    depth: np.ndarray

    def __post_init__(self):
        for k in ("x", "y", "nx", "ny", "depth"):
            setattr(self, k, np.ascontiguousarray(getattr(self, k), np.float64))
        n = self.x.size
        if any(getattr(self, k).size != n for k in ("y", "nx", "ny", "depth")):
            raise ValueError("BoundarySet arrays must have equal lengths")

    @property
    def size(self):
        return self.x.size

    @staticmethod
    def concat(sets):
        sets = list(sets)
        if not sets:
            z = np.zeros(0)
            return BoundarySet(z, z, z, z, z)
        return BoundarySet(*(np.concatenate([getattr(s, k) for s in sets])
                             for k in ("x", "y", "nx", "ny", "depth")))


@dataclass
class Body:
    """A rigid wall or body with prescribed motion."""

    name: str
    boundary: BoundarySet
    motion: Motion = field(default_factory=Fixed)
    force: bool = False  # record the fluid force on this body (eqs. 39-41)


@dataclass
class Scene:
    """Everything a simulation needs; SI units (or any consistent set)."""

    name: str
    dx: float                      # initial particle spacing
    h: float                       # kernel support radius
    fluid_x: np.ndarray
    fluid_y: np.ndarray
    bodies: list
    rho0: float                    # reference density
    c0: float                      # artificial sound speed
    nu: float                      # kinematic viscosity
    lo: tuple                      # domain box (for the cell list and the watchdog)
    hi: tuple
    periodic: tuple = (False, False)
    fluid_u: np.ndarray = None     # initial velocity (default rest)
    fluid_v: np.ndarray = None
    fluid_C: np.ndarray = None     # initial concentration: None = no transport
    alpha: float = 0.0             # molecular diffusivity (eq. 12)
    g: tuple = (0.0, 0.0)          # body force per unit mass
    p0: float = 0.0                # background pressure (eq. 13)
    fluid_p: np.ndarray = None     # initial pressure (default p0)
    params: dict = field(default_factory=dict)   # scene parameters for output metadata
    labels: dict = field(default_factory=dict)   # per-fluid-particle integer labels

    def __post_init__(self):
        self.fluid_x = np.ascontiguousarray(self.fluid_x, np.float64)
        self.fluid_y = np.ascontiguousarray(self.fluid_y, np.float64)
        n = self.fluid_x.size
        if n < 1:
            raise ValueError("scene has no fluid particles")
        for k in ("fluid_u", "fluid_v", "fluid_p"):
            a = getattr(self, k)
            setattr(self, k, np.zeros(n) if a is None else np.ascontiguousarray(a, np.float64))
        if self.fluid_p is not None and not np.any(self.fluid_p):
            self.fluid_p = np.full(n, float(self.p0))
        if self.fluid_C is not None:
            self.fluid_C = np.ascontiguousarray(self.fluid_C, np.float64)

    @property
    def n_fluid(self):
        return self.fluid_x.size

    @property
    def n_boundary(self):
        return sum(b.boundary.size for b in self.bodies)

    @property
    def has_concentration(self):
        return self.fluid_C is not None


def resolution_builder(builder, key, default):
    """The scene contract's ``build(resolution, **params)`` for a builder whose own
    name for the resolution is ``key`` (sphsolver.scenes: one signature for all)."""
    def build(resolution=default, **params):
        return builder(**{key: resolution}, **params)
    build.__doc__ = (f"{builder.__name__}({key}=resolution, **params): the scene at "
                     f"resolution {key} (default {default}); params: see PARAMS.")
    return build
