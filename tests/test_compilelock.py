"""The compile lock: one job compiles a kernel group while the others wait for the cache."""

import fcntl
import os
import subprocess
import sys
from pathlib import Path

import numba
import pytest

from nlsph.pipeline.runner.compilelock import compile_lock, lock_path


def _held(path):
    # True if another open file description holds the lock (flock locks are per open file)
    fd = os.open(path, os.O_RDWR)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return False
    except BlockingIOError:
        return True
    finally:
        os.close(fd)


def test_the_lock_is_held_for_the_body_and_released_after(tmp_path, monkeypatch):
    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path / "numba"))
    path = lock_path("group")
    assert path == tmp_path / "numba" / "group.lock"
    with compile_lock("group"):
        assert _held(path)
    assert not _held(path)
    with pytest.raises(KeyError), compile_lock("group"):       # released when the body raises
        raise KeyError
    assert not _held(path)


def test_a_second_process_waits_for_the_first(tmp_path, monkeypatch):
    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path))
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path),
               PYTHONPATH=os.pathsep.join([str(Path(__file__).parents[1] / "src"),
                                           os.environ.get("PYTHONPATH", "")]))
    waiter = ("from nlsph.pipeline.runner.compilelock import compile_lock\n"
              "with compile_lock('group'): print(open(%r).read())" % str(tmp_path / "cache"))
    with compile_lock("group"):
        proc = subprocess.Popen([sys.executable, "-c", waiter], env=env, stdout=subprocess.PIPE, text=True)
        with pytest.raises(subprocess.TimeoutExpired):
            proc.wait(timeout=2)           # blocked while this process "compiles"
        (tmp_path / "cache").write_text("compiled")
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 0
    assert out.strip() == "compiled"      # it ran after the "cache" was written


def test_without_a_writable_cache_directory_the_body_runs_unlocked(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setattr(numba.config, "CACHE_DIR", str(blocker / "sub"))   # cannot be created
    ran = []
    with compile_lock("group"):
        ran.append(True)
    assert ran == [True]


_SIGNATURES = """
import numba
from nlsph.ch4.dirichlet2d import experiments, geometry, solver, weights
def counts():
    return {f"{m.__name__}.{n}": len(d.signatures) for m in (solver, geometry, weights)
            for n, d in vars(m).items() if isinstance(d, numba.core.registry.CPUDispatcher)}
solver.warm_up()
before = counts()
cfg = {"deltas": [0.4], "h_ratio": 3, "methods": list(solver.METHODS)}
for lv in experiments.levels(cfg).values():
    experiments.run_level(lv)
print(before == counts(), sum(before.values()))
"""


def test_the_2d_warm_up_compiles_every_signature_the_solves_use():
    # What the warm-up does not compile under the lock, a job compiles unlocked later.
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(Path(__file__).parents[1] / "src"),
                                                       os.environ.get("PYTHONPATH", "")]))
    out = subprocess.run([sys.executable, "-c", _SIGNATURES], env=env, check=True,
                         capture_output=True, text=True).stdout.split()
    assert out[0] == "True"
    assert int(out[1]) >= 6               # the dispatchers the warm-up reached


def test_simulate_compiles_each_model_under_its_lock_once_and_runs_outside_it(monkeypatch):
    import contextlib

    import numpy as np

    from nlsph.pipeline.runner import compilelock
    from nlsph.ch2 import schemes, sources

    taken = []

    @contextlib.contextmanager
    def recording(name):
        taken.append(name)
        yield

    monkeypatch.setattr(compilelock, "compile_lock", recording)
    monkeypatch.setattr(compilelock, "_WARMED", set())
    x0 = np.linspace(0, 6, 8)
    args = (np.zeros(8), 1, 0.01)
    tail = (1, 0.5, 0, 1.0, np.zeros((2, 3, 3), complex), sources.FIELDS)
    before = set(schemes._simulate_model1.signatures)
    schemes.simulate(x0, *args, 1, *tail)
    schemes.simulate(x0, *args, 1, *tail, 2.0, np.zeros(2))
    schemes.simulate(x0, *args, 2, *tail)
    assert taken == ["ch2-model1", "ch2-model2"]      # once per model
    # the locked compile had the call's own signature: the calls added no other
    call = (x0, *args, *tail, 1e300, np.empty(0))            # the entry point: no model
    expected = tuple(numba.typeof(a) for a in call)
    assert expected in schemes._simulate_model1.signatures
    assert set(schemes._simulate_model1.signatures) - before <= {expected}
    with pytest.raises(ValueError, match="model=3"):
        schemes.simulate(x0, *args, 3, *tail)
