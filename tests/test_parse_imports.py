"""The parse of the workflow imports no numerical library that it does not need.

Every Snakemake invocation, and every job step of a cluster run, parses the Snakefile:
``workflow/rules/common.smk`` imports the registries and, for each configured
experiment, its module (``check``, ``estimate``, ``levels``). Those modules import
numba-compiled code, scipy, xarray and pandas inside the functions that run in the job
(nlsph.pipeline.registry); one of them imported at module level would cost every parse 0.1-0.3 s.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
NOT_AT_PARSE = ("numba", "scipy", "xarray", "pandas", "matplotlib")

# What common.smk imports and calls when the workflow is parsed, short of reconcile (which
# dates files) and the captions' table summaries (read with pandas, in `--report` runs only).
PARSE = """
import json, sys
sys.path.insert(0, {src!r})
from pathlib import Path

from nlsph.pipeline.config import check_resources, load_config, validate_config
from nlsph.pipeline.freshness import reconcile  # noqa: F401
from nlsph.pipeline.io import remove_stale_tmp  # noqa: F401
from nlsph.pipeline.registry import assign_stamps, chapters, plan
from nlsph.publish.report import claims_summary, rst_text, table_summary  # noqa: F401
from nlsph.pipeline.runner.patches import limit_reevaluation_timers  # noqa: F401

repo = Path({repo!r})
cfg = load_config([{config!r}], {{}}, repo / "config" / "config.yaml")
limits = validate_config(cfg, chapters(), repo / "workflow" / "schemas")
jobs = plan(cfg)
assign_stamps(jobs)
check_resources(jobs, limits)
print(json.dumps(sorted({{m.partition(".")[0] for m in sys.modules}} & set({lazy!r}))))
"""


@pytest.mark.parametrize("config", ["config.yaml", "quick.yaml", "sweep.yaml"])
def test_parse_imports_no_numerical_library(config):
    code = PARSE.format(src=str(REPO / "src"), repo=str(REPO), config=str(REPO / "config" / config),
                        lazy=NOT_AT_PARSE)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout) == [], "imported while parsing; import it inside the function that uses it"
