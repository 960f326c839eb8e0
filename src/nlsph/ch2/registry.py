"""Chapter 2 wiring: experiments (config block ``ch2``), their tables and figures."""

from nlsph.registry import Chapter, Experiment, Figure, Summary, Table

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
        Experiment("work_precision_ch2",
                   figures=(Figure("work_precision_ch2", "nlsph.workprecision_figures:work_precision",
                                   "Work-precision (chapter 2 particle schemes): error against the median wall time of the "
                                   "computation per method, the baseline dashed; see tables work_precision "
                                   "and time_to_error."),)),
    ),
    summaries=(Summary("benchmark_ch2", "nlsph.ch2.benchmark:benchmark_table", "results/benchmarks/ch2.csv",
                       inputs=("model1_fixed", "model1_ac", "model2_fixed", "model2_ac", "model_comparison")),),
)]
