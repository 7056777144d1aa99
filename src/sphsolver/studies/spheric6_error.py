"""Where the C_D error of SPHERIC test 6 comes from (issue 14): spectrum bands, pulse, options.

* :func:`band_errors` splits C_D - C_D,ref over the window t in [1.5, 8] s by
  frequency and gives the MAD (in % of the reference mean, on the runs'
  0.01 s samples) that would remain without each part: the mean (a bias no
  filtering removes), the band 1-5 Hz (the box's acoustic modes: the
  fundamental is c0 / 20, 2 Hz at c0 = 40, excited by the start pulse) and
  the band above 5 Hz (the corner noise).  The error's linear trend is taken
  out before the FFT and counted with the slow part, so that the window's
  ends do not leak into the bands.
* :func:`pulse_impulse` integrates the pressure drag over the start pulse,
  t in [0, 0.8] s, where the flow is nearly inviscid: potential flow gives
  :func:`potential_impulse` (the added mass of ``potential_flow``, which
  changes a little as the square moves), and a boundary layer growing as
  sqrt(nu t) adds a part proportional to Re^-1/2.  :func:`inviscid_limit`
  fits a + b Re^-1/2 to runs at several Re, so that a minus the potential
  impulse is the inviscid excess of the discretisation (:func:`inviscid_excess`).
* :func:`drag_bias` gives the mean pressure and viscous drag against the
  reference's over a window, for the option variants.
"""

import numpy as np

from ..scenes.moving_square import CENTRE0, SIDE, pulse_velocity
from . import potential_flow
from .spheric6 import COVER_TOL, WINDOW, moving_average

PULSE_END = 0.8         # s: U(0.8) = 0.974 U_max, the pulse is over
ACOUSTIC_BAND = (1.0, 5.0)   # Hz: the box's modes at c0 = 20-40 (c0 / 20 and c0 / 10)
GRIDS = (20, 40, 80)    # cells per unit for the potential-flow added mass
SAMPLE_DT = 0.01        # s, the runs' sampling interval (spheric6.run_case)


def _error_on_grid(ds, ref, window=WINDOW, dt=SAMPLE_DT):
    t = ds["time"].values
    if t[-1] < window[1] - COVER_TOL or t[0] > window[0] + COVER_TOL:
        raise ValueError(f"the run does not cover the window {window}")
    tt = np.arange(window[0], window[1], dt)
    err = np.interp(tt, t, ds["cd"].values)
    ref_s = np.interp(tt, ref["t"], moving_average(ref["t"], ref["cd"]))
    return tt, err - ref_s, ref_s


def band_errors(ds, ref, window=WINDOW, band=ACOUSTIC_BAND):
    """MAD (% of the mean reference) of C_D's error with parts of its spectrum removed."""
    tt, e, ref_s = _error_on_grid(ds, ref, window)
    trend = np.polyval(np.polyfit(tt, e, 1), tt)
    spec = np.fft.rfft(e - trend)
    f = np.fft.rfftfreq(e.size, tt[1] - tt[0])
    scale = 100.0 / np.mean(ref_s)
    acoustic = (f >= band[0]) & (f < band[1])
    noise = f >= band[1]

    def mad(keep):
        return float(scale * np.mean(np.abs(trend + np.fft.irfft(spec * keep, e.size))))

    def rms(part):
        return float(np.std(np.fft.irfft(spec * part, e.size)))

    return dict(mad=mad(np.ones_like(f)), mad_mean_only=float(scale * abs(np.mean(e))),
                mad_below_1hz=mad(f < band[0]), mad_without_acoustic=mad(~acoustic),
                mad_without_noise=mad(~noise), rms_acoustic=rms(acoustic),
                rms_noise=rms(noise))


def pulse_impulse(t, cd, t1=PULSE_END):
    """Integral of a drag coefficient over [0, t1] (trapezoidal; the end interpolated)."""
    t, cd = np.asarray(t, float), np.asarray(cd, float)
    if t[-1] < t1:
        raise ValueError(f"the series ends at t = {t[-1]:g}, before the pulse ends at {t1:g}")
    w = t < t1
    return float(np.trapezoid(np.append(cd[w], np.interp(t1, t, cd)), np.append(t[w], t1)))


def _square(dx=0.0, side=SIDE):
    x0, y0 = CENTRE0[0] - 0.5 * side + dx, CENTRE0[1] - 0.5 * side
    return (x0, x0 + side, y0, y0 + side)


def square_added_mass(grids=GRIDS):
    """Potential-flow added mass of test 6's square in its box at t = 0.

    Returns (values per grid, observed order, value extrapolated with that
    order); the convex corners (phi ~ r^(2/3)) make the order low, 0.5-0.7.
    """
    m = [potential_flow.added_mass_in_box(rect=_square(), cells_per_unit=n) for n in grids]
    d1, d2 = m[1] - m[0], m[2] - m[1]
    ratio = grids[1] / grids[0]
    order = float(np.log(d1 / d2) / np.log(ratio))
    return m, order, float(m[2] + d2 / (ratio ** order - 1.0))


def added_mass_gradients(grid=40, shift=0.275, grow=0.05):
    """d m_a / dx (the square moved by ``shift`` along the box) and d m_a / d side
    (its side grown by ``grow`` about its centre), by differences on one grid."""
    def m(**kw):
        return potential_flow.added_mass_in_box(rect=_square(**kw), cells_per_unit=grid)
    m0 = m()
    return (m(dx=shift) - m0) / shift, (m(side=SIDE + grow) - m0) / grow


def potential_impulse(m_a, dm_dx=0.0, t1=PULSE_END, n=2001):
    """Integral over [0, t1] of C_D = D / (rho U_max^2 L / 2) in potential flow.

    With T = m(x) U^2 / 2 the drag is D = d(m U)/dt - (1/2) U^2 dm/dx
    (Lagrange's equation for the body; Kelvin's impulse), so the integral
    is 2 [m(x(t1)) U(t1) - (1/2) dm/dx integral U^2 dt], m linear in x.
    """
    t = np.linspace(0.0, t1, n)
    u = pulse_velocity(t)
    x1 = float(np.trapezoid(u, t))
    return 2.0 * ((m_a + dm_dx * x1) * float(u[-1]) - 0.5 * dm_dx * float(np.trapezoid(u * u, t)))


def inviscid_limit(re, impulse):
    """Least-squares fit impulse = a + b Re^-1/2; returns (a, b)."""
    x = np.asarray(re, float) ** -0.5
    b, a = np.polyfit(x, np.asarray(impulse, float), 1)
    return float(a), float(b)


def inviscid_excess(a, ideal, dx, dm_dside):
    """The fit's inviscid limit a against potential flow's impulse ``ideal``:
    (excess in %, excess / dx, the side growth that potential flow would
    need for it, in dx)."""
    excess = a - ideal
    grow = excess / (2.0 * float(pulse_velocity(PULSE_END)) * dm_dside)
    return 100.0 * excess / ideal, excess / dx, grow / dx


def drag_bias(ds, ref, window=(1.5, 3.0)):
    """Mean pressure and viscous drag over the window, and the reference's."""
    t = ds["time"].values
    w = (t >= window[0]) & (t <= window[1])
    wr = (ref["t"] >= window[0]) & (ref["t"] <= window[1])
    return dict(cd_pressure=float(ds["cd_pressure"].values[w].mean()),
                cd_pressure_ref=float(ref["cd_pressure"][wr].mean()),
                cd_viscous=float(ds["cd_viscous"].values[w].mean()),
                cd_viscous_ref=float(ref["cd_viscous"][wr].mean()))
