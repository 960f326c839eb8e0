# Replication pipeline for H. Lee (2021). `snakemake -j2` regenerates every figure
# and rate table from config/config.yaml; `--configfile config/quick.yaml` runs the
# small sizes used by the tests.
from pathlib import Path

REPO = Path(workflow.basedir)

configfile: str(REPO / "config" / "config.yaml")

include: "workflow/rules/common.smk"
include: "workflow/rules/ch2.smk"
include: "workflow/rules/ch4_1d.smk"
include: "workflow/rules/ch4_2d.smk"


rule all:
    input:
        ALL_TARGETS,
    default_target: True
