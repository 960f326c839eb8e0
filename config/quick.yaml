# Small sizes for the tests and CI: same experiments, fewer and coarser levels.
ch2:
  model1_fixed:
    model: "I"
    kernel: singular
    schemes: [1, 2]
    delta: 0.2
    N: [80, 160, 320]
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
ch4_2d:
  dirichlet_2d_table:
    deltas: [0.1, 0.05, 0.025, 0.0125]
    eps_ratio: 0.3333333333333333
  dirichlet_2d:
    deltas: [0.2, 0.1, 0.05]
    h_ratio: 3
    methods: [proposed, morris, constant]
    map_delta: 0.1
