"""SPHERIC benchmark test 6: a square moving through a closed box (paper section 6).

Nondimensional set-up of the benchmark (rho0 = 1, U_max = 1, L = 1, nu = 1/Re):

* box [0, 10] x [0, 5], no-slip walls, no gravity, fluid at rest, p = 0;
* square of side 1, initially x in [1, 2], y in [2, 3] (centre (1.5, 2.5)),
  accelerated to the right by a Gaussian pulse of acceleration
      a(t) = A exp(-(t - t0)^2 / (2 s^2)),  A = 2.8209512, t0 = 0.525652, s = 0.14142151,
  u(t) = A s sqrt(pi/2) [erf((t - t0)/(s sqrt 2)) + erf(t0/(s sqrt 2))]  (-> 0.999899),
  which reproduces the benchmark's ``Motion_Body.dat`` to 1e-5 in velocity;
  that file (columns t, a, u, x) can be used instead (``motion_file``).

Particles (sphsolver.scenes.scene, "the Scene contract"):

* spacing dx = 1 / k with k = round(sqrt(N / 49)) from the requested fluid
  particle count N over the fluid area 49, so that the box and the square edges
  lie on the lattice of the walls; the fluid fills the lattice
  ((i + 1/2) dx, (j + 1/2) dx), i.e. every fluid particle is >= dx/2 from every
  wall and the fluid count is exactly 49 / dx^2 (19,600 for N = 20,000);
* box walls: wall row on the surface and two ghost rows at dx and 2 dx behind
  it, normals into the fluid; the bottom and top walls run on through the
  concave corner blocks (``geometry.box_walls``);
* square: rows at depth 0, dx, 2 dx inside each face, each spanning the whole
  face, normals out of the square (into the fluid); the ghost rows of adjacent
  faces overlap in the convex corners (intended: a fluid particle sees only the
  particles of the faces it is in front of); the depth-0 corner points belong to
  the bottom and top faces (``geometry.rectangle_body``).  The body is marked
  ``force=True``; its drag is computed by :mod:`sphsolver.numerics.forces`.

Sound speed.  The benchmark is incompressible; WCSPH needs c0 >> every flow
speed and the pressure must be able to follow the body's acceleration.
Mach 0.1 on U_max = 1 gives c0 >= 10.  The acceleration pulse sets a second
bound: the added-mass pressure scales as rho0 a_max L ~ 2.8 and the peak
pressure difference across the square is ~ 0.5 C_D,max ~ 4.3, so c0 = 10 keeps
|rho/rho0 - 1| <= p/c0^2 ~ 3 % (c0 = 20: < 1 %); and the pressure must cross
the square's neighbourhood (~2 L) in a time short compared with the pulse
width 2 s ~ 0.28: 2 L / c0 = 0.2 at c0 = 10, 0.1 at c0 = 20.  The default
c0 = 20 (Mach 0.05) satisfies both comfortably; the time step (eq. 28) is
proportional to 1 / (c0 + U), so c0 = 20 costs about twice c0 = 10.  The
sensitivity of C_D to c0 is measured in the validation (see the report of
``workflow/scripts/spheric6_report.py``).
"""

import math
from pathlib import Path

import numpy as np
from scipy.special import erf

from ..numerics.motion import Fixed, Translation
from .geometry import box_walls, rectangle_body
from .scene import H_OVER_DX, Body, Scene, resolution_builder

BOX = (10.0, 5.0)
SIDE = 1.0
CENTRE0 = (1.5, 2.5)
FLUID_AREA = BOX[0] * BOX[1] - SIDE * SIDE   # 49
# Gaussian fit of the benchmark's acceleration pulse (reference README)
PULSE_A, PULSE_T0, PULSE_SIGMA = 2.8209512, 0.525652, 0.14142151


def pulse_velocity(t):
    """Velocity of the square under the Gaussian acceleration pulse (-> 0.999899)."""
    t = np.asarray(t, float)
    c = PULSE_A * PULSE_SIGMA * math.sqrt(0.5 * math.pi)
    s2 = PULSE_SIGMA * math.sqrt(2.0)
    return c * (erf((t - PULSE_T0) / s2) + erf(PULSE_T0 / s2))


def pulse_acceleration(t):
    t = np.asarray(t, float)
    return PULSE_A * np.exp(-(t - PULSE_T0) ** 2 / (2.0 * PULSE_SIGMA ** 2))


def read_motion_file(path):
    """(t, u) from ``Motion_Body.dat`` (columns t, a, u, x; non-numeric lines skipped)."""
    rows = []
    for line in Path(path).read_text().splitlines():
        parts = line.replace(",", " ").split()
        try:
            vals = [float(v) for v in parts]
        except ValueError:
            continue
        if len(vals) >= 3:
            rows.append(vals[:4])
    a = np.array(rows)
    if a.shape[0] < 2:
        raise ValueError(f"{path}: no numeric motion rows found")
    return a[:, 0], a[:, 2]


