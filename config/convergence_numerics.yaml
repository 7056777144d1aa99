# Convergence of Table 1's numerics at the defaults (issue 13 item 1): each
# numerical knob changed one at a time from the default of the Re 3.94 cases.
# The base runs are the error-bar sweep at 3,100 particles (`snakemake
# errorbars`), the particle doubling is Table 1 itself (6,200); this file adds
#   - density_variation / 4 (0.0025: c0 x 2, i.e. the Mach number halved);
#   - beta_t / 2 (0.2: twice the steps, and so twice the paper form's
#     shifting per revolution, eqs. 29-34).
# workflow/scripts/numerics.py collects them into results/convergence/numerics.csv.
#   snakemake --cores 2 --configfile config/convergence_numerics.yaml
sweep:
  - {geometry: [circular, twin], rotation: [co, counter], re: [3.94], particles: [3100],
     density_variation: [0.0025]}
  - {geometry: [circular, twin], rotation: [co, counter], re: [3.94], particles: [3100],
     beta_t: [0.2], density_variation: [0.01]}
extra_axes:
  - {name: density_variation, option: --density-variation, type: number, minimum: 0,
     exclusive_minimum: true, code: dv, in_name: swept, role: paired,
     help: "density variation that sets c0 from the blades' pressures"}
revolutions: 15
snapshot_revolutions: [0, 15]
checkpoint_minutes: 0
results_dir: results/convergence/numerics
logs_dir: logs/convergence/numerics
