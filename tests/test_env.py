"""The locked environment (requirements.lock, workflow/envs/nlsph.yaml) and what results record.

conda is not needed here: the conda file is checked against the lock it is generated
from, not installed (README, "Locked environment").
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
import tomllib

import pytest

from conftest import REPO, load_config

_spec = importlib.util.spec_from_file_location("lock_script", REPO / "workflow" / "scripts" / "lock.py")
lock = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(lock)

#: recorded in package_versions but not a locked package: the interpreter and the project
NOT_LOCKED = {"python", "nlsph"}


def _pins(spec_list):
    """normalized name -> version of the ``name==version`` entries of a pyproject list."""
    out = {}
    for req in spec_list:
        name, sep, version = req.partition("==")
        if sep:
            out[lock.normalize(name.split("[")[0].strip())] = version.split(";")[0].strip()
    return out


def test_the_lock_pins_every_direct_dependency_at_its_pyproject_version():
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    main = lock.read_lock(lock.LOCK)
    slurm = lock.read_lock(lock.SLURM_LOCK)
    want = _pins(project["dependencies"]) | _pins(project["optional-dependencies"]["dev"])
    assert want and {k: main.get(k) for k in want} == want
    want_slurm = _pins(project["optional-dependencies"]["slurm"])
    assert {k: slurm.get(k) for k in want_slurm} == want_slurm
    # the cluster's lock is the local one plus the plugin: no package at another version
    assert {k: slurm[k] for k in main} == main


def test_every_pin_of_the_lock_has_hashes():
    """Each ``name==version \\`` line is followed by its files' SHA-256 (pip --require-hashes)."""
    for path in (lock.LOCK, lock.SLURM_LOCK):
        lines = path.read_text().splitlines()
        pins = [i for i, line in enumerate(lines) if lock._PIN.match(line.strip())]
        assert len(pins) > 50
        for i in pins:
            assert lines[i + 1].strip().startswith("--hash=sha256:"), lines[i]


def test_the_conda_environment_has_the_versions_of_the_lock():
    python, pins = lock.read_conda_yaml(lock.CONDA_ENV)
    assert python == lock.PYTHON
    linux = {"python_version": "3.11", "python_full_version": lock.PYTHON, "sys_platform": "linux",
             "platform_system": "Linux", "platform_machine": "x86_64"}
    assert pins == lock.read_lock(lock.LOCK, linux)
    assert lock.main(["--check"]) == 0           # and it is byte for byte what `make lock` writes


def test_this_environment_is_the_lock():
    """The .venv running the tests was installed from the lock (make env)."""
    import importlib.metadata as md

    pins = lock.read_lock(lock.LOCK)
    got = {}
    for dist in md.distributions():
        name = lock.normalize(dist.metadata["Name"])
        if name in pins:
            got[name] = dist.version
    assert got == pins


def _versions(path) -> dict[str, str]:
    import netCDF4

    with netCDF4.Dataset(path) as nc:
        return json.loads(nc.getncattr("package_versions"))


def _against_lock(recorded: dict[str, str]) -> dict[str, tuple]:
    pins = lock.read_lock(lock.LOCK)
    out = {}
    for name, version in recorded.items():
        key = lock.normalize(name)
        if key in NOT_LOCKED:
            continue
        if pins.get(key) != version:
            out[name] = (version, pins.get(key))
    return out


def test_a_fresh_job_records_the_versions_of_the_lock(tmp_path):
    """A job run in a new process (as Snakemake runs it) records in its file's
    package_versions exactly the lock's versions, and the archive's Python."""
    from nlsph.pipeline.registry import assign_stamps, plan

    jobs = plan(load_config("quick.yaml"))
    assign_stamps(jobs)
    spec = dict(next(j for j in jobs if j.rule == "stokes_steady").spec)
    spec["outputs"] = {"nc": str(tmp_path / "stokes_steady.nc")}
    spec["stamp_file"] = str(tmp_path / "stokes_steady.json")
    env = {k: v for k, v in os.environ.items() if not k.startswith("NLSPH_")}
    env |= {"PYTHONPATH": str(REPO / "src"), "NLSPH_JOBSERVER": "0",
            "NLSPH_CACHE_DIR": str(tmp_path / "cache"), "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    out = subprocess.run([sys.executable, "-m", "nlsph.pipeline.jobs", json.dumps(spec)], cwd=tmp_path,
                         env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    recorded = _versions(tmp_path / "stokes_steady.nc")
    assert {"numpy", "xarray", "netCDF4", "cftime", "setuptools"} <= set(recorded)
    assert _against_lock(recorded) == {}
    assert recorded["python"] == lock.PYTHON


def test_the_archive_was_computed_with_the_versions_of_the_lock():
    files = sorted(REPO.glob("results/*/*.nc")) + sorted(REPO.glob("results/*/levels/*/*.nc"))
    if not files:
        pytest.skip("no archive in this checkout")
    bad = {}
    for f in files:
        recorded = _versions(f)
        diff = _against_lock(recorded)
        if recorded.get("python") != lock.PYTHON:
            diff["python"] = (recorded.get("python"), lock.PYTHON)
        if diff:
            bad[str(f.relative_to(REPO))] = diff
    assert bad == {}


STUB_CONDA = """#!/bin/sh
# a stand-in for conda answering the checks of Snakemake's dry run; it installs nothing
case "$*" in
  "info --json") echo '{"conda_prefix": "%(prefix)s", "platform": "linux-64"}';;
  "--version") echo "conda 25.1.1";;
  "config --get channel_priority --json") echo '{"get": {"channel_priority": "strict"}}';;
  *) echo "stub conda: $*" >&2; exit 1;;
esac
"""


def test_conda_deployment_runs_every_job_in_the_locked_environment(tmp_path):
    """`--software-deployment-method conda` (dry run; conda is not installed here, a stub
    answers Snakemake's checks): the job is planned in workflow/envs/nlsph.yaml and runs
    that environment's `python`, not this interpreter and not the job server."""
    from conftest import snakemake

    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    (bin_dir / "conda").write_text(STUB_CONDA % {"prefix": tmp_path})
    (bin_dir / "conda").chmod(0o755)
    env_path = os.environ["PATH"]
    os.environ["PATH"] = f"{bin_dir}:{env_path}"
    try:
        out = snakemake("-n", "-p", "--software-deployment-method", "conda", "--configfile",
                        REPO / "config" / "quick.yaml", "--directory", tmp_path / "run",
                        "results/ch3/stokes_steady.nc").stdout
    finally:
        os.environ["PATH"] = env_path
    assert f"Conda environment {REPO / 'workflow' / 'envs' / 'nlsph.yaml'} will be created" in out
    command = next(line for line in out.splitlines() if "-m nlsph.pipeline.jobs" in line)
    assert " NLSPH_JOBSERVER=0 python -m nlsph.pipeline.jobs " in command
    assert sys.executable not in command
