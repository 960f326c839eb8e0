# The pipeline's rules, generated from the chapters' registries (nlsph.<chapter>.registry).
# Every job runs `python -m nlsph.pipeline.jobs '<spec>'`; see nlsph.pipeline.registry for the job kinds.
import json
import re
import shlex
import sys
from collections import defaultdict

from nlsph.pipeline.config import check_resources, load_config, validate_config
from nlsph.pipeline.freshness import reconcile
from nlsph.pipeline.io import remove_stale_tmp
from nlsph.pipeline.runner.client import HUGEPAGE_DEFAULT, HUGEPAGE_VAR, THREAD_VARS
from nlsph.pipeline.registry import assign_stamps, chapters, plan
from nlsph.publish.report import claims_summary, rst_text, table_summary
from nlsph.pipeline.runner.patches import limit_reevaluation_timers
from snakemake_interface_executor_plugins.settings import DeploymentMethod
from nlsph.pipeline import safety

SCHEMAS = REPO / "workflow" / "schemas"
CHAPTERS = chapters()

# the whole configuration: --configfile if given (no fallback to the paper file)
_cfg = load_config(
    workflow.overwrite_configfiles,
    workflow.config_settings.config,
    REPO / "config" / "config.yaml",
)
config.clear()
config.update(_cfg)
LIMITS = validate_config(config, CHAPTERS, SCHEMAS)

JOBS = plan(config)
assign_stamps(JOBS)
check_resources(JOBS, LIMITS)
# a run that executes jobs (not -n, --list-rules, --report, ...; a cluster job step is none)
RUNS_JOBS = workflow.is_main_process and safety.runs_jobs(sys.argv)
if workflow.is_main_process:
    # at most one pending scheduler re-evaluation (Snakemake 9.27.1; nlsph.pipeline.runner.patches)
    limit_reevaluation_timers()
    for _root in ("results", "figures"):
        remove_stale_tmp(_root)
    # interrupt safety (nlsph.pipeline.safety): what a killed or failed job's outputs were
    # comes back from the backup before freshness is decided; a dry run only says so
    if RUNS_JOBS:
        safety.clear_stale_locks()
        safety.register_run()
        safety.restore(JOBS)
    else:
        _n = len(safety.missing_with_backup(JOBS))
        if _n:
            safety.warn(
                f"{_n} job(s) miss outputs that a run restores from .snakemake/nlsph-backup/ "
                "(the dry run plans them as missing)"
            )
    FRESHNESS = reconcile(JOBS)
    if RUNS_JOBS:
        safety.unmark_fresh(JOBS, FRESHNESS["fresh"])
        safety.back_up(JOBS)

# jobs use the threads their rule declares, no more (BLAS, numba)
THREAD_ENV = " ".join(f"{v}={{threads}}" for v in THREAD_VARS)
# and NumPy's hugepage advice off unless the environment sets it (nlsph.pipeline.runner.client)
HUGEPAGE_ENV = f"{HUGEPAGE_VAR}=${{{{{HUGEPAGE_VAR}:-{HUGEPAGE_DEFAULT}}}}}"


# paths quoted for the shell (a checkout path may hold spaces) and braces doubled for
# Snakemake's formatting of the command
def _shell_path(p):
    return shlex.quote(str(p)).replace("{", "{{").replace("}", "}}")


# `--software-deployment-method conda`: every job runs in the conda environment
# CONDA_ENV (the versions of requirements.lock; workflow/scripts/lock.py) with its own
# `python`, and not in the job server, which is this run's interpreter.
CONDA_ENV = str(REPO / "workflow" / "envs" / "nlsph.yaml")
_deploy = getattr(workflow, "deployment_settings", None)
USE_CONDA = _deploy is not None and DeploymentMethod.CONDA in _deploy.deployment_method
PYTHON = "NLSPH_JOBSERVER=0 python" if USE_CONDA else _shell_path(sys.executable)
# numba's cache: one per user unless NUMBA_CACHE_DIR says otherwise, shared by every
# checkout (nlsph.pipeline.runner.numbacache keys it by the package path and the source's
# hash, not by the checkout's absolute path), so a fresh clone on the same CPU loads the
# kernels a previous checkout compiled instead of compiling them again
NUMBA_ENV = "NUMBA_CACHE_DIR=${{NUMBA_CACHE_DIR:-${{XDG_CACHE_HOME:-${{HOME:-/tmp}}/.cache}}/nlsph/numba}}"
RUN = (
    f"{THREAD_ENV} {HUGEPAGE_ENV} {NUMBA_ENV} PYTHONPATH={_shell_path(REPO / 'src')} "
    f"{PYTHON} -m nlsph.pipeline.jobs"
)


def level_pattern(path, level):
    """The wildcard pattern of a level job's path (its level id replaced by {level})."""
    return "{level}".join(path.rsplit(level, 1))


def _spec(by_level):
    return lambda wc: json.dumps(by_level[wc.level].spec)


# The scheduler enforces `runtime` as the job's time limit (SLURM: sbatch -t, minutes),
# and there a job's wall time includes its start-up (the jobstep's Snakemake parse,
# imports, numba JIT: 20-80 s on a loaded 2-core node), which the registries'
# estimates (the computation; nlsph.pipeline.config.check_resources) leave out. A 1-minute
# estimate made work_precision_ch4_2d end in TIMEOUT under `make test-slurm`.
RUNTIME_MIN = 10


