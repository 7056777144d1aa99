"""Numerics: the Numba kernels (kernel, neighbour list, operators, boundaries and
the rigid motions of walls, shifting, forces) and the time step that combines
them (schemes, simulation).  Plain-Python parts of the step sit beside them
(viscous: the implicit and RKC predictors; options, soundspeed, analytical).
Nothing here knows a scene or a study.
"""
