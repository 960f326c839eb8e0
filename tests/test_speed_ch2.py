"""The fused compiled chapter-2 kernels equal a weights-then-update reference and the NumPy baseline."""
import math

import numba
import numpy as np
import pytest

from nlsph.ch2 import runs as experiments, sources   # experiments is a package of modules since b996f29
from nlsph.ch2.baseline import simulate_numpy
from nlsph.ch2.kernels import get_kernel
from nlsph.ch2.schemes import _model1_update, model1_weights, simulate


@numba.njit(cache=True, fastmath=True)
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
@pytest.mark.parametrize("R", [1e-4, 0.05, 0.4])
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
    # jittered start: on the uniform start R = 4h is an exact tie d_4 = R, decided by the
    # last bit of atan2 (np.arctan2 and libm differ by one ulp at some points)
    x0 = h * (np.arange(N) + 0.1 * np.sin(np.arange(N)))
    args = (x0, np.cos(x0), 60, 0.25 * h / 2, 1 if model == "I" else 2, scheme, R,
            get_kernel(kernel).code, sources.MU, coef, sources.FIELDS)
    x, u, c, *_ = simulate(*args)
    xb, ub, cb = simulate_numpy(*args)
    assert c == cb
    assert np.abs(x - xb).max() < 1e-14
    assert np.abs(u - ub).max() < 1e-12 * np.abs(u).max()
