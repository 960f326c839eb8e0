"""nlsph.pipeline.jobs.execute: a module's warm_up is the job's JIT phase, not its computation."""

import json
import sys
import textwrap

import pytest
import xarray as xr

from nlsph.pipeline import io, jobs

WARM_S, RUN_S = 0.3, 0.05

MODULE = textwrap.dedent(f'''
    import time
    import xarray as xr

    CALLS = []

    def warm_up(cfg):
        CALLS.append(("warm_up", dict(cfg)))
        time.sleep({WARM_S})

    def _ds(cfg):
        time.sleep({RUN_S})
        return xr.Dataset({{"error": ((), float(cfg["x"]), {{"long_name": "error", "units": "1"}})}})

    def run(cfg):
        CALLS.append(("run", dict(cfg)))
        return _ds(cfg)

    def run_level(cfg):
        CALLS.append(("run_level", dict(cfg)))
        return _ds(cfg)

    def merge(cfg, parts):
        CALLS.append(("merge", dict(cfg)))
        return parts[0]
''')


@pytest.fixture
def module(tmp_path, monkeypatch):
    (tmp_path / "jit_probe_mod.py").write_text(MODULE)
    (tmp_path / "no_warm_mod.py").write_text(MODULE.replace("def warm_up(cfg):", "def _unused(cfg):"))
    monkeypatch.syspath_prepend(str(tmp_path))
    for name in ("jit_probe_mod", "no_warm_mod"):
        sys.modules.pop(name, None)
    yield tmp_path
    for name in ("jit_probe_mod", "no_warm_mod"):
        sys.modules.pop(name, None)


def _nc(tmp_path, name):
    return tmp_path / "results" / "chX" / f"{name}.nc"


def _spec(tmp_path, role, name, module="jit_probe_mod", inputs=()):
    return {"role": role, "module": module, "cfg": {"x": 1.5}, "inputs": [str(p) for p in inputs],
            "outputs": {"nc": str(_nc(tmp_path, name))}, "stamp": "s",
            "stamp_file": str(tmp_path / f"{name}.json"), "rule": name, "experiment": name,
            "timing_file": str(io.timing_path(_nc(tmp_path, name))),
            "code": "c", **({"level": "l1"} if role == "level" else {})}


def _record(tmp_path, name):
    """The job's timing file (results/benchmarks/<name>.json)."""
    return json.loads(io.timing_path(_nc(tmp_path, name)).read_text())


def _timing(tmp_path, name):
    return _record(tmp_path, name)["timing"]


@pytest.mark.parametrize("role", ["run", "level"])
def test_warm_up_is_booked_as_jit_and_not_as_the_computation(module, role):
    jobs.execute(_spec(module, role, role))
    calls = sys.modules["jit_probe_mod"].CALLS
    assert [c[0] for c in calls] == ["warm_up", "run" if role == "run" else "run_level"]
    assert calls[0][1] == {"x": 1.5}                       # the job's (level's) config
    t = _timing(module, role)
    assert t["jit_s"] >= WARM_S
    assert RUN_S <= t["compute_s"] < WARM_S
    with xr.open_dataset(_nc(module, role)) as ds:
        assert "wall_time_s" not in ds.attrs and "created" not in ds.attrs
    assert "timing" not in json.loads((module / f"{role}.json").read_text())     # the stamp
    wall = _record(module, role)["wall_time_s"]
    assert RUN_S <= wall < WARM_S                          # the result's time: the computation only


def test_merge_and_modules_without_warm_up_have_no_jit_time(module):
    jobs.execute(_spec(module, "run", "plain", module="no_warm_mod"))
    assert _timing(module, "plain")["jit_s"] < WARM_S / 3
    jobs.execute(_spec(module, "merge", "merged", inputs=[_nc(module, "plain")]))
    assert [c[0] for c in sys.modules["jit_probe_mod"].CALLS] == ["merge"]   # a merge computes nothing
    assert _timing(module, "merged")["jit_s"] < WARM_S / 3
    # a merge's wall time is its levels', read from their timing files
    assert _record(module, "merged")["wall_time_s"] == _record(module, "plain")["wall_time_s"]


#: experiments that import a module with numba kernels but run none of them
NO_KERNELS = {"dirichlet_2d_table": "the bracket of section 4.2.1: closed form and scipy quadrature"}


def test_the_experiments_with_compiled_kernels_warm_them_up():
    """Every experiment whose code (its code-hash closure) has numba kernels has a
    warm_up: otherwise an empty cache's compile is booked as its computation."""
    import re

    from nlsph.pipeline import codehash, registry

    found, missing = [], []
    for chapter in registry.chapters().values():
        for e in chapter.experiments:
            files = codehash.closure([f"{chapter.package}.{e.name}"])
            if not any(re.search(r"^@(\w+\.)?njit\b", f.read_text(), re.M) for f in files):
                continue
            found.append(e.name)
            mod = registry.experiment_module(chapter, e.name)
            if e.name not in NO_KERNELS and not callable(getattr(mod, "warm_up", None)):
                missing.append(e.name)
    assert {"model1_fixed", "stress_viscosity", "dirichlet_2d", "work_precision_ch4_2d"} <= set(found)
    assert not missing


def test_two_runs_of_a_job_write_the_same_bytes(tmp_path):
    """A real job (stokes_steady, quick config) run twice as Snakemake runs it (a new
    process, the spec of the plan), in two directories: its result and its stamp are
    byte-identical; what differs (date, times) is only in its timing file under
    results/benchmarks/."""
    import os
    import subprocess
    import time

    from conftest import REPO, load_config
    from nlsph.pipeline.registry import assign_stamps, plan

    planned = plan(load_config("quick.yaml"))
    assign_stamps(planned)
    job = next(j for j in planned if j.rule == "stokes_steady")
    env = {k: v for k, v in os.environ.items() if not k.startswith("NLSPH_")}
    env |= {"PYTHONPATH": str(REPO / "src"), "NLSPH_JOBSERVER": "0",
            "NLSPH_CACHE_DIR": str(tmp_path / "cache"), "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    runs = []
    for name in ("a", "b"):
        cwd = tmp_path / name
        cwd.mkdir()
        out = subprocess.run([sys.executable, "-m", "nlsph.pipeline.jobs", json.dumps(job.spec)], cwd=cwd,
                             env=env, capture_output=True, text=True)
        assert out.returncode == 0, out.stderr
        runs.append(cwd)
        time.sleep(1.1)                                    # another second: no date may show
    a, b = runs
    for f in (job.outputs["nc"], job.stamp_file):
        assert (a / f).read_bytes() == (b / f).read_bytes(), f
    ta, tb = (json.loads((r / job.timing_file).read_text()) for r in runs)
    assert job.timing_file.startswith("results/benchmarks/") and ta["created"] != tb["created"]
    assert ta["wall_time_s"] > 0 and set(ta["timing"]) >= {"startup_s", "compute_s", "cpu_s", "max_rss_mb"}
    made = {p.relative_to(a).as_posix() for p in a.rglob("*") if p.is_file()}
    assert made == {job.outputs["nc"], job.stamp_file, job.timing_file}
