"""The fused compiled chapter-2 kernels equal a weights-then-update reference and the NumPy baseline."""
import math
import os
import subprocess
import sys
from pathlib import Path

import numba
import numpy as np
import pytest

from nlsph.ch2 import runs as experiments, sources   # experiments is a package of modules since b996f29
from nlsph.ch2.baseline import simulate_numpy
from nlsph.ch2.kernels import get_kernel
from nlsph.ch2.schemes import FAST, _model1_update, _model2_update, model1_weights, model2_weights, simulate


@numba.njit(cache=True, fastmath=FAST)
def _model1_update_unfused(xe, ue, cx, be, che, R, code, scheme, dt, f, side, un):
    # weights into a buffer (model1_weights), then the update: the pre-fusion kernel
    n = cx.size
    W = np.empty(n)
    count = 0
    for j in range(n):
        m = n + j
        s = 1 if side[j] == 0 else -1
        uj, bj, chj = ue[m], be[m], che[m]
        L = model1_weights(xe, m, s, R, code, W)
        acc = 0.0
        for k in range(1, L + 1):
            i = m - s * k
            if scheme == 1:
                acc += (chj * uj - che[i] * ue[i]) * W[k - 1]
            else:
                acc += ((bj - be[i]) * uj + chj * uj - che[i] * ue[i]) * W[k - 1]
        count += L
        acc *= s
        if scheme == 1:
            acc += cx[j] * uj
        un[j] = uj - dt * acc + dt * f[j]
    return count


@pytest.mark.parametrize("code", [0, 1])
@pytest.mark.parametrize("scheme", [1, 2])
@pytest.mark.parametrize("R", [1e-6, 1e-4, 0.05, 0.4])   # 1e-6, 1e-4: the three-point path
def test_fused_model1_update_equals_unfused(code, scheme, R):
    rng = np.random.default_rng(3)
    n = 200
    x = np.sort(rng.uniform(0, 2 * np.pi, n))
    xe = np.concatenate([x - 2 * np.pi, x, x + 2 * np.pi])
    ue, be, che = (np.tile(a, 3) for a in (np.cos(3 * x), np.sin(x), 0.2 + np.cos(2 * x) / 3 - np.sin(x)))
    cx, f = np.cos(x), rng.standard_normal(n)
    side = (che[n:2 * n] <= 0).astype(np.int64)
    a, b = np.empty(n), np.empty(n)
    ca = _model1_update(xe, ue, cx, be, che, R, code, scheme, 1e-3, f, side, a)
    cb = _model1_update_unfused(xe, ue, cx, be, che, R, code, scheme, 1e-3, f, side, b)
    assert ca == cb
    assert np.abs(a - b).max() <= 1e-15 * np.abs(b).max()


@numba.njit(cache=True, fastmath=FAST)
def _model2_update_reference(xe, ue, che, she, cx, R, mu, scheme, dt, f, un, fields):
    # weights into a buffer (model2_weights), then the sums: the kernel before the index window
    c0, c2, b1 = fields[0], fields[1], fields[2]
    n = un.size
    W = np.empty(n)
    count = 0
    for j in range(n):
        m = n + j
        xj, uj, cj, sj = xe[m], ue[m], che[m], she[m]
        A = B = D = Nj = reach = 0.0
        for s in (1, -1):
            K = model2_weights(xe, m, s, R, W)
            for k in range(1, K + 1):
                i = m + s * k
                dx = xe[i] - xj
                sm = sj * che[i] + cj * she[i]
                bm = b1 * sm
                chm = c0 + c2 * (1.0 - 2.0 * sm * sm) - bm
                A += chm * (uj + ue[i]) * W[k - 1]
                B += bm * W[k - 1]
                D += (ue[i] - uj) / dx * W[k - 1]
                Nj += dx * W[k - 1]
            count += K
            reach = max(reach, s * (xe[m + s * K] - xj))
        visc = mu * max(R, reach)
        if scheme == 1:
            op = b1 * cx[j] * uj + (A - visc * D) / Nj
        else:
            op = 2.0 * B / Nj * uj + (A - visc * D) / Nj
        un[j] = uj - dt * op + dt * f[j]
    return count


