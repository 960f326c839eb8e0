$schema: "https://json-schema.org/draft/2020-12/schema"
description: Chapter 2 experiments (thesis section 2.3); one block per experiment rule.
type: object
propertyNames:
  enum: [model1_fixed, model1_ac, model2_fixed, model2_ac, model_comparison, work_precision_ch2,
         stress_cfl, stress_long_time, stress_disorder, stress_horizon, stress_viscosity,
         stationary, truncation]
properties:
  work_precision_ch2:
    type: object
    additionalProperties: false
    required: [models, schemes, paths, delta, N, c_dt]
    properties:
      models: {type: array, minItems: 1, uniqueItems: true, items: {enum: ["I", "II"]}}
      schemes: {type: array, minItems: 1, uniqueItems: true, items: {enum: [1, 2]}}
      paths: {type: array, uniqueItems: true, items: {enum: ["4h", "sqrt_h", "h2"]}}
      delta: {type: number, exclusiveMinimum: 0, description: "fixed horizon (support radius)"}
      N: {type: array, minItems: 2, items: {type: integer, minimum: 8}}
      c_dt:
        type: object
        additionalProperties: false
        properties: {"I": {type: number, exclusiveMinimum: 0}, "II": {type: number, exclusiveMinimum: 0}}
      T: {type: number, exclusiveMinimum: 0}
      repeats: {type: integer, minimum: 3, description: "timed repetitions (median and spread)"}
      baseline_N_max: {type: integer, minimum: 0, description: "NumPy baseline on the levels N <= this"}
  stationary:
    type: object
    additionalProperties: false
    required: [models, layouts, paths, N, cfl]
    properties:
      models: {type: array, minItems: 1, uniqueItems: true, items: {enum: ["I", "II"]},
               description: "I: scheme (2.5), singular kernel; II: scheme (2.18), cubic B-spline"}
      layouts: {type: array, minItems: 1, uniqueItems: true, items: {enum: [uniform, graded, jittered]},
                description: "x_j = (j + 1/2) h; s + a sin s at s = j h; (j + theta xi_j) h"}
      paths: {type: array, minItems: 1, uniqueItems: true, items: {enum: [fixed, "4h", sqrt_h, h2]},
              description: "fixed horizon delta, or delta = 4h, sqrt(h), h^2 (h = 2 pi / N)"}
      delta: {type: number, exclusiveMinimum: 0, default: 0.2, description: "fixed horizon (support radius)"}
      N: {type: array, minItems: 2, items: {type: integer, minimum: 16}, description: "particle numbers, h = 2 pi / N"}
      cfl: {type: number, exclusiveMinimum: 0, maximum: 1,
            description: "dt = cfl x the Lemma 2 (Model I) or Lemma 6 (Model II) bound on the smallest spacing"}
      seed: {type: integer, minimum: 0, default: 0, description: "seed of the jittered layout"}
      T: {type: number, exclusiveMinimum: 0, default: 1.0, description: "final time"}
  truncation:
    type: object
    additionalProperties: false
    required: [layouts, paths, N]
    properties:
      layouts: {type: array, minItems: 1, uniqueItems: true, items: {enum: [uniform, graded, jittered]},
                description: "x_j = (j + 1/2) h; s + a sin s at s = j h; (j + theta xi_j) h"}
      paths: {type: array, minItems: 1, uniqueItems: true, items: {enum: [fixed, "4h", sqrt_h, h2]},
              description: "fixed horizon delta, or delta = 4h, sqrt(h), h^2 (h = 2 pi / N)"}
      delta: {type: number, exclusiveMinimum: 0, default: 0.2, description: "fixed horizon (support radius)"}
      N: {type: array, minItems: 2, items: {type: integer, minimum: 16}, description: "particle numbers, h = 2 pi / N"}
      seeds: {type: array, minItems: 1, items: {type: integer, minimum: 0},
              description: "jittered layout: each level is the maximum over these realisations"}
  # --- stress experiments
  stress_cfl:
    type: object
    additionalProperties: false
    required: [models, horizons, N, ratios]
    properties:
      models: {type: array, minItems: 1, uniqueItems: true, items: {enum: ["I", "II"]}}
      horizons: {type: array, minItems: 1, uniqueItems: true, items: {enum: [fixed, "4h", sqrt_h, h2]}}
      delta: {type: number, exclusiveMinimum: 0, default: 0.2}
      N: {type: array, minItems: 1, items: {type: integer, minimum: 8}}
      ratios: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0},
               description: "dt / dt_bound tried first (then doubling to r_max, then bisection)"}
      r_max: {type: number, exclusiveMinimum: 0, default: 256}
      n_bisect: {type: integer, minimum: 0, default: 6}
      times: {type: array, minItems: 1, items: {type: number, minimum: 0},
              description: "times at which the step matrix is frozen"}
      scheme: {enum: [1, 2], default: 1}
      T: {type: number, exclusiveMinimum: 0, default: 1.0}
  stress_long_time:
    type: object
    additionalProperties: false
    required: [models, horizons, N, times, c_dt]
    properties:
      models: {type: array, minItems: 1, uniqueItems: true, items: {enum: ["I", "II"]}}
      horizons: {type: array, minItems: 1, uniqueItems: true, items: {enum: [fixed, "4h", sqrt_h, h2]}}
      delta: {type: number, exclusiveMinimum: 0, default: 0.2}
      N: {type: integer, minimum: 8}
      times: {type: array, minItems: 2, items: {type: number, exclusiveMinimum: 0}}
      c_dt: {type: object, additionalProperties: {type: number, exclusiveMinimum: 0},
             description: "dt/h per model, e.g. {I: 0.25, II: 0.125}"}
      scheme: {enum: [1, 2], default: 1}
  stress_disorder:
    type: object
    additionalProperties: false
    required: [models, horizons, amplitudes, seeds, N, c_dt]
    properties:
      models: {type: array, minItems: 1, uniqueItems: true, items: {enum: ["I", "II"]}}
      horizons: {type: array, minItems: 1, uniqueItems: true, items: {enum: [fixed, "4h", sqrt_h, h2]}}
      delta: {type: number, exclusiveMinimum: 0, default: 0.2}
      amplitudes: {type: array, minItems: 1, items: {type: number, minimum: 0},
                   description: "perturbation of the initial positions in units of h"}
      seeds: {type: array, minItems: 1, items: {type: integer, minimum: 0}}
      N: {type: array, minItems: 2, items: {type: integer, minimum: 8}}
      c_dt: {type: object, additionalProperties: {type: number, exclusiveMinimum: 0}}
      scheme: {enum: [1, 2], default: 1}
  stress_horizon:
    type: object
    additionalProperties: false
    required: [models, N, c_dt]
    properties:
      models: {type: array, minItems: 1, uniqueItems: true, items: {enum: ["I", "II"]}}
      N: {type: array, minItems: 2, items: {type: integer, minimum: 8}}
      c_dt: {type: object, additionalProperties: {type: number, exclusiveMinimum: 0}}
      scheme: {enum: [1, 2], default: 1}
  stress_viscosity:
    type: object
    additionalProperties: false
    required: [horizons, N, mu_factors, c_dt]
    properties:
      horizons: {type: array, minItems: 1, uniqueItems: true, items: {enum: [fixed, "4h", sqrt_h, h2]}}
      delta: {type: number, exclusiveMinimum: 0, default: 0.2}
      N: {type: array, minItems: 2, items: {type: integer, minimum: 8}}
      mu_factors: {type: array, minItems: 1, items: {type: number, minimum: 0},
                   description: "mu / ||c - b||_inf"}
      c_dt: {type: number, exclusiveMinimum: 0}
      scheme: {enum: [1, 2], default: 1}
additionalProperties:
  type: object
  additionalProperties: false
  required: [model, kernel, schemes, N, c_dt]
  oneOf:
    - required: [delta]
    - required: [paths]
  properties:
    model: {enum: ["I", "II"], description: "Model I (upwind kernel) or Model II (nonlocal viscosity)"}
    kernel: {enum: [singular, bspline, bspline_onesided]}
    schemes:
      type: array
      minItems: 1
      uniqueItems: true
      items: {enum: [1, 2], description: "1: (2.10)/(2.21) with local b'; 2: (2.12)/(2.23) fully nonlocal"}
    delta:
      type: number
      exclusiveMinimum: 0
      description: "fixed horizon: delta for Model I, delta_bar (support radius) for B-spline kernels"
    paths:
      type: array
      minItems: 1
      uniqueItems: true
      items: {enum: ["4h", "sqrt_h", "h2"]}
    N:
      type: array
      minItems: 2
      items: {type: integer, minimum: 8}
      description: particle numbers, h = 2 pi / N
    c_dt: {type: number, exclusiveMinimum: 0, description: "dt = T / ceil(T / (c_dt h))"}
    T: {type: number, exclusiveMinimum: 0, default: 1.0}
    allow_unstable: {type: boolean, default: false}
