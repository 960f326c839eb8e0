"""Interrupt safety (nlsph.pipeline.safety), end to end on a tiny configuration in a copy
of the workflow whose path holds a space: a deleted result, or a run interrupted by
SIGINT or SIGKILL of Snakemake, of the job server or of one job, is repaired by one plain
run, which ends with the archive of a clean run (the same files, every stamp the same,
nothing left to do) and no traceback in a tracked log.

Slow tier: the clean run takes 20-60 s, each case 5-40 s.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest
import yaml

from conftest import REPO, SNAKEMAKE, planned_jobs

pytestmark = pytest.mark.slow

TINY = {
    "ch3": {
        "stokes_steady": {"kernel": "constant", "delta": [0.1, 0.05], "n_angle_over_pi": [0.0], "N": 8},
        "benchmark_ch3": {"K": 8, "n_count": 4, "deltas": [0.4], "repeats": 1},
    },
    "ch4_2d": {
        "dirichlet_2d": {"deltas": [0.2, 0.1, 0.05], "h_ratio": 4, "methods": ["proposed", "morris"],
                         "map_delta": 0.1},
    },
}
#: the longest job of TINY: the one interrupted
TARGET_LOG = "results/benchmarks/logs/dirichlet_2d/proposed-0.05.log"
TARGET_STAMP = "results/stamps/dirichlet_2d_level/proposed-0.05.json"
#: one file of each kind of job, with its stamp
KINDS = {
    "experiment": ("results/ch3/stokes_steady.nc", "results/stamps/stokes_steady.json"),
    "level": ("results/ch4/levels/dirichlet_2d/morris-0.1.nc", "results/stamps/dirichlet_2d_level/morris-0.1.json"),
    "merge": ("results/ch4/dirichlet_2d.nc", "results/stamps/dirichlet_2d.json"),
    "table": ("results/tables/dirichlet_2d.csv", "results/stamps/table_dirichlet_2d.json"),
    "figure": ("figures/fig4_2d_error.png", "results/stamps/fig4_2d_error.json"),
}


def sm(root, *args, check=True, timeout=300):
    cmd = [str(SNAKEMAKE), "-s", str(root / "Snakefile"), "--configfile", "config/tiny.yaml", *map(str, args)]
    out = subprocess.run(cmd, cwd=root, capture_output=True, text=True, timeout=timeout)
    if check and out.returncode != 0:
        raise AssertionError(f"{cmd} failed:\n{out.stdout}\n{out.stderr}")
    return out


def archive(root) -> dict[str, str]:
    """Every archived file -> its stamp value (stamps) or "" (other files)."""
    out = {}
    for top in ("results", "figures"):
        for p in sorted((root / top).rglob("*")):
            if p.is_file():
                rel = str(p.relative_to(root))
                out[rel] = json.loads(p.read_text())["stamp"] if rel.startswith("results/stamps/") else ""
    return out


def _procs_in(root) -> list[int]:
    """Processes whose working directory is ``root`` (jobs, servers, Snakemake)."""
    pids = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                if os.readlink(d / "cwd") == str(root):
                    pids.append(int(d.name))
            except OSError:
                pass
    return pids


def _cmdline(pid) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


def _ppid(pid) -> int:
    try:
        return int(Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[1])
    except (OSError, IndexError, ValueError):
        return 0


def _wait_quiet(root, timeout=60.0):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if not [p for p in _procs_in(root) if Path(f"/proc/{p}/stat").exists()
                and Path(f"/proc/{p}/stat").read_text().rpartition(")")[2].split()[0] != "Z"]:
            return
        time.sleep(0.2)
    pytest.fail(f"processes still running in {root}: {[_cmdline(p) for p in _procs_in(root)]}")


@pytest.fixture(scope="module")
def clean(tmp_path_factory):
    """A copy of the workflow under a path with a space, run once: (root, its archive)."""
    root = tmp_path_factory.mktemp("interrupts") / "a checkout"
    root.mkdir()
    for part in ("Snakefile", "workflow", "config", "src", "profiles", "pyproject.toml"):
        src = REPO / part
        if src.is_dir():
            shutil.copytree(src, root / part, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy(src, root / part)
    (root / "config/tiny.yaml").write_text(yaml.safe_dump(TINY))
    for args in (["init", "-q"], ["add", "-A"], ["-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "copy"]):
        subprocess.run(["git", *args], cwd=root, check=True, capture_output=True)
    sm(root, "-j2")
    return root, archive(root)


def assert_clean(root, reference, plain_run=None):
    if plain_run is not None:
        text = plain_run.stdout + plain_run.stderr
        assert "Nothing to be done" in text, "\n".join(
            line for line in text.splitlines() if line.startswith(("rule ", "    reason", "nlsph")))
    assert planned_jobs(sm(root, "-n").stdout) == {}
    assert archive(root) == reference
    for log in (root / "results/benchmarks/logs").rglob("*.log"):
        text = log.read_text()
        assert "Traceback" not in text and "KeyboardInterrupt" not in text, log


def test_the_clean_run_works_in_a_path_with_a_space(clean):
    root, reference = clean
    assert " " in str(root)
    assert TARGET_STAMP in reference and all(f in reference for pair in KINDS.values() for f in pair)
    assert planned_jobs(sm(root, "-n").stdout) == {}
    # a dry run of an up-to-date tree changes no file, not even a date
    dates = {p: p.stat().st_mtime_ns for top in ("results", "figures") for p in (root / top).rglob("*")}
    assert planned_jobs(sm(root, "-n").stdout) == {}
    assert {p: p.stat().st_mtime_ns for top in ("results", "figures") for p in (root / top).rglob("*")} == dates


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_a_deleted_result_and_stamp_are_restored_by_a_plain_run(clean, kind):
    root, reference = clean
    for f in KINDS[kind]:
        (root / f).unlink()
    out = sm(root, "-n")
    assert "a run restores from .snakemake/nlsph-backup" in out.stderr    # -n: says, changes nothing
    assert not (root / KINDS[kind][0]).exists()
    out = sm(root, "-j2")
    assert "restored" in out.stderr
    assert_clean(root, reference, out)


@pytest.mark.parametrize("kind", ["experiment", "level", "figure"])
def test_a_deleted_result_without_a_backup_is_rebuilt_by_a_plain_run(clean, kind):
    # a fresh clone has no .snakemake: the file is a target of `all`, so its job reruns
    root, reference = clean
    shutil.rmtree(root / ".snakemake/nlsph-backup")
    for f in KINDS[kind]:
        (root / f).unlink()
    assert sm(root, "-n").stdout.count("rule ") >= 2
    sm(root, "-j2")
    assert_clean(root, reference)


def _server_pid(root) -> int:
    for p in _procs_in(root):
        if "nlsph.pipeline.runner.server" in _cmdline(p) and "nlsph.pipeline.runner.server" not in _cmdline(_ppid(p)):
            return p
    pytest.fail("no job server")


def _worker_pid(root) -> int:
    """The process computing the target job: the server's fork whose stderr is its log."""
    server = _server_pid(root)
    for p in _procs_in(root):
        try:
            if _ppid(p) == server and os.readlink(f"/proc/{p}/fd/2") == str(root / TARGET_LOG):
                return p
        except OSError:
            pass
    pytest.fail("the target job is not served")


