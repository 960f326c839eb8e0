"""Chapter 4 wiring: the 1D (block ``ch4_1d``) and 2D (block ``ch4_2d``) experiments."""

from nlsph.pipeline.registry import Chapter, Experiment, Figure, Summary, Table

T1 = "nlsph.ch4.dirichlet1d.tables:"
F1 = "nlsph.ch4.dirichlet1d.figures:"
T2 = "nlsph.ch4.dirichlet2d.tables:"
F2 = "nlsph.ch4.dirichlet2d.figures:"
STRESS = ("stress_cfl", "stress_long_time", "stress_disorder", "stress_horizon", "stress_viscosity",
          "stress_coercivity", "stress_boundary")
TP = "nlsph.ch4.particles.tables:"
FP = "nlsph.ch4.particles.figures:"

CHAPTERS = [
    Chapter(
        block="ch4_1d", package="nlsph.ch4.experiments", results="ch4", schema="ch4_1d.schema.yaml",
        title="Chapter 4 in 1D: nonlocal Dirichlet conditions (sections 4.1-4.2)",
        experiments=(
            Experiment("dirichlet_1d",
                       tables=(Table("dirichlet_1d", T1 + "rate_table",
                                     "Chapter 4, 1D: ||u_delta - u||_inf (Props 9-11) and "
                                     "||u_delta - u||_2 (Theorem 12) against delta, discretization errors"),),
                       figures=(Figure("fig4_error", F1 + "fig4_error",
                                       "Props 9-11: ||u_delta - u||_inf against delta; proposed order 2, "
                                       "constant extension order 1, Morris order 2 (capped: 1)."),
                                Figure("fig4_profile", F1 + "fig4_profile",
                                       "Boundary-layer profiles of u_delta - u near x = 0 and x = 1."))),
            Experiment("dirichlet_1d_hypotheses",
                       tables=(Table("dirichlet_1d_hypotheses", T1 + "hypotheses_table",
                                     "Chapter 4, 1D: (A2), (A3), (A2s), Prop 7, comparison principle, "
                                     "Lemmas 18-19, Theorem 11, Prop 8 on the discrete operators"),),
                       figures=(Figure("fig4_stability", F1 + "fig4_stability",
                                       "Prop 8: the norm of the inverse operators against delta."),)),
            Experiment("dirichlet_1d_truncation",
                       tables=(Table("dirichlet_1d_truncation", T1 + "truncation_table",
                                     "Chapter 4, 1D: truncation error (Lemma 20), bulk and layer, "
                                     "and its L2 norm (proof of Theorem 12)"),),
                       figures=(Figure("fig4_truncation", F1 + "fig4_truncation",
                                       "Lemma 20: truncation error in the bulk and in the boundary layer."),)),
            # --- stress test; also owns the combined stability table of all stress results
            Experiment("stress_boundary",
                       tables=(Table("stress_boundary", "nlsph.analysis.stability:table",
                                     "stress_boundary: verdicts of the stress test (beyond the thesis)"),
                               Table("stability", "nlsph.analysis.stability:stability",
                                     "Stress tests of numerical stability (beyond the thesis): every verdict",
                                     inputs=STRESS)),
                       figures=(Figure("fig_stress_boundary", "nlsph.ch4.figures:stress_boundary",
                                       "Section 4.1: condition number, ||M^-1|| and error against the end-node "
                                       "distance from the wall; Morris (no cap) ill-conditioned like 1/distance. "
                                       "Bottom row, §4.2.1 hole in 2D: condition estimate, GMRES iterations and "
                                       "error against the distance of a ring of nodes from the circle."),)),
        Experiment("work_precision_ch4_1d",
                   figures=(Figure("work_precision_ch4_1d", "nlsph.analysis.plotting:work_precision",
                                   "Work-precision (1D Dirichlet methods): error against the median wall time of the "
                                   "computation per method, the baseline dashed; see tables work_precision "
                                   "and time_to_error."),)),
            Experiment("dirichlet_particles_1d",
                       tables=(Table("dirichlet_particles_1d", TP + "rate_table",
                                     "Beyond the thesis, 1D: the chapter-4 closures as particle schemes; observed order "
                                     "against delta per method, layout, delta/h (expected: continuum order)"),),
                       figures=(Figure("fig4_particles_1d", FP + "fig4_particles_1d",
                                       "Beyond Props 9-11: particle-scheme error against delta, uniform and "
                                       "perturbed particles, delta/h fixed and h = delta^2 (continuum orders "
                                       "2, 2, 1, 1)."),)),
        ),
    ),
    Chapter(
        block="ch4_2d", package="nlsph.ch4.experiments", results="ch4", schema="ch4_2d.schema.yaml",
        title="Chapter 4 in 2D: the circular hole of section 4.2.1",
        experiments=(
            Experiment("dirichlet_2d_table",
                       tables=(Table("dirichlet_2d_table", T2 + "table",
                                     "§4.2.1 bracket: eps |B ∩ U| (two methods) against the printed values"),),
                       figures=(Figure("fig4_2d_table", F2 + "fig4_2d_table",
                                       "§4.2.1: the truncation-error bracket against delta, ours and printed."),)),
            Experiment("dirichlet_2d",
                       tables=(Table("dirichlet_2d", T2 + "rate_table",
                                     "§4.2.1: max and L2 error against delta per method (expected: Prop. 12 for proposed, the "
                                     "O(delta) claimed in §4.2.1 for Morris, the project's predictions for "
                                     "constant, capped and radial Morris)"),),
                       figures=(Figure("fig4_2d_error", F2 + "fig4_2d_error",
                                       "§4.2.1: ||u_delta - u||_inf against delta for proposed (order 2), "
                                       "Morris and constant extension."),
                                Figure("fig4_2d_maps", F2 + "fig4_2d_maps",
                                       "§4.2.1: maps of u_delta,h - u around the hole."))),
        Experiment("work_precision_ch4_2d",
                   figures=(Figure("work_precision_ch4_2d", "nlsph.analysis.plotting:work_precision",
                                   "Work-precision (2D Dirichlet methods): error against the median wall time of the "
                                   "computation per method, the baseline dashed; see tables work_precision "
                                   "and time_to_error."),)),
            Experiment("dirichlet_particles_2d",
                       tables=(Table("dirichlet_particles_2d", TP + "rate_table",
                                     "Beyond the thesis, 2D (§4.2.1 hole): particle schemes; observed order against "
                                     "delta per method, layout, delta/h (expected: continuum order)"),),
                       figures=(Figure("fig4_particles_2d", FP + "fig4_particles_2d",
                                       "Beyond §4.2.1: particle-scheme error against delta around the hole, "
                                       "lattice and perturbed particles (continuum: proposed and Morris 2, "
                                       "capped Morris and constant 1)."),)),
        ),
        summaries=(Summary("benchmark_ch4_2d", "nlsph.ch4.dirichlet2d.benchmark:write_benchmark",
                           "results/benchmarks/ch4_2d.csv", inputs=("dirichlet_2d",)),),
    ),
]
