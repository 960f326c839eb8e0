"""The project's numba cache does not depend on the checkout's absolute path."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).parents[1] / "src"

_PROBE = """
import numpy as np
from nlsph.ch4.dirichlet2d import geometry as geo
t = np.linspace(0, 1, 12).reshape(3, 4); s = t[::-1].copy()
z1, z2 = geo._rotate(t, s, np.array([0.6, 0.8, 1.0]), np.array([0.8, 0.6, 0.0]))
st = geo._rotate.stats
print(sum(st.cache_hits.values()), sum(st.cache_misses.values()), repr(z1.tobytes() + z2.tobytes()))
"""


def _run(src, cache):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), PYTHONPATH=str(src))
    out = subprocess.run([sys.executable, "-c", _PROBE], env=env, check=True, capture_output=True,
                         text=True, cwd=src).stdout.split(" ", 2)
    return int(out[0]), int(out[1]), out[2]


@pytest.mark.slow
def test_a_clone_elsewhere_loads_the_kernels_a_first_checkout_compiled(tmp_path):
    # two copies of the package at different absolute paths, one NUMBA_CACHE_DIR: the
    # first compiles (a miss) and writes the cache, the second loads it (a hit) and gets
    # the same bits; an edited copy of the file compiles again, into a directory of its own
    cache = tmp_path / "numba"
    a, b, c = (tmp_path / n / "src" for n in ("first", "elsewhere", "edited"))
    for d in (a, b, c):
        shutil.copytree(SRC / "nlsph", d / "nlsph", ignore=shutil.ignore_patterns("__pycache__"))
    geo = c / "nlsph" / "ch4" / "dirichlet2d" / "geometry.py"
    geo.write_text(geo.read_text() + "\n# an edit\n")
    hits, misses, first = _run(a, cache)
    assert (hits, misses) == (0, 1)
    hits, misses, again = _run(b, cache)
    assert (hits, misses) == (1, 0) and again == first
    hits, misses, edited = _run(c, cache)
    assert (hits, misses) == (0, 1) and edited == first
    dirs = sorted(p.name for p in (cache / "nlsph" / "ch4" / "dirichlet2d").iterdir())
    assert len([d for d in dirs if d.startswith("geometry.py-")]) == 2