def _wait_for_target(root, proc, t0, timeout=120.0):
    log = root / TARGET_LOG
    while time.monotonic() - t0 < timeout:
        assert proc.poll() is None, "the run ended before the target job started"
        if (log.exists() and log.stat().st_mtime > time.time() - (time.monotonic() - t0)
                and "start" in log.read_text() and not (root / TARGET_STAMP).exists()):
            return
        time.sleep(0.02)
    pytest.fail("the target job did not start")


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGKILL], ids=["SIGINT", "SIGKILL"])
@pytest.mark.parametrize("whom", ["snakemake", "server", "job"])
def test_an_interrupted_forced_rerun_is_repaired_by_a_plain_run(clean, whom, sig):
    root, reference = clean
    if planned_jobs(sm(root, "-n").stdout):          # an earlier case failed: start clean
        sm(root, "-j2")
    t0 = time.monotonic()
    proc = subprocess.Popen([str(SNAKEMAKE), "-s", str(root / "Snakefile"), "--configfile", "config/tiny.yaml",
                             "-j2", "--forceall"], cwd=root, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, start_new_session=True)
    try:
        _wait_for_target(root, proc, t0)
        if whom == "snakemake":
            if sig == signal.SIGINT:
                os.killpg(proc.pid, signal.SIGINT)             # Ctrl-C: the terminal's process group
            else:
                proc.kill()
        elif whom == "server":
            os.kill(_server_pid(root), sig)
        else:
            os.kill(_worker_pid(root), sig)
        proc.communicate(timeout=180)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    _wait_quiet(root)
    assert proc.returncode != 0
    if whom != "snakemake" or sig != signal.SIGKILL:
        # Snakemake removed what the killed job had (its outputs, its stamp). A SIGKILL of
        # Snakemake alone cleans nothing: its running jobs finish, outputs marked incomplete
        assert not (root / TARGET_STAMP).exists(), "the target job finished before the signal"
    out = sm(root, "-j2")
    assert_clean(root, reference, out)
