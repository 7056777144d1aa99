"""Diffusion of a concentration step in a closed box with insulated walls.

Box [0, Lx] x [0, Ly] closed by four fixed walls (wall row on the surface and
two ghost rows behind, ``geometry.box_walls`` with diagonal corners), fluid at rest on the lattice
(i + 1/2) dx, so that the particles tile the box exactly and the first row
is dx/2 from each wall.  C = 1 for x > Lx/2, 0 otherwise; the exact solution
is the cosine series ``sphsolver.numerics.analytical.diffusion_step`` (dC/dn = 0 at
x = 0 and x = Lx; the solution does not depend on y).

Units are those of the problem's own scales: Lx = 1, alpha = 1, so time is in
units of Lx^2 / alpha (the slowest mode decays as exp(-pi^2 t)).

The fluid stays at rest exactly: u = 0 and a uniform pressure give zero
viscous, pressure and divergence terms, so nu only enters the time-step limit
(eq. 28).  nu = 0 by default (frozen flow), and c0 = 1 puts the acoustic limit
dx / c0 well above the diffusive limit dx^2 / alpha (for dx < 1), so that the
time step is the diffusive one, dt = beta_t dx^2 / alpha.  Shifting should be
switched off (SolverOptions(shifting=0)) for this scene: the particles do not
move, and shifting would only push the rows next to the walls (dx/2 from the
wall row) away from it, Taylor-correcting C as it does so.

Accuracy to expect: the insulated walls give their particles the Shepard mean
of the visible fluid's C (boundaries.boundary_scalar), which is exact for a
flat profile but not for the curved profile next to a wall (dC/dn = 0,
d2C/dn2 != 0); the slowest mode then decays as if the box were ~0.8 dx longer
at each end, so the error is first order in dx (max |C - C_exact| at
alpha t / Lx^2 = 0.1: 2.0 %, 1.0 %, 0.51 % at 40, 80, 160 particles across).
The box height matters a little for the same reason (a box only 8 rows high
doubles the error); the default aspect 0.25 keeps it to the end walls.
"""

import numpy as np

from ..numerics.motion import Fixed
from ._walls import box_fluid
from .geometry import box_walls
from .scene import H_OVER_DX, Body, Scene, resolution_builder


def exact(x, t, Lx=1.0, alpha=1.0, x_step=None, terms=400):
    """C(x, t) for C = 1 where x > x_step (default Lx/2), insulated at 0 and Lx.

    C = (1 - s) - sum_n (2 / (n pi)) sin(n pi s) cos(n pi x / Lx) e^{-alpha n^2 pi^2 t / Lx^2},
    s = x_step / Lx; for s = 1/2 this is ``sphsolver.numerics.analytical.diffusion_step``.
    """
    s = 0.5 if x_step is None else x_step / Lx
    x = np.asarray(x, float)
    c = np.full_like(x, 1.0 - s)
    for n in range(1, terms + 1):
        c -= (2.0 / (n * np.pi) * np.sin(n * np.pi * s) * np.cos(n * np.pi * x / Lx)
              * np.exp(-alpha * n * n * np.pi ** 2 * t / Lx ** 2))
    return c


def diffusion_box(n=40, Lx=1.0, aspect=0.25, alpha=1.0, nu=0.0, c0=1.0, rho0=1.0,
                  x_step=None, h_over_dx=H_OVER_DX):
    """Box with n particles across Lx and round(aspect n) rows; C = 1 for x > x_step.

    x_step defaults to Lx/2.  With the step in the middle the problem is
    antisymmetric about Lx/2 (C -> 1 - C), so any linear operator that
    respects the mirror symmetry conserves the total concentration exactly;
    an off-centre step (e.g. Lx/4) is needed to see the drift of a
    non-conservative Laplacian.
    """
    dx = Lx / n
    ny = max(1, int(round(aspect * n)))
    Ly = ny * dx
    xs = 0.5 * Lx if x_step is None else float(x_step)
    x, y = box_fluid(Lx, Ly, dx)
    C = (x > xs).astype(float)
    walls = Body("box", box_walls(0.0, Lx, 0.0, Ly, dx, corners="diagonal"), Fixed())
    margin = 4 * dx
    return Scene(name="diffusion_box", dx=dx, h=h_over_dx * dx, fluid_x=x, fluid_y=y,
                 bodies=[walls], rho0=rho0, c0=c0, nu=nu, lo=(-margin, -margin),
                 hi=(Lx + margin, Ly + margin), fluid_C=C, alpha=alpha,
                 labels={"half": (x > xs).astype(int)},
                 params=dict(n=n, Lx=Lx, Ly=Ly, alpha=alpha, nu=nu, c0=c0, x_step=xs))


# --------------------------------------------------------------------------- scene contract
RESOLUTION = 'particles along the box length'
DEFAULT_RESOLUTION = 40
SMALL_RESOLUTION = 20
PARAMS = {
    'alpha': 'diffusivity',
    'aspect': 'box height / length',
    'x_step': 'position of the concentration step',
}
BUILDER, RESOLUTION_KEY = diffusion_box, 'n'
build = resolution_builder(BUILDER, RESOLUTION_KEY, DEFAULT_RESOLUTION)
