# Paper resolution. One block per experiment; the key is the rule name, the
# result file results/<chapter>/<key>.nc, the table and the figure it feeds.
ch2:
  model1_fixed:          # Fig 2.1: schemes (2.10), (2.12), singular kernel, fixed delta
    model: "I"
    kernel: singular
    schemes: [1, 2]
    delta: 0.2
    N: [160, 320, 640, 1280]
    c_dt: 0.25
  model1_ac:             # Fig 2.2: delta = 4h, sqrt(h), h^2
    model: "I"
    kernel: singular
    schemes: [1, 2]
    paths: ["4h", "sqrt_h", "h2"]
    N: [320, 640, 1280, 2560]
    c_dt: 0.25
  model2_fixed:          # Fig 2.3: schemes (2.21), (2.23), B-spline, fixed delta_bar
    model: "II"
    kernel: bspline
    schemes: [1, 2]
    delta: 0.2
    N: [160, 320, 640, 1280]
    c_dt: 0.125
  model2_ac:             # Fig 2.4
    model: "II"
    kernel: bspline
    schemes: [1, 2]
    paths: ["4h", "sqrt_h", "h2"]
    N: [320, 640, 1280, 2560]
    c_dt: 0.125
  model_comparison:      # Fig 2.5: Model I with the one-sided B-spline kernel against model2_ac
    model: "I"
    kernel: bspline_onesided
    schemes: [1, 2]
    paths: ["4h", "sqrt_h", "h2"]
    N: [320, 640, 1280, 2560]
    c_dt: 0.125
  stationary:            # Theorems 1, 4: stationary non-uniform particles, dt = cfl x Lemma 2/6 bound
    models: ["I", "II"]
    layouts: [uniform, graded, jittered]
    paths: [fixed, "4h", sqrt_h, h2]
    delta: 0.2
    N: [160, 320, 640, 1280]
    cfl: 0.8
    seed: 0
  truncation:            # Lemmas 1, 3, 5, 7: operators at the exact solution (no time stepping)
    layouts: [uniform, graded, jittered]
    paths: [fixed, "4h", sqrt_h, h2]
    delta: 0.2
    N: [320, 640, 1280, 2560, 5120, 10240]
    seeds: [0, 1, 2, 3]
  # --- stress tests: blow-ups are results, never pipeline failures
  stress_cfl:            # dt/dt_bound 0.5, 1, 2, ... then bisection; step-matrix thresholds
    models: ["I", "II"]
    horizons: [fixed, "4h", sqrt_h, h2]
    delta: 0.2
    N: [80, 160, 320]
    ratios: [0.5, 1, 2, 4, 8, 16]
    r_max: 256
    n_bisect: 6
    times: [0.0, 1.0]
  stress_long_time:      # T = 20 against (1 + dt ||c'||)^n
    models: ["I", "II"]
    horizons: [fixed, sqrt_h, h2]
    N: 160
    times: [1, 2, 4, 6, 8, 12, 20]
    c_dt: {"I": 0.25, "II": 0.125}
  stress_disorder:       # x0_j = (j + a xi_j) h, seeded
    models: ["I", "II"]
    horizons: [fixed, "4h"]
    amplitudes: [0.0, 0.1, 0.2, 0.4]
    seeds: [0, 1]
    N: [160, 320, 640]
    c_dt: {"I": 0.25, "II": 0.125}
  stress_horizon:        # delta = h^2/10 and delta = 1
    models: ["I", "II"]
    N: [80, 160, 320, 640]
    c_dt: {"I": 0.25, "II": 0.125}
  stress_viscosity:      # Model II, mu = f ||c - b||_inf
    horizons: [fixed, sqrt_h]
    N: [80, 160, 320]
    mu_factors: [1.0, 0.75, 0.5, 0.25, 0.0]
    c_dt: 0.125
  work_precision_ch2:    # error against time of the particle updates, NumPy baseline beside
    models: ["I", "II"]
    schemes: [1, 2]
    paths: ["4h", "sqrt_h", "h2"]
    delta: 0.2
    N: [160, 320, 640]
    c_dt: {"I": 0.25, "II": 0.125}
    repeats: 3
    baseline_N_max: 160
