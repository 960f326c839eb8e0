$schema: "https://json-schema.org/draft/2020-12/schema"
description: Chapter 3 experiments (half-disk nonlocal gradients in Fourier space); one block per rule.
type: object
additionalProperties: false
$defs:
  kernel: {enum: [constant, linear, frac1, "frac1.5"], description: "registered kernel (nlsph.ch3.kernels)"}
  deltas:
    type: array
    minItems: 2
    uniqueItems: true
    items: {type: number, exclusiveMinimum: 0}
  angles:
    type: array
    minItems: 1
    items: {type: number, minimum: 0, maximum: 2}
    description: "angles of n in units of pi"
  grid: {type: integer, minimum: 8, description: "N x N Fourier grid (band-limited data need N > 2 * 3)"}
  directions3:
    type: array
    minItems: 1
    items: {type: array, minItems: 3, maxItems: 3, items: {type: number}}
    description: "directions n of the half ball (3-vectors, normalised by the code; nonzero)"
  grid3: {type: integer, minimum: 8, maximum: 64, multipleOf: 2, description: "N^3 Fourier grid (the fixed 3D field has wave number 3)"}
  lames:
    type: array
    minItems: 1
    items: {type: number}
properties:
  symbol_bounds:
    type: object
    additionalProperties: false
    required: [kernels, delta, K, n_count, n_alpha, star_k, k_profile_min, k_profile_max, k_profile_count, map_K, map_delta]
    properties:
      kernels: {type: array, minItems: 1, uniqueItems: true, items: {$ref: "#/$defs/kernel"}}
      delta: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
      K: {type: integer, minimum: 1}
      n_count: {type: integer, minimum: 1}
      n_alpha: {type: integer, minimum: 2}
      star_k: {type: array, minItems: 2, maxItems: 2, items: {type: number}}
      k_profile_min: {type: number, exclusiveMinimum: 0}
      k_profile_max: {type: number, exclusiveMinimum: 0, maximum: 5000}
      k_profile_count: {type: integer, minimum: 2}
      map_K: {type: integer, minimum: 1}
      map_delta: {type: number, exclusiveMinimum: 0}
      map_kernel: {$ref: "#/$defs/kernel"}
      seed: {type: integer}
  stokes_steady:
    type: object
    additionalProperties: false
    required: [kernel, delta, n_angle_over_pi, N]
    properties:
      kernel: {$ref: "#/$defs/kernel"}
      delta: {$ref: "#/$defs/deltas"}
      n_angle_over_pi: {$ref: "#/$defs/angles"}
      N: {$ref: "#/$defs/grid"}
  stokes_unsteady:
    type: object
    additionalProperties: false
    required: [kernel, delta, n_angle_over_pi, N, T]
    properties:
      kernel: {$ref: "#/$defs/kernel"}
      delta: {$ref: "#/$defs/deltas"}
      n_angle_over_pi: {$ref: "#/$defs/angles"}
      N: {$ref: "#/$defs/grid"}
      T: {type: number, exclusiveMinimum: 0}
  helmholtz:
    type: object
    additionalProperties: false
    required: [kernel, delta, n_angle_over_pi, N]
    properties:
      kernel: {$ref: "#/$defs/kernel"}
      delta: {$ref: "#/$defs/deltas"}
      n_angle_over_pi: {$ref: "#/$defs/angles"}
      N: {$ref: "#/$defs/grid"}
      seed: {type: integer}
  helmholtz_3d:
    type: object
    additionalProperties: false
    required: [kernel, delta, n, N]
    properties:
      kernel: {$ref: "#/$defs/kernel"}
      delta: {$ref: "#/$defs/deltas"}
      n: {$ref: "#/$defs/directions3"}
      N: {$ref: "#/$defs/grid3"}
      seed: {type: integer, description: "seed of the random smooth field"}
  divcurl_3d:
    type: object
    additionalProperties: false
    required: [kernel, delta, n, N, K]
    properties:
      kernel: {$ref: "#/$defs/kernel"}
      delta: {$ref: "#/$defs/deltas"}
      n: {$ref: "#/$defs/directions3"}
      N: {$ref: "#/$defs/grid3"}
      seed: {type: integer, description: "seed of the random smooth field"}
      K: {type: integer, minimum: 1, maximum: 16, description: "lattice 0 < max_i abs(xi_i) <= K for the best constant of (3.18)"}
  navier_steady:
    type: object
    additionalProperties: false
    required: [kernel, delta, n_angle_over_pi, N, mu, lame_lambda]
    properties:
      kernel: {$ref: "#/$defs/kernel"}
      delta: {$ref: "#/$defs/deltas"}
      n_angle_over_pi: {$ref: "#/$defs/angles"}
      N: {$ref: "#/$defs/grid"}
      mu: {type: number, exclusiveMinimum: 0}
      lame_lambda: {$ref: "#/$defs/lames"}
  navier_dynamic:
    type: object
    additionalProperties: false
    required: [kernel, delta, n_angle_over_pi, N, mu, lame_lambda, T, n_time]
    properties:
      kernel: {$ref: "#/$defs/kernel"}
      delta: {$ref: "#/$defs/deltas"}
      n_angle_over_pi: {$ref: "#/$defs/angles"}
      N: {$ref: "#/$defs/grid"}
      mu: {type: number, exclusiveMinimum: 0}
      lame_lambda: {$ref: "#/$defs/lames"}
      T: {type: number, exclusiveMinimum: 0}
      n_time: {type: integer, minimum: 8, description: "Gauss-Legendre nodes in time"}
  lemma15_kernel:
    type: object
    additionalProperties: false
    required: [kernels, n_a, delta_energy]
    properties:
      kernels:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [constant, linear, frac1, "frac1.5", sine]}
      n_a: {type: integer, minimum: 4}
      delta_energy: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
  work_precision_ch3:
    type: object
    additionalProperties: false
    required: [kernel, delta, n_angle_over_pi, N, N_ref, path_delta0, path_N0, path_levels]
    properties:
      kernel: {$ref: "#/$defs/kernel"}
      delta: {type: number, exclusiveMinimum: 0}
      n_angle_over_pi: {type: number, minimum: 0, maximum: 2}
      N: {type: array, minItems: 2, items: {type: integer, minimum: 4, multipleOf: 2}}
      N_ref: {type: integer, minimum: 8, multipleOf: 2}
      path_delta0: {type: number, exclusiveMinimum: 0}
      path_N0: {type: integer, minimum: 4, multipleOf: 2}
      path_levels: {type: integer, minimum: 2}
      repeats: {type: integer, minimum: 3}
  benchmark_ch3:
    type: object
    additionalProperties: false
    description: "sizes of the symbol-throughput benchmark (rule benchmark_ch3)"
    properties:
      K: {type: integer, minimum: 2, description: "modes with integer components in [-K, K]: (2K+1)^2 of them"}
      n_count: {type: integer, minimum: 1, description: "unit vectors n per mode"}
      deltas: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}, description: "horizons timed"}
      repeats: {type: integer, minimum: 1, description: "timed calls per kernel and delta; the fastest is kept"}
  spectral_modes:
    type: object
    additionalProperties: false
    required: [kernel, delta, n_angle_over_pi, N, N_ref, path_delta0, path_N0, path_levels]
    properties:
      kernel: {$ref: "#/$defs/kernel"}
      delta: {type: number, exclusiveMinimum: 0}
      n_angle_over_pi: {type: number, minimum: 0, maximum: 2}
      N: {type: array, minItems: 2, items: {type: integer, minimum: 4, multipleOf: 2}}
      N_ref: {type: integer, minimum: 8, multipleOf: 2}
      path_delta0: {type: number, exclusiveMinimum: 0}
      path_N0: {type: integer, minimum: 4, multipleOf: 2}
      path_levels: {type: integer, minimum: 2}
  # --- stress experiment
  stress_coercivity:
    type: object
    additionalProperties: false
    required: [kernels, N, delta]
    properties:
      kernels: {type: array, minItems: 1, uniqueItems: true, items: {$ref: "#/$defs/kernel"}}
      N: {type: array, minItems: 1, items: {$ref: "#/$defs/grid"}}
      delta: {$ref: "#/$defs/deltas"}
      mu: {type: number, exclusiveMinimum: 0, default: 1.0}
      lame_lambda: {type: number, default: 1.0}
      n_angle_over_pi: {type: number, minimum: 0, maximum: 2, default: 0.0}
      seed: {type: integer, minimum: 0, default: 0}
