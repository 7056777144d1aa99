# SPHERIC test 6 at Re 100 with the paper's and the fickian shifting (issue 18
# item 3): both schemes at 10,000 and 20,000 particles, beta_t 0.25, c0 = 20,
# to t = 8 s, without the wall clearance, the bulk viscosity and the acoustic
# damper (the study's settings when the comparison was made).  About 15 min on
# 2 cores:
#   snakemake --cores 2 spheric6_front --configfile config/spheric6_shifting.yaml
spheric6_front:
  re: 100
  resolutions: [10000, 20000]
  schemes: [recoupled, standard]
  beta_ts: [0.25]
  c0s: [20.0]
  shifting_forms: [fickian, paper]
  physics: {wall_clearance: 0.0, bulk_viscosity: 0.0, acoustic_damping: 0.0}
  factorial_max_particles: 20000
  t_end: 8.0
results_dir: results/spheric6_shifting
logs_dir: logs/spheric6_shifting
