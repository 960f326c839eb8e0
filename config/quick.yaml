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
ch4_1d:
  dirichlet_1d:
    deltas: [0.1, 0.05, 0.025, 0.0125]
    methods: [proposed, constant, morris, morris_capped]
    kernels: [constant, linear]
    m: [8, 16, 32]
    beta_max: 1.5
    profile_xi_max: 4.0
  dirichlet_1d_hypotheses:
    deltas: [0.1, 0.05, 0.025]
    methods: [proposed, constant, morris, morris_capped]
    kernels: [constant, linear]
    m: 8
    dense_max: 400
    power_iterations: 20
  dirichlet_1d_truncation:
    deltas: [0.1, 0.05, 0.025, 0.0125]
    methods: [proposed, constant, morris, morris_capped]
    kernels: [constant, linear]
    n_xi: 60
    n_bulk: 201
  dirichlet_particles_1d:
    kernel: linear
    methods: [proposed, proposed_volfrac, constant, morris, morris_capped]
    layouts: [uniform, perturbed_0.3]
    seeds: [0, 1]
    fixed:
      - {ratio: 4, deltas: [0.2, 0.1, 0.05]}
    path_deltas: [0.2, 0.1]
    continuum_m: 16
ch3:
  symbol_bounds:
    kernels: [constant, frac1]
    delta: [0.4, 0.1, 0.025]
    K: 16
    n_count: 8
    n_alpha: 31
    star_k: [1.0, 0.0]
    k_profile_min: 0.01
    k_profile_max: 100.0
    k_profile_count: 60
    map_K: 12
    map_delta: 0.2
  stokes_steady:
    kernel: constant
    delta: [0.1, 0.05, 0.025]
    n_angle_over_pi: [0.0, 0.2]
    N: 16
  stokes_unsteady:
    kernel: constant
    delta: [0.1, 0.05, 0.025]
    n_angle_over_pi: [0.0, 0.2]
    N: 16
    T: 1.0
  helmholtz:
    kernel: constant
    delta: [0.1, 0.05, 0.025]
    n_angle_over_pi: [0.0, 0.2]
    N: 32
    seed: 1
  navier_steady:
    kernel: constant
    delta: [0.1, 0.05, 0.025]
    n_angle_over_pi: [0.0, 0.2]
    N: 16
    mu: 1.0
    lame_lambda: [-1.0, -0.5, 1.0, 100.0]   # -1 = -mu: contrast with order 2
  navier_dynamic:
    kernel: constant
    delta: [0.1, 0.05, 0.025]
    n_angle_over_pi: [0.0, 0.2]
    N: 16
    mu: 1.0
    lame_lambda: [-1.0, -0.5, 1.0, 100.0]   # -1 = -mu: contrast with order 2
    T: 1.0
    n_time: 48
  lemma15_kernel:
    kernels: [constant, frac1, frac1.5, sine]
    n_a: 50
    delta_energy: [1.0]
  spectral_modes:
    kernel: constant
    delta: 0.2
    n_angle_over_pi: 0.2
    N: [4, 8, 16, 24]
    N_ref: 64
    path_delta0: 0.4
    path_N0: 8
    path_levels: 3
ch4_2d:
  dirichlet_2d_table:
    deltas: [0.1, 0.05, 0.025, 0.0125]
    eps_ratio: 0.3333333333333333
  dirichlet_2d:
    deltas: [0.2, 0.1, 0.05]
    h_ratio: 3
    methods: [proposed, morris, constant, morris_capped, morris_radial]
    map_delta: 0.1
  dirichlet_particles_2d:
    kernel: linear
    methods: [proposed, proposed_volfrac, constant, morris, morris_capped, morris_radial]
    layouts: [uniform, perturbed_0.3]
    seeds: [0]
    fixed:
      - {ratio: 2, deltas: [0.4, 0.2, 0.1]}
    path_deltas: [0.5, 0.4]
