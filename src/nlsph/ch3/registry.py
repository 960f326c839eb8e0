"""Chapter 3 wiring: experiments (config block ``ch3``), their tables and figures."""

from nlsph.pipeline.registry import Chapter, Experiment, Figure, Summary, Table

T = "nlsph.ch3.tables:"
F = "nlsph.ch3.figures:"


def _exp(name, title, figures=()):
    return Experiment(name, tables=(Table(name, T + name, title),), figures=figures)


CHAPTERS = [Chapter(
    block="ch3", package="nlsph.ch3.experiments", results="ch3", schema="ch3.schema.yaml",
    title="Chapter 3: half-disk nonlocal gradients in Fourier space",
    experiments=(
        _exp("symbol_bounds", "Theorem 7: bounds of |lambda| (half disk, full disk, G*)", (
            Figure("fig3_symbol_bounds", F + "fig3_symbol_bounds",
                   "Theorem 7: |lambda|/|xi| of the half-disk, full-disk and G* symbols against |xi| delta."),
            Figure("fig3_symbol_map", F + "fig3_symbol_map",
                   "Half-disk symbol over the Fourier lattice (real and imaginary parts)."))),
        _exp("stokes_steady", "Proposition 1: steady nonlocal Stokes, errors against delta", (
            Figure("fig3_stokes", F + "fig3_stokes",
                   "Propositions 1-3: nonlocal Stokes, steady and unsteady; errors against delta, "
                   "expected order 1 (order 2 when xi || n).",
                   inputs=("stokes_steady", "stokes_unsteady")),)),
        _exp("stokes_unsteady", "Propositions 2-3: unsteady Stokes, L2(0,T;L2) error"),
        _exp("helmholtz", "Theorem 8: nonlocal Helmholtz decomposition"),
        _exp("helmholtz_3d", "Theorem 9: nonlocal Helmholtz decomposition in 3D (half ball)", (
            Figure("fig3_3d", F + "fig3_3d",
                   "Theorems 9-10 (3D, half ball): Helmholtz parts and div-curl solution against delta, "
                   "expected order 1; the constant of (3.18) against delta.",
                   inputs=("helmholtz_3d", "divcurl_3d")),)),
        _exp("divcurl_3d", "Theorem 10: nonlocal div-curl system in 3D and the constant of (3.18)"),
        _exp("navier_steady", "Proposition 4: steady nonlocal Navier, L2 and energy errors", (
            Figure("fig3_navier", F + "fig3_navier",
                   "Propositions 4-6: nonlocal Navier, steady and dynamic; errors against delta, "
                   "expected order 1 (order 2 for lame_lambda = -mu).",
                   inputs=("navier_steady", "navier_dynamic")),)),
        _exp("navier_dynamic", "Propositions 5-6: dynamic Navier against the local wave solution"),
        _exp("lemma15_kernel", "Lemmas 15-16: rho kernels and the bond-based energy identity", (
            Figure("fig3_rho", F + "fig3_rho", "Lemma 15: the kernels rho and their symbols."),)),
        _exp("spectral_modes", "Fourier discretisation: error against N and the joint path", (
            Figure("fig3_spectral", F + "fig3_spectral",
                   "Fourier discretisation: error against N at fixed delta and on the joint path."),)),
        # --- stress test
        Experiment("stress_coercivity",
                   tables=(Table("stress_coercivity", "nlsph.analysis.stability:table",
                                 "stress_coercivity: verdicts of the stress test (beyond the thesis)"),),
                   figures=(Figure("fig_stress_coercivity", "nlsph.ch3.figures:stress_coercivity",
                                   "Theorem 7: min |lambda| and the Navier error against N delta, half-disk "
                                   "against full-disk gradient (constant kernel: full disk breaks)."),)),
        Experiment("work_precision_ch3",
                   figures=(Figure("work_precision_ch3", "nlsph.analysis.plotting:work_precision",
                                   "Work-precision (chapter 3 Fourier solves): error against the median wall time of the "
                                   "computation per method, the baseline dashed; see tables work_precision "
                                   "and time_to_error."),)),
    ),
    summaries=(Summary("benchmark_ch3", "nlsph.ch3.benchmark:benchmark_table", "results/benchmarks/ch3.csv",
                       inputs=("symbol_bounds", "stokes_steady", "stokes_unsteady", "helmholtz", "navier_steady",
                               "navier_dynamic", "lemma15_kernel", "spectral_modes")),),
)]
