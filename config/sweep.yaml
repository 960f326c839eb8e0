# A parameter sweep beyond the thesis that needs only this file (no code, no rule):
#   .venv/bin/snakemake -j2 --configfile config/sweep.yaml --directory build/sweep
# Chapter 3: the symbol bounds of all four kernels on six horizons, and steady Stokes
# with the linear kernel (the thesis uses the constant one) on eight horizons and four
# directions n; chapter 4 in 1D: both kernels on eight horizons down to delta = 1/640.
ch3:
  symbol_bounds:
    kernels: [constant, linear, frac1, "frac1.5"]
    delta: [0.4, 0.2, 0.1, 0.05, 0.025, 0.0125]
    K: 24
    n_count: 8
    n_alpha: 31
    star_k: [1.0, 0.0]
    k_profile_min: 0.01
    k_profile_max: 100.0
    k_profile_count: 60
    map_K: 12
    map_delta: 0.2
  stokes_steady:
    kernel: linear
    delta: [0.8, 0.4, 0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625]
    n_angle_over_pi: [0.0, 0.1, 0.2, 0.3]
    N: 16
ch4_1d:
  dirichlet_1d:
    deltas: [0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625, 0.003125, 0.0015625]
    methods: [proposed, constant, morris, morris_capped]
    kernels: [constant, linear]
    m: [8, 16, 32]
    beta_max: 1.5
    profile_xi_max: 4.0
