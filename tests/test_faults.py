"""Faults and bad input: a configuration refused with its file, line, key and rule before
any work; a read-only tree that can still be checked; a dry run that changes nothing; a
full disk that says so; a Snakemake that differs from the tested one."""

from __future__ import annotations

import copy
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from conftest import REPO, load_config, planned_jobs, snakemake
from nlsph.pipeline import config as cfgmod, freshness, safety
from nlsph.pipeline.config import ConfigError, read_config_file, validate_config
from nlsph.pipeline.registry import Job, chapters
from nlsph.pipeline.runner import patches

SCHEMAS = REPO / "workflow" / "schemas"


# ----------------------------------------------------------------------------- config
@pytest.mark.parametrize("block,rule,key,edit", [
    ("ch2", "model1_fixed", "N", lambda c: c.__setitem__("N", [320, 640, 640])),
    ("ch2", "stress_disorder", "N", lambda c: c.__setitem__("N", [80, 80, 160])),
    ("ch4_2d", "dirichlet_2d_table", "deltas", lambda c: c.__setitem__("deltas", [0.1, 0.05, 0.1])),
    ("ch4_1d", "dirichlet_particles_1d", "path_deltas", lambda c: c.__setitem__("path_deltas", [0.2, 0.2])),
    ("ch4_1d", "dirichlet_particles_1d", "fixed[0].deltas",
     lambda c: c["fixed"][0].__setitem__("deltas", [0.2, 0.1, 0.2])),
    ("ch3", "stokes_steady", "delta", lambda c: c.__setitem__("delta", [0.1, 0.05, 0.05])),
])
def test_duplicate_levels_are_refused_naming_key_and_rule(block, rule, key, edit):
    cfg = copy.deepcopy(load_config())
    edit(cfg[block][rule])
    with pytest.raises(ConfigError) as err:
        validate_config(cfg, chapters(), SCHEMAS)
    msg = str(err.value)
    assert f"config key {block}.{rule}.{key}:" in msg and "appears twice" in msg and f"(rule {rule})" in msg


def test_the_shipped_configurations_have_no_duplicates():
    for name in ("config.yaml", "quick.yaml"):
        assert cfgmod.duplicates(load_config(name)) == []


def test_config_size_is_bounded_before_parsing(tmp_path, monkeypatch):
    big = tmp_path / "big.yaml"
    big.write_text("ch3: [" + ",".join(["1"] * 600_000) + "]\n")          # 1.2 MB
    monkeypatch.setattr(yaml, "compose", lambda *a, **k: pytest.fail("parsed"))
    monkeypatch.setattr(yaml, "load", lambda *a, **k: pytest.fail("parsed"))
    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match=r"big.yaml: 1200007 bytes; a configuration larger than 1 MB is refused before parsing"):
        read_config_file(big)
    assert time.perf_counter() - t0 < 1.0


def test_a_yaml_bomb_is_refused_quickly(tmp_path):
    text = "a0: &a0 [" + ",".join(["1"] * 9) + "]\n"
    for i in range(1, 9):
        text += f"a{i}: &a{i} [" + ",".join([f"*a{i - 1}"] * 9) + "]\n"
    (tmp_path / "bomb.yaml").write_text(text)
    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match=r"bomb.yaml: expands to \d+ YAML nodes \(aliases included\)"):
        read_config_file(tmp_path / "bomb.yaml")
    assert time.perf_counter() - t0 < 2.0


@pytest.mark.parametrize("content,where,what", [
    (b"ch3:\n  stokes_steady:\n\tkernel: constant\n", "line 3, column 1", "a tab"),
    (b"ch3:\n  stokes_steady: [1, 2\n  x: 1\n", "line 3, column 4", "did not find expected ',' or ']'"),
    (b"ch3:\n  stokes_steady:\n    kernel: \"\xff\xfe\"\n", "line 3, column 14", "not UTF-8 (byte 0xff)"),
])
def test_yaml_errors_name_file_and_line(tmp_path, content, where, what):
    path = tmp_path / "bad.yaml"
    path.write_bytes(content)
    with pytest.raises(ConfigError) as err:
        read_config_file(path)
    msg = str(err.value)
    assert msg.startswith(f"config file {path}, {where}:") and what in msg