ch4_1d:
  dirichlet_1d:          # Props 9-11: error(method, delta), discretization_error(method, delta)
    deltas: [0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625]
    methods: [proposed, constant, morris, morris_capped]
    kernels: [constant, linear]
    m: [16, 32, 64]      # delta/h, refinement at fixed delta
    beta_max: 1.5
    profile_xi_max: 4.0
  dirichlet_1d_hypotheses:   # (A2), (A3), (A2s), comparison principle, Prop 8
    deltas: [0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625]
    methods: [proposed, constant, morris, morris_capped]
    kernels: [constant, linear]
    m: 16
    dense_max: 1400
    power_iterations: 40
  dirichlet_1d_truncation:   # Lemma 20
    deltas: [0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625]
    methods: [proposed, constant, morris, morris_capped]
    kernels: [constant, linear]
    n_xi: 300
    n_bulk: 2001
  # --- stress test
  stress_boundary:       # end nodes at eps h from the boundary
    methods: [proposed, constant, morris, morris_capped]
    kernel: constant
    deltas: [0.1, 0.05]
    m: 8
    eps: [0.5, 1.0e-1, 1.0e-2, 1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6]
    methods_2d: [proposed, morris, morris_capped]   # 2D: a ring of nodes at eps h from the hole (constant: flat, 562-574, notes)
    delta_2d: 0.2
    h_ratio_2d: 3        # N = 60, 2903 unknowns
    eps_2d: [1.0e-1, 1.0e-2, 1.0e-4, 1.0e-6]
  work_precision_ch4_1d:
    deltas: [0.1, 0.05, 0.025, 0.0125]
    methods: [proposed, constant, morris, morris_capped]
    kernels: [constant]
    m: 16
    repeats: 3
  dirichlet_particles_1d:    # beyond the thesis: the closures as particle schemes (uniform, perturbed)
    kernel: linear
    methods: [proposed, proposed_volfrac, constant, morris, morris_capped]
    layouts: [uniform, perturbed_0.1, perturbed_0.3]
    seeds: [0, 1, 2, 3]
    fixed:               # delta/h fixed
      - {ratio: 2, deltas: [0.2, 0.1, 0.05, 0.025, 0.0125]}
      - {ratio: 4, deltas: [0.2, 0.1, 0.05, 0.025, 0.0125]}
      - {ratio: 8, deltas: [0.2, 0.1, 0.05, 0.025, 0.0125]}
    path_deltas: [0.2, 0.1, 0.05, 0.025]   # h = delta^2
    continuum_m: 32      # grid collocation of dirichlet_1d for u_delta (discretization error)