@pytest.mark.parametrize("scheme", [1, 2])
@pytest.mark.parametrize("R", [1e-6, 1e-4, 0.05, 0.4, 3.0])
@pytest.mark.parametrize("uniform", [False, True])
def test_model2_update_equals_reference(scheme, R, uniform):
    # R = 1e-6, 1e-4 (and 0.05 on the uniform start): no second neighbour within R, the three-point
    # path; the others the index windows (R = 3: almost half the period on each side)
    rng = np.random.default_rng(5)
    n = 200
    x = 2 * np.pi / n * np.arange(n) if uniform else np.sort(rng.uniform(0, 2 * np.pi, n))
    xe = np.concatenate([x - 2 * np.pi, x, x + 2 * np.pi])
    ue = np.tile(np.cos(3 * x), 3)
    cx, f = np.cos(x), rng.standard_normal(n)
    fields = np.array([0.0, 1.0 / 3.0, 1.0])
    a, b = np.empty(n), np.empty(n)
    ca = _model2_update(xe, ue, np.cos(xe / 2), np.sin(xe / 2), cx, R, 4 / 3, scheme, 1e-3, f, a, fields)
    cb = _model2_update_reference(xe, ue, np.cos(xe / 2), np.sin(xe / 2), cx, R, 4 / 3, scheme, 1e-3, f, b,
                                  fields)
    assert ca == cb
    assert np.abs(a - b).max() <= 1e-15 * np.abs(b).max()


CASES = [("I", "singular", 1, 0.3, False), ("I", "singular", 2, 0.3, False),
         ("I", "singular", 1, "h2", True), ("I", "bspline_onesided", 2, "4h", True),
         ("II", "bspline", 1, 0.3, False), ("II", "bspline", 2, "sqrt_h", True),
         ("II", "bspline", 1, "h2", True)]


@pytest.mark.parametrize("model,kernel,scheme,R,local", CASES)
def test_numpy_baseline_equals_compiled(model, kernel, scheme, R, local):
    N = 160
    h = 2 * math.pi / N
    R = experiments.PATHS[R](h) if isinstance(R, str) else R
    coef = experiments.source_coefficients(model, kernel, scheme, float(R), local)
    # jittered start (the uniform one, with its exact ties on delta = 4h, is tested below)
    x0 = h * (np.arange(N) + 0.1 * np.sin(np.arange(N)))
    args = (x0, np.cos(x0), 60, 0.25 * h / 2, 1 if model == "I" else 2, scheme, R,
            get_kernel(kernel).code, sources.MU, coef, sources.FIELDS)
    x, u, c, *_ = simulate(*args)
    xb, ub, cb = simulate_numpy(*args)
    assert c == cb
    assert np.abs(x - xb).max() < 1e-14
    assert np.abs(u - ub).max() < 1e-12 * np.abs(u).max()


@pytest.mark.parametrize("model,kernel,scheme", [("I", "singular", 1), ("I", "bspline_onesided", 2),
                                                 ("II", "bspline", 1)])
def test_ties_on_the_4h_path_do_not_depend_on_rounding(model, kernel, scheme):
    # Uniform start, delta = 4h: the fourth neighbour sits at distance R to rounding.
    # Counted by d <= R (1 + TIE), the run must not care how the positions round: the
    # NumPy twin (np.arctan2, one ulp off schemes.atan2 at some points) and a start
    # shifted by a few ulp give the same neighbour counts and the same answer to
    # rounding.  With a bare d <= R they differed at 1e-5 (and the counts differed).
    N = 160
    h = 2 * math.pi / N
    R = experiments.PATHS["4h"](h)
    coef = experiments.source_coefficients(model, kernel, scheme, float(R), False)
    x0 = h * np.arange(N)
    run = lambda x, f=simulate: f(x, np.cos(x), 40, 0.25 * h / 2, 1 if model == "I" else 2, scheme, R,
                                  get_kernel(kernel).code, sources.MU, coef, sources.FIELDS)
    x, u, c, *_ = run(x0)
    xb, ub, cb = run(x0, simulate_numpy)
    xs, us, cs, *_ = run(x0 + 4 * np.spacing(x0) * (-1) ** np.arange(N))
    assert c == cb == cs
    assert np.abs(u - ub).max() < 1e-12 * np.abs(u).max()
    assert np.abs(u - us).max() < 1e-12 * np.abs(u).max()


_CACHE_PROBE = """
import math, sys
from nlsph.ch2 import runs
h = lambda N: 2 * math.pi / N
cases = [("I", "singular", s, 1280, 0.2) for s in (1, 2)] + [("II", "bspline", 1, 1280, 0.2),
         ("I", "singular", 1, 2560, h(2560) ** 2), ("II", "bspline", 2, 1280, math.sqrt(h(1280)))]
print(repr([runs.simulate_run(*c, 0.25, 1.0, False)["error"] for c in cases]))
"""


