# Chapter 3: half-disk nonlocal gradients in Fourier space (nlsph.ch3).
CH3 = chapter_config("ch3", "ch3.schema.yaml", "nlsph.ch3.experiments")  # validates before any job
CH3_CORE = ("ch3/kernels.py", "ch3/symbols.py", "ch3/solvers.py", "ch3/fields.py",
            "ch3/experiments/__init__.py", "io.py")


def code3(name):
    """Hash of what experiment `name` runs: the operator layer and its own module."""
    return code_hash(*CH3_CORE, f"ch3/experiments/{name}.py")


CODE3_TABLE = code_hash("rates.py")
CODE3_FIG = code_hash("ch3/figures.py", "plotting.py", "nlsph.mplstyle")

CH3_TABLES = {  # experiment -> (table function, title)
    "symbol_bounds": ("table", "Theorem 7: bounds of |lambda| (half disk, full disk, G*)"),
    "stokes_steady": ("rate_table", "Proposition 1: steady nonlocal Stokes, errors against delta"),
    "stokes_unsteady": ("rate_table", "Propositions 2-3: unsteady Stokes, L2(0,T;L2) error"),
    "helmholtz": ("rate_table", "Theorem 8: nonlocal Helmholtz decomposition"),
    "navier_steady": ("rate_table", "Proposition 4: steady nonlocal Navier, L2 and energy errors"),
    "navier_dynamic": ("rate_table", "Propositions 5-6: dynamic Navier against the local wave solution"),
    "lemma15_kernel": ("table", "Lemmas 15-16: rho kernels and the bond-based energy identity"),
    "spectral_modes": ("rate_table", "Fourier discretisation: error against N and the joint path"),
}
CH3_FIGURES = {  # figure -> (function, experiments read)
    "fig3_symbol_bounds": ("fig3_symbol_bounds", ["symbol_bounds"]),
    "fig3_symbol_map": ("fig3_symbol_map", ["symbol_bounds"]),
    "fig3_stokes": ("fig3_stokes", ["stokes_steady", "stokes_unsteady"]),
    "fig3_navier": ("fig3_navier", ["navier_steady", "navier_dynamic"]),
    "fig3_rho": ("fig3_rho", ["lemma15_kernel"]),
    "fig3_spectral": ("fig3_spectral", ["spectral_modes"]),
}

for _name in CH3:

    rule:
        name: _name
        output: f"results/ch3/{_name}.nc"
        params: module=f"nlsph.ch3.experiments.{_name}", cfg=CH3[_name], code=code3(_name)
        log: f"results/logs/{_name}.log"
        benchmark: f"results/benchmarks/{_name}.tsv"
        script: "../scripts/run_experiment.py"

    rule:
        name: f"table_{_name}"
        input: f"results/ch3/{_name}.nc"
        output: **table_outputs(_name)
        params: module=f"nlsph.ch3.experiments.{_name}", function=CH3_TABLES[_name][0],
                title=CH3_TABLES[_name][1], code=code3(_name) + CODE3_TABLE
        script: "../scripts/make_table.py"

    ALL_TARGETS.extend(table_outputs(_name).values())

for _fig, (_fn, _exps) in CH3_FIGURES.items():
    if all(e in CH3 for e in _exps):

        rule:
            name: _fig
            input: [f"results/ch3/{e}.nc" for e in _exps]
            output: **figure_outputs(_fig)
            params: module="nlsph.ch3.figures", function=_fn, code=CODE3_FIG
            script: "../scripts/make_figure.py"

        ALL_TARGETS.extend(figure_outputs(_fig).values())

rule benchmark_ch3:
    input: [f"results/ch3/{n}.nc" for n in CH3]
    output: "results/benchmarks/ch3.csv"
    params: module="nlsph.ch3.benchmark", function="benchmark_table", code=code_hash("ch3/benchmark.py")
    script: "../scripts/make_summary.py"

ALL_TARGETS.append("results/benchmarks/ch3.csv")