ch3:
  symbol_bounds:         # Theorem 7 / Lemma 10: |lam| bounds vs delta, half disk vs full disk vs G*
    kernels: [constant, linear, frac1, frac1.5]
    delta: [0.4, 0.2, 0.1, 0.05, 0.025]
    K: 40                # lattice 0 < |xi|_inf <= K
    n_count: 12          # unit vectors n at angles 2 pi j / n_count
    n_alpha: 61          # angles in [0, pi] for the profile in k = delta |xi|
    star_k: [1.0, 0.0]   # vector k of G^{*,k} (3.8)
    k_profile_min: 0.01
    k_profile_max: 1000.0
    k_profile_count: 200
    map_K: 24
    map_delta: 0.2
  stokes_steady:         # Proposition 1
    kernel: constant
    delta: [0.4, 0.2, 0.1, 0.05, 0.025]
    n_angle_over_pi: [0.0, 0.2]
    N: 16
  stokes_unsteady:       # Propositions 2-3
    kernel: constant
    delta: [0.4, 0.2, 0.1, 0.05, 0.025]
    n_angle_over_pi: [0.0, 0.2]
    N: 16
    T: 1.0
  helmholtz:             # Theorem 8
    kernel: constant
    delta: [0.4, 0.2, 0.1, 0.05, 0.025]
    n_angle_over_pi: [0.0, 0.2]
    N: 64
    seed: 1
  helmholtz_3d:          # Theorem 9: 3D half-ball Helmholtz decomposition (band-limited fields: exact per mode)
    kernel: constant
    delta: [0.4, 0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625]
    n: [[0, 0, 1], [1, 2, 2]]   # directions of the half ball (normalised by the code)
    N: 16                # 16^3 grid for the random field (the fixed one has wave number 3)
    seed: 1
  divcurl_3d:            # Theorem 10: div-curl system (3.17), the constant of (3.18)
    kernel: constant
    delta: [0.4, 0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625]
    n: [[0, 0, 1], [1, 2, 2]]
    N: 16
    seed: 1
    K: 6                 # lattice 0 < |xi|_inf <= K for the best constant of (3.18)
  navier_steady:         # Proposition 4
    kernel: constant
    delta: [0.4, 0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625]   # the fixed five, then two more for the asymptotic range
    n_angle_over_pi: [0.0, 0.2]
    N: 16
    mu: 1.0
    lame_lambda: [-1.0, -0.5, 1.0, 100.0]   # -1 = -mu: contrast with order 2
  navier_dynamic:        # Propositions 5-6
    kernel: constant
    delta: [0.4, 0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625]   # the fixed five, then two more for the asymptotic range
    n_angle_over_pi: [0.0, 0.2]
    N: 16
    mu: 1.0
    lame_lambda: [-1.0, -0.5, 1.0, 100.0]   # -1 = -mu: contrast with order 2
    T: 1.0
    n_time: 64
  lemma15_kernel:        # Lemmas 15-16
    kernels: [constant, linear, frac1, frac1.5, sine]
    n_a: 200
    delta_energy: [1.0, 0.5]
  spectral_modes:        # Fourier discretisation: exponential in N, joint path delta -> 0, N -> oo
    kernel: constant
    delta: 0.2
    n_angle_over_pi: 0.2
    N: [4, 8, 12, 16, 24, 32, 48]
    N_ref: 256
    path_delta0: 0.4
    path_N0: 8
    path_levels: 5
  # --- stress test
  stress_coercivity:     # full-disk (3.1) against half-disk (3.2) gradient, Stokes and Navier
    kernels: [constant, linear, "frac1.5"]
    N: [16, 32, 64, 128]
    delta: [0.4, 0.2, 0.1, 0.05, 0.025]
    mu: 1.0
    lame_lambda: 1.0
    n_angle_over_pi: 0.0
  work_precision_ch3:
    kernel: constant
    delta: 0.2
    n_angle_over_pi: 0.2
    N: [8, 16, 32, 64]
    N_ref: 128
    path_delta0: 0.4
    path_N0: 8
    path_levels: 4
    repeats: 3
  benchmark_ch3:         # the symbol-throughput benchmark (results/benchmarks/ch3.csv): a 129 x 129 lattice
    K: 64
    n_count: 16
    deltas: [0.1, 0.4]
    repeats: 3
ch4_2d:
  dirichlet_2d_table:    # §4.2.1 bracket, eps = delta/3, last delta 0.0125 (reading 25)
    deltas: [0.1, 0.05, 0.025, 0.0125]
    eps_ratio: 0.3333333333333333
  dirichlet_2d:          # §4.2.1 solves: proposed (4.10), Morris (4.6), constant (4.5)
    deltas: [0.2, 0.1, 0.05, 0.025]
    h_ratio: 4           # h = delta/4 and delta/8 (error on delta/8)
    methods: [proposed, morris, constant, morris_capped, morris_radial]
    map_delta: 0.05
  work_precision_ch4_2d:
    deltas: [0.4, 0.2, 0.1, 0.05]
    h_ratio: 4
    methods: [proposed, morris, constant]
    repeats: 3
    baseline_max_unknowns: 10000   # SuperLU grows like n^2.6: delta = 0.4 only
    baseline_repeats: 1            # one SuperLU solve there takes seconds, the FFT solve a fraction of one
  dirichlet_particles_2d:    # beyond the thesis: particle schemes around the hole (lattice, perturbed)
    kernel: linear
    methods: [proposed, proposed_volfrac, constant, morris, morris_capped, morris_radial]
    layouts: [uniform, perturbed_0.1, perturbed_0.3]
    seeds: [0, 1]
    fixed:               # delta/h fixed; N = 4 ratio/delta must be an integer
      - {ratio: 2, deltas: [0.4, 0.2, 0.1, 0.05]}
      - {ratio: 4, deltas: [0.4, 0.2, 0.1]}
      - {ratio: 8, deltas: [0.5, 0.4, 0.32]}
    path_deltas: [0.4, 0.25, 0.2]          # h = delta^2 (4/delta^2 an integer)
