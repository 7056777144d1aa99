# Workflow configuration: the paper's mixer study (Shamsoddini, Sefid & Fatehi
# 2014, sections 7-8).  Every key is checked against
# config/schema/config.schema.yaml; keys left out take the schema's default.
# Override any of them with --config key=value or an extra --configfile.

# Chamber shapes to simulate: "circular" and/or "twin" (docs/geometry.md).
geometries: [circular, twin]

# Blade rotation senses: "co" (omega1/omega2 = +1), "counter" (omega1/omega2 = -1).
rotations: [co, counter]

# Reynolds numbers Re = L^2 omega / (2 nu) (paper eq. 42, Table 1).
re: [3.94, 5.91, 7.88]

# Schmidt number Sc = nu / alpha (paper eq. 42).
sc: 1000

# Approximate number of fluid particles (the paper uses about 6200).
particles: 6200

# Blade revolutions to simulate; the improvement is read at revolution 15.
revolutions: 15

# Time-stepping scheme: "recoupled" (paper eqs. 18-27) or "standard" (eqs. 14-17).
scheme: recoupled

# Time-step factor beta_t in eq. 28 (0 < beta_t <= 2).  0.4 is stable for the
# mixer (stability matrix in the README) and changes the mixing index at
# revolution 2 by 0.6 % against 0.25, at 1.6x fewer steps.
beta_t: 0.4

# Particle-shifting coefficient eps of eqs. 29-34 (0 disables shifting).
shifting: 0.05

# Samples of the time series (mixing index, energy, ...) per revolution.
samples_per_revolution: 20

# Revolutions at which particle snapshots are stored (Figs. 5, 8, 11; the
# last one is used for the contour/streamline figures 6, 9, 12).  Every value
# must be <= revolutions.
snapshot_revolutions: [0, 1, 2, 4, 8, 15]

# Minutes of wall time between solver checkpoints (0 disables checkpoints).
checkpoint_minutes: 5

# Pass --resume to every case, so that a job re-run after a crash or a
# cluster time limit continues from its last checkpoint.
resume: true

# Extra sweep axes.  An empty list means "only the single value above"
# (particles, scheme, beta_t, shifting).  An axis with more than one value is
# encoded in the case names (e.g. circular-co-re3.94-n3100); with one value it
# is not, so the default case names stay short.
resolutions: []   # particle counts, e.g. [3100, 6200, 12400]
schemes: []       # e.g. [recoupled, standard]
beta_ts: []       # e.g. [0.125, 0.25]
shiftings: []     # e.g. [0.0, 0.05]

# Revolution at which the table reports mixing index and improvement (paper: 15).
table_revolution: 15

# Step budget of each run of the stability matrix (`snakemake stability`): 62
# runs, about 10 min on one core.
stability_steps: 3000
# Where results (cases, table, figures, benchmarks) and logs are written.
results_dir: results
logs_dir: logs
