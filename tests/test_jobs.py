"""nlsph.pipeline.jobs.execute: a module's warm_up is the job's JIT phase, not its computation."""

import json
import sys
import textwrap

import pytest
import xarray as xr

from nlsph.pipeline import jobs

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


def _spec(tmp_path, role, name, module="jit_probe_mod", inputs=()):
    return {"role": role, "module": module, "cfg": {"x": 1.5}, "inputs": list(inputs),
            "outputs": {"nc": str(tmp_path / f"{name}.nc")}, "stamp": "s",
            "stamp_file": str(tmp_path / f"{name}.json"), "rule": name, "experiment": name,
            "code": "c", **({"level": "l1"} if role == "level" else {})}


def _timing(tmp_path, name):
    return json.loads((tmp_path / f"{name}.json").read_text())["timing"]


@pytest.mark.parametrize("role", ["run", "level"])
def test_warm_up_is_booked_as_jit_and_not_as_the_computation(module, role):
    jobs.execute(_spec(module, role, role))
    calls = sys.modules["jit_probe_mod"].CALLS
    assert [c[0] for c in calls] == ["warm_up", "run" if role == "run" else "run_level"]
    assert calls[0][1] == {"x": 1.5}                       # the job's (level's) config
    t = _timing(module, role)
    assert t["jit_s"] >= WARM_S
    assert RUN_S <= t["compute_s"] < WARM_S
    with xr.open_dataset(module / f"{role}.nc") as ds:
        wall = float(ds.attrs["wall_time_s"])
    assert RUN_S <= wall < WARM_S                          # the result's time: the computation only


def test_merge_and_modules_without_warm_up_have_no_jit_time(module):
    jobs.execute(_spec(module, "run", "plain", module="no_warm_mod"))
    assert _timing(module, "plain")["jit_s"] < WARM_S / 3
    jobs.execute(_spec(module, "merge", "merged", inputs=[module / "plain.nc"]))
    assert [c[0] for c in sys.modules["jit_probe_mod"].CALLS] == ["merge"]   # a merge computes nothing
    assert _timing(module, "merged")["jit_s"] < WARM_S / 3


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
