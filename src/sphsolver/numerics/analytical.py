"""Analytical solutions of the validation cases, and the mixing index (paper eq. 43).

Start-up plane Poiseuille and Couette flow as Fourier series (Morris, Fox &
Zhu 1997), a concentration step diffusing in an insulated box (cosine series),
and the Taylor-Green kinetic-energy decay rate.
"""

import numpy as np



def poiseuille(y, t, L, nu, F, terms=200):
    """Start-up plane Poiseuille flow (Morris, Fox & Zhu 1997)."""
    y = np.asarray(y, float)
    u = F * y * (L - y) / (2 * nu)
    for n in range(terms):
        k = 2 * n + 1
        u -= (4 * F * L * L / (nu * np.pi ** 3 * k ** 3) * np.sin(k * np.pi * y / L)
              * np.exp(-k * k * np.pi ** 2 * nu * t / (L * L)))
    return u


def couette(y, t, L, nu, U0, terms=400):
    """Start-up plane Couette flow, upper wall at y = L moving at U0."""
    y = np.asarray(y, float)
    u = U0 * y / L
    for n in range(1, terms + 1):
        u += (2 * U0 / (n * np.pi) * (-1) ** n * np.sin(n * np.pi * y / L)
              * np.exp(-nu * n * n * np.pi ** 2 * t / (L * L)))
    return u


def diffusion_step(x, t, Lx, alpha, terms=400):
    """Concentration step C = 1 for x > Lx/2 in an insulated box [0, Lx]."""
    x = np.asarray(x, float)
    c = np.full_like(x, 0.5)
    for n in range(1, terms + 1):
        a = -(2.0 / (n * np.pi)) * np.sin(n * np.pi / 2)
        c += a * np.cos(n * np.pi * x / Lx) * np.exp(-alpha * n * n * np.pi ** 2 * t / Lx ** 2)
    return c


def taylor_green_decay_rate(nu, L=1.0):
    """Decay rate 2b of the kinetic energy, b = -8 pi^2 nu / L^2."""
    return -16.0 * np.pi ** 2 * nu / L ** 2


def mixing_index(C, C_mean):
    """Paper eq. 43: D = sqrt(mean(((C - C_mean)/C_mean)^2))."""
    C = np.asarray(C, float)
    return float(np.sqrt(np.mean(((C - C_mean) / C_mean) ** 2)))

