# Circular two-blade mixer (paper section 7, Fig. 4; docs: docs/geometry.md).
# Lengths in units of the blade length L (physics.L, metres).  Read by
# sphsolver.scenes.scenefile.load_scene_file / sphsolver.scenes.build_mixer(scene_file=...).
# The blades give no omega_factor: build_mixer's `rotation` sets their sense
# ("co": both +omega; "counter": the second blade turns at -omega).
name: circular
description: >
  Circular chamber D = 2.4 L; two flat blades L x W (L/W = 9) spinning about
  their midpoints at (-L/2, 0) and (+L/2, 0); left blade horizontal and right
  blade vertical at t = 0; C = 1 above y = 0, 0 below.
physics:
  L: 0.00035        # blade length [m]
  nu: 1.0e-6        # kinematic viscosity [m^2/s]
  rho0: 1000.0      # reference density [kg/m^3]
  density_variation: 0.01  # |rho/rho0 - 1| allowed: sets c0 (sphsolver.numerics.soundspeed); a mach: key wins
  sc: 1000.0        # Schmidt number nu / alpha
chamber:
  type: circle
  centre: [0.0, 0.0]
  radius: 1.2       # D / (2 L)
bodies:
  - name: blade_left
    type: blade
    centre: [-0.5, 0.0]
    length: 1.0
    width: 0.1111111111111111   # 1 / 9
    phase_deg: 0.0
  - name: blade_right
    type: blade
    centre: [0.5, 0.0]
    length: 1.0
    width: 0.1111111111111111
    phase_deg: 90.0
concentration:
  - {type: half_plane, normal: [0.0, 1.0], offset: 0.0, value: 1.0}
