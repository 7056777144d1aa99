"""Potential flow of a rectangle translating in a closed box: its added mass.

The inviscid reference for the start of SPHERIC test 6 (the square's
acceleration pulse), solved numerically: finite volumes on a uniform grid,
scipy's sparse direct solver.  Plain numpy, no Numba.
"""

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spl


def added_mass_in_box(box=(10.0, 5.0), rect=(1.0, 2.0, 2.0, 3.0), cells_per_unit=40, rho=1.0):
    """Potential-flow added mass (x-direction) of a rectangle translating in a closed box.

    Incompressible inviscid flow started from rest has a velocity potential
    phi = U(t) phi_1 with lap phi_1 = 0, d phi_1/dn = n_x on the rectangle and 0 on
    the box walls; the fluid's kinetic energy is m_a U^2 / 2, so the force on
    the body while it accelerates is -m_a dU/dt and
        m_a = rho * integral over the fluid of |grad phi_1|^2.
    Solved by cell-centred finite volumes on a uniform grid (``cells_per_unit``
    cells per unit length; box and rectangle edges must lie on it), the energy
    summed over the faces between fluid cells.  The convex corners make phi_1
    singular (phi_1 ~ r^(2/3)), so the grid converges slowly, from below: for
    SPHERIC test 6 (the defaults) 1.300, 1.312, 1.319 at 20, 40, 80 cells per
    unit (observed order 0.71; 0.51 on 10, 20, 40).  An unbounded square of
    side L has m_a = 1.19 rho L^2 (C_A = 1.51 on the area pi L^2 / 4 [DNV2010,
    table A-1]).  The energy form is Kelvin's: the kinetic energy of the flow
    set up by the body is (1/2) m_a U^2 [LAMB1932, chapter VI].
    """
    n = int(cells_per_unit)
    nx, ny = int(round(box[0] * n)), int(round(box[1] * n))
    edges = np.array(rect, float) * n
    if np.any(np.abs(edges - np.round(edges)) > 1e-9) or min(nx, ny) < 2:
        raise ValueError("added_mass_in_box: box and rectangle edges must lie on the grid")
    i0, i1, j0, j1 = (int(round(e)) for e in edges)
    solid = np.zeros((nx, ny), bool)
    solid[i0:i1, j0:j1] = True
    index = np.full((nx, ny), -1)
    index[~solid] = np.arange(np.count_nonzero(~solid))
    nfl = int(np.count_nonzero(~solid))
    rows, cols, vals = [], [], []
    rhs = np.zeros(nfl)
    h = 1.0 / n
    for di, dj in ((1, 0), (0, 1)):          # each interior face once
        a = index[:nx - di, :ny - dj]
        b = index[di:, dj:]
        both = (a >= 0) & (b >= 0)
        fa, fb = a[both], b[both]
        rows += [fa, fa, fb, fb]
        cols += [fa, fb, fb, fa]
        vals += [-np.ones(fa.size), np.ones(fa.size), -np.ones(fa.size), np.ones(fa.size)]
        # faces between fluid and rectangle: flux (u . d) h = d_x h into the fluid cell
        rhs[a[(a >= 0) & (b < 0)]] -= di * h
        rhs[b[(b >= 0) & (a < 0)]] += di * h
    A = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(nfl, nfl)).tolil()
    A[0, :] = 0.0            # pure Neumann problem: fix the constant (the fluxes sum to zero)
    A[0, 0] = 1.0
    rhs[0] = 0.0
    phi = spl.spsolve(A.tocsr(), rhs)
    P = np.full((nx, ny), np.nan)
    P[~solid] = phi
    energy = 0.0
    for d in ((1, 0), (0, 1)):
        dphi = P[d[0]:, d[1]:] - P[:nx - d[0], :ny - d[1]]
        energy += float(np.nansum(dphi * dphi))
    return rho * energy
