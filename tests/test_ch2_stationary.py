"""Stationary particles (Theorems 1, 4), truncation errors (Lemmas 1, 3, 5, 7), CFL bounds (Lemmas 2, 6).

The CFL cases have closed forms: constant c > 0 on a uniform stationary grid with the
horizon below the spacing (one neighbour per side), where scheme (2.5) is first-order
upwinding, L = (c/h)(I - S), and scheme (2.18) with mu >= c is the three-point scheme
c (u_{j+1} - u_{j-1})/(2h) - (mu/(2h)) (u_{j+1} - 2u_j + u_{j-1}) (upwinding for mu = c).
Their largest stable forward-Euler steps are h/c and h/mu (von Neumann, worst at the
sawtooth theta = pi); Lemma 2's bound h/||c|| is sharp there, Lemma 6's h/(2 mu) has a
factor 2 to spare.  The thresholds are computed by the machinery ``stress_cfl`` uses
(``stress.step_operator``, ``critical_dt``, ``positivity_dt``) and must equal the closed
forms to rounding, so that a bound or a threshold off by even 1e-9 fails.
"""

import math

import numpy as np
import pytest

from nlsph.ch2 import stationary as st
from nlsph.ch2 import stress, tables
from nlsph.ch2.experiments import stationary as stationary_exp
from nlsph.ch2.experiments import truncation as truncation_exp
from nlsph.ch2.schemes import simulate

N_CFL = 64
H = 2 * math.pi / N_CFL
REL = 1e-9


def _step_matrix(model, c, R, mu=0.0):
    return stress.step_operator(model, 1, N_CFL, R, 0.0, mu=mu, fields=np.array([c, 0.0, 0.0]))


@pytest.mark.parametrize("c", [0.7, 1.3])
def test_cfl_model1_one_neighbour_is_upwinding_with_threshold_h_over_c(c):
    """Lemma 2: dt <= h/||c||; one neighbour (delta = h/2): the exact threshold is h/c."""
    L = _step_matrix("I", c, 0.5 * H)
    assert np.allclose(L, (c / H) * (np.eye(N_CFL) - np.roll(np.eye(N_CFL), -1, axis=1)), rtol=0, atol=1e-12 / H)
    lam = np.linalg.eigvals(L)
    lemma2 = H / c
    assert stress.positivity_dt(L) == pytest.approx(lemma2, rel=REL)        # Lemma 2 is sharp here
    # stress_cfl's step-matrix threshold: |1 - dt lam| <= 1 + dt g with g = 2 ||c'|| = 4/3 (section
    # 2.3's c; g_L = 0).  With a = 1 - cos theta, dt <= 2 (k a + g) / (2 k^2 a - g^2), k = c/h,
    # decreasing in a: worst at theta = pi, dt = 2 / (2k - g) = h / (c - g h / 2) -> h/c as h -> 0.
    # (g = 0 is not a usable allowance: the conserved mode lam = 0 then enters at rounding level.)
    g = 2 * stress.C_PRIME
    assert stress.critical_dt(lam) == pytest.approx(H / (c - g * H / 2), rel=REL)


@pytest.mark.parametrize("mu_factor", [1.0, 2.0])
def test_cfl_model2_one_neighbour_threshold_h_over_mu_twice_lemma6(mu_factor):
    """Lemma 6: dt <= h/(2 mu); delta_bar = h/2, mu >= c: the exact threshold is h/mu."""
    c = 0.7
    mu = mu_factor * c
    L = _step_matrix("II", c, 0.5 * H, mu)
    eye, right, left = np.eye(N_CFL), np.roll(np.eye(N_CFL), 1, axis=1), np.roll(np.eye(N_CFL), -1, axis=1)
    three_point = c * (right - left) / (2 * H) - mu / (2 * H) * (right - 2 * eye + left)
    assert np.allclose(L, three_point, rtol=0, atol=1e-12 / H)
    lam = np.linalg.eigvals(L)
    lemma6 = H / (2 * mu)
    assert stress.positivity_dt(L) / lemma6 == pytest.approx(2.0, rel=REL)
    # lam = (mu/h) a + i (c/h) sin theta: for mu >= c the threshold of |1 - dt lam| <= 1 + dt g is
    # again decreasing in a (derivative -12 q^3 a^2 - 12 q^2 a g - 4 q^2 g - 4 q g^2 < 0 for mu = 2c,
    # q = c/h; as for Model I when mu = c): dt = 2 / (2 mu/h - g) -> h/mu = 2 x Lemma 6's bound
    g = 2 * stress.C_PRIME
    assert stress.critical_dt(lam) == pytest.approx(H / (mu - g * H / 2), rel=REL)


@pytest.mark.parametrize("model", ["I", "II"])
def test_cfl_sawtooth_time_stepping_changes_at_the_closed_form(model):
    """Forward Euler on the sawtooth (-1)^j: amplification 1 - 2 dt/dt_crit per step exactly,
    dt_crit = h/c (Model I) or h/mu (Model II, mu = c): bounded just below, growing just above."""
    c = 0.7
    u0 = (-1.0) ** np.arange(N_CFL)
    x0 = H * np.arange(N_CFL)
    code = 0 if model == "I" else 2
    crit = H / c
    umax = {}
    for ratio in (0.99, 1.01):
        _, u, _, unstable, _ = simulate(x0, u0, 50, ratio * crit, 1 if model == "I" else 2, 1, 0.5 * H, code,
                                        c, np.zeros((2, 3, 3), complex), np.array([c, 0.0, 0.0]), 1e300,
                                        np.empty(0))
        assert unstable < 0
        assert np.allclose(u, (1 - 2 * ratio) ** 50 * u0, rtol=1e-10)
        umax[ratio] = np.max(np.abs(u))
    assert umax[0.99] < 1.0 < 2.5 < umax[1.01]


