# Chapter 2: Model I / Model II particle schemes (thesis section 2.3, Figures 2.1-2.5).
# One rule per experiment, named as its config key; its table and figure rules follow.
CH2 = chapter_config("ch2", "ch2.schema.yaml", "nlsph.ch2.experiments")
# Each job hashes only the sources it runs, so editing figures.py redraws figures only.
CODE_CH2 = {
    "run": code_hash("ch2/kernels.py", "ch2/schemes.py", "ch2/sources.py", "ch2/experiments.py", "io.py"),
    "table": code_hash("ch2/experiments.py", "rates.py"),
    "figure": code_hash("ch2/figures.py", "ch2/experiments.py", "plotting.py", "nlsph.mplstyle"),
    "benchmark": code_hash("ch2/benchmark.py"),
}
CH2_FIGURES = {
    "model1_fixed": "fig2_1",
    "model1_ac": "fig2_2",
    "model2_fixed": "fig2_3",
    "model2_ac": "fig2_4",
    "model_comparison": "fig2_5",
}


def ch2_inputs(name):
    # Fig 2.5 compares against Model II of model2_ac: reuse that file.
    return ["results/ch2/model2_ac.nc"] if name == "model_comparison" and "model2_ac" in CH2 else []


for _name in CH2:

    rule:
        name: _name
        input: ch2_inputs(_name)
        output: f"results/ch2/{_name}.nc"
        params:
            module="nlsph.ch2.experiments",
            cfg=CH2[_name],
            code=CODE_CH2["run"],
        log: f"results/logs/{_name}.log"
        benchmark: f"results/benchmarks/{_name}.tsv"
        script: "../scripts/run_experiment.py"

    rule:
        name: f"table_{_name}"
        input: f"results/ch2/{_name}.nc"
        output: **table_outputs(_name)
        params:
            module="nlsph.ch2.experiments",
            function="rate_table",
            title=f"{_name}: observed orders (thesis {CH2_FIGURES[_name].replace('fig2_', 'Figure 2.')})",
            code=CODE_CH2["table"],
        script: "../scripts/make_table.py"

    rule:
        name: CH2_FIGURES[_name]
        input: f"results/ch2/{_name}.nc"
        output: **figure_outputs(CH2_FIGURES[_name])
        params:
            module="nlsph.ch2.figures",
            function=CH2_FIGURES[_name],
            code=CODE_CH2["figure"],
        script: "../scripts/make_figure.py"


rule model_comparison_accuracy:
    input: "results/ch2/model_comparison.nc"
    output: **table_outputs("model_comparison_accuracy")
    params:
        module="nlsph.ch2.experiments",
        function="accuracy_table",
        title="Figure 2.5: is Model II more accurate than Model I?",
        code=CODE_CH2["table"],
    script: "../scripts/make_table.py"


rule benchmark_ch2:
    input: expand("results/ch2/{name}.nc", name=CH2)
    output: "results/benchmarks/ch2.csv"
    params: module="nlsph.ch2.benchmark", function="benchmark_table", code=CODE_CH2["benchmark"]
    script: "../scripts/make_summary.py"


ALL_TARGETS.extend(
    [f"figures/{CH2_FIGURES[n]}.{ext}" for n in CH2 for ext in ("pdf", "png")]
    + [f"results/tables/{n}.{ext}" for n in CH2 for ext in ("csv", "md")]
    + ["results/benchmarks/ch2.csv"]
    + (["results/tables/model_comparison_accuracy.csv"] if "model_comparison" in CH2 else [])
)