def time_limit(estimate):
    return max(RUNTIME_MIN, estimate)


def _res(by_level, key):
    return lambda wc: by_level[wc.level].resources.get(key, 1)


def _runtime(by_level):
    return lambda wc: time_limit(by_level[wc.level].resources.get("runtime", 1))


CAPTION = REPO / "workflow" / "report" / "caption.rst"


def outputs(job):
    """The job's outputs; figures (PNG) and tables (HTML) flagged for the report."""
    outs = dict(job.outputs)
    key = {
        "figure": "png",
        "table": "html",
        "summary": "html" if "html" in outs else None,
    }.get(job.role)
    if key:
        outs[key] = report(
            outs[key],
            caption=str(CAPTION),
            category=job.category,
            subcategory=job.subcategory,
            labels={"kind": job.role, "name": job.rule.removeprefix("table_")},
        )
    return outs


# Only `snakemake --report` (REPORT, Snakefile) shows captions. Their verdicts read the
# rate tables with pandas, 0.4 s of every parse, so other runs carry the thesis' caption
# alone: captions are params, which are no rerun trigger (profiles/default), and no job
# reads them.


def caption(job):
    """The caption: what the thesis claims, then (in a report) the claims of the ledger
    these tables test with their outcomes (results/claims.csv), and the orders read
    from the rate tables."""
    tables = job.caption_tables if REPORT else []
    parts = [job.caption, claims_summary(tables)] + [table_summary(t) for t in tables]
    return rst_text(" ".join(p for p in parts if p))


# The greedy scheduler ranks ready jobs by (priority, input size). Ranked by size, the
# chapter-3 experiments (few source files) ran last, and after them benchmark_ch3's 3-s
# symbol benchmark ran alone at the end of the run, one core idle: a chapter's summary
# and the experiments it reads go first.
FIRST = {
    p
    for j in JOBS
    if j.role == "summary" and j.block != "global"
    for p in (*j.inputs, *j.outputs.values())
}


def priority(job):
    return 1 if FIRST.intersection(job.outputs.values()) else 0


# `snakemake --list-rules` describes each rule by what it makes (the experiment module's summary
# line, the table's title, the figure's caption, from the registries; or the summary's files)
def _first_line(text):
    text = " ".join((text or "").strip().split("\n\n")[0].split())
    return text if len(text) <= 160 else text[:157] + "..."


def rule_description(job):
    outs = ", ".join(job.outputs.values())
    if job.role in ("run", "level", "merge"):
        doc = (
            _first_line(sys.modules[job.spec["module"]].__doc__)
            or f"experiment {job.spec['experiment']}"
        )
        if job.role == "level":
            return f"one level of {job.spec['experiment']} (-> {level_pattern(job.outputs['nc'], job.level)}): {doc}"
        return f"{doc} (-> {outs}" + (
            ", from its levels)" if job.role == "merge" else ")"
        )
    what = _first_line(job.caption) or f"writes {outs}"
    return f"{what} (-> {outs})" if job.caption else what


RULES = defaultdict(list)
for _job in JOBS:
    RULES[_job.rule].append(_job)
TARGETS = defaultdict(list)  # chapter block -> final outputs

for _rule, _jobs in RULES.items():
    _j = _jobs[0]
    # every archived file is a product of its own (results, levels, tables, figures and
    # their stamps): none is a mere intermediate that Snakemake would not rebuild if missing
    for _jj in _jobs:
        TARGETS[_jj.block].extend([*_jj.outputs.values(), _jj.stamp_file])
    if _j.level is None:

        rule:
            name:
                _rule
            input:
                _j.inputs + _j.sources,
            output:
                **outputs(_j),
                stamp=_j.stamp_file,
            log:
                _j.log,
            benchmark:
                _j.benchmark
            priority: priority(_j)
            conda:
                CONDA_ENV
            threads: _j.threads
            resources:
                mem_mb=_j.resources.get("mem_mb", 1000),
                runtime=time_limit(_j.resources.get("runtime", 10)),
            params:
                job=json.dumps(_j.spec),
                caption=caption(_j),
            shell:
                RUN + " {params.job:q} 2> {log}"

    else:
        _by = {j.level: j for j in _jobs}

        rule:
            name:
                _rule
            input:
                _j.sources,
            output:
                **{k: level_pattern(v, _j.level) for k, v in _j.outputs.items()},
                stamp=level_pattern(_j.stamp_file, _j.level),
            log:
                level_pattern(_j.log, _j.level),
            benchmark:
                level_pattern(_j.benchmark, _j.level)
            wildcard_constraints:
                level="|".join(re.escape(k) for k in _by),
            conda:
                CONDA_ENV
            threads: _j.threads
            resources:
                mem_mb=_res(_by, "mem_mb"),
                runtime=_runtime(_by),
            params:
                job=_spec(_by),
            shell:
                RUN + " {params.job:q} 2> {log}"


for _rule, _jobs in RULES.items():
    workflow.get_rule(_rule).docstring = rule_description(_jobs[0])
