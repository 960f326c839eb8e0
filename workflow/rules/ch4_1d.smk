# Chapter 4 in 1D (issue 4): nonlocal Dirichlet conditions, thesis sections 4.1-4.2.
CH4_1D = chapter_config("ch4_1d", "ch4_1d.schema.yaml", "nlsph.ch4.dirichlet1d.experiments")
CODE_CH4_1D = code_hash("ch4/dirichlet1d", "io.py")
CODE_CH4_1D_TABLE = code_hash("ch4/dirichlet1d", "rates.py")
CODE_CH4_1D_FIG = code_hash("ch4/dirichlet1d", "plotting.py", "nlsph.mplstyle")
CH4_1D_MODULES = {
    "dirichlet_1d": "nlsph.ch4.dirichlet1d.convergence",
    "dirichlet_1d_hypotheses": "nlsph.ch4.dirichlet1d.hypotheses",
    "dirichlet_1d_truncation": "nlsph.ch4.dirichlet1d.truncation",
}


rule dirichlet_1d:
    output: "results/ch4/dirichlet_1d.nc"
    params: module=CH4_1D_MODULES["dirichlet_1d"], cfg=CH4_1D.get("dirichlet_1d", {}), code=CODE_CH4_1D
    log: "results/logs/dirichlet_1d.log"
    benchmark: "results/benchmarks/dirichlet_1d.tsv"
    script: "../scripts/run_experiment.py"


rule dirichlet_1d_hypotheses:
    output: "results/ch4/dirichlet_1d_hypotheses.nc"
    params: module=CH4_1D_MODULES["dirichlet_1d_hypotheses"], cfg=CH4_1D.get("dirichlet_1d_hypotheses", {}), code=CODE_CH4_1D
    log: "results/logs/dirichlet_1d_hypotheses.log"
    benchmark: "results/benchmarks/dirichlet_1d_hypotheses.tsv"
    script: "../scripts/run_experiment.py"


rule dirichlet_1d_truncation:
    output: "results/ch4/dirichlet_1d_truncation.nc"
    params: module=CH4_1D_MODULES["dirichlet_1d_truncation"], cfg=CH4_1D.get("dirichlet_1d_truncation", {}), code=CODE_CH4_1D
    log: "results/logs/dirichlet_1d_truncation.log"
    benchmark: "results/benchmarks/dirichlet_1d_truncation.tsv"
    script: "../scripts/run_experiment.py"


rule table_dirichlet_1d:
    input: rules.dirichlet_1d.output
    output: **table_outputs("dirichlet_1d")
    params: module="nlsph.ch4.dirichlet1d.tables", function="rate_table",
            title="Chapter 4, 1D: ||u_delta - u||_inf against delta (Props 9-11), discretization errors", code=CODE_CH4_1D_TABLE
    script: "../scripts/make_table.py"


rule table_dirichlet_1d_hypotheses:
    input: rules.dirichlet_1d_hypotheses.output
    output: **table_outputs("dirichlet_1d_hypotheses")
    params: module="nlsph.ch4.dirichlet1d.tables", function="hypotheses_table",
            title="Chapter 4, 1D: (A2), (A3), (A2s), comparison principle, Prop 8 on the discrete operators", code=CODE_CH4_1D_TABLE
    script: "../scripts/make_table.py"


rule table_dirichlet_1d_truncation:
    input: rules.dirichlet_1d_truncation.output
    output: **table_outputs("dirichlet_1d_truncation")
    params: module="nlsph.ch4.dirichlet1d.tables", function="truncation_table",
            title="Chapter 4, 1D: truncation error (Lemma 20), bulk and layer", code=CODE_CH4_1D_TABLE
    script: "../scripts/make_table.py"


rule fig4_error:
    input: rules.dirichlet_1d.output
    output: **figure_outputs("fig4_error")
    params: module="nlsph.ch4.dirichlet1d.figures", function="fig4_error", code=CODE_CH4_1D_FIG
    script: "../scripts/make_figure.py"


rule fig4_profile:
    input: rules.dirichlet_1d.output
    output: **figure_outputs("fig4_profile")
    params: module="nlsph.ch4.dirichlet1d.figures", function="fig4_profile", code=CODE_CH4_1D_FIG
    script: "../scripts/make_figure.py"


rule fig4_truncation:
    input: rules.dirichlet_1d_truncation.output
    output: **figure_outputs("fig4_truncation")
    params: module="nlsph.ch4.dirichlet1d.figures", function="fig4_truncation", code=CODE_CH4_1D_FIG
    script: "../scripts/make_figure.py"


rule fig4_stability:
    input: rules.dirichlet_1d_hypotheses.output
    output: **figure_outputs("fig4_stability")
    params: module="nlsph.ch4.dirichlet1d.figures", function="fig4_stability", code=CODE_CH4_1D_FIG
    script: "../scripts/make_figure.py"


ALL_TARGETS.extend([
    *table_outputs("dirichlet_1d").values(),
    *table_outputs("dirichlet_1d_hypotheses").values(),
    *table_outputs("dirichlet_1d_truncation").values(),
    *figure_outputs("fig4_error").values(),
    *figure_outputs("fig4_profile").values(),
    *figure_outputs("fig4_truncation").values(),
    *figure_outputs("fig4_stability").values(),
])
