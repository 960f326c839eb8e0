"""Chapter 2 wiring: experiments (config block ``ch2``), their tables and figures."""

from nlsph.pipeline.registry import Chapter, Experiment, Figure, Summary, Table

T = "nlsph.ch2.tables:rate_table"
F = "nlsph.ch2.figures:"

CHAPTERS = [Chapter(
    block="ch2", package="nlsph.ch2.experiments", results="ch2", schema="ch2.schema.yaml",
    title="Chapter 2: Model I / Model II particle schemes for 1D advection (section 2.3)",
    experiments=(
        Experiment("model1_fixed",
                   tables=(Table("model1_fixed", T, "model1_fixed: observed orders (thesis Figure 2.1)"),),
                   figures=(Figure("fig2_1", F + "fig2_1", "Thesis Figure 2.1: Model I, schemes (2.10) and "
                                   "(2.12), fixed horizon; error against h, expected order 1."),)),
        Experiment("model1_ac",
                   tables=(Table("model1_ac", T, "model1_ac: observed orders (thesis Figure 2.2)"),),
                   figures=(Figure("fig2_2", F + "fig2_2", "Thesis Figure 2.2: Model I on the AC paths "
                                   "delta = 4h, sqrt(h), h^2; error against max(h, delta), expected order 1."),)),
        Experiment("model2_fixed",
                   tables=(Table("model2_fixed", T, "model2_fixed: observed orders (thesis Figure 2.3)"),),
                   figures=(Figure("fig2_3", F + "fig2_3", "Thesis Figure 2.3: Model II, schemes (2.21) and "
                                   "(2.23), fixed horizon; error against h, expected order 1."),)),
        Experiment("model2_ac",
                   tables=(Table("model2_ac", T, "model2_ac: observed orders (thesis Figure 2.4)"),),
                   figures=(Figure("fig2_4", F + "fig2_4", "Thesis Figure 2.4: Model II on the AC paths; "
                                   "error against max(h, delta_bar), expected order 1."),)),
        Experiment("model_comparison", inputs=("model2_ac",),
                   tables=(Table("model_comparison", T, "model_comparison: observed orders (thesis Figure 2.5)"),
                           Table("model_comparison_accuracy", "nlsph.ch2.tables:accuracy_table",
                                 "Figure 2.5: is Model II more accurate than Model I?")),
                   figures=(Figure("fig2_5", F + "fig2_5", "Thesis Figure 2.5: Model I (one-sided B-spline) "
                                   "against Model II on the AC paths."),)),
        Experiment("stationary",
                   tables=(Table("stationary", "nlsph.ch2.tables:stationary_table",
                                 "stationary: Theorems 1 and 4 on stationary non-uniform particles, observed orders"),),
                   figures=(Figure("fig_stationary", F + "fig_stationary",
                                   "Theorems 1 and 4: schemes (2.5), (2.18) on stationary uniform, graded and "
                                   "jittered particles; time-extrapolated error against h_bar (fixed horizon) "
                                   "or max(h_bar, delta), expected order 1."),)),
        Experiment("truncation",
                   tables=(Table("truncation", "nlsph.ch2.tables:truncation_table",
                                 "truncation: Lemmas 1, 3, 5, 7, truncation errors on stationary particles "
                                 "(upper bounds)"),),
                   figures=(Figure("fig_truncation", F + "fig_truncation",
                                   "Lemmas 1, 3, 5, 7: truncation errors of schemes (2.5) and (2.18) at the "
                                   "exact solution against h_bar or max(h_bar, delta); stated order 1."),)),
        # --- stress tests: runs expected to blow up end cleanly with a recorded verdict
        Experiment("stress_cfl",
                   tables=(Table("stress_cfl", "nlsph.analysis.stability:table",
                                 "stress_cfl: verdicts of the stress test (beyond the thesis)"),),
                   figures=(Figure("fig_stress_cfl", "nlsph.ch2.figures:stress_cfl",
                                   "Lemmas 2 and 6: critical dt/dt_bound (step matrix, positivity) against N, and max|U^n| against steps at dt/dt_bound = 0.5, 2, 8, ..."),)),
        Experiment("stress_long_time",
                   tables=(Table("stress_long_time", "nlsph.analysis.stability:table",
                                 "stress_long_time: verdicts of the stress test (beyond the thesis)"),),
                   figures=(Figure("fig_stress_long_time", "nlsph.ch2.figures:stress_long_time",
                                   "Lemmas 2 and 6 beyond T = 1: error against T with the bound (1 + dt||c'||)^n, and max|U^n| of the T = 20 run."),)),
        Experiment("stress_disorder",
                   tables=(Table("stress_disorder", "nlsph.analysis.stability:table",
                                 "stress_disorder: verdicts of the stress test (beyond the thesis)"),),
                   figures=(Figure("fig_stress_disorder", "nlsph.ch2.figures:stress_disorder",
                                   "Theorems 1-6 on perturbed initial positions: error against h for a = 0, 0.1h, 0.2h, 0.4h (expected order 1)."),)),
        Experiment("stress_horizon",
                   tables=(Table("stress_horizon", "nlsph.analysis.stability:table",
                                 "stress_horizon: verdicts of the stress test (beyond the thesis)"),),
                   figures=(Figure("fig_stress_horizon", "nlsph.ch2.figures:stress_horizon",
                                   "delta = h^2/10 (classical upwinding) and delta = 1: error against h; order 1 to the local (h^2/10) or nonlocal (delta = 1) solution, order 0 to the local one at delta = 1."),)),
        Experiment("stress_viscosity",
                   tables=(Table("stress_viscosity", "nlsph.analysis.stability:table",
                                 "stress_viscosity: verdicts of the stress test (beyond the thesis)"),),
                   figures=(Figure("fig_stress_viscosity", "nlsph.ch2.figures:stress_viscosity",
                                   "Lemma 6 needs mu >= ||c - b||: Model II errors for mu below it down to 0, and the constant-c maximum principle."),)),
        Experiment("work_precision_ch2",
                   figures=(Figure("work_precision_ch2", "nlsph.analysis.plotting:work_precision",
                                   "Work-precision (chapter 2 particle schemes): error against the median wall time of the "
                                   "computation per method, the baseline dashed; see tables work_precision "
                                   "and time_to_error."),)),
    ),
    summaries=(Summary("benchmark_ch2", "nlsph.ch2.benchmark:benchmark_table", "results/benchmarks/ch2.csv",
                       inputs=("model1_fixed", "model1_ac", "model2_fixed", "model2_ac", "model_comparison")),),
)]
