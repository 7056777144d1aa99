"""Rigid motions: the solver's one-pass placement is the motion of the module docstring."""

import math

import numpy as np
import pytest

from sphsolver.numerics.motion import Fixed, Rotation, Translation

rng = np.random.default_rng(3)
XR, YR = rng.uniform(-1, 1, 257), rng.uniform(-1, 1, 257)
ANG = rng.uniform(0, 2 * math.pi, 257)
NXR, NYR = np.cos(ANG), np.sin(ANG)


@pytest.mark.parametrize("motion, t", [
    (Rotation(centre=(0.3, -0.2), omega=2.5, spin_up=0.8), 0.37),   # in the spin-up
    (Rotation(centre=(0.3, -0.2), omega=2.5, spin_up=0.8), 3.1),
    (Translation(t=[0.0, 1.0, 2.0], u=[0.0, 1.0, 1.0], v=[0.0, -0.5, 0.2],
                 centre=(1.5, 2.5)), 1.3),
    (Fixed(), 4.0),
])
def test_place_is_apply_and_rotate_vectors_bit_for_bit(motion, t):
    out = np.empty((9, XR.size))
    motion.place(t, XR, YR, NXR, NYR, out)
    want = (*motion.apply(t, XR, YR), *motion.rotate_vectors(t, NXR, NYR))
    for row, ref in zip(out[:8], want):
        np.testing.assert_array_equal(row, ref)
        assert np.array_equal(np.signbit(row), np.signbit(ref))   # signed zeros too
    assert np.all(out[8] == motion.state(t)[7])


def test_rotation_kinematics():
    """Velocity omega k x r and acceleration alpha k x r - omega^2 r about the centre
    (the module docstring's formulas), checked by central differences in time."""
    m = Rotation(centre=(0.3, -0.2), omega=2.5, spin_up=0.8)
    t, e = 0.37, 1e-5
    out = np.empty((9, XR.size))
    m.place(t, XR, YR, NXR, NYR, out)
    xp, yp, up, vp = m.apply(t + e, XR, YR)[:4]
    xm, ym, um, vm = m.apply(t - e, XR, YR)[:4]
    np.testing.assert_allclose(out[2], (xp - xm) / (2 * e), atol=1e-8)
    np.testing.assert_allclose(out[3], (yp - ym) / (2 * e), atol=1e-8)
    np.testing.assert_allclose(out[4], (up - um) / (2 * e), atol=1e-6)
    np.testing.assert_allclose(out[5], (vp - vm) / (2 * e), atol=1e-6)
    np.testing.assert_allclose(np.hypot(out[6], out[7]), 1.0, rtol=1e-14)
