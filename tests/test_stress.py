"""Stress tests: blow-ups end cleanly with a recorded status; rate verdicts cannot hide failure."""

import math

import numpy as np
import pytest
import xarray as xr

from nlsph.ch2 import runs, sources, tables
from nlsph.ch2.schemes import simulate
from nlsph.pipeline.health import check_finite
from nlsph.analysis.rates import scatter, series_rows, verdict


def test_blowup_ends_cleanly_with_status_and_finite_errors():
    """A run far beyond the CFL bound: Model I, T = 20, c_dt = 4 (29x the Lemma-2 bound e^-20/mu... and 14x that of T = 1)."""
    cfg = {"model": "I", "kernel": "singular", "schemes": [1], "delta": 0.2, "N": [40, 80],
           "c_dt": 4.0, "T": 20.0, "allow_unstable": True}
    ds = runs.run(cfg)
    status = ds.status.values.ravel()
    assert all(s.startswith("unstable at step ") for s in status), status
    steps = ds.unstable_step.values.ravel()
    assert np.all((steps > 0) & (steps <= ds.n_steps.values))
    assert [int(s.rsplit(" ", 1)[1]) for s in status] == list(steps)
    assert np.all(np.isfinite(ds.error.values))            # no silent NaN / 1e229
    rows = tables.rate_table(ds)
    assert not rows["pass"].any()
    assert rows.reason.str.startswith("level 0: unstable at step").all()


def test_blowup_check_leaves_stable_runs_bit_identical():
    N, h = 64, 2 * math.pi / 64
    x0 = h * np.arange(N)
    coef = runs.source_coefficients("II", "bspline", 1, 0.2, False)
    args = (x0, np.cos(x0), 100, 0.1 * h, 2, 1, 0.2, 2, sources.MU, coef, sources.FIELDS)
    _, u1, c1, s1, d1 = simulate(*args, 1e300, np.empty(0))
    _, u2, c2, s2, d2 = simulate(*args, 2.0, np.full(101, np.nan))
    assert s1 == s2 == -1 and d1 == d2 == 100 and c1 == c2
    assert np.array_equal(u1, u2)


def test_blowup_reports_first_step_past_bound():
    """Classical upwinding (delta << h) at 3x its CFL limit grows by >= 5 per step on a sawtooth."""
    N = 32
    h = 2 * math.pi / N
    x0 = h * np.arange(N)
    u0 = 1e-3 * (-1.0) ** np.arange(N)
    hist = np.full(201, np.nan)
    c = 0.5
    _, u, _, k, done = simulate(x0, u0, 200, 3 * h / c, 1, 1, 1e-4, 0, c, np.zeros((2, 3, 3), complex),
                                np.array([c, 0.0, 0.0]), 1.0, hist)
    # sawtooth amplification |1 - 2 nu| = 5 per step: 1e-3 * 5^k > 1 first at k = 5
    assert k == 5 and done == 5
    assert np.max(np.abs(u)) > 1.0 and np.all(np.isfinite(u))
    assert np.allclose(hist[:6], 1e-3 * 5.0 ** np.arange(6), rtol=1e-9)
    assert np.all(np.isnan(hist[7:]))


H = 2 * np.pi / np.array([160, 320, 640, 1280])


def test_verdict_non_finite_fails_with_reason():
    ok, why = verdict(H, [0.1, 0.05, np.nan, 0.01], 1.0, (0.8, 1.2))
    assert not ok and why == "non-finite error at level 2"
    rows = series_rows({"s": 1}, H, [0.1, 0.05, np.inf, 0.01], 1.0, (0.8, 1.2), "h")
    assert not any(r["pass"] for r in rows) and rows[0]["reason"] == "non-finite error at level 2"


def test_verdict_non_monotone_fails():
    """Errors of Model II at c_dt = 8, above its CFL bound: 0.231, 0.815, 0.061."""
    ok, why = verdict(H[:3], [0.231, 0.815, 0.061], 1.0, (0.8, 1.2))
    assert not ok and why == "error not decreasing from level 0 to 1"


