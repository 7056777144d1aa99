"""sphsolver: a compact 2-D weakly compressible SPH solver (Numba) for stirred mixing.

Reproduces Shamsoddini, Sefid & Fatehi (2014), "Numerical investigation of the
mixing performance of two-blade twin and circular mixers by using an improved
WCSPH".
"""

__version__ = "0.1.0"
