$schema: "https://json-schema.org/draft/2020-12/schema"
title: Mixer workflow configuration
description: >
  Configuration of the mixer study (config/config.yaml).  Checked by
  snakemake.utils.validate, which also fills in the defaults below.
type: object
additionalProperties: false

properties:
  sweep:
    description: >
      The sweep: axis name -> list of values; the study runs every
      combination.  Or a list of such blocks, whose cases are joined (a
      design that is not a full product, or a value of one axis that
      belongs with a value of another).  The axes, their allowed values and
      their case-name codes are declared in
      src/sphsolver/studies/mixer_axes.yaml (plus extra_axes), which checks
      the values; an axis left out takes the study's default
      (sphsolver.studies.mixer.DEFAULTS).  An axis with more than one value
      anywhere in the sweep is encoded in the case names.
    oneOf:
      - $ref: "#/$defs/block"
      - type: array
        minItems: 1
        items: {$ref: "#/$defs/block"}
    default:
      geometry: [circular, twin]
      rotation: [co, counter]
      re: [3.94, 5.91, 7.88]

  extra_axes:
    description: >
      Further sweep axes, declared like those of
      src/sphsolver/studies/mixer_axes.yaml (name, option, type, code,
      in_name, role, help, and allowed or a range); each is passed to
      run_case.py as its option.
    type: array
    items: {type: object}
    default: []

  revolutions:
    description: Blade revolutions to simulate.
    type: number
    exclusiveMinimum: 0
    default: 15

  samples_per_revolution:
    description: Time-series samples per revolution.
    type: integer
    minimum: 1
    default: 20

  snapshot_revolutions:
    description: Revolutions at which particle snapshots are stored.
    type: array
    items: {type: number, minimum: 0}
    uniqueItems: true
    default: [0, 1, 2, 4, 8, 15]

  checkpoint_minutes:
    description: Wall-time minutes between checkpoints (0 disables them).
    type: number
    minimum: 0
    default: 5

  resume:
    description: Pass --resume so re-run jobs continue from their checkpoint.
    type: boolean
    default: true

  factorial_max_particles:
    description: >
      Particle counts above this run only with the first value of every
      other paired sweep axis (scheme, beta_t, shifting, ...: the fine levels
      of a resolution ladder); the product of the axes runs at and below it.
      0: no limit.
    type: integer
    minimum: 0
    default: 0

  keep_diverged:
    description: >
      A run the watchdog stops is a result of the study (its file records the
      diagnosis in the 'status' attribute) instead of a failed job.  For
      studies such as the speed/accuracy front; Table 1 refuses such files.
    type: boolean
    default: false

  error_bar_particles:
    description: >
      Particle count of the coarser sweep that `snakemake errorbars` runs to put
      resolution error bars on Table 1 (paper resolution vs this one).
    type: integer
    minimum: 200
    default: 3100

  spheric6_front:
    description: >
      Speed/accuracy front of SPHERIC test 6 (`snakemake spheric6_front`):
      Reynolds number, particle counts, schemes, beta_t values, sound speeds
      c0, shifting forms (default: the study's fickian); particle counts above
      factorial_max_particles run with the first scheme, beta_t and form only,
      at every c0.  physics: the wall clearance, bulk viscosity and acoustic
      damper (keys of spheric6_validation; default: spheric6_validation's
      values, a key left out: the study's default).
    type: object
    additionalProperties: false
    properties:
      re: {type: integer, enum: [50, 100, 150]}
      resolutions:
        type: array
        items: {type: integer, minimum: 500}
        minItems: 1
        uniqueItems: true
      schemes:
        type: array
        items: {type: string, enum: [recoupled, standard]}
        minItems: 1
        uniqueItems: true
      beta_ts:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
        minItems: 1
        uniqueItems: true
      c0s:
        type: array
        items: {type: number, exclusiveMinimum: 1}
        minItems: 1
        uniqueItems: true
      shifting_forms:
        type: array
        items: {type: string, enum: [paper, fickian]}
        minItems: 1
        uniqueItems: true
      physics:
        type: object
        additionalProperties: false
        properties:
          wall_clearance: {type: number, minimum: 0, exclusiveMaximum: 0.5}
          bulk_viscosity: {type: number, minimum: 0}
          acoustic_damping: {type: number, minimum: 0, maximum: 2}
          acoustic_modes: {type: integer, minimum: 1}
      factorial_max_particles: {type: integer, minimum: 0}
      t_end: {type: number, exclusiveMinimum: 0}
    required: [re, resolutions, schemes, beta_ts, factorial_max_particles, t_end]
    default:
      re: 100
      resolutions: [5000, 10000, 20000, 40000, 80000]
      schemes: [recoupled, standard]
      beta_ts: [0.25, 0.4]
      c0s: [20.0, 40.0]
      shifting_forms: [fickian]
      factorial_max_particles: 20000
      t_end: 8.0

  spheric6_validation:
    description: >
      Settings of the SPHERIC test 6 validation runs (`snakemake validation`:
      both schemes at Re 50, 100 and 150 into results/validation/): fluid
      particles, sound speed c0, the no-penetration wall clearance / dx, the
      bulk viscosity zeta / rho0 (0: off; 3 damps the box's sound, README
      "bulk viscosity as an acoustic damper"), the damping ratio of the box's
      longest sound waves (0: off) and how many of them (half-wavelength >= box
      length / acoustic_modes; README "damping the box's sound"), and the end
      time.
    type: object
    additionalProperties: false
    properties:
      particles: {type: integer, minimum: 500}
      c0: {type: number, exclusiveMinimum: 1}
      wall_clearance: {type: number, minimum: 0, exclusiveMaximum: 0.5}
      bulk_viscosity: {type: number, minimum: 0}
      acoustic_damping: {type: number, minimum: 0, maximum: 2}
      acoustic_modes: {type: integer, minimum: 1}
      t_end: {type: number, exclusiveMinimum: 0}
    required: [particles, c0, wall_clearance, bulk_viscosity, acoustic_damping, acoustic_modes,
               t_end]
    default:
      particles: 40000
      c0: 20.0
      wall_clearance: 0.25
      bulk_viscosity: 3.0
      acoustic_damping: 0.5
      acoustic_modes: 10
      t_end: 8.0

  stability_steps:
    description: Step budget of each run of the stability matrix.
    type: integer
    minimum: 10
    default: 600

  table_revolution:
    description: Revolution at which the table reports mixing index and improvement.
    type: number
    exclusiveMinimum: 0
    default: 15

  table_target_d:
    description: >
      Common mixing index at which the table compares the cases (revolutions,
      time and energy to reach it); null: the largest D of the table at
      table_revolution, which every case reaches.
    type: [number, "null"]
    exclusiveMinimum: 0
    default: null

  table_equal_power:
    description: >
      Common mean power per unit depth [W/m] of the table's equal-power
      columns (each design turned at the speed that gives it this power);
      null: the smallest mean power of the table.
    type: [number, "null"]
    exclusiveMinimum: 0
    default: null

  results_dir:
    description: Directory for cases, table, figures and benchmarks.
    type: string
    minLength: 1
    default: results

  logs_dir:
    description: Directory for job logs.
    type: string
    minLength: 1
    default: logs

$defs:
  block:
    type: object
    additionalProperties:
      type: array
      minItems: 1
      items: {type: [string, number]}
