# Software of every rule, for `snakemake --sdm conda`.  Without --sdm conda
# the rules run in the current environment (after `pip install -e .`).
# The scripts find the sphsolver package in ../../src when it is not installed.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python >=3.11
  - numpy
  - numba
  - xarray
  - netcdf4
  - pandas
  - matplotlib
  - pyyaml
  - pyevtk
