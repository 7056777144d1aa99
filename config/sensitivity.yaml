# What the paper leaves open (issue 13 item 4): one choice at a time from the
# defaults, Re 3.94, 3,100 particles (the screening level).  The base runs are
# the error-bar sweep (`snakemake errorbars`: results/cases/*-re3.94-n3100.nc).
#   snakemake --cores 2 --configfile config/sensitivity.yaml      (36 runs)
#   python workflow/scripts/numerics.py --study sensitivity --table results/table.csv \
#       --cases results/cases/*-re3.94-n3100.nc results/sensitivity/cases/*.nc \
#       --out-csv results/sensitivity/sensitivity.csv \
#       --out-md results/sensitivity/sensitivity.md --out-png results/sensitivity/changes.png
# Each block changes one axis; the others stay at the study's defaults, so a
# case name carries every axis that varies (circular-co-re3.94-sc1000-hs0.9-hv-...).
# The sound speed follows the physics (sphsolver.numerics.soundspeed): a choice that
# narrows a gap (hubs 0.9 L apart, the Cassini outline) also raises c0 at the
# same density variation; numerics.py reports the Mach number that ran.
sweep:
  - {geometry: [circular, twin], rotation: [co, counter], re: [3.94], particles: [3100],
     hub_separation: [0.9, 1.1]}                       # at fixed chamber area
  - {geometry: [circular, twin], rotation: [co, counter], re: [3.94], particles: [3100],
     blade_phases: [vh]}                               # initial blade angles swapped
  # both diagonal (45, 135 degrees): co-rotation only, because counter-rotating
  # blades with theta_left + theta_right = 0 (mod 180) meet tip to tip
  - {geometry: [circular, twin], rotation: [co], re: [3.94], particles: [3100],
     blade_phases: [diagonal]}
  - {geometry: [twin], rotation: [co, counter], re: [3.94], particles: [3100],
     outline: [cassini]}                               # a second outline family
  - {geometry: [twin], rotation: [co, counter], re: [3.94], particles: [3100],
     fillet: [0.05, 0.2]}                              # waist fillet radius / L
  - {geometry: [circular, twin], rotation: [co, counter], re: [3.94], particles: [3100],
     spin_up_revolutions: [0.0]}                       # impulsive start
  - {geometry: [circular, twin], rotation: [co, counter], re: [3.94], particles: [3100],
     sc: [250.0, 4000.0]}
  - {geometry: [circular, twin], rotation: [co, counter], re: [3.94], particles: [3100],
     transport: [paper]}                               # eq. 8 + Taylor correction (eq. 34)
revolutions: 15
snapshot_revolutions: [0, 15]
checkpoint_minutes: 0
results_dir: results/sensitivity
logs_dir: logs/sensitivity
