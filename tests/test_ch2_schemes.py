"""Trajectories, maximum principle and first-order convergence of the chapter-2 schemes."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from nlsph.ch2 import runs as experiments
from nlsph.ch2 import tables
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


@pytest.mark.parametrize("model,code,R", [(1, 0, 0.3), (1, 1, 0.3), (1, 0, 0.01), (2, 2, 0.3)])
def test_maximum_principle_constant_velocity(model, code, R):
    """Constant c on stationary non-uniform particles, no source, rough data:
    min u0 <= U^n <= max u0 (Lemma 2 for Model I; mu = |c| for Model II) under the CFL bound."""
    rng = np.random.default_rng(5)
    n = 128
    h = TWO_PI / n
    x0 = np.sort((np.arange(n) + 0.4 * rng.uniform(-1, 1, n)) * h)
    hmin = np.min(np.diff(np.concatenate([x0, [x0[0] + TWO_PI]])))
    c = 0.7
    dt = 0.9 * (hmin / c if model == 1 else hmin / (2 * c))
    coef = np.zeros((2, 3, 3), complex)
    fields = np.array([c, 0.0, 0.0])                     # c = 0.7, b = 0: stationary particles
    u0 = np.cos(x0) + 0.5 * np.sign(np.sin(3 * x0))      # discontinuous data
    for steps in (1, 7, 60):
        x, u, *_ = simulate(x0, u0, steps, dt, model, 1, R, code, c, coef, fields)
        assert np.allclose(x, x0, rtol=0, atol=1e-14)
        assert u.max() <= u0.max() + 1e-13 and u.min() >= u0.min() - 1e-13
    if R < hmin:
        # plain upwinding (Remark 1), where the CFL bound is sharp: beyond it the principle fails
        _, u, *_ = simulate(x0, u0, 60, 2.5 * dt, model, 1, R, code, c, coef, fields)
        assert not (u.max() <= u0.max() + 1e-13 and u.min() >= u0.min() - 1e-13)


def test_run_ends_exactly_at_T():
    for N in (160, 333, 2560):
        h = TWO_PI / N
        s = experiments.n_steps(h, 0.125, 1.0)
        assert 1.0 / s <= 0.125 * h + 1e-15 and 1.0 / (s - 1) > 0.125 * h


QUICK = load_config("quick.yaml")["ch2"]


@pytest.mark.parametrize("name", [k for k in QUICK if k.startswith("model")])   # paper runs only: stress_* and work_precision_* have their own tests
def test_first_order_on_quick_config(name):
    """Least-squares order against h (fixed) or max(h, delta) (AC) within ORDER_WINDOW."""
    cfg = QUICK[name]
    ds = experiments.run(cfg)
    table = tables.rate_table(ds)
    lo, hi = tables.ORDER_WINDOW
    fits = table.groupby([c for c in ("path", "scheme") if c in table])["lsq_order"].first()
    assert ((fits >= lo) & (fits <= hi)).all(), fits
    assert np.all(ds.error.values < 0.2)


def test_cfl_check_names_the_bound():
    cfg = dict(QUICK["model2_fixed"], c_dt=0.2)
    with pytest.raises(ValueError, match=r"c_dt=0.2 exceeds the CFL bound 0.1380 of Lemma 6"):
        experiments.check("model2_fixed", cfg)
    experiments.check("model2_fixed", dict(cfg, allow_unstable=True))
    with pytest.raises(ValueError, match="Lemma 2"):
        experiments.check("model1_fixed", dict(QUICK["model1_fixed"], c_dt=0.3))
    with pytest.raises(ValueError, match="not a Model II kernel"):
        experiments.check("model2_fixed", dict(QUICK["model2_fixed"], kernel="singular"))
