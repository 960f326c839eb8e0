"""Self-describing result files: CF/ACDD attributes, long_name and units, umask,
atomic writes, stale temporary files and the imported-package list."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from nlsph.pipeline import io, metadata

PROVENANCE = ("experiment", "thesis", "thesis_reproduces", "git_commit", "git_dirty",
              "config_json", "package_versions", "host_cpus", "host_cpu")
#: what differs between two runs: in results/benchmarks/, never in a result file
RUN_DEPENDENT = ("wall_time_s", "created")
CF_ACDD = ("Conventions", "title", "summary", "history", "source", "references",
           "date_created", "license")


def small_dataset() -> xr.Dataset:
    delta = [0.2, 0.1, 0.05]
    ds = xr.Dataset(
        {"error": (("method", "delta"), np.ones((2, 3))),
         "time_s": (("method", "delta"), np.ones((2, 3))),
         "n_steps": (("delta",), np.array([10, 20, 40]))},
        coords={"method": ["proposed", "morris"], "delta": delta,
                "n_angle": ("n_angle", [0.0, 0.6], {"units": "rad"})})
    ds.attrs["thesis_reproduces"] = "Prop. 12"
    return ds


@pytest.fixture
def written(tmp_path) -> Path:
    return io.write_netcdf(small_dataset(), tmp_path / "ch9" / "demo.nc", experiment="demo",
                           cfg={"deltas": [0.2, 0.1, 0.05]}, command="pytest")


def test_global_attributes(written):
    ds = io.open_result(written)
    for key in PROVENANCE + CF_ACDD:
        assert key in ds.attrs, key
    assert ds.attrs["Conventions"] == "CF-1.8, ACDD-1.3"
    assert ds.attrs["license"] == "MIT"
    assert "Columbia University, 2021" in ds.attrs["references"]
    assert ds.attrs["git_commit"] in ds.attrs["history"] and "pytest" in ds.attrs["history"]
    assert ds.attrs["thesis_reproduces"] == "Prop. 12" and "Prop. 12" in ds.attrs["title"]
    assert not set(RUN_DEPENDENT) & set(ds.attrs)
    commit_date = subprocess.run(["git", "log", "-1", "--format=%cI"], cwd=io._REPO, capture_output=True,
                                 text=True).stdout.strip()
    assert ds.attrs["date_created"] == commit_date          # the date of the code, not of the run
    assert json.loads(ds.attrs["config_json"]) == {"deltas": [0.2, 0.1, 0.05]}
    assert ds.attrs["host_cpu"] == io.cpu_model() != ""


def test_cpu_is_named_with_its_widest_vector_extension():
    xeon = ("processor\t: 0\nmodel name\t: Intel(R) Xeon(R) Platinum 8488C\n"
            "flags\t\t: fpu sse4_2 avx avx2 fma avx512f avx512dq\nprocessor\t: 1\n"
            "model name\t: Intel(R) Xeon(R) Platinum 8488C\n")
    assert io.describe_cpu(xeon) == "Intel(R) Xeon(R) Platinum 8488C (avx512f)"
    assert io.describe_cpu("model name\t: AMD EPYC\nflags\t: sse4_2 avx avx2 fma\n") == "AMD EPYC (avx2)"
    assert io.describe_cpu("Features\t: fp asimd evtstrm\nModel\t: Raspberry Pi 4\n") == "Raspberry Pi 4 (asimd)"
    assert io.describe_cpu("model name\t: QEMU Virtual CPU\n") == "QEMU Virtual CPU"
    assert io.describe_cpu("") == ""


def test_every_variable_described(written):
    ds = io.open_result(written)
    for name, var in ds.variables.items():
        assert var.attrs.get("long_name"), name
        assert var.attrs.get("units"), name
    assert ds.time_s.attrs["units"] == "s"
    assert ds.n_angle.attrs["units"] == "rad"
    assert ds.error.attrs["units"] == "1"
    assert ds.time_s.dtype == np.float64  # "s" is not decoded to timedelta


def test_own_attributes_kept_and_name_as_long_name_replaced():
    ds = small_dataset()
    ds.error.attrs["long_name"] = "max |u_h - u|"
    ds.time_s.attrs["long_name"] = "time_s"
    out = metadata.describe(ds)
    assert out.error.attrs["long_name"] == "max |u_h - u|"
    assert out.time_s.attrs["long_name"] == metadata.DEFAULTS["time_s"][0]
    assert "units" not in ds.error.attrs  # the input is not modified


def test_undescribed_variable_is_an_error(tmp_path):
    ds = small_dataset().assign(mystery=("delta", np.zeros(3)))
    assert metadata.missing_metadata(ds) == {"mystery": ["long_name", "units"]}
    with pytest.raises(ValueError, match="mystery"):
        io.write_netcdf(ds, tmp_path / "m.nc", experiment="m", cfg={})
    assert not list(tmp_path.iterdir())
    ds["mystery"].attrs.update(long_name="a described quantity", units="1")
    io.write_netcdf(ds, tmp_path / "m.nc", experiment="m", cfg={})


def test_archived_variable_names_have_defaults():
    """Every variable and coordinate name of the archive is described somewhere."""
    repo = Path(__file__).resolve().parents[1]
    files = sorted((repo / "results").glob("*/*.nc"))
    if not files:
        pytest.skip("no archive")
    for f in files:
        with xr.open_dataset(f, decode_timedelta=False) as ds:
            assert metadata.missing_metadata(ds) == {}, f.name


@pytest.mark.parametrize("mask", [0o022, 0o077, 0o002])
def test_umask_respected(tmp_path, mask):
    old = os.umask(mask)
    try:
        p = io.write_netcdf(small_dataset(), tmp_path / "u.nc", experiment="u", cfg={})
    finally:
        os.umask(old)
    assert p.stat().st_mode & 0o777 == 0o666 & ~mask


def test_failed_write_leaves_no_tmp(tmp_path, monkeypatch):
    def boom(self, *args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(RuntimeError, match="disk full"):
        io.write_netcdf(small_dataset(), tmp_path / "f.nc", experiment="f", cfg={})
    assert list(tmp_path.iterdir()) == []


def test_remove_stale_tmp(tmp_path):
    d = tmp_path / "ch2"
    d.mkdir()
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    host = io._host()
    killed = d / f"model1_fixed.nc.{host}-{dead.pid}.abc123.tmp"
    live = d / f"model2_fixed.nc.{host}-{os.getpid()}.def456.tmp"
    elsewhere = d / "model1_ac.nc.node07-12.ghi789.tmp"
    old_untagged = d / "model2_ac.nc.jkl012.tmp"
    keep = d / "model1_fixed.nc"
    for p in (killed, live, elsewhere, old_untagged, keep):
        p.write_text("x")
    hour_ago = time.time() - 3600
    os.utime(old_untagged, (hour_ago, hour_ago))
    removed = io.remove_stale_tmp(tmp_path)
    assert sorted(removed) == sorted([killed, old_untagged])
    assert live.exists() and elsewhere.exists() and keep.exists()
    assert io.remove_stale_tmp(tmp_path / "absent") == []


def test_package_versions_follow_imports():
    code = ("import json, sys; from nlsph.pipeline.io import package_versions as pv; "
            "a = pv(); import numba; b = pv(); print(json.dumps([a, b]))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    before, after = json.loads(out.splitlines()[-1])
    assert "numpy" in before and "python" in before
    assert "numba" not in before
    assert "numba" in after and "llvmlite" in after


def test_package_versions_of_given_modules():
    out = io.package_versions(["numpy.linalg", "json", "no_such_module"])
    assert set(out) == {"python", "numpy"}


def test_package_versions_are_importlib_metadatas_and_cached_per_environment(tmp_path, monkeypatch):
    # the versions come from a cache file keyed by the installed distributions; they must
    # be importlib.metadata's, and a second process must read them from that file
    import importlib.metadata as md

    monkeypatch.setenv("NLSPH_CACHE_DIR", str(tmp_path))
    io._distributions.cache_clear()
    try:
        out = io.package_versions(["numpy", "scipy", "xarray"])
        assert {k: v for k, v in out.items() if k != "python"} == {
            d: md.version(d) for d in ("numpy", "scipy", "xarray")}
        (cached,) = tmp_path.glob("distributions-v2-*.json")
        assert json.loads(cached.read_text())["versions"]["numpy"] == md.version("numpy")
    finally:
        io._distributions.cache_clear()


def test_code_hash_recorded(tmp_path):
    p = io.write_netcdf(small_dataset(), tmp_path / "h.nc", experiment="h", cfg={},
                        code_hash="0123abcd")
    assert io.open_result(p).attrs["code_hash"] == "0123abcd"
    q = io.write_netcdf(small_dataset(), tmp_path / "n.nc", experiment="n", cfg={})
    assert "code_hash" not in io.open_result(q).attrs


def test_a_result_file_written_again_is_the_same_bytes(tmp_path):
    """Nothing in a result depends on when, or in which directory, it was written."""
    a = io.write_netcdf(small_dataset(), tmp_path / "a" / "ch9" / "x.nc", experiment="x", cfg={"N": 4})
    time.sleep(1.1)
    b = io.write_netcdf(small_dataset(), tmp_path / "b" / "ch9" / "x.nc", experiment="x", cfg={"N": 4})
    assert a.read_bytes() == b.read_bytes()
    history = io.open_result(a).attrs["history"]
    assert history.startswith("python -m nlsph.pipeline.jobs x (nlsph at git ")
    assert not re.search(r"(^|[\s'\"=(])/", history)       # no absolute path


def test_the_timing_of_a_result_is_kept_in_benchmarks(tmp_path):
    assert io.timing_path("results/ch2/model1_fixed.nc") == Path("results/benchmarks/model1_fixed.json")
    level = tmp_path / "results" / "ch4" / "levels" / "dirichlet_2d" / "constant-0.1.nc"
    assert io.timing_path(level) == tmp_path / "results" / "benchmarks" / "dirichlet_2d" / "constant-0.1.json"
    assert np.isnan(io.wall_time(level))
    io.write_timing(io.timing_path(level), {"wall_time_s": 2.5, "created": io.now_utc()})
    assert io.wall_time(level) == 2.5


def test_every_job_keeps_what_varies_in_benchmarks(quick_config):
    """Logs and timing files of every job are under results/benchmarks/; a result job's
    timing file is where io.timing_path looks for it."""
    from nlsph.pipeline.registry import plan

    jobs = plan(quick_config)
    for j in jobs:
        assert j.log.startswith("results/benchmarks/logs/") and j.timing_file.startswith("results/benchmarks/")
        if j.role in ("run", "level", "merge"):
            assert j.timing_file == str(io.timing_path(j.outputs["nc"]))
