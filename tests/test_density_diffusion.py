"""delta-SPH density diffusion (operators.density_diffusion, schemes.density_diffusion)."""

import numpy as np
import pytest

from sphsolver.numerics import neighbours
from sphsolver.numerics import operators as op
from sphsolver.numerics.simulation import SolverOptions
from sphsolver.scenes.scene import H_OVER_DX


def _cloud(n=24, jitter=0.15, seed=1):
    rng = np.random.default_rng(seed)
    dx = 1.0 / n
    X, Y = np.meshgrid((np.arange(n) + 0.5) * dx, (np.arange(n) + 0.5) * dx)
    x = X.ravel() + jitter * dx * rng.uniform(-1, 1, X.size)
    y = Y.ravel() + jitter * dx * rng.uniform(-1, 1, X.size)
    h = H_OVER_DX * dx
    nl = neighbours.build(x, y, h, (-0.1, -0.1), (1.1, 1.1))
    return x, y, dx, nl


def _D(x, y, dx, nl, rho):
    nf = x.size
    V = dx * dx * np.ones(nf)
    B, _, _, _ = op.corrections(nf, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.w, nl.gx, nl.gy, V)
    grad = op.gradient(nf, nl.start, nl.j, nl.gx, nl.gy, V, B, rho[None, :])[0]
    return op.density_diffusion(nf, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.gx, nl.gy, V,
                                rho, grad), V


def test_vanishes_for_a_linear_density_field():
    """The renormalised gradient is exact for a linear field, and each pair's psi . dW is
    then zero (dW is parallel to r_ij): D = 0 to round-off, edges of the cloud included."""
    x, y, dx, nl = _cloud()
    rho = 1000.0 + 30.0 * x - 20.0 * y
    D, _ = _D(x, y, dx, nl, rho)
    scale = 50.0 / dx       # |grad rho| / dx: the size of one pair's term
    assert np.max(np.abs(D)) < 1e-9 * scale


def test_moves_density_without_making_any():
    """psi_ji . dW_ji = -psi_ij . dW_ij: sum_i V_i D_i = 0 over fluid-fluid pairs."""
    x, y, dx, nl = _cloud(seed=3)
    rng = np.random.default_rng(4)
    rho = 1000.0 + rng.normal(0.0, 5.0, x.size)
    D, V = _D(x, y, dx, nl, rho)
    assert abs(np.sum(V * D)) < 1e-12 * np.sum(np.abs(V * D))


def test_smooths_a_bump():
    """A density bump: D < 0 at its top (the continuity equation gains + delta h c0 D)."""
    x, y, dx, nl = _cloud(seed=5)
    rho = 1000.0 + 10.0 * np.exp(-((x - 0.5) ** 2 + (y - 0.5) ** 2) / 0.01)
    D, _ = _D(x, y, dx, nl, rho)
    top = np.argmax(rho)
    assert D[top] < 0.0
    assert D[np.argmin(np.hypot(x - 0.5, y - 0.65))] > 0.0      # the foot fills (r > sqrt(2) sigma)


def test_off_by_default_and_checked():
    assert SolverOptions().density_diffusion == 0.0
    with pytest.raises(ValueError, match="density_diffusion"):
        SolverOptions(density_diffusion=-0.1).validate()
