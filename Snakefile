# Replication pipeline for H. Lee (2021). `snakemake -j2` regenerates every figure
# and rate table from config/config.yaml; `--configfile config/quick.yaml` runs the
# small sizes used by the tests. `snakemake -j2 chapter_ch3` builds one chapter.
from pathlib import Path

REPO = Path(workflow.basedir)

configfile: str(REPO / "config" / "config.yaml")

include: "workflow/rules/common.smk"

CHAPTER_TARGETS = {}
_n = len(ALL_TARGETS)
include: "workflow/rules/ch2.smk"
CHAPTER_TARGETS["ch2"], _n = ALL_TARGETS[_n:], len(ALL_TARGETS)
include: "workflow/rules/ch3.smk"
CHAPTER_TARGETS["ch3"], _n = ALL_TARGETS[_n:], len(ALL_TARGETS)
include: "workflow/rules/ch4_1d.smk"
CHAPTER_TARGETS["ch4_1d"], _n = ALL_TARGETS[_n:], len(ALL_TARGETS)
include: "workflow/rules/ch4_2d.smk"
CHAPTER_TARGETS["ch4_2d"], _n = ALL_TARGETS[_n:], len(ALL_TARGETS)


rule all:
    input:
        ALL_TARGETS,
    default_target: True


for _chapter, _targets in CHAPTER_TARGETS.items():

    rule:
        name: f"chapter_{_chapter}"
        input: _targets
