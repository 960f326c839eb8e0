$schema: "https://json-schema.org/draft/2020-12/schema"
description: Chapter 4, §4.2.1 (2D, circular hole); one block per experiment rule.
type: object
propertyNames:
  enum: [dirichlet_2d_table, dirichlet_2d, work_precision_ch4_2d, dirichlet_particles_2d]
properties:
  work_precision_ch4_2d:
    type: object
    additionalProperties: false
    required: [deltas, h_ratio, methods]
    properties:
      deltas: {type: array, minItems: 2, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}}
      h_ratio: {type: integer, minimum: 1}
      methods: {type: array, minItems: 1, uniqueItems: true, items: {type: string}}
      repeats: {type: integer, minimum: 3}
      baseline_max_unknowns: {type: integer, minimum: 0}
      baseline_repeats:
        type: integer
        minimum: 1
        description: timed repetitions of the sparse direct baseline (default repeats; one SuperLU solve costs seconds)
  dirichlet_2d_table:
    type: object
    additionalProperties: false
    required: [deltas]
    properties:
      deltas:
        type: array
        minItems: 2
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        description: horizons delta of the §4.2.1 table
      eps_ratio:
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.3333333333333333
        description: "eps = eps_ratio * delta, x* = (1 + eps, 0) (reading 25: eps = delta/3)"
  dirichlet_2d:
    type: object
    additionalProperties: false
    required: [deltas, h_ratio]
    properties:
      deltas:
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        description: horizons delta, decreasing
      h_ratio:
        type: integer
        minimum: 2
        description: "coarser grid h = delta / h_ratio; the finer grid halves h (4 h_ratio / delta must be an integer)"
      methods:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [proposed, morris, constant, morris_capped, morris_radial]}
        default: [proposed, morris, constant]
      refine:
        type: boolean
        default: true
        description: solve also on h/2 and store discretization_error
      map_delta:
        type: [number, "null"]
        description: delta whose error field (coarser grid) is stored for the error maps
      map_window:
        type: number
        exclusiveMinimum: 1
        maximum: 2
        default: 1.5
        description: half-width of the stored error map
  dirichlet_particles_2d:
    type: object
    additionalProperties: false
    required: [methods, layouts, seeds, fixed]
    properties:
      kernel: {enum: [constant, linear], default: linear, description: "particle kernel (normalised on the lattice)"}
      methods:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [proposed, proposed_volfrac, constant, morris, morris_capped, morris_radial]}
      layouts:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, pattern: "^(uniform|perturbed_[0-9.]+)$"}
        description: "uniform, or perturbed_<a>: random displacement a*h (a < 1/2)"
      seeds:
        type: array
        minItems: 1
        items: {type: integer, minimum: 0}
      fixed:
        type: array
        description: "sweeps at fixed delta/h"
        items:
          type: object
          additionalProperties: false
          required: [ratio, deltas]
          properties:
            ratio: {type: integer, minimum: 1}
            deltas:
              type: array
              minItems: 1
              uniqueItems: true
              items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      path_deltas:
        type: array
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        description: "the path h = delta^2"
      rtol: {type: number, exclusiveMinimum: 0, default: 1.0e-8, description: "GMRES relative tolerance"}