def _interior(x, R):
    return (x > R + 0.1) & (x < 2 * math.pi - R - 0.1)


@pytest.mark.parametrize("layout", ["graded", "jittered"])
@pytest.mark.parametrize("R", [0.01, 0.3])
def test_weights_reproduce_constants_and_linears(layout, R):
    """Remark 2 (sum_k (x_j - x_{j-k}) W^L = 1) and Lemma 4 (2.16): with constant c, scheme (2.5)
    gives (c u)_x exactly for u = 1 and u = x, and so does A^h - mu max{...} D^h of (2.18)."""
    c = 0.45
    x = st.layout(layout, 200, seed=3)
    inner = _interior(x, R)
    fields = np.array([c, 0.0, 0.0])
    for model, mu in (("I", 0.0), ("II", 0.8)):
        for u, exact in ((np.ones_like(x), 0.0), (x.copy(), c)):
            op = st.apply_operator(model, x, u, R, mu=mu, fields=fields)
            assert np.max(np.abs(op[inner] - exact)) < 1e-11, (model, exact)


def test_layouts():
    for N in (160, 1280):
        h = 2 * math.pi / N
        for name in st.LAYOUTS:
            x = st.layout(name, N)
            assert x.size == N and np.all(np.diff(x) > 0) and 0 <= x[0] and x[-1] < 2 * math.pi
            st.upwind_left(x)                               # no particle at a zero of c
            hbar, hlow = st.spacings(x)
            assert {"uniform": (1, 1), "graded": (1.5, 0.5), "jittered": (1.6, 0.4)}[name][0] * h >= hbar * (1 - 1e-9)
        assert st.spacings(st.layout("graded", N))[1] == pytest.approx(0.5 * h, rel=1e-3)
    with pytest.raises(ValueError, match="layout='random'"):
        st.layout("random", 10)
    with pytest.raises(ValueError, match="zero of c"):
        st.upwind_left(2 * math.pi / 64 * np.arange(64))   # x_j = j h, 8 | N: x = pi/4 is a particle


def test_stationary_first_order_small_sweep():
    """Theorems 1, 4: time-extrapolated error of order 1 (window 0.8-1.2) against h_bar or
    max(h_bar, delta) on graded and jittered particles, fixed horizon and delta = h^2."""
    cfg = {"models": ["I", "II"], "layouts": ["graded", "jittered"], "paths": ["fixed", "h2"], "delta": 0.2,
           "N": [160, 320, 640], "cfl": 0.8}
    stationary_exp.check("stationary", cfg)
    df = tables.stationary_table(stationary_exp.run(cfg))
    per = df.groupby(["model", "layout", "path"]).first()
    assert len(per) == 8
    assert per["pass"].all(), per[["lsq_order", "reason"]]
    assert per["lsq_order"].between(*tables.ORDER_WINDOW).all()
    # the time-stepping part is a sizeable share of the plain error (why the rate is fitted to the
    # extrapolated error): Model II on the fixed horizon, > 50 % on every layout
    assert (df.query("model == 'II' and path == 'fixed'").time_share > 0.5).all()


def test_truncation_orders_small_sweep():
    """Lemmas 1, 3, 5, 7 on uniform and graded particles: each claimed series at least first order;
    Model II's A^h on the uniform layout with delta = 4h second order (symmetric sums), measured."""
    cfg = {"layouts": ["uniform", "graded"], "paths": ["fixed", "4h", "h2"], "delta": 0.2,
           "N": [640, 1280, 2560]}
    truncation_exp.check("truncation", cfg)
    ds = truncation_exp.run(cfg)
    df = tables.truncation_table(ds)
    per = df.groupby(["quantity", "layout", "path"]).first()
    assert set(per.index.get_level_values("quantity")) == set(tables.TRUNCATION_CLAIMS)
    assert per["pass"].all(), per[["lsq_order", "reason"]]
    assert per.loc[("lemma1", "graded", "fixed"), "lsq_order"] == pytest.approx(1.0, abs=0.15)
    assert per.loc[("lemma7_V", "graded", "h2"), "lsq_order"] == pytest.approx(1.0, abs=0.05)
    assert per.loc[("lemma7_A", "uniform", "4h"), "lsq_order"] > 1.8
    # Lemma 3 on the fixed horizon tends to the O(delta) gap: no rate, and not in the table
    e = ds.error.sel(quantity="lemma3", layout="graded", path="fixed").values
    assert e[-1] > 0.5 * e[0]


def test_bound_rows_pass_faster_fail_slower():
    x = 2.0 ** -np.arange(4)
    fast = tables.bound_rows({}, x, x**2, 1.0, "h")
    assert fast[0]["pass"] and "faster than the stated bound" in fast[0]["reason"]
    slow = tables.bound_rows({}, x, x**0.7, 1.0, "h")
    assert not slow[0]["pass"] and "below 0.8" in slow[0]["reason"]
    late = tables.bound_rows({}, x, np.array([1.0, 0.5, 0.25, 0.2]), 1.0, "h")
    assert not late[0]["pass"]


def test_checks_name_the_parameter():
    cfg = {"models": ["I"], "layouts": ["graded"], "paths": ["fixed"], "N": [16, 32], "cfl": 1.2}
    with pytest.raises(ValueError, match=r"cfl=1.2 must be in \(0, 1\]"):
        stationary_exp.check("stationary", cfg)
    with pytest.raises(ValueError, match="N=.*strictly increasing"):
        truncation_exp.check("truncation", {"layouts": ["graded"], "paths": ["fixed"], "N": [32, 16]})
