$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Chapter 4 in 1D (thesis sections 4.1-4.2); one block per experiment rule.
  The experiments' check() adds: 0 < delta < 1/2, m/delta an integer, nested m levels.
type: object
propertyNames:
  enum: [dirichlet_1d, dirichlet_1d_hypotheses, dirichlet_1d_truncation, work_precision_ch4_1d, stress_boundary, dirichlet_particles_1d]
$defs:
  deltas:
    type: array
    minItems: 2
    uniqueItems: true
    items: {type: number, exclusiveMinimum: 0}
    description: "horizons delta (check(): 0 < delta < 1/2, the layers must not overlap)"
  methods:
    type: array
    minItems: 1
    uniqueItems: true
    items: {enum: [proposed, constant, morris, morris_capped]}
  kernels:
    type: array
    minItems: 1
    uniqueItems: true
    items: {enum: [constant, linear]}
  beta_max: {type: number, minimum: 1, default: 1.5, description: "cap of morris_capped (Morris et al. 1997)"}
properties:
  work_precision_ch4_1d:
    type: object
    additionalProperties: false
    required: [deltas, methods, kernels, m]
    properties:
      deltas: {$ref: "#/$defs/deltas"}
      methods: {$ref: "#/$defs/methods"}
      kernels: {$ref: "#/$defs/kernels"}
      m: {type: integer, minimum: 2, description: "grid h = delta/m"}
      repeats: {type: integer, minimum: 3}
  dirichlet_1d:
    type: object
    additionalProperties: false
    required: [deltas, methods, kernels, m]
    properties:
      deltas: {$ref: "#/$defs/deltas"}
      methods: {$ref: "#/$defs/methods"}
      kernels:
        allOf:
          - {$ref: "#/$defs/kernels"}
          - {contains: {const: constant}}
      m:
        type: array
        minItems: 2
        items: {type: integer, minimum: 4}
        description: grid levels delta/h at fixed delta (nested); the error is taken on the finest
      beta_max: {$ref: "#/$defs/beta_max"}
      profile_xi_max: {type: number, exclusiveMinimum: 0, default: 4.0, description: "profiles on x in [0, xi_max delta]"}
  dirichlet_1d_hypotheses:
    type: object
    additionalProperties: false
    required: [deltas, methods, kernels, m]
    properties:
      deltas: {$ref: "#/$defs/deltas"}
      methods: {$ref: "#/$defs/methods"}
      kernels: {$ref: "#/$defs/kernels"}
      m: {type: integer, minimum: 4, description: "delta/h of the checked matrices"}
      dense_max: {type: integer, minimum: 0, default: 1500, description: "largest matrix inverted densely"}
      power_iterations: {type: integer, minimum: 5, default: 40}
      beta_max: {$ref: "#/$defs/beta_max"}
  dirichlet_1d_truncation:
    type: object
    additionalProperties: false
    required: [deltas, methods, kernels]
    properties:
      deltas: {$ref: "#/$defs/deltas"}
      methods: {$ref: "#/$defs/methods"}
      kernels: {$ref: "#/$defs/kernels"}
      n_xi: {type: integer, minimum: 10, default: 300, description: "profile points on xi = x/delta in (0, 3]"}
      n_bulk: {type: integer, minimum: 10, default: 2001}
      beta_max: {$ref: "#/$defs/beta_max"}
  # --- stress experiment
  stress_boundary:
    type: object
    additionalProperties: false
    required: [methods, deltas, m, eps]
    properties:
      methods: {type: array, minItems: 1, uniqueItems: true, items: {enum: [proposed, constant, morris, morris_capped]}}
      kernel: {enum: [constant, linear], default: constant}
      deltas: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5}}
      m: {type: integer, minimum: 4, description: "delta / h"}
      eps: {type: array, minItems: 2, items: {type: number, exclusiveMinimum: 0, maximum: 0.5},
            description: "distance of the end nodes from the boundary in units of h (first: reference)"}
      # 2D (all four or none): the hole of §4.2.1, dirichlet2d.Discretization
      methods_2d:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [proposed, morris, constant, morris_capped, morris_radial]}
        description: "2D boundary treatments (dirichlet2d.solver.METHODS)"
      delta_2d: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "2D horizon delta"}
      h_ratio_2d:
        type: integer
        minimum: 3
        description: "2D delta/h; N = 4 h_ratio_2d/delta_2d must be an even integer (check()); at 2 the near-hole moment fit breaks down"
      eps_2d:
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 0.25}
        description: "distance of a ring of grid nodes from the hole in units of h (first: reference; check(): a lattice ring with a gap > max + 0.02 below it)"
    dependentRequired:
      methods_2d: [delta_2d, h_ratio_2d, eps_2d]
      delta_2d: [methods_2d, h_ratio_2d, eps_2d]
      h_ratio_2d: [methods_2d, delta_2d, eps_2d]
      eps_2d: [methods_2d, delta_2d, h_ratio_2d]
  dirichlet_particles_1d:
    type: object
    additionalProperties: false
    required: [methods, layouts, seeds, fixed]
    properties:
      kernel: {enum: [constant, linear], default: linear, description: "particle kernel (normalised on the lattice)"}
      methods:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [proposed, proposed_volfrac, constant, morris, morris_capped]}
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
      continuum_m: {type: integer, minimum: 4, default: 32, description: "delta/h of the grid collocation giving u_delta"}
