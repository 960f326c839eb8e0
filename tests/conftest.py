"""Shared test helpers: repository paths, configs and a Snakemake runner."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "slow: heavy cases (quick-config sizes); excluded by default, run with -m slow")


def load_config(name: str = "quick.yaml") -> dict:
    return yaml.safe_load((REPO / "config" / name).read_text())


@pytest.fixture(scope="session")
def quick_config() -> dict:
    return load_config("quick.yaml")


def snakemake(*args, cwd=REPO, check=True, snakefile=REPO / "Snakefile"):
    """Run snakemake; return the CompletedProcess (stdout and stderr merged)."""
    cmd = [str(SNAKEMAKE), "-s", str(snakefile), *map(str, args)]
    out = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if check and out.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed:\n{out.stdout}\n{out.stderr}")
    return out


def planned_jobs(output: str) -> dict[str, int]:
    """Rule -> job count from the 'Job stats' table of a dry run."""
    jobs, inside = {}, False
    for line in output.splitlines():
        if line.startswith("job ") and "count" in line:
            inside = True
            continue
        if inside:
            m = re.match(r"^(\w+)\s+(\d+)$", line.strip())
            if line.startswith("---"):
                continue
            if not m or m.group(1) == "total":
                break
            jobs[m.group(1)] = int(m.group(2))
    return jobs
