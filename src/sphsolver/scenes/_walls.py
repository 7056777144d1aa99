"""Fluid fills and ring walls shared by the validation scenes (box walls: geometry.box_walls).

Every wall is a wall row on the surface (depth 0) plus two ghost rows at
depths dx and 2 dx behind it, spacing ~dx along the wall, the normal of each
particle pointing into the fluid (sphsolver.scenes.scene, "the Scene contract").
"""

import numpy as np

from .scene import BoundarySet

GHOST_ROWS = 2



def box_fluid(Lx, Ly, dx, x0=0.0, y0=0.0):
    """Fluid lattice (i + 1/2) dx inside the box: dx/2 from every wall."""
    xs = x0 + (np.arange(int(round(Lx / dx))) + 0.5) * dx
    ys = y0 + (np.arange(int(round(Ly / dx))) + 0.5) * dx
    X, Y = np.meshgrid(xs, ys)
    return X.ravel(), Y.ravel()


def ring_walls(R, dx, centre=(0.0, 0.0)):
    """Circular container wall of radius R: rings at R, R + dx, R + 2 dx.

    Each ring has round(2 pi r / dx) equally spaced particles (spacing ~dx);
    the normals point to the centre (into the fluid), depth = r - R.
    """
    parts = []
    for d in range(GHOST_ROWS + 1):
        r = R + d * dx
        n = int(round(2.0 * np.pi * r / dx))
        # stagger consecutive rings by half a spacing (a hexagonal-like wall)
        th = (np.arange(n) + 0.5 * (d % 2)) * 2.0 * np.pi / n
        c, s = np.cos(th), np.sin(th)
        parts.append(BoundarySet(centre[0] + r * c, centre[1] + r * s, -c, -s,
                                 np.full(n, d * dx)))
    return BoundarySet.concat(parts)


def disc_fluid(R, dx, centre=(0.0, 0.0), gap=0.5):
    """Cartesian lattice (spacing dx, a node at the centre) inside r <= R - gap dx."""
    n = int(np.ceil(R / dx)) + 1
    k = np.arange(-n, n + 1) * dx
    X, Y = np.meshgrid(k, k)
    X, Y = X.ravel(), Y.ravel()
    keep = X * X + Y * Y <= (R - gap * dx) ** 2 * (1.0 + 1e-12)
    return centre[0] + X[keep], centre[1] + Y[keep]