def test_the_make_targets_check_a_config_file_before_snakemake(tmp_path):
    # `make figures CONFIG=...` runs this first: Snakemake's own reading of --configfile
    # names neither file nor line
    path = tmp_path / "bad.yaml"
    path.write_bytes(b"ch3:\n\tx: 1\n")
    out = subprocess.run([sys.executable, "-m", "nlsph.pipeline.config", str(path)],
                         capture_output=True, text=True)
    assert out.returncode == 2 and f"config file {path}, line 2, column 1" in out.stderr
    out = subprocess.run([sys.executable, "-m", "nlsph.pipeline.config", str(REPO / "config/quick.yaml")],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


# ----------------------------------------------------------------------------- freshness
def _job(tmp, name, inputs=()):
    out = f"results/x/{name}.nc"
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    Path(out).write_text(name)
    job = Job(rule=name, role="run", block="b", outputs={"nc": out}, inputs=list(inputs),
              log=f"results/benchmarks/logs/{name}.log", benchmark=f"results/benchmarks/{name}.tsv", spec={},
              stamp=f"s-{name}")
    freshness.write_stamp(job.stamp_file, job.stamp, [out])
    return job


def test_a_dry_run_of_an_up_to_date_tree_changes_no_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    a = _job(tmp_path, "a")
    b = _job(tmp_path, "b", inputs=[a.outputs["nc"]])
    first = freshness.reconcile([a, b])
    assert first["fresh"] == ["a", "b"]
    before = {p: os.stat(p).st_mtime_ns for p in map(str, Path("results").rglob("*"))}
    second = freshness.reconcile([a, b])
    assert second["fresh"] == ["a", "b"] and second["redated"] == []
    assert {p: os.stat(p).st_mtime_ns for p in map(str, Path("results").rglob("*"))} == before
    # only a wrong order is put right: the producer newer than its reader
    os.utime(a.outputs["nc"], (time.time() + 100,) * 2)
    third = freshness.reconcile([a, b])
    assert set(third["redated"]) == {b.outputs["nc"], b.stamp_file}


def test_an_unwritable_file_is_named_and_the_check_goes_on(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    a = _job(tmp_path, "a")
    os.utime(a.stamp_file, (1000, 1000))
    os.utime(a.outputs["nc"], (1000, 1000))
    Path("src.py").write_text("")                    # a source newer than the outputs
    a.sources = ["src.py"]
    real = os.utime

    def utime(path, *args, **kw):
        if str(path) == a.stamp_file:
            raise PermissionError(1, "Operation not permitted")
        return real(path, *args, **kw)

    monkeypatch.setattr(os, "utime", utime)
    said = []
    report = freshness.reconcile([a], warn=said.append)
    assert report["fresh"] == ["a"] and report["unwritable"] == [a.stamp_file]
    assert len(said) == 1 and a.stamp_file in said[0] and "Operation not permitted" in said[0]


def _unshare_ok() -> bool:
    if shutil.which("unshare") is None or os.geteuid() != 0:
        return False
    return subprocess.run(["unshare", "-m", "true"], capture_output=True).returncode == 0


def _read_only_dry_run(work, cfg_path):
    cmd = (f"mount --bind {work}/results {work}/results && mount -o remount,ro,bind {work}/results && "
           f"mount --bind {work}/figures {work}/figures && mount -o remount,ro,bind {work}/figures && "
           f"{Path(sys.executable).with_name('snakemake')} -n -s {REPO}/Snakefile --configfile {cfg_path} "
           f"--directory {work}")
    out = subprocess.run(["unshare", "-m", "sh", "-c", cmd], capture_output=True, text=True)
    return out, out.stdout + out.stderr


@pytest.mark.slow
@pytest.mark.skipif(not _unshare_ok(), reason="needs root and unshare (a private mount namespace)")
def test_a_read_only_results_tree_can_be_checked_with_a_dry_run(tmp_path):
    cfg = {"ch3": {"lemma15_kernel": load_config()["ch3"]["lemma15_kernel"],
                   "benchmark_ch3": {"K": 8, "n_count": 4, "deltas": [0.4], "repeats": 1}}}
    cfg_path = tmp_path / "cfg.yaml"
    cfg_path.write_text(yaml.safe_dump(cfg))
    work = tmp_path / "w"
    snakemake("-j2", "--configfile", cfg_path, "--directory", work)
    # up to date: the check says so, and changes nothing
    out, text = _read_only_dry_run(work, cfg_path)
    assert out.returncode == 0 and "Nothing to be done" in text, text
    # one stamp dated before its output: the order cannot be put right on a read-only
    # mount; the parse goes on and names the file (Snakemake then names the outputs it
    # would have to rewrite)
    stamp = work / "results/stamps/lemma15_kernel.json"
    os.utime(stamp, (5000, 5000))
    out, text = _read_only_dry_run(work, cfg_path)
    assert "cannot set the modification time of results/stamps/lemma15_kernel.json (Read-only file system)" in text
    assert "Traceback" not in text and "reconcile" not in text
    assert os.stat(stamp).st_mtime == 5000


ENOSPC_WRITE = r'''
import sys, numpy as np, xarray as xr
from nlsph.pipeline.io import write_netcdf
ds = xr.Dataset({"error": (("x",), np.random.default_rng(0).random(200000), {"long_name": "an error", "units": "1"})},
                coords={"x": ("x", np.arange(200000.0), {"long_name": "position", "units": "1"})})
write_netcdf(ds, sys.argv[1] + "/r.nc", experiment="t", cfg={})
'''


@pytest.mark.slow
@pytest.mark.skipif(not _unshare_ok(), reason="needs root and unshare (a private mount namespace)")
def test_a_full_disk_says_no_space_left_with_the_file(tmp_path):
    small = tmp_path / "small"
    small.mkdir()
    script = tmp_path / "w.py"
    script.write_text(ENOSPC_WRITE)
    cmd = f"mount -t tmpfs -o size=256k tmpfs {small} && {sys.executable} {script} {small}; ls -A {small}"
    out = subprocess.run(["unshare", "-m", "sh", "-c", cmd], capture_output=True, text=True)
    assert f"no space left on device while writing {small}/r.nc" in out.stderr, out.stderr
    assert out.stdout.strip() == ""                  # no partial file, no temporary file


# ----------------------------------------------------------------------------- the run's kind
@pytest.mark.parametrize("argv,runs", [
    (["snakemake", "-j2"], True), (["snakemake", "-j2", "--forceall", "chapter_ch3"], True),
    (["snakemake", "-n"], False), (["snakemake", "-pn"], False), (["snakemake", "--dry-run"], False),
    (["snakemake", "--list-rules"], False), (["snakemake", "--report=r.html"], False),
    (["snakemake", "--unlock"], False), (["snakemake", "-j2", "-p", "-F"], True),
])
def test_only_runs_that_execute_jobs_restore_or_back_up(argv, runs):
    assert safety.runs_jobs(argv) is runs


# ----------------------------------------------------------------------------- Snakemake
def test_the_scheduler_patch_is_for_the_tested_snakemake_only(capsys):
    pinned = [line for line in (REPO / "pyproject.toml").read_text().splitlines() if '"snakemake==' in line]
    assert pinned == [f'    "snakemake=={patches.TESTED_SNAKEMAKE}",']
    # fails when the installed Snakemake is not the one the patch was written against
    assert patches.snakemake_version() == patches.TESTED_SNAKEMAKE
    cls = type("Scheduler", (), {"_schedule_reevalutation": lambda self, delay: None})
    original = cls._schedule_reevalutation
    assert not patches.limit_reevaluation_timers(cls, installed="9.28.0")
    assert cls._schedule_reevalutation is original
    assert "Snakemake 9.28.0 is not the tested 9.27.1" in capsys.readouterr().err
    assert patches.limit_reevaluation_timers(cls)


def _small_config(tmp_path, **blocks):
    quick = load_config()
    cfg = {b: {name: quick[b][name] for name in names} for b, names in blocks.items()}
    path = tmp_path / "small.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


@pytest.mark.slow
def test_every_rule_has_a_description(tmp_path):
    cfg = _small_config(tmp_path, ch2=["model2_fixed"], ch4_2d=["dirichlet_2d"])
    out = snakemake("--list-rules", "--configfile", cfg).stdout
    rules = [line for line in out.splitlines() if line and not line.startswith(("Using ", " "))]
    assert len(rules) > 10
    bare = [r for r in rules if not r.endswith(")") or " (" not in r]
    assert bare == []
    text = "\n".join(rules)
    assert "fig2_3 (Thesis Figure 2.3" in text and "one level of dirichlet_2d" in text


@pytest.mark.slow
def test_the_documented_one_figure_command_rebuilds_that_figure(tmp_path):
    # README: `.venv/bin/snakemake -j2 --force figures/fig2_3.pdf` -- its job alone, even
    # when it is up to date
    assert "snakemake -j2 --force figures/fig2_3.pdf" in (REPO / "README.md").read_text()
    out = snakemake("-n", "--force", "figures/fig2_3.pdf", "--configfile", REPO / "config/quick.yaml",
                    "--directory", tmp_path).stdout
    assert set(planned_jobs(out)) >= {"fig2_3"}
    # in the archive: what a plain request plans (nothing when it is up to date), plus the figure
    plain = planned_jobs(snakemake("-n", "figures/fig2_3.pdf").stdout)
    forced = planned_jobs(snakemake("-n", "--force", "figures/fig2_3.pdf").stdout)
    assert forced == {**plain, "fig2_3": 1}


def test_every_archived_file_is_a_target_of_all(tmp_path):
    # an archived result (a level file, a work-precision result) that goes missing is
    # rebuilt by a plain run: none is a mere intermediate
    from nlsph.pipeline.registry import assign_stamps, plan

    cfg = _small_config(tmp_path, ch4_2d=["dirichlet_particles_2d", "work_precision_ch4_2d"])
    jobs = plan(yaml.safe_load(cfg.read_text()))
    assign_stamps(jobs)
    out = snakemake("-n", "--forceall", "--configfile", cfg, "--directory", tmp_path / "w").stdout
    block = out[out.index("rule all:"):]
    inputs = set(block.split("input: ", 1)[1].split("\n", 1)[0].split(", "))
    expected = {f for j in jobs for f in (*j.outputs.values(), j.stamp_file)}
    assert expected <= inputs
    assert "results/ch4/levels/dirichlet_particles_2d/path-0.4.nc" in inputs
    assert "results/ch4/work_precision_ch4_2d.nc" in inputs
    assert json.dumps(sorted(expected - inputs)) == "[]"


# ----------------------------------------------------------------------------- interrupt safety (units)
def test_a_job_whose_outputs_were_removed_gets_its_backed_up_set_back(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    a = _job(tmp_path, "a")
    Path(a.log).parent.mkdir(parents=True, exist_ok=True)
    Path(a.log).write_text("old log\n")
    assert safety.back_up([a]) == 3                          # output, stamp (linked), log (copied)
    assert os.path.samefile(a.outputs["nc"], safety.BACKUP / a.outputs["nc"])
    assert not os.path.samefile(a.log, safety.BACKUP / a.log)
    assert safety.back_up([a]) == 0                          # nothing changed: nothing to do
    # Snakemake removes a failed job's outputs and stamp; the shell truncated its log
    os.unlink(a.outputs["nc"])
    os.unlink(a.stamp_file)
    Path(a.log).write_text("")
    assert safety.missing_with_backup([a]) == [a]
    restored = safety.restore([a])
    assert set(restored) == {a.outputs["nc"], a.stamp_file, a.log}
    assert Path(a.outputs["nc"]).read_text() == "a" and Path(a.log).read_text() == "old log\n"
    assert freshness.is_fresh(a)
    # an incomplete backup (no stamp) restores nothing: the job reruns
    os.unlink(a.outputs["nc"])
    os.unlink(safety.BACKUP / a.stamp_file)
    assert safety.restore([a]) == [] and not Path(a.outputs["nc"]).exists()


def test_stale_locks_are_cleared_only_when_every_registered_run_is_dead(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    safety.LOCKS.mkdir(parents=True)
    lock = safety.LOCKS / "0.output.lock"
    lock.write_text("results/x.nc\n")
    assert safety.clear_stale_locks() == []                  # no run of ours: Snakemake's business
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    safety.register_run(dead.pid)
    mine = safety.register_run()                             # a live run holds the lock
    assert safety.clear_stale_locks() == [] and lock.exists()
    mine.unlink()
    assert safety.clear_stale_locks() == [lock] and not lock.exists()
    assert list(safety.RUNS.iterdir()) == []


def test_a_list_of_vectors_must_hold_each_vector_once_but_components_may_repeat():
    assert cfgmod.duplicates({"ch3": {"helmholtz_3d": {"n": [[0, 0, 1], [1, 2, 2]]}}}) == []
    assert cfgmod.duplicates({"ch3": {"helmholtz_3d": {"n": [[0, 0, 1], [0, 0, 1.0]]}}}) == [
        ("ch3.helmholtz_3d.n", [0, 0, 1.0])]
