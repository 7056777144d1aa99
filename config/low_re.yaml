# The micromixer regime (issue 16 item 3): Re 0.01 to 1 with the implicit
# viscous step where the viscous limit would bind (viscous: auto) and the
# physics-based sound speed.  Two series beside the Re 3.94 reference:
#   - fixed Sc = 1000 (the paper's fluid and dye: a slower rotation at the
#     same nu and alpha), so the Peclet number Pe = Re Sc falls with Re;
#   - fixed Pe = 3940 (Sc = 3940 / Re: the Re 3.94 case's Pe), which keeps
#     the diffusion per revolution and isolates the flow's own Re dependence.
# Re 0.01 runs the circular chamber only, for its cost (about 10 min per case).
# 800 particles and 5 revolutions, for the cost: at Re 0.01 a revolution
# takes about 57,000 steps (the acoustic limit, c0 ~ 500 tip speeds); the
# paper's 6,200 particles x 15 revolutions take about 3.4 h per case at
# Re 0.01 on this machine (config/low_re_6200.yaml; README, "The mixer at
# Re 0.01-1").
#   snakemake --cores 2 low_re --configfile config/low_re.yaml
sweep:
  - {geometry: [circular, twin], rotation: [co], re: [3.94, 1.0, 0.1], particles: [800],
     viscous: [auto]}
  - {geometry: [circular], rotation: [co], re: [0.01], particles: [800], viscous: [auto]}
  - {geometry: [circular, twin], rotation: [co], re: [1.0], sc: [3940.0], particles: [800],
     viscous: [auto]}
  - {geometry: [circular, twin], rotation: [co], re: [0.1], sc: [39400.0], particles: [800],
     viscous: [auto]}
  - {geometry: [circular], rotation: [co], re: [0.01], sc: [394000.0], particles: [800],
     viscous: [auto]}
revolutions: 5
samples_per_revolution: 20
snapshot_revolutions: [0, 5]
checkpoint_minutes: 5
results_dir: results/low_re
logs_dir: logs/low_re