def test_verdict_zigzag_scatter_fails_even_with_good_fit():
    # orders 1.0, 1.6, 0.9: total variation 1.3 minus net change 0.1 = 1.2 > window width 0.4
    e = [1.0]
    for p in (1.0, 1.6, 0.9):
        e.append(e[-1] / 2 ** p)
    assert scatter([1.0, 1.6, 0.9]) == pytest.approx(1.2)
    ok, why = verdict(H, e, 1.0, (0.8, 1.2))
    assert not ok and why.startswith("observed orders scatter by 1.2 > window width 0.4")


@pytest.mark.parametrize("orders,passes", [((0.74, 0.89, 0.94), True), ((1.24, 1.07, 1.02, 1.005), True),
                                           ((0.63, 0.84, 0.91), False), ((1.75, 1.41, 1.15, 1.04, 1.01), False)])
def test_verdict_honest_monotone_series_are_not_scatter(orders, passes):
    """Archived honest series (Model I fixed horizon; ch3 Stokes/Navier pre-asymptotic): a monotone
    approach to the order is no scatter; they pass, or fail only on the least-squares window as before."""
    e = [1.0]
    for p in orders:
        e.append(e[-1] / 2 ** p)
    x = 2.0 ** -np.arange(len(e))
    assert scatter(orders) == pytest.approx(0.0, abs=1e-12)
    ok, why = verdict(x, e, 1.0, (0.8, 1.25))
    assert ok == passes
    assert why == "" if passes else why.startswith("least-squares order")


def test_check_finite_counts_and_status():
    ds = xr.Dataset({"e": ("n", [1.0, np.nan, np.inf]), "p": ("n", [np.nan, 1.0, 2.0]),
                     "s": ("n", ["a", "b", "c"])})
    check_finite(ds, allowed=("p",))
    assert ds.e.attrs["nonfinite_count"] == 2 and ds.p.attrs["nonfinite_count"] == 1
    assert ds.attrs["health_status"] == "nonfinite: e (2)"
    assert check_finite(xr.Dataset({"e": ("n", [1.0])})).attrs["health_status"] == "ok"


def test_stress_horizon_end_to_end():
    """delta = h^2/10: classical upwinding, order 1 to the local solution; delta = 1 with the local
    source: the O(delta) model error, order 0 (window +-0.2); with the nonlocal source: order 1."""
    from nlsph.ch2.experiments import stress_horizon
    from nlsph.analysis.stability import table
    ds = stress_horizon.run({"models": ["I", "II"], "N": [80, 160, 320], "c_dt": {"I": 0.25, "II": 0.125}})
    df = table(ds)
    assert list(df.columns) == ["experiment", "case", "parameter", "value", "verdict", "measure", "measure_name"]
    assert (df.experiment == "stress_horizon").all() and len(df) == 6
    assert df.verdict.str.startswith("stable").all()
    order = dict(zip(df.case, df.measure))
    for m in ("I", "II"):
        assert 0.8 <= order[f"Model {m}, h2_10, local source"] <= 1.2
        assert 0.8 <= order[f"Model {m}, one, nonlocal source"] <= 1.2
        assert abs(order[f"Model {m}, one, local source"]) <= 0.2
    for v in ds.data_vars.values():
        assert "long_name" in v.attrs and "units" in v.attrs


def test_stress_boundary_morris_conditioning_grows_like_inverse_distance():
    from nlsph.ch4.experiments import stress_boundary
    ds = stress_boundary.run({"methods": ["proposed", "morris", "morris_capped"], "deltas": [0.1], "m": 8,
                              "eps": [1e-3, 1e-6]})
    c = ds.condition.sel(delta=0.1)
    ratio = {m: float(c.sel({"method": m, "eps": 1e-6}) / c.sel({"method": m, "eps": 1e-3}))
             for m in ("proposed", "morris", "morris_capped")}
    assert 500 < ratio["morris"] < 2000                      # A ~ 1/d at the end nodes
    assert ratio["proposed"] == pytest.approx(1.0, rel=0.05)
    assert ratio["morris_capped"] == pytest.approx(1.0, rel=0.05)
    assert np.all(np.isfinite(ds.error.values)) and np.all(ds.error.values < 0.2)