def square_motion(motion_file=None, t_end=10.0, dt_table=0.002):
    """Translation of the square: table of the Gaussian fit, or the benchmark file.

    The Translation integrates the piecewise-linear velocity exactly, and its
    acceleration (used by the wall pressure condition, eq. 37) is the
    piecewise-constant slope; a table step of 0.002 resolves the pulse
    (width 0.14) to 0.1 %.
    """
    if motion_file is not None:
        t, u = read_motion_file(motion_file)
    else:
        t = np.arange(0.0, t_end + dt_table, dt_table)
        u = pulse_velocity(t)
    return Translation(t=t, u=u, v=np.zeros_like(u), centre=CENTRE0)


def spacing(particles):
    """dx = 1 / round(sqrt(N / 49)): the edges of box and square lie on the lattice."""
    k = max(2, int(round(math.sqrt(particles / FLUID_AREA))))
    return 1.0 / k


def square_vertices():
    """Counter-clockwise corners of the square in its reference pose (t = 0)."""
    x0, y0 = CENTRE0[0] - 0.5 * SIDE, CENTRE0[1] - 0.5 * SIDE
    return np.array([[x0, y0], [x0 + SIDE, y0], [x0 + SIDE, y0 + SIDE], [x0, y0 + SIDE]])


def _fluid(dx):
    Lx, Ly = BOX
    nx, ny = int(round(Lx / dx)), int(round(Ly / dx))
    X, Y = np.meshgrid((np.arange(nx) + 0.5) * dx, (np.arange(ny) + 0.5) * dx)
    x, y = X.ravel(), Y.ravel()
    (x0, y0), (x1, y1) = square_vertices()[0], square_vertices()[2]
    # distance to the square (0 inside); keep >= dx/2 (exactly dx/2 on the lattice)
    qx = np.maximum(np.maximum(x0 - x, x - x1), 0.0)
    qy = np.maximum(np.maximum(y0 - y, y - y1), 0.0)
    keep = np.hypot(qx, qy) >= 0.5 * dx * (1.0 - 1e-9)
    return x[keep], y[keep]


def moving_square(re=150.0, particles=20000, c0=20.0, mach=None, motion_file=None,
                  rho0=1.0, h_over_dx=H_OVER_DX, t_end=10.0):
    """Scene of SPHERIC test 6 at Reynolds number ``re`` (= U_max L / nu).

    particles : requested number of fluid particles (the actual count is
                49 / dx^2 with dx = 1 / round(sqrt(particles / 49)))
    c0        : artificial sound speed; ``mach`` (= U_max / c0), if given, overrides it
    motion_file : path of the benchmark's Motion_Body.dat (default: the Gaussian fit)
    """
    if not re > 0:
        raise ValueError(f"re: must be > 0, got {re}")
    u_max, L = 1.0, SIDE
    if mach is not None:
        if not mach > 0:
            raise ValueError(f"mach: must be > 0, got {mach}")
        c0 = u_max / mach
    if not c0 > 0:
        raise ValueError(f"c0: must be > 0, got {c0}")
    dx = spacing(particles)
    Lx, Ly = BOX
    fx, fy = _fluid(dx)
    walls = Body("box", box_walls(0.0, Lx, 0.0, Ly, dx), Fixed())
    square = Body("square", rectangle_body(CENTRE0[0], CENTRE0[1], SIDE, SIDE, 0.0, dx),
                  square_motion(motion_file, t_end=t_end), force=True)
    nu = u_max * L / re
    margin = 4 * dx
    return Scene(name="moving_square", dx=dx, h=h_over_dx * dx, fluid_x=fx, fluid_y=fy,
                 bodies=[walls, square], rho0=rho0, c0=float(c0), nu=nu,
                 lo=(-margin, -margin), hi=(Lx + margin, Ly + margin),
                 params=dict(re=float(re), particles_requested=int(particles),
                             n_fluid=int(fx.size), dx=dx, h_over_dx=h_over_dx, c0=float(c0),
                             mach=u_max / float(c0), nu=nu, rho0=rho0, u_max=u_max, L=L,
                             box_x=Lx, box_y=Ly, square_x0=CENTRE0[0] - 0.5 * L,
                             square_y0=CENTRE0[1] - 0.5 * L,
                             motion="file" if motion_file else "gaussian_fit"))


# --------------------------------------------------------------------------- scene contract
RESOLUTION = 'approximate number of fluid particles'
DEFAULT_RESOLUTION = 20000
SMALL_RESOLUTION = 1000
PARAMS = {
    're': 'Reynolds number U_max L / nu (benchmark: 50, 100, 150)',
    'c0': 'sound speed',
    'motion_file': 'Motion_Body.dat to interpolate instead of the Gaussian fit',
    't_end': 'end of the tabulated motion',
}
BUILDER, RESOLUTION_KEY = moving_square, 'particles'
build = resolution_builder(BUILDER, RESOLUTION_KEY, DEFAULT_RESOLUTION)
