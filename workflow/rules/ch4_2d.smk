# Chapter 4, §4.2.1: the truncation-error table and the 2D solves around the hole.
CH4_2D = chapter_config("ch4_2d", "ch4_2d.schema.yaml", "nlsph.ch4.dirichlet2d.experiments")
# numerics and figures hashed apart, so that restyling a figure does not rerun the solves
CODE_CH4_2D = code_hash(*(f"ch4/dirichlet2d/{m}.py" for m in
                          ("__init__", "geometry", "weights", "solver", "manufactured", "experiments",
                           "table")), "io.py")
CODE_CH4_2D_TABLE = code_hash("rates.py")
CODE_CH4_2D_FIG = code_hash("ch4/dirichlet2d/figures.py", "plotting.py", "nlsph.mplstyle")

rule dirichlet_2d_table:
    output: "results/ch4/dirichlet_2d_table.nc"
    params: module="nlsph.ch4.dirichlet2d.table", cfg=CH4_2D["dirichlet_2d_table"], code=CODE_CH4_2D
    log: "results/logs/dirichlet_2d_table.log"
    benchmark: "results/benchmarks/dirichlet_2d_table.tsv"
    script: "../scripts/run_experiment.py"

rule table_dirichlet_2d_table:
    input: rules.dirichlet_2d_table.output
    output: **table_outputs("dirichlet_2d_table")
    params: module="nlsph.ch4.dirichlet2d.experiments", function="table",
            title="§4.2.1 bracket: eps |B ∩ U| (two methods) against the printed values", code=CODE_CH4_2D + CODE_CH4_2D_TABLE
    script: "../scripts/make_table.py"

rule dirichlet_2d:
    output: "results/ch4/dirichlet_2d.nc"
    params: module="nlsph.ch4.dirichlet2d.experiments", cfg=CH4_2D["dirichlet_2d"], code=CODE_CH4_2D
    log: "results/logs/dirichlet_2d.log"
    benchmark: "results/benchmarks/dirichlet_2d.tsv"
    script: "../scripts/run_experiment.py"

rule table_dirichlet_2d:
    input: rules.dirichlet_2d.output
    output: **table_outputs("dirichlet_2d")
    params: module="nlsph.ch4.dirichlet2d.experiments", function="rate_table",
            title="§4.2.1: max error against delta (expected: thesis Prop. 12 and §4.2.1)", code=CODE_CH4_2D + CODE_CH4_2D_TABLE
    script: "../scripts/make_table.py"

rule benchmark_ch4_2d:
    input: rules.dirichlet_2d.output
    output: "results/benchmarks/ch4_2d.csv"
    params: module="nlsph.ch4.dirichlet2d.benchmark", function="write_benchmark", code=code_hash("ch4/dirichlet2d/benchmark.py")
    script: "../scripts/make_summary.py"

rule fig4_2d_table:
    input: rules.dirichlet_2d_table.output
    output: **figure_outputs("fig4_2d_table")
    params: module="nlsph.ch4.dirichlet2d.figures", function="fig4_2d_table", code=CODE_CH4_2D_FIG
    script: "../scripts/make_figure.py"

rule fig4_2d_error:
    input: rules.dirichlet_2d.output
    output: **figure_outputs("fig4_2d_error")
    params: module="nlsph.ch4.dirichlet2d.figures", function="fig4_2d_error", code=CODE_CH4_2D_FIG
    script: "../scripts/make_figure.py"

rule fig4_2d_maps:
    input: rules.dirichlet_2d.output
    output: **figure_outputs("fig4_2d_maps")
    params: module="nlsph.ch4.dirichlet2d.figures", function="fig4_2d_maps", code=CODE_CH4_2D_FIG
    script: "../scripts/make_figure.py"

if CH4_2D:
    ALL_TARGETS.extend([
        *table_outputs("dirichlet_2d_table").values(), *table_outputs("dirichlet_2d").values(),
        *figure_outputs("fig4_2d_table").values(), *figure_outputs("fig4_2d_error").values(),
        *figure_outputs("fig4_2d_maps").values(), "results/benchmarks/ch4_2d.csv",
    ])