# --- stress_boundary in 2D: a ring of grid nodes at eps h from the hole (dirichlet2d, box > 4)
def test_dirichlet2d_default_grid_is_the_old_one_bit_for_bit():
    """The box parameter leaves the default grid, hence every dirichlet_2d number, unchanged."""
    from nlsph.ch4.dirichlet2d.solver import Discretization, grid
    for N in (40, 60, 80):
        X1, X2, h = grid(N)
        old = -2.0 + (4.0 / N) * np.arange(N)            # the formula before the box parameter
        assert h == 4.0 / N
        assert np.array_equal(X1[:, 0], old) and np.array_equal(X2[0], old)
    D = Discretization("morris", 0.4, 40)
    assert D.box == 4.0 and D.h == 0.1
    assert np.array_equal(D.x[:, 0], np.meshgrid(old := -2.0 + 0.1 * np.arange(40), old,
                                                 indexing="ij")[0].ravel()[D.idx])


def test_stress_boundary_ring_is_the_closest_node_set_at_eps_h():
    from nlsph.ch4.dirichlet2d.solver import Discretization
    from nlsph.ch4.experiments import stress_boundary as sb
    assert sb.ring(60, 0.1) == (225, pytest.approx(15 - np.sqrt(221)))   # 15^2 = 9^2 + 12^2: 12 nodes
    assert sb.ring(80, 0.1)[0] == 386           # 400, 397, 394 = 13^2 + 15^2 are < 0.12 apart; 386 - 377: 0.23
    with pytest.raises(ValueError, match="no lattice ring"):
        sb.ring(60, 1.0)
    for eps in (1e-1, 1e-6):
        D = Discretization("proposed", 0.2, 60, box=60 / (15 - eps))
        dist = (D.r - 1.0) / D.h
        assert D.box >= 4.0
        assert dist.min() == pytest.approx(eps, rel=1e-6)
        assert np.sum(dist < eps * (1 + 1e-6)) == 12
        assert np.sort(dist)[12] > eps + 0.03                           # next ring: 226 = 15^2 + 1


def test_stress_boundary_2d_morris_grows_like_inverse_distance_proposed_and_cap_flat():
    from nlsph.ch4.experiments import stress_boundary as sb
    n_ring, _ = sb.ring(30, 1e-2)              # delta/h = 3, 731 unknowns, ring 53 = 7^2 + 2^2 (8 nodes)
    r = {(m, e): sb.case_2d(m, 0.4, 30, n_ring, e) for m in ("proposed", "morris", "morris_capped")
         for e in (1e-2, 1e-5)}
    ratio = {m: r[m, 1e-5]["condition_2d"] / r[m, 1e-2]["condition_2d"] for m in ("proposed", "morris", "morris_capped")}
    assert 500 < ratio["morris"] < 2000                      # A ~ 1/d on the ring's rows, as in 1D
    assert ratio["proposed"] == pytest.approx(1.0, rel=0.05)   # no distance in the normalisation
    assert ratio["morris_capped"] == pytest.approx(1.0, rel=0.05)
    for m in ("proposed", "morris", "morris_capped"):
        a, b = r[m, 1e-2], r[m, 1e-5]
        assert b["distance_2d"] == pytest.approx(1e-5, rel=1e-6) and b["n_closest_2d"] == 8
        assert b["inverse_norm_2d"] == pytest.approx(a["inverse_norm_2d"], rel=0.1)   # the damage is in ||A||
        assert abs(b["iterations_2d"] - a["iterations_2d"]) <= 2                      # the Jacobi sweeps absorb it
        assert b["error_2d"] == pytest.approx(a["error_2d"], rel=0.05) and b["solver_difference_2d"] < 1e-8


def test_stress_boundary_2d_keys_all_or_none():
    from nlsph.ch4.experiments import stress_boundary as sb
    cfg = {"methods": ["proposed"], "deltas": [0.1], "m": 8, "eps": [0.5, 1e-3],
           "methods_2d": ["proposed"], "delta_2d": 0.4, "h_ratio_2d": 4, "eps_2d": [1e-1, 1e-3]}
    sb.check("stress_boundary", cfg)
    with pytest.raises(ValueError, match="all or none"):
        sb.check("stress_boundary", {k: v for k, v in cfg.items() if k != "h_ratio_2d"})
    with pytest.raises(ValueError, match="not an even integer"):
        sb.check("stress_boundary", {**cfg, "delta_2d": 0.3})


