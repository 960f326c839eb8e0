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
  stationary:
    models: ["I", "II"]
    layouts: [graded, jittered]
    paths: [fixed, "4h", h2]
    delta: 0.2
    N: [160, 320, 640]
    cfl: 0.8
    seed: 0
  truncation:
    layouts: [uniform, graded, jittered]
    paths: [fixed, "4h", sqrt_h, h2]
    delta: 0.2
    N: [640, 1280, 2560, 5120]
    seeds: [0, 1, 2, 3]
  # --- stress tests, reduced
  stress_cfl:
    models: ["I", "II"]
    horizons: [fixed, h2]
    delta: 0.2
    N: [40, 80]
    ratios: [0.5, 1, 2, 4, 8, 16]
    r_max: 64
    n_bisect: 4
    times: [0.0, 1.0]
  stress_long_time:
    models: ["I", "II"]
    horizons: [fixed, h2]
    N: 64
    times: [1, 4, 10]
    c_dt: {"I": 0.25, "II": 0.125}
  stress_disorder:
    models: ["I", "II"]
    horizons: ["4h"]
    amplitudes: [0.0, 0.4]
    seeds: [0]
    N: [80, 160, 320]
    c_dt: {"I": 0.25, "II": 0.125}
  stress_horizon:
    models: ["I", "II"]
    N: [80, 160, 320]
    c_dt: {"I": 0.25, "II": 0.125}
  stress_viscosity:
    horizons: [fixed]
    N: [80, 160]
    mu_factors: [1.0, 0.0]
    c_dt: 0.125
  work_precision_ch2:    # error against time of the particle updates, NumPy baseline beside
    models: ["I", "II"]
    schemes: [1, 2]
    paths: ["4h", "sqrt_h", "h2"]
    delta: 0.2
    N: [80, 160]
    c_dt: {"I": 0.25, "II": 0.125}
    repeats: 3
    baseline_N_max: 80
ch4_1d:
  dirichlet_1d:
    deltas: [0.1, 0.05, 0.025, 0.0125]
    methods: [proposed, constant, morris, morris_capped]
    kernels: [constant, linear]
    m: [16, 32, 64]     # the paper's grids: comparable with the archive (make review)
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
  # --- stress test, reduced
  stress_boundary:
    methods: [proposed, morris, morris_capped]
    kernel: constant
    deltas: [0.1]
    m: 8
    eps: [0.5, 1.0e-3, 1.0e-6]
    methods_2d: [proposed, morris, morris_capped]
    delta_2d: 0.4
    h_ratio_2d: 4        # N = 40, about 1300 unknowns
    eps_2d: [1.0e-1, 1.0e-3, 1.0e-6]
  work_precision_ch4_1d:
    deltas: [0.1, 0.05, 0.025]
    methods: [proposed, constant, morris, morris_capped]
    kernels: [constant]
    m: 8
    repeats: 3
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
    N: 64
    seed: 1
  helmholtz_3d:
    kernel: constant
    delta: [0.1, 0.05, 0.025]
    n: [[0, 0, 1], [1, 2, 2]]
    N: 8
    seed: 1
  divcurl_3d:
    kernel: constant
    delta: [0.1, 0.05, 0.025]
    n: [[0, 0, 1], [1, 2, 2]]
    N: 8
    seed: 1
    K: 4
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
  # --- stress test, reduced
  stress_coercivity:
    kernels: [constant]
    N: [16, 32]
    delta: [0.4, 0.1]
    mu: 1.0
    lame_lambda: 1.0
    n_angle_over_pi: 0.0
  work_precision_ch3:
    kernel: constant
    delta: 0.2
    n_angle_over_pi: 0.2
    N: [8, 16]
    N_ref: 32
    path_delta0: 0.4
    path_N0: 8
    path_levels: 2
    repeats: 3
  benchmark_ch3:         # the symbol-throughput benchmark on a 33 x 33 lattice (a timing only: nothing
                         # checks it; the paper config's 129 x 129 took 3 s of this run's 30)
    K: 16
    n_count: 16
    deltas: [0.1, 0.4]
    repeats: 3
ch4_2d:
  dirichlet_2d_table:
    deltas: [0.1, 0.05, 0.025, 0.0125]
    eps_ratio: 0.3333333333333333
  dirichlet_2d:
    deltas: [0.2, 0.1, 0.05]
    h_ratio: 4           # the paper's grids: comparable with the archive
    methods: [proposed, morris, constant, morris_capped, morris_radial]
    map_delta: 0.05
  work_precision_ch4_2d:
    deltas: [0.4, 0.2]
    h_ratio: 3
    methods: [proposed, morris, constant]
    repeats: 3
    baseline_max_unknowns: 5000
    baseline_repeats: 1
  dirichlet_particles_2d:
    kernel: linear
    methods: [proposed, proposed_volfrac, constant, morris, morris_capped, morris_radial]
    layouts: [uniform, perturbed_0.3]
    seeds: [0]
    fixed:
      - {ratio: 2, deltas: [0.4, 0.2, 0.1]}
    path_deltas: [0.5, 0.4]
