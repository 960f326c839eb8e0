# Small sizes for the tests and CI: same experiments, fewer and coarser levels.
ch2:
  model1_fixed:          # the finest three paper levels: below N = 320 Model I at
    model: "I"           # delta = 0.2 is pre-asymptotic (observed orders 0.63-0.74)
    kernel: singular
    schemes: [1, 2]
    delta: 0.2
    N: [320, 640, 1280]
    c_dt: 0.25
  model1_ac:
    model: "I"
    kernel: singular
    schemes: [1, 2]
    paths: ["4h", "sqrt_h", "h2"]
    N: [160, 320, 640]
    c_dt: 0.25
  model2_fixed:
    model: "II"
    kernel: bspline
    schemes: [1, 2]
    delta: 0.2
    N: [80, 160, 320]
    c_dt: 0.125
  model2_ac:
    model: "II"
    kernel: bspline
    schemes: [1, 2]
    paths: ["4h", "sqrt_h", "h2"]
    N: [160, 320, 640]
    c_dt: 0.125
  model_comparison:
    model: "I"
    kernel: bspline_onesided
    schemes: [1, 2]
    paths: ["4h", "sqrt_h", "h2"]
    N: [160, 320, 640]
    c_dt: 0.125
