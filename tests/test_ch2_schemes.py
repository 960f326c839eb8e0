"""Trajectories, maximum principle and first-order convergence of the chapter-2 schemes."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from nlsph.ch2 import runs as experiments
from nlsph.ch2.labels import PATHS
from nlsph.ch2.schemes import positions, simulate

from conftest import load_config

TWO_PI = 2 * np.pi


def test_trajectories_match_ode_solution():
    x0 = np.linspace(0, TWO_PI, 37, endpoint=False)
    sol = solve_ivp(lambda t, x: np.sin(x), (0, 1), x0, rtol=1e-12, atol=1e-12,
                    t_eval=[0.3, 1.0])
    x = np.empty_like(x0)
    for i, t in enumerate(sol.t):
        positions(np.sin(x0 / 2), np.cos(x0 / 2), t, x, 1.0)
        assert np.max(np.abs(x - sol.y[:, i])) < 1e-9
    assert np.all(np.diff(x) > 0)                       # order preserved
    # spacing stays above h e^{-T}, the bound behind the CFL check
    assert np.min(np.diff(np.concatenate([x, [x[0] + TWO_PI]]))) >= TWO_PI / 37 * math.exp(-1)


@pytest.mark.parametrize("model,code,R", [(1, 0, 0.3), (1, 1, 0.3), (1, 0, 0.002), (2, 2, 0.3),
                                          (2, 2, 0.002)])
def test_maximum_principle_constant_velocity(model, code, R):
    """Constant c on stationary non-uniform particles, no source, rough data:
    min u0 <= U^n <= max u0 (Lemma 2 for Model I; mu = |c| for Model II) under the CFL bound.

    R = 0.002 lies below the smallest spacing (>= 0.2 h = 0.0098): Model I is plain upwinding
    (Remark 1) and Model II's viscosity mu max{delta_bar, reach} is set by the neighbour
    distance, not by delta_bar (with mu delta_bar alone the update is central, not monotone)."""
    rng = np.random.default_rng(5)
    n = 128
    h = TWO_PI / n
    x0 = np.sort((np.arange(n) + 0.4 * rng.uniform(-1, 1, n)) * h)
    hmin = np.min(np.diff(np.concatenate([x0, [x0[0] + TWO_PI]])))
    assert hmin >= 0.2 * h
    c = 0.7
    dt = 0.9 * (hmin / c if model == 1 else hmin / (2 * c))
    coef = np.zeros((2, 3, 3), complex)
    fields = np.array([c, 0.0, 0.0])                     # c = 0.7, b = 0: stationary particles
    u0 = np.cos(x0) + 0.5 * np.sign(np.sin(3 * x0))      # discontinuous data
    for steps in (1, 7, 60):
        x, u, *_ = simulate(x0, u0, steps, dt, model, 1, R, code, c, coef, fields)
        assert np.allclose(x, x0, rtol=0, atol=1e-14)
        assert u.max() <= u0.max() + 1e-13 and u.min() >= u0.min() - 1e-13
    if model == 1 and R < hmin:
        # plain upwinding (Remark 1), where the CFL bound is sharp: beyond it the principle fails
        _, u, *_ = simulate(x0, u0, 60, 2.5 * dt, model, 1, R, code, c, coef, fields)
        assert not (u.max() <= u0.max() + 1e-13 and u.min() >= u0.min() - 1e-13)


def test_run_ends_exactly_at_T():
    for N in (160, 333, 2560):
        h = TWO_PI / N
        s = experiments.n_steps(h, 0.125, 1.0)
        assert 1.0 / s <= 0.125 * h + 1e-15 and 1.0 / (s - 1) > 0.125 * h


QUICK = load_config("quick.yaml")["ch2"]


# Theorems 2, 3, 5, 6: first order in h (fixed horizon) and in max(h, delta) along the AC
# paths.  The window is stated here, not imported from nlsph.ch2.tables.  Pin: the quick
# model1_fixed starts at N = 320 because below it Model I at delta = 0.2 is pre-asymptotic
# (measured orders 0.63-0.74 between N = 160 and 320); the theorems give no rate for when
# the asymptotic range begins, so the level choice is a measurement, recorded in quick.yaml.
FIRST_ORDER = (0.8, 1.2)


def _lsq(x, e):
    return float(np.polyfit(np.log(x), np.log(e), 1)[0])


@pytest.mark.parametrize("name", [k for k in QUICK if k.startswith("model")])   # paper runs only: stress_* and work_precision_* have their own tests
def test_first_order_on_quick_config(name):
    """Least-squares order against h (fixed) or max(h, delta) (AC) within FIRST_ORDER."""
    cfg = QUICK[name]
    ds = experiments.run(cfg)
    h = 2 * np.pi / ds.N.values
    assert np.allclose(ds.h.values, h)
    err = ds.error
    models = list(err.model.values) if "model" in err.dims else [None]
    paths = list(err.path.values) if "path" in err.dims else [None]
    for m in models:
        for p in paths:
            x = h if p is None else np.maximum(h, [PATHS[str(p)](hh) for hh in h])
            for s in ds.scheme.values:
                sel = {k: v for k, v in (("model", m), ("path", p), ("scheme", s)) if v is not None}
                order = _lsq(x, err.sel(sel).values)
                assert FIRST_ORDER[0] <= order <= FIRST_ORDER[1], (sel, order)
    assert np.all(ds.error.values < 0.2)


@pytest.mark.parametrize("scheme", [1, 2])
def test_model2_first_order_with_delta_below_spacing(scheme):
    """Model II on the AC path delta_bar = h^2 (below every spacing, >= h/e): first order in h
    (Theorems 5, 6) on N = 640..2560.  The viscosity mu max{delta_bar, reach} ~ mu h keeps the
    scheme monotone; with mu delta_bar alone it is central with forward Euler, whose growth
    exp(c^2 c_dt T / (2 h)) makes rounding visible by N = 2560 (measured error 0.6)."""
    Ns = [640, 1280, 2560]
    h = np.array([2 * np.pi / N for N in Ns])
    err = [experiments.simulate_run("II", "bspline", scheme, N, hh * hh, 0.125, 1.0, True)["error"]
           for N, hh in zip(Ns, h)]
    assert FIRST_ORDER[0] <= _lsq(h, err) <= FIRST_ORDER[1], err
    assert np.all(np.asarray(err) < 2 * h)          # and bounded by C h: C = 1.36 measured (pin)


def test_cfl_check_names_the_bound():
    cfg = dict(QUICK["model2_fixed"], c_dt=0.2)
    with pytest.raises(ValueError, match=r"c_dt=0.2 exceeds the CFL bound 0.1380 of Lemma 6"):
        experiments.check("model2_fixed", cfg)
    experiments.check("model2_fixed", dict(cfg, allow_unstable=True))
    with pytest.raises(ValueError, match="Lemma 2"):
        experiments.check("model1_fixed", dict(QUICK["model1_fixed"], c_dt=0.3))
    with pytest.raises(ValueError, match="not a Model II kernel"):
        experiments.check("model2_fixed", dict(QUICK["model2_fixed"], kernel="singular"))


def test_atan2_within_two_ulp_of_libm():
    # schemes.atan2 (Cephes' atan, vectorisable) replaces math.atan2 in the trajectories
    import numba

    from nlsph.ch2.schemes import atan2, positions

    @numba.njit
    def many(y, x, out):
        for j in range(y.size):
            out[j] = atan2(y[j], x[j])

    rng = np.random.default_rng(0)
    n = 200_000
    y = rng.standard_normal(n) * 10.0 ** rng.uniform(-8, 8, n)
    x = rng.standard_normal(n) * 10.0 ** rng.uniform(-8, 8, n)
    y[:4], x[:4] = [0.0, 1.0, -1.0, 0.0], [-1.0, 1e-300, -1e-300, 2.0]
    out = np.empty(n)
    many(y, x, out)
    ref = np.arctan2(y, x)
    assert np.all(np.abs(out - ref) <= 2 * np.spacing(np.abs(ref)))
    # on the trajectories x(t) = 2 atan2(sin(x0/2) e^t, cos(x0/2)): 1 ulp of x
    x0 = np.linspace(0.0, 2 * np.pi, 4097)[:-1]
    for t in (0.0, 0.3, 1.0, 5.0):
        got = np.empty_like(x0)
        positions(np.sin(0.5 * x0), np.cos(0.5 * x0), t, got, 1.0)
        want = 2.0 * np.arctan2(np.sin(0.5 * x0) * np.exp(t), np.cos(0.5 * x0))
        assert np.all(np.abs(got - want) <= np.spacing(np.maximum(np.abs(want), 1e-300)))
