# Replication pipeline for H. Lee (2021). `snakemake -j2` regenerates every figure and
# rate table from config/config.yaml; `--configfile FILE` runs FILE instead (the whole
# configuration, e.g. config/quick.yaml); `snakemake -j2 chapter_ch3` builds one chapter;
# `snakemake -j2 --force figures/fig2_3.pdf` rebuilds one figure (its job alone).
# The rules are generated from the registries in src/nlsph/<chapter>/registry.py.
import os
import sys
from pathlib import Path

from snakemake.utils import min_version

min_version("9.0")

REPO = Path(workflow.basedir)
# this checkout's sources, for the parse and (PYTHONPATH in common.smk) for every job
sys.path.insert(0, str(REPO / "src"))


# `snakemake --report`: runs nothing; only it reads the captions' verdicts (common.smk)
REPORT = any(a == "--report" or a.startswith("--report=") for a in sys.argv)
if workflow.is_main_process:
    # Snakemake's run records (job start and end times) live in .snakemake/, which a
    # clone does not have: the report then warns once per output file (about 360
    # lines), and a dry run lists ~140 rules "with missing metadata" that freshness never
    # reads (it comes from the stamps). One line says each instead.
    from nlsph.pipeline.runner.patches import quiet_missing_metadata

    quiet_missing_metadata()

# The job server (below) imports its libraries while the workflow is parsed; it is put
# to work only if the run turns out to be local (onstart), and exits otherwise.
if (
    workflow.is_main_process
    and os.environ.get("NLSPH_JOBSERVER") != "0"
    and not REPORT
    and not {"-n", "--dry-run", "--dryrun", "--lint"} & set(sys.argv)
):
    from nlsph.pipeline.runner import server as jobserver

    jobserver.spawn(
        os.getcwd(), str(REPO / "src"), ".snakemake/log/nlsph-jobserver.log"
    )


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"


rule all:
    """Every archived file of the configuration: results (levels included), tables, figures, summaries and their stamps."""
    default_target: True
    input:
        [t for block in TARGETS for t in TARGETS[block]],


for _block, _targets in TARGETS.items():

    rule:
        name:
            f"chapter_{_block}"
        input:
            _targets,

    workflow.get_rule(f"chapter_{_block}").docstring = (
        f"Every archived file of the config block {_block}"
    )


# Local runs hand each job to a warm process that forks it (nlsph.pipeline.runner.server): the same
# code, without ~1 s of interpreter and library start-up per job. NLSPH_JOBSERVER=0
# turns it off; cluster executors never use it.
onstart:
    from nlsph.pipeline.runner import server as jobserver

    if (
        workflow.executor_plugin.name == "local"
        and os.environ.get(jobserver.ENV) != "0"
    ):
        _sock = jobserver.start(
            os.getcwd(), str(REPO / "src"), ".snakemake/log/nlsph-jobserver.log"
        )
        if _sock:
            os.environ[jobserver.ENV] = _sock
    else:
        jobserver.discard()


onsuccess:
    from nlsph.pipeline.runner import server as jobserver

    jobserver.stop(os.environ.get(jobserver.ENV))
    if RUNS_JOBS:  # the backup follows what this run wrote (nlsph.pipeline.safety)
        safety.back_up(JOBS)
        safety.unregister_run()


onerror:
    from nlsph.pipeline.runner import server as jobserver

    jobserver.stop(os.environ.get(jobserver.ENV))
    if RUNS_JOBS:  # the backup follows what this run wrote (nlsph.pipeline.safety)
        safety.back_up(JOBS)
        safety.unregister_run()