@pytest.mark.slow
def test_stress_boundary_2d_condition_estimate_is_the_exact_inf_norm():
    """onenormest on the SuperLU factors against the dense inverse (1283 unknowns)."""
    from nlsph.ch4.dirichlet2d.baseline import sparse_matrix
    from nlsph.ch4.dirichlet2d.solver import Discretization
    from nlsph.ch4.experiments import stress_boundary as sb
    import scipy.sparse.linalg as spla
    n_ring, _ = sb.ring(40, 0.1)
    for m, e in (("proposed", 1e-1), ("morris", 1e-4)):
        A = sparse_matrix(Discretization(m, 0.4, 40, box=40 / (np.sqrt(n_ring) - e))).tocsc()
        est = sb._inverse_norm_inf(spla.splu(A, permc_spec="MMD_AT_PLUS_A"), A.shape[0])
        exact = np.abs(np.linalg.inv(A.toarray())).sum(axis=1).max()
        assert exact / 3 <= est <= exact * (1 + 1e-12)              # a lower bound, within Higham's factor
        assert est == pytest.approx(exact, rel=1e-6)                # and exact on these matrices (measured)


@pytest.mark.slow
def test_stress_boundary_quick_config_2d_verdicts(quick_config):
    from nlsph.ch4.experiments import stress_boundary as sb
    ds = sb.run(quick_config["ch4_1d"]["stress_boundary"])
    v = dict(zip(ds.case.values, ds.verdict.values))
    assert v["2D morris, delta=0.4, N=40"].startswith("unstable at eps = 1e-06")   # 5.8e4 at 1e-3
    assert v["2D proposed, delta=0.4, N=40"].startswith("stable")
    assert v["2D morris_capped, delta=0.4, N=40"].startswith("stable")
    for name, var in ds.variables.items():
        assert var.attrs.get("long_name") and var.attrs.get("units"), name


@pytest.mark.slow
def test_stress_boundary_figure_with_and_without_2d_row():
    """Old 1D-only results still draw (one row); with the *_2d arrays a second row, colours by method.
    (~1.1 s of CPU for the two figures, several s of wall on a loaded machine: slow tier.)"""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from nlsph.ch4.figures import stress_boundary as fig_fn
    eps, eps2 = [0.5, 1e-3], [1e-1, 1e-4]
    one = np.ones((2, 1, 2))
    ds = xr.Dataset({k: (("method", "delta", "eps"), one) for k in ("condition", "inverse_norm", "matrix_norm", "error")},
                    coords={"method": ["proposed", "morris"], "delta": [0.1], "eps": eps})
    assert fig_fn(ds).axes.__len__() == 3
    two = ds.assign({k: (("method_2d", "eps_2d"), np.ones((2, 2))) for k in
                     ("condition_2d", "iterations_2d", "iterations_bare_2d", "error_2d")}).assign_coords(
        method_2d=["morris_capped", "morris"], eps_2d=eps2)
    fig = fig_fn(two)
    assert len(fig.axes) == 6
    colour = {ln.get_label(): ln.get_color() for ax in fig.axes for ln in ax.get_lines() if not ln.get_label().startswith("_")}
    assert colour["morris"] == fig.axes[0].get_lines()[1].get_color() == fig.axes[3].get_lines()[1].get_color()
    plt.close("all")


def test_verdict_stalled_series_fails_whatever_the_fit():
    """Radial Morris, 0.1-perturbed, delta/h = 2 (observed orders 1.80, 0.44, 0.06): the errors stop
    falling; with expected order 1 the fit 0.73 would sit in [0.7, 1.3], the stall check fails it."""
    e = [1.0]
    for p in (1.80, 0.44, 0.06):
        e.append(e[-1] / 2 ** p)
    x = 2.0 ** -np.arange(len(e))
    ok, why = verdict(x, e, 1.0, (0.5, 1.3))
    assert not ok and why.startswith("errors stall: last observed order 0.06")
