"""Numerics: the Numba kernels (kernel, neighbour list, operators, boundaries,
shifting, viscous solvers, forces) and the time step that combines them
(schemes, simulation).  Plain-Python helpers of the step sit beside them
(options, soundspeed, analytical).  Nothing here knows a scene or a study.
"""