@pytest.mark.slow
def test_results_do_not_depend_on_numba_cache_state(tmp_path):
    # A job compiles the kernels or loads them from the shared numba cache, depending on
    # what ran before it (a SLURM run starts empty).  With fastmath "contract" the two
    # gave errors 2e-14 apart (fused multiply-adds formed in one and not the other), and
    # with "reassoc" still 2e-14 in Model I scheme 2 once simulate() had grown (the
    # vectorised sums split differently); the flags in schemes.FAST must give the same
    # bits either way.
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"),
               PYTHONPATH=os.pathsep.join([str(Path(__file__).parents[1] / "src"),
                                           os.environ.get("PYTHONPATH", "")]))
    run = lambda: subprocess.run([sys.executable, "-c", _CACHE_PROBE], env=env, check=True,
                                 capture_output=True, text=True).stdout
    fresh = run()                     # empty cache: everything compiled in this process
    assert any((tmp_path / "numba").rglob("*.nbc"))
    assert run() == fresh             # everything loaded from the cache


_ONE_MODEL_PROBE = """
import sys
from nlsph.ch2 import runs, schemes
runs._warmup(sys.argv[1])
print(len(schemes._model1_update.signatures), len(schemes._model2_update.signatures))
"""


@pytest.mark.slow
@pytest.mark.parametrize("model,compiled", [("I", "1 0"), ("II", "0 1")])
def test_a_job_compiles_only_its_models_kernels(tmp_path, model, compiled):
    # With an empty numba cache, warming up one model compiles that model's update and
    # not the other's (they were both compiled when simulate took the model at run time,
    # 12.6 s in each of the first two jobs of a run).
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"),
               PYTHONPATH=os.pathsep.join([str(Path(__file__).parents[1] / "src"),
                                           os.environ.get("PYTHONPATH", "")]))
    out = subprocess.run([sys.executable, "-c", _ONE_MODEL_PROBE, model], env=env, check=True,
                         capture_output=True, text=True).stdout
    assert out.split() == compiled.split()


@pytest.mark.parametrize("scheme", [1, 2])
@pytest.mark.parametrize("R", [0.05, 0.4, 1.5])
def test_model2_update_reads_only_what_the_windows_reach(scheme, R):
    # as in simulate(): the periodic copies only as far as a window can reach (+2), the
    # rest of the extended arrays not filled (NaN here).  The rank-by-rank sums mask the
    # lanes beyond each particle's window; no NaN may reach a result.
    rng = np.random.default_rng(11)
    n = 300
    x = np.sort(rng.uniform(0, 2 * np.pi, n))
    full = np.concatenate([x - 2 * np.pi, x, x + 2 * np.pi])
    gl = min(n, int(np.sum(x - 2 * np.pi >= x[0] - R - 1e-12)) + 2)   # copies on the left
    gr = min(n, int(np.sum(x + 2 * np.pi <= x[-1] + R + 1e-12)) + 2)
    keep = np.zeros(3 * n, bool)
    keep[n - gl:2 * n + gr] = True
    xe = np.where(keep, full, np.nan)
    ue = np.where(keep, np.tile(np.cos(3 * x), 3), np.nan)
    che, she = np.where(keep, np.cos(full / 2), np.nan), np.where(keep, np.sin(full / 2), np.nan)
    cx, f = np.cos(x), rng.standard_normal(n)
    fields = np.array([0.0, 1.0 / 3.0, 1.0])
    a, b = np.empty(n), np.empty(n)
    ca = _model2_update(xe, ue, che, she, cx, R, 4 / 3, scheme, 1e-3, f, a, fields)
    cb = _model2_update_reference(xe, ue, che, she, cx, R, 4 / 3, scheme, 1e-3, f, b, fields)
    assert ca == cb
    assert np.all(np.isfinite(a))
    assert np.abs(a - b).max() <= 1e-15 * np.abs(b).max()


@pytest.mark.parametrize("n", [3, 4, 9, 64])
def test_no_second_neighbour_sees_every_pair(n):
    # the three-point path is taken only if no particle, the first and last included (whose
    # second neighbours are periodic copies), has a second neighbour within R (1 + TIE):
    # each pair (m - 2, m), m = n .. 2n + 1, is moved to within R in turn, to exactly R
    # (inside) and to just past the cutoff (outside)
    from nlsph.ch2.schemes import _no_second_neighbour, cutoff

    R = 1.5
    x = np.arange(n, dtype=float)
    xe = np.concatenate([x - n, x, x + n])
    assert _no_second_neighbour(xe, n, R)
    assert not _no_second_neighbour(xe, n, 2.0)
    for m in range(n, 2 * n + 2):
        for gap, far in ((R, False), (cutoff(R), False), (cutoff(R) * (1 + 1e-12), True)):
            ye = xe.copy()
            ye[m - 2] = ye[m] - gap
            ye[m - 1] = ye[m] - gap / 2
            assert _no_second_neighbour(ye, n, R) == far, (m, gap)
