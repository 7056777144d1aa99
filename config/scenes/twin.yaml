# Twin two-blade mixer (paper section 7, Fig. 7; stand-in outline adopted in
# docs/geometry.md): the union of two circles centred on the blade
# hubs, waist cusps rounded by fillets of radius `fillet`, radius r solved so
# that the area equals the circular chamber's, pi (1.2 L)^2.
# Lengths in units of the blade length L (physics.L, metres).  The blades give
# no omega_factor: build_mixer's `rotation` sets their sense.
name: twin
description: >
  Twin chamber of area pi (1.2 L)^2, hubs L apart; same blades, phases and
  initial concentration as the circular mixer.
physics:
  L: 0.00035
  nu: 1.0e-6
  rho0: 1000.0
  density_variation: 0.01
  sc: 1000.0
chamber:
  type: twin_circles
  centre: [0.0, 0.0]
  hub_separation: 1.0
  fillet: 0.1
  area: 4.523893421169302   # pi * 1.2^2
bodies:
  - name: blade_left
    type: blade
    centre: [-0.5, 0.0]
    length: 1.0
    width: 0.1111111111111111
    phase_deg: 0.0
  - name: blade_right
    type: blade
    centre: [0.5, 0.0]
    length: 1.0
    width: 0.1111111111111111
    phase_deg: 90.0
concentration:
  - {type: half_plane, normal: [0.0, 1.0], offset: 0.0, value: 1.0}
