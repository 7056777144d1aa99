# The micromixer regime at the paper's resolution (issue 16 item 3): circular
# and twin co-rotating mixers at Re 1, 0.1 and 0.01 beside Re 3.94, with about
# 6,200 fluid particles and 15 revolutions, viscous: auto (RKC where the
# viscous limit would bind) and the physics-based sound speed, at the paper's
# Sc = 1000.  The Re 3.94 cases are Table 1's.  Cost on this machine, one
# core per case: about 12 min (Re 3.94), 18 min (Re 1), 1 h (Re 0.1) and
# 3.4 h (Re 0.01) per case; the runs checkpoint every 5 min and resume.
#   snakemake --cores 2 low_re --configfile config/low_re_6200.yaml
sweep:
  - {geometry: [circular, twin], rotation: [co], re: [3.94, 1.0, 0.1, 0.01], particles: [6200],
     viscous: [auto]}
revolutions: 15
samples_per_revolution: 20
snapshot_revolutions: [0, 1, 2, 4, 8, 15]   # Table 1's (Figs. 5, 8, 11)
checkpoint_minutes: 5
results_dir: results/low_re_6200
logs_dir: logs/low_re_6200
