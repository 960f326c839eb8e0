$schema: "https://json-schema.org/draft/2020-12/schema"
description: Chapter 2 experiments (thesis section 2.3); one block per experiment rule.
type: object
propertyNames:
  enum: [model1_fixed, model1_ac, model2_fixed, model2_ac, model_comparison]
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
