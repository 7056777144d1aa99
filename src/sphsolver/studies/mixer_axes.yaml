# Sweep axes of the mixer study, declared once.  From this table come the
# case names, the Snakemake wildcard pattern, the run_case.py options a case
# is run with, the checks of the values in the config's `sweep`, the
# command-line options of sphsolver-case, and the parameters by which the
# table pairs a case with its circular co-rotating reference.  Defaults are
# not here: they are the study's (sphsolver.studies.mixer.DEFAULTS).
#
# name:      the axis, the run_case keyword and the case file's attribute
# option:    the run_case.py / sphsolver-case option that takes its value
# type:      string | number | integer
# allowed:   a list, or {registry: NAME} (sphsolver.studies.sweep.REGISTRIES)
# minimum / maximum (with exclusive_minimum / exclusive_maximum: true|false)
# code:      the value's prefix in case names (circular-co-re3.94-n3100)
# in_name:   always (part of every case name) | swept (only when the study
#            gives the axis more than one value)
# role:      compared (Table 1 compares its values: geometry, rotation) |
#            paired (a case's reference has the same value)
# required:  the command line needs it (default false)
# help:      what it is, for --help and the README
axes:
  - name: geometry
    option: --geometry
    type: string
    allowed: {registry: geometries}
    code: ""
    in_name: always
    role: compared
    help: "chamber shape: circular, or twin (two lobes of equal total area); required unless --scene is given"
  - name: rotation
    option: --rotation
    type: string
    allowed: {registry: rotations}
    code: ""
    in_name: always
    role: compared
    required: true
    help: "blade rotation sense: co (omega1/omega2 = +1) or counter (-1)"
  - name: re
    option: --re
    type: number
    minimum: 0
    exclusive_minimum: true
    code: re
    in_name: always
    role: paired
    required: true
    help: "Reynolds number Re = L^2 omega / (2 nu) (paper eq. 42; Table 1: 3.94, 5.91, 7.88)"
  - name: particles
    option: --particles
    type: integer
    minimum: 200
    code: n
    in_name: swept
    role: paired
    help: "approximate number of fluid particles"
  - name: scheme
    option: --scheme
    type: string
    allowed: {registry: schemes}
    code: ""
    in_name: swept
    role: paired
    help: "time stepping: recoupled (paper eqs. 18-27) or standard WCSPH (eqs. 14-17)"
  - name: beta_t
    option: --beta-t
    type: number
    minimum: 0
    exclusive_minimum: true
    maximum: 2
    code: bt
    in_name: swept
    role: paired
    help: "time-step factor beta_t of eq. 28"
  - name: shifting
    option: --shifting
    type: number
    minimum: 0
    code: sh
    in_name: swept
    role: paired
    help: "particle-shifting coefficient of eqs. 29-34 (0 disables shifting)"
  - name: shifting_form
    option: --shifting-form
    type: string
    allowed: {registry: shifting_forms}
    code: ""
    in_name: swept
    role: paired
    help: "particle-shifting form: paper (eps R_i every step, eqs. 29-34) or fickian (dr = -A h U dt grad C with anti-clumping: the shift per unit time does not depend on dt)"
  - name: fickian_a
    option: --fickian-a
    type: number
    minimum: 0
    exclusive_minimum: true
    code: fa
    in_name: swept
    role: paired
    help: "coefficient A of the fickian shifting form, dr = -A h U dt grad C (h the support radius, U the largest speed)"
  - name: sc
    option: --sc
    type: number
    minimum: 0
    exclusive_minimum: true
    code: sc
    in_name: swept
    role: paired
    help: "Schmidt number Sc = nu / alpha (paper eq. 42)"
  - name: speed_ratio
    option: --speed-ratio
    type: number
    minimum: 0
    exclusive_minimum: true
    code: sr
    in_name: swept
    role: paired
    help: "|omega2 / omega1|: the second blade turns this many times as fast as the first (whose omega sets Re; the sense is --rotation; the faster tip speed sets c0)"
  - name: hub_separation
    option: --hub-separation
    type: number
    minimum: 0
    exclusive_minimum: true
    code: hs
    in_name: swept
    role: paired
    help: "distance between the blade hubs in units of the blade length L (docs/geometry.md: 1); ignored with --scene"
  - name: blade_phases
    option: --blade-phases
    type: string
    allowed: {registry: blade_phases}
    code: ""
    in_name: swept
    role: paired
    help: "initial blade angles (left, right): hv (0, 90 degrees: the paper's left horizontal, right vertical), vh (swapped) or diagonal (45, 135); ignored with --scene"
  - name: outline
    option: --outline
    type: string
    allowed: {registry: outlines}
    code: ""
    in_name: swept
    role: paired
    help: "twin chamber outline at the circle's area: circles (two circles, filleted waist; docs/geometry.md) or cassini (a Cassini oval with the same waist / width ratio); the circular chamber takes circles only; ignored with --scene"
  - name: fillet
    option: --fillet
    type: number
    minimum: 0
    code: fi
    in_name: swept
    role: paired
    help: "radius of the twin chamber's waist fillets in units of L (docs/geometry.md: 0.1); no effect on the circular chamber; ignored with --scene"
  - name: spin_up_revolutions
    option: --spin-up-revolutions
    type: number
    minimum: 0
    code: su
    in_name: swept
    role: paired
    help: "revolutions over which the blades reach full speed (smooth ramp; 0: impulsive start)"
  - name: transport
    option: --transport
    type: string
    allowed: {registry: transports}
    code: ""
    in_name: swept
    role: paired
    help: "concentration transport: conservative (pairwise antisymmetric Laplacian, no Taylor correction of C by shifting: total C conserved, C stays in [0, 1]) or paper (eq. 8 and the Taylor correction of eq. 34, as printed: not bounded, C left [0, 1] over 15 revolutions)"
  - name: viscous
    option: --viscous
    type: string
    allowed: {registry: viscous}
    code: ""
    in_name: swept
    role: paired
    help: "viscous part of the predictor: explicit (dt <= beta_t dx^2 / nu), implicit (backward Euler, sphsolver.numerics.viscous: no viscous limit), trbdf2 (TR-BDF2, second order, two solves with one matrix: no viscous limit), rkc (Runge-Kutta-Chebyshev stages, sphsolver.numerics.viscous: no viscous limit) or auto (rkc in the steps where the viscous limit would bind, explicit elsewhere)"
