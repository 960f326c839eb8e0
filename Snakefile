# Replication pipeline for H. Lee (2021). `snakemake -j2` regenerates every figure and
# rate table from config/config.yaml; `--configfile FILE` runs FILE instead (the whole
# configuration, e.g. config/quick.yaml); `snakemake -j2 chapter_ch3` builds one chapter.
# The rules are generated from the registries in src/nlsph/<chapter>/registry.py.
import sys
from pathlib import Path

from snakemake.utils import min_version

min_version("9.0")

REPO = Path(workflow.basedir)
# this checkout's sources, for the parse and (PYTHONPATH in common.smk) for every job
sys.path.insert(0, str(REPO / "src"))


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"


rule all:
    default_target: True
    input:
        [t for block in TARGETS for t in TARGETS[block]],


for _block, _targets in TARGETS.items():

    rule:
        name:
            f"chapter_{_block}"
        input:
            _targets,
