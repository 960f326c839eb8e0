"""Weights of the chapter-2 schemes on random non-uniform particles.

Remark 2: W^L >= 0 and sum_k (x_j - x_{j-k}) W^L_{k,j} = 1; Remark 1: plain upwinding
when the nearest neighbour is beyond the horizon; Lemma 4: sum W / N_j = 0,
sum (x_{j+k} - x_j) W / N_j = 1 and |N_j - 1| <= C h_bar / delta_bar.
"""

import numpy as np
import pytest
from scipy.integrate import quad

from nlsph.ch2.kernels import KERNELS
from nlsph.ch2.schemes import model1_weights, model2_weights

TWO_PI = 2 * np.pi
MODEL_I = [k for k in KERNELS.values() if k.model == "I"]
MODEL_II = [k for k in KERNELS.values() if k.model == "II"]


def random_particles(n, seed, jitter=0.45):
    rng = np.random.default_rng(seed)
    h = TWO_PI / n
    x = np.sort((np.arange(n) + jitter * rng.uniform(-1, 1, n)) * h % TWO_PI)
    return x, np.concatenate([x - TWO_PI, x, x + TWO_PI])


@pytest.mark.parametrize("kernel", MODEL_I, ids=lambda k: k.name)
@pytest.mark.parametrize("R", [0.003, 0.05, 0.3])
def test_model1_moment_identity(kernel, R):
    n = 200
    x, xe = random_particles(n, 1)
    W = np.empty(n)
    for s in (1, -1):
        for j in range(n):
            L = model1_weights(xe, n + j, s, R, kernel.code, W)
            d = s * (xe[n + j] - xe[n + j - s * np.arange(1, L + 1)])
            assert np.all(W[:L] >= 0)
            assert np.all(d[:-1] <= R) and (L == 1 or d[-1] <= R)
            assert abs(np.dot(d, W[:L]) - 1.0) < 1e-13
            if L > 1 or d[0] <= R:           # next neighbour beyond the horizon
                assert s * (xe[n + j] - xe[n + j - s * (L + 1)]) > R


@pytest.mark.parametrize("kernel", MODEL_I, ids=lambda k: k.name)
def test_model1_plain_upwinding_when_delta_below_spacing(kernel):
    n = 100
    x, xe = random_particles(n, 2)
    R = 0.2 * np.min(np.diff(x))
    W = np.empty(n)
    for j in range(n):
        assert model1_weights(xe, n + j, 1, R, kernel.code, W) == 1
        assert W[0] == pytest.approx(1.0 / (xe[n + j] - xe[n + j - 1]), rel=1e-14)


def _bspline_w(z, d):
    """w^d(z) = -(1/d^2) rho'(z/d) of the cubic B-spline (reading 4), z > 0."""
    t = z / d
    drho = (2 / 3) * (-3 * t + 2.25 * t * t) if t <= 1 else (-0.5 * (2 - t) ** 2 if t <= 2 else 0.0)
    return -drho / d**2


@pytest.mark.parametrize("kernel", MODEL_II, ids=lambda k: k.name)
@pytest.mark.parametrize("R", [0.003, 0.05, 0.3, 1.0])
def test_model2_renormalisation(kernel, R):
    n = 200
    x, xe = random_particles(n, 3)
    hbar = np.max(np.diff(np.concatenate([x, [x[0] + TWO_PI]])))
    W = np.empty(n)
    gaps = []
    for j in range(n):
        d_all, w_all = [], []
        for s in (1, -1):
            K = model2_weights(xe, n + j, s, R, W)
            d_all.append(xe[n + j + s * np.arange(1, K + 1)] - xe[n + j])
            w_all.append(W[:K].copy())
            assert np.all(s * W[:K] >= 0)   # W >= 0 on the right, <= 0 on the left
        d, w = np.concatenate(d_all), np.concatenate(w_all)
        Nj = np.dot(d, w)
        assert abs(w.sum() / Nj) < 1e-12                 # (2.16), first identity
        # each weight is the cell integral of w^delta over (d_{k-1}, d_k) (the last one up to
        # delta_bar), from the B-spline of reading 4 by quadrature; then (2.16)'s second
        # identity sum d W / N_j = 1 holds by the definition of N_j
        if j % 23 == 0:
            for s, dd, ww in ((1, d_all[0], w_all[0]), (-1, -d_all[1], w_all[1])):
                edges = np.concatenate([[0.0], dd[:-1], [R]])
                ref = [quad(_bspline_w, a, b, args=(R / 2,), epsabs=1e-14, epsrel=1e-13,
                            points=[R / 2])[0] for a, b in zip(edges[:-1], edges[1:])]
                assert np.allclose(s * ww, ref, rtol=1e-12, atol=1e-12 / R), (j, s)
        gaps.append(Nj - 1.0)
    gaps = np.array(gaps)
    # |N_j - 1| <= h_bar int |w| = h_bar * 2 F(R) = (8/3) h_bar / R  (proof of Lemma 4)
    assert np.all(np.abs(gaps) <= 8.0 / 3.0 * hbar / R + 1e-12)


def test_lemma4_lower_bound_can_fail():
    """Finding: N_j >= 1 (Lemma 4) fails when the last neighbour inside the horizon is
    close to x_j: the tail (x_{j+r}, x_j + delta_bar) is credited to x_{j+r}, where
    (x_{j+r} - y) < 0.  Its proof assumes nonnegative integrands; measured, not assumed."""
    R = 1.0
    x = np.array([0.0, 0.2, 1.01, 2.0, 3.0, 4.0, 5.0, TWO_PI - 1.01, TWO_PI - 0.2])
    n = x.size
    xe = np.concatenate([x - TWO_PI, x, x + TWO_PI])
    W = np.empty(n)
    Nj = 0.0
    for s in (1, -1):
        K = model2_weights(xe, n, s, R, W)
        assert K == 1
        Nj += np.dot(xe[n + s * np.arange(1, K + 1)] - xe[n], W[:K])
    assert Nj == pytest.approx(2 * 0.2 * 4 / (3 * R), rel=1e-12)   # = 0.533 < 1
    assert Nj < 1.0
