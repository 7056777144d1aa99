"""Studies: the runs that turn a scene into results (the layer above ``scenes``).

* :mod:`.mixer`: one two-blade mixer case -> NetCDF (paper sections 7-8, Table 1).
* :mod:`.spheric6`: SPHERIC test 6, the moving square, against the benchmark's
  reference (paper section 6).
* :mod:`.validation`: the analytical flows that prove the solver right.
* :mod:`.driver`: the run loop they share (samples, progress, checkpoints,
  resume, Ctrl-C, the watchdog's diagnosis, atomic NetCDF).
* :mod:`.sweep` and ``mixer_axes.yaml``: the mixer study's sweep axes, case
  names and checks.
* :mod:`.spheric6_error` and :mod:`.potential_flow`: where test 6's error
  comes from, against potential flow.

The layers below (:mod:`sphsolver.numerics`, :mod:`sphsolver.scenes`) know
nothing of these; the command line (:mod:`sphsolver.cli`) and
the Snakemake workflow call them.
"""
