# Mach convergence of Table 1 at Re 3.94 (issue 13 item 1, first part): the
# four mixers at Mach 0.1 (c0 = 10 tip speeds, the earlier default), 0.05 and
# 0.025, at 1,500 and 3,100 particles.  The Mach number is an extra axis here
# (run_case takes --mach, which wins over the sound speed from the physics,
# the scene's default), and the table pairs each case
# with the circular co-rotating reference at the same Mach.  The steps grow as
# 1/Mach.  About 40 min on 2 cores:
#   snakemake --cores 2 table --configfile config/convergence_mach.yaml
sweep:
  geometry: [circular, twin]
  rotation: [co, counter]
  re: [3.94]
  particles: [1500, 3100]
  mach: [0.1, 0.05, 0.025]
extra_axes:
  - {name: mach, option: --mach, type: number, minimum: 0, exclusive_minimum: true,
     code: ma, in_name: swept, role: paired,
     help: "Mach number of the fastest blade tip (c0 = tip speed / Mach)"}
revolutions: 15
snapshot_revolutions: [0, 15]
checkpoint_minutes: 0
results_dir: results/convergence/mach
logs_dir: logs/convergence/mach
