$schema: "https://json-schema.org/draft/2020-12/schema"
title: Mixer workflow configuration
description: >
  Configuration of the mixer study (config/config.yaml).  Checked by
  snakemake.utils.validate, which also fills in the defaults below.
type: object
additionalProperties: false

properties:
  geometries:
    description: Chamber shapes to simulate.
    type: array
    items: {type: string, enum: [circular, twin]}
    minItems: 1
    uniqueItems: true
    default: [circular, twin]

  rotations:
    description: Blade rotation senses (co = omega1/omega2 +1, counter = -1).
    type: array
    items: {type: string, enum: [co, counter]}
    minItems: 1
    uniqueItems: true
    default: [co, counter]

  re:
    description: Reynolds numbers Re = L^2 omega / (2 nu).
    type: array
    items: {type: number, exclusiveMinimum: 0}
    minItems: 1
    uniqueItems: true
    default: [3.94, 5.91, 7.88]

  sc:
    description: Schmidt number nu / alpha.
    type: number
    exclusiveMinimum: 0
    default: 1000

  particles:
    description: Approximate number of fluid particles.
    type: integer
    minimum: 200
    default: 6200

  revolutions:
    description: Blade revolutions to simulate.
    type: number
    exclusiveMinimum: 0
    default: 15

  scheme:
    description: Time-stepping scheme.
    type: string
    enum: [recoupled, standard]
    default: recoupled

  beta_t:
    description: Time-step factor of eq. 28.
    type: number
    exclusiveMinimum: 0
    maximum: 2
    default: 0.4

  shifting:
    description: Particle-shifting coefficient (0 disables shifting).
    type: number
    minimum: 0
    default: 0.05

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

  resolutions:
    description: Sweep over particle counts; empty means [particles].
    type: array
    items: {type: integer, minimum: 200}
    uniqueItems: true
    default: []

  schemes:
    description: Sweep over schemes; empty means [scheme].
    type: array
    items: {type: string, enum: [recoupled, standard]}
    uniqueItems: true
    default: []

  beta_ts:
    description: Sweep over beta_t; empty means [beta_t].
    type: array
    items: {type: number, exclusiveMinimum: 0, maximum: 2}
    uniqueItems: true
    default: []

  shiftings:
    description: Sweep over shifting coefficients; empty means [shifting].
    type: array
    items: {type: number, minimum: 0}
    uniqueItems: true
    default: []

  factorial_max_particles:
    description: >
      Particle counts above this run only with `scheme`, `beta_t` and
      `shifting` (the fine levels of a resolution ladder); the product of the
      other sweep axes runs at and below it.  0: no limit.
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
      Reynolds number, particle counts, schemes, beta_t values; particle
      counts above factorial_max_particles run with the first scheme and beta_t only.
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
      factorial_max_particles: {type: integer, minimum: 0}
      t_end: {type: number, exclusiveMinimum: 0}
    required: [re, resolutions, schemes, beta_ts, factorial_max_particles, t_end]
    default:
      re: 100
      resolutions: [5000, 10000, 20000, 30000, 40000]
      schemes: [recoupled, standard]
      beta_ts: [0.25, 0.4]
      factorial_max_particles: 20000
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
