# Speed/accuracy front of the mixer (issue 7): the circular co-rotating mixer at
# Re 3.94 over resolution x scheme x time-step factor, for 4 revolutions (15
# revolutions at 12,400+ particles would cost hours here: the number of steps
# per revolution grows as 1/dx, the work per step as 1/dx^2).  Run:
#   snakemake --cores 2 front --configfile config/front.yaml
geometries: [circular]
rotations: [co]
re: [3.94]
revolutions: 4
resolutions: [800, 1500, 3100]
schemes: [recoupled, standard]
beta_ts: [0.25, 0.4]
snapshot_revolutions: [0, 4]
table_revolution: 4
results_dir: results/front
logs_dir: logs/front
