"""Figures, tables and benchmark summaries on small constructed datasets.

Figures are checked by their plotted data (the line and mesh data of the axes equal the
dataset's values), tables by their verdicts on errors with a known order, against windows
stated here.  Nothing is recomputed from a run, so this file is fast.
"""

import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402

from nlsph.ch2 import figures as f2  # noqa: E402
from nlsph.ch2 import tables as t2  # noqa: E402
from nlsph.ch3 import figures as f3  # noqa: E402
from nlsph.ch3 import tables as t3  # noqa: E402
from nlsph.ch4.dirichlet2d import figures as f42  # noqa: E402

RNG = np.random.default_rng(3)
ORDER1 = (0.8, 1.25)   # chapter-3 "order 1" window, stated here
ORDER2 = (1.8, 2.25)


def _lines(ax, label=None):
    return [ln for ln in ax.get_lines() if label is None or ln.get_label() == label]


def _line(ax, label):
    found = _lines(ax, label)
    assert len(found) == 1, (label, [ln.get_label() for ln in ax.get_lines()])
    return found[0]


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


# ----------------------------------------------------------------------------- chapter 2
def _ch2_fixed():
    N = np.array([80, 160, 320])
    h = 2 * np.pi / N
    err = np.stack([0.3 * h, 0.5 * h]) * (1 + 0.01 * RNG.standard_normal((2, 3)))
    return xr.Dataset({"error": (("scheme", "N"), err), "h": ("N", h), "delta": 0.2},
                      coords={"scheme": [1, 2], "N": N})


def _ch2_ac(models=("I", "II")):
    N = np.array([160, 320, 640])
    h = 2 * np.pi / N
    paths = ["4h", "sqrt_h", "h2"]
    delta = np.stack([4 * h, np.sqrt(h), h * h])
    err = RNG.uniform(1e-3, 1e-2, (len(models), 3, 2, 3))
    ds = xr.Dataset({"error": (("model", "path", "scheme", "N"), err), "h": ("N", h),
                     "delta": (("path", "N"), delta)},
                    coords={"model": list(models), "path": paths, "scheme": [1, 2], "N": N})
    return ds if len(models) > 1 else ds.isel(model=0, drop=True)


def test_fig2_1_plots_the_errors_against_h():
    ds = _ch2_fixed()
    fig = f2.fig2_1(ds)
    ax = fig.axes[0]
    for s, eq in ((1, "(2.10)"), (2, "(2.12)")):
        ln = _line(ax, f"Scheme {s} {eq}")
        assert np.array_equal(ln.get_xdata(), ds.h.values)
        assert np.array_equal(ln.get_ydata(), ds.error.sel(scheme=s).values)
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    slope = _line(ax, "slope 1")
    y = slope.get_ydata()
    assert np.allclose(np.diff(np.log(y)) / np.diff(np.log(slope.get_xdata())), 1.0)


def test_fig2_2_one_panel_per_path_with_x_max_h_delta():
    ds = _ch2_ac(("I",))
    fig = f2.fig2_2(ds)
    assert len(fig.axes) == 3
    for ax, p in zip(fig.axes, ds.path.values):
        x = np.maximum(ds.h.values, ds.delta.sel(path=p).values)
        ln = _line(ax, "Scheme 2 (2.12)")
        assert np.array_equal(ln.get_xdata(), x)
        assert np.array_equal(ln.get_ydata(), ds.error.sel(path=p, scheme=2).values)


def test_fig2_5_lines_are_model_I_and_II_errors():
    ds = _ch2_ac()
    fig = f2.fig2_5(ds)
    for ax, p in zip(fig.axes, ds.path.values):
        for m, tag, eqs in (("I", "m1", ("(2.10)", "(2.12)")), ("II", "m2", ("(2.21)", "(2.23)"))):
            for s, eq in zip((1, 2), eqs):
                ln = _line(ax, f"{tag} scheme {s} {eq}")
                assert np.array_equal(ln.get_ydata(), ds.error.sel(model=m, path=p, scheme=s).values)
                assert ln.get_linestyle() == ("-" if m == "I" else "--")


def test_accuracy_table_fig2_5_verdict():
    """Model II is 'more accurate' exactly where its error is the smaller one."""
    ds = _ch2_ac()
    e = ds.error.values.copy()
    e[1] = e[0] / 2                               # Model II twice as accurate everywhere ...
    e[1, 1, 1, :] = e[0, 1, 1, :] * 3             # ... except sqrt_h, scheme 2 (the thesis' exception)
    ds["error"] = (ds.error.dims, e)
    df = t2.accuracy_table(ds)
    assert len(df) == 3 * 2 * 3
    exc = (df.path == "sqrt_h") & (df.scheme == 2)
    assert not df.loc[exc, "model_II_more_accurate"].any()
    assert df.loc[~exc, "model_II_more_accurate"].all()
    assert np.allclose(df.loc[~exc, "ratio_I_over_II"], 2.0)
    assert np.allclose(df.loc[exc, "ratio_I_over_II"], 1 / 3)
    row = df[(df.path == "h2") & (df.scheme == 1) & (df.N == 320)].iloc[0]
    assert row.error_model_I == ds.error.sel(model="I", path="h2", scheme=1, N=320)


def test_ch2_rate_table_orders_and_verdict():
    ds = _ch2_fixed()
    h = ds.h.values
    ds["error"] = (("scheme", "N"), np.stack([0.4 * h, 0.2 * h**0.5]))   # order 1, order 1/2
    df = t2.rate_table(ds)
    fit = df.groupby("scheme").lsq_order.first()
    assert fit[1] == pytest.approx(1.0) and fit[2] == pytest.approx(0.5)
    verdict = df.groupby("scheme")["pass"].first()
    assert bool(verdict[1]) and not bool(verdict[2])
    assert list(df.N) == [80, 160, 320] * 2


# ----------------------------------------------------------------------------- chapter 3
DELTA = np.array([0.1, 0.05, 0.025])
ANGLES = np.array([0.0, 0.2 * np.pi])


def _ch3_stokes(p_u=1.0):
    err = np.stack([np.stack([c * DELTA**p for c in (1.0, 1.3)]) for p in (p_u, 1.0, 1.0)])
    par = np.stack([0.5 * DELTA**2, DELTA / np.pi, 1e-16 * np.ones(3)])
    return xr.Dataset({"error": (("quantity", "n_angle", "delta"), err),
                       "error_xi_parallel_n": (("quantity", "delta"), par)},
                      coords={"quantity": ["u", "p", "div"], "n_angle": ANGLES, "delta": DELTA})


def test_ch3_stokes_steady_table_verdicts():
    df = t3.stokes_steady(_ch3_stokes())
    fixed = df[df.forcing == "fixed"]
    assert np.allclose(fixed.lsq_order, 1.0) and fixed["pass"].all()
    assert ((fixed.window_low == ORDER1[0]) & (fixed.window_high == ORDER1[1])).all()
    par = df[df.forcing == "xi_parallel_n"]
    u = par[par.quantity == "u"]
    assert np.allclose(u.lsq_order, 2.0) and (u.expected_order == 2.0).all() and u["pass"].all()
    assert ((u.window_low == ORDER2[0]) & (u.window_high == ORDER2[1])).all()
    bad = t3.stokes_steady(_ch3_stokes(p_u=0.5))
    b = bad[(bad.forcing == "fixed") & (bad.quantity == "u")]
    assert np.allclose(b.lsq_order, 0.5) and not b["pass"].any()


def test_ch3_order_rows_adds_finest3_with_four_levels():
    d = np.array([0.2, 0.1, 0.05, 0.025])
    e = np.array([0.3, 0.1, 0.05, 0.025])            # pre-asymptotic first level
    rows = pd.DataFrame(t3.order_rows({"s": 1}, d, e, 1.0))
    assert set(rows.fit) == {"all", "finest3"}
    assert rows[rows.fit == "finest3"].lsq_order.iloc[0] == pytest.approx(1.0)
    assert rows[rows.fit == "all"].lsq_order.iloc[0] > 1.1


def test_ch3_navier_tables_expect_order_two_at_lambda_minus_mu():
    ll = np.array([-1.0, 1.0])
    e = np.stack([np.stack([DELTA**2] * 2), np.stack([DELTA] * 2)])
    ds = xr.Dataset({"error": (("lame_lambda", "n_angle", "delta"), e),
                     "energy_error": (("lame_lambda", "n_angle", "delta"), 2 * e),
                     "velocity_error": (("lame_lambda", "n_angle", "delta"), 3 * e)},
                    coords={"lame_lambda": ll, "n_angle": ANGLES, "delta": DELTA}, attrs={"mu": 1.0})
    for fn in (t3.navier_steady, t3.navier_dynamic):
        df = fn(ds)
        assert df["pass"].all()
        assert (df[df.lame_lambda == -1.0].expected_order == 2.0).all()
        assert (df[df.lame_lambda == 1.0].expected_order == 1.0).all()
    # an order-1 error at lambda = -mu fails the order-2 window
    ds["error"] = (ds.error.dims, np.stack([np.stack([DELTA] * 2)] * 2))
    df = t3.navier_steady(ds)
    assert not df[(df.lame_lambda == -1.0) & (df.norm == "L2")]["pass"].any()


def test_ch3_unsteady_helmholtz_spectral_lemma15_bounds_tables():
    e = np.stack([DELTA, 2 * DELTA])
    du = xr.Dataset({"error": (("n_angle", "delta"), e), "initial_projection_error": (("n_angle", "delta"), e)},
                    coords={"n_angle": ANGLES, "delta": DELTA})
    df = t3.stokes_unsteady(du)
    assert len(df) == 2 * 2 * 3 and df["pass"].all()
    fld = ["a", "b"]
    hz = xr.Dataset({v: (("field", "n_angle", "delta"), np.stack([e, e ** 0.5])) for v in ("p_error", "q_error")}
                    | {v: (("field", "n_angle", "delta"), np.full((2, 2, 3), 1e-15))
                       for v in ("reconstruction_error", "rotational_divergence")}
                    | {"potential_bound": (("field", "n_angle", "delta"), np.full((2, 2, 3), 1.1))},
                    coords={"field": fld, "n_angle": ANGLES, "delta": DELTA})
    df = t3.helmholtz(hz)
    assert df[df.field == "a"]["pass"].all() and not df[df.field == "b"]["pass"].any()
    assert (df.reconstruction_error == 1e-15).all()
    sp = xr.Dataset({"error_N": ("N", [1e-2, 1e-5, 1e-9]), "path_delta": ("level", DELTA),
                     "path_error": ("level", 3 * DELTA)}, coords={"N": [4, 8, 16]})
    df = t3.spectral_modes(sp)
    fixed = df[df.series == "fixed_delta"]
    assert np.allclose(fixed.log10_error_drop.values[1:], [3.0, 4.0])
    assert df[df.series == "path"]["pass"].all()
    kern = ["constant", "sine"]
    lm = xr.Dataset({"mass": ("kernel", [1.0, 1.0]), "rho_min": ("kernel", [0.0, -0.1]),
                     "closed_form_error": ("kernel", [1e-14, 1e-13]),
                     "E_plus": (("kernel", "delta"), [[2.0], [4.0]]),
                     "E_minus": (("kernel", "delta"), [[2.0], [4.0]]),
                     "E_bond": (("kernel", "delta"), [[2.0 * (1 + 1e-9)], [4.0]])},
                    coords={"kernel": kern, "delta": [1.0], "nonincreasing": ("kernel", [True, False])})
    df = t3.lemma15_kernel(lm)
    assert df.rel_diff_bond.iloc[0] == pytest.approx(1e-9, rel=1e-6)
    assert list(df.nonincreasing) == [True, False]
    ops, kk = ["half", "full", "star"], ["constant"]
    sb = xr.Dataset({"min_abs": (("op", "kernel", "delta"), np.ones((3, 1, 3))),
                     "lower_envelope": (("op", "kernel", "delta"), np.ones((3, 1, 3))),
                     "max_ratio": (("op", "kernel", "delta"), [[[0.99, 0.99, 0.99]], [[0.99] * 3], [[3.0] * 3]]),
                     "quadrature_check": ("kernel", [1e-14]), "im_anisotropy": ("kernel", [1e-15])},
                    coords={"op": ops, "kernel": kk, "delta": DELTA})
    df = t3.symbol_bounds(sb)
    assert df[df.op != "star"].upper_bound_ok.all() and not df[df.op == "star"].upper_bound_ok.any()


def test_fig3_symbol_bounds_and_map_plot_the_dataset():
    kp = np.geomspace(0.01, 100, 7)
    ops, kk = ["half", "full", "star"], ["constant", "frac1"]
    sb = xr.Dataset({"lower_envelope": (("op", "kernel", "delta"), RNG.uniform(0.1, 1, (3, 2, 3))),
                     "max_ratio": (("op", "kernel", "delta"), RNG.uniform(0.9, 1, (3, 2, 3))),
                     "profile": (("op", "kernel", "k"), RNG.uniform(0.1, 1, (3, 2, 7))),
                     "abs_map": (("map_op", "xi1", "xi2"), RNG.uniform(0, 5, (2, 5, 5)))},
                    coords={"op": ops, "kernel": kk, "delta": DELTA, "k": kp, "map_op": ["half", "full"],
                            "xi1": np.arange(-2, 3.0), "xi2": np.arange(-2, 3.0)}, attrs={"map_delta": 0.2})
    fig = f3.fig3_symbol_bounds(sb)
    a0, a1, a2 = fig.axes[:3]
    ln = _line(a0, "frac1, full")
    assert np.array_equal(ln.get_ydata(), sb.lower_envelope.sel(kernel="frac1", op="full").values)
    ys = [ln.get_ydata() for ln in a1.get_lines()]
    assert any(np.array_equal(y, sb.max_ratio.sel(kernel="constant", op="half").values) for y in ys)
    ln = _line(a2, "constant, half")
    assert np.array_equal(ln.get_xdata(), kp)
    assert np.array_equal(ln.get_ydata(), sb.profile.sel(kernel="constant", op="half").values)
    fig = f3.fig3_symbol_map(sb)
    for ax, op in zip(fig.axes[:2], ["half", "full"]):
        mesh = ax.collections[0]
        assert np.array_equal(np.asarray(mesh.get_array()).reshape(5, 5), sb.abs_map.sel(map_op=op).values.T)


def test_fig3_stokes_navier_rho_spectral_plot_the_dataset():
    ds = _ch3_stokes()
    du = xr.Dataset({"error": (("n_angle", "delta"), np.stack([DELTA, 2 * DELTA]))},
                    coords={"n_angle": ANGLES, "delta": DELTA})
    fig = f3.fig3_stokes(ds, du)
    ln = _line(fig.axes[0], "p, n at 0.2$\\pi$")
    assert np.array_equal(ln.get_ydata(), ds.error.sel(quantity="p", n_angle=ANGLES[1]).values)
    ln = _line(fig.axes[1], "n at 0.2$\\pi$")
    assert np.array_equal(ln.get_ydata(), du.error.sel(n_angle=ANGLES[1]).values)
    ll = np.array([-1.0, 1.0])
    e = RNG.uniform(1e-3, 1e-2, (2, 2, 3))
    nv = xr.Dataset({"error": (("lame_lambda", "n_angle", "delta"), e),
                     "energy_error": (("lame_lambda", "n_angle", "delta"), 2 * e)},
                    coords={"lame_lambda": ll, "n_angle": ANGLES, "delta": DELTA}, attrs={"mu": 1.0})
    nd = nv.assign(error=3 * nv.error)
    fig = f3.fig3_navier(nv, nd)
    ln = _line(fig.axes[0], "$\\lambda$=-1, n at 0$\\pi$")
    assert np.array_equal(ln.get_ydata(), e[0, 0])
    ys = [ln.get_ydata() for ln in fig.axes[2].get_lines()]
    assert any(np.array_equal(y, 3 * e[1, 1]) for y in ys)
    a = np.linspace(0.05, 0.95, 10)
    rho = xr.Dataset({"rho": (("kernel", "a"), np.stack([2 * a**3, np.sin(np.pi * a) - 0.2])),
                      "mass": ("kernel", [1.0, 1.0])}, coords={"kernel": ["constant", "sine"], "a": a})
    fig = f3.fig3_rho(rho)
    ln = _line(fig.axes[0], "sine (mass 1.000000)")
    assert np.array_equal(ln.get_ydata(), rho.rho.sel(kernel="sine").values)
    sp = xr.Dataset({"error_N": ("N", [1e-2, 1e-5, 1e-9]), "path_delta": ("level", DELTA),
                     "path_error": ("level", 3 * DELTA), "path_discretisation_error": ("level", DELTA / 10)},
                    coords={"N": [4, 8, 16]}, attrs={"delta": 0.2})
    fig = f3.fig3_spectral(sp)
    assert np.array_equal(fig.axes[0].get_lines()[0].get_ydata(), sp.error_N.values)
    assert np.array_equal(_line(fig.axes[1], "Fourier error alone").get_ydata(), DELTA / 10)


# ----------------------------------------------------------------------------- chapter 4 (2D)
def _ch4_2d(with_map=True):
    methods = ["proposed", "morris", "constant"]
    d = np.array([0.2, 0.1, 0.05])
    e = np.stack([1e-2 * (d / 0.2) ** 2, 2e-2 * (d / 0.2) ** 2, 3e-2 * d / 0.2])
    ds = xr.Dataset({"error": (("method", "delta"), e), "discretization_error": (("method", "delta"), e / 50),
                     "x1_max": (("method", "delta"), np.full((3, 3), 1.05)),
                     "x2_max": (("method", "delta"), np.full((3, 3), 0.1))},
                    coords={"method": methods, "delta": d}, attrs={"h_ratio": 3, "map_delta": 0.1})
    if with_map:
        x = np.linspace(-1.5, 1.5, 7)
        ds["error_map"] = (("method", "map_x1", "map_x2"), RNG.standard_normal((3, 7, 7)))
        ds = ds.assign_coords(map_x1=x, map_x2=x)
    return ds


def test_fig4_2d_error_and_maps_plot_the_dataset():
    ds = _ch4_2d()
    fig = f42.fig4_2d_error(ds)
    ax = fig.axes[0]
    for m in ds.method.values:                                  # the methods the dataset has
        ln = _line(ax, f42.LABELS[str(m)])
        assert np.array_equal(ln.get_xdata(), ds.delta.values)
        assert np.array_equal(ln.get_ydata(), ds.error.sel({"method": m}).values)
    ys = [ln.get_ydata() for ln in ax.get_lines()]
    assert any(np.array_equal(y, ds.discretization_error.sel({"method": "morris"}).values) for y in ys)
    fig = f42.fig4_2d_maps(ds)
    for ax, m in zip(fig.axes[:3], ds.method.values):          # then the colour bars
        mesh = ax.collections[0]
        assert np.array_equal(np.asarray(mesh.get_array()).reshape(7, 7), ds.error_map.sel({"method": m}).values.T)
        vmin, vmax = mesh.get_clim()
        assert vmax == pytest.approx(np.abs(ds.error_map.sel({"method": m})).max()) and vmin == -vmax


def test_fig4_2d_table_plots_value_and_gap():
    d = np.array([0.1, 0.05, 0.025])
    v = 0.3 * d**3
    ds = xr.Dataset({"value": ("delta", v), "paper_value": ("delta", v * (1 + 0.35 * d**2)),
                     "relative_difference": ("delta", 0.35 * d**2),
                     "method_difference": ("delta", [1e-14, 0.0, 1e-15]),
                     "thesis_leading_term": ("delta", 1 / d), "morris_truncation": ("delta", [2.0, 2.0, 2.0])},
                    coords={"delta": d})
    fig = f42.fig4_2d_table(ds)
    a, b, c = fig.axes[:3]
    assert np.array_equal(_line(a, "ours: eps |B ∩ U|").get_ydata(), v)
    assert np.array_equal(_line(b, "|printed - ours| / ours").get_ydata(), 0.35 * d**2)
    assert np.array_equal(_line(b, "|quad - closed| / closed").get_ydata(), [1e-14, 1e-17, 1e-15])
    assert np.array_equal(_line(c, "Morris truncation at x* (exact)").get_ydata(), [2.0, 2.0, 2.0])


def test_ch4_2d_rate_table_orders():
    from nlsph.ch4.dirichlet2d.tables import rate_table

    ds = _ch4_2d(with_map=False)
    for v in ("r_max", "theta_max", "truncation_layer", "time_s"):
        ds[v] = (("method", "delta"), np.ones((3, 3)))
    df = rate_table(ds)
    fit = df.groupby("method").lsq_order.first()
    assert fit["proposed"] == pytest.approx(2.0) and fit["constant"] == pytest.approx(1.0)
    assert df[df.method == "proposed"]["pass"].all() and df[df.method == "constant"]["pass"].all()
    assert np.allclose(df.disc_over_error, 1 / 50)


# ----------------------------------------------------------------------------- benchmarks
def _write(ds, path, **attrs):
    ds.attrs.update(attrs)
    ds.to_netcdf(path, engine="netcdf4")
    return path


def test_ch2_benchmark_table(tmp_path):
    from nlsph.ch2.benchmark import benchmark_table

    fx = _ch2_fixed().drop_vars("delta")
    fx["run_time"] = fx.error * 0 + 0.5
    fx["interactions"] = fx.error * 0 + 1e6
    fx["ns_per_interaction"] = 1e9 * fx.run_time / fx.interactions
    fx["n_steps"] = ("N", [40, 80, 160])
    fx = fx.drop_vars("error")
    ac = _ch2_ac()
    for v, val in (("run_time", 2.0), ("interactions", 4e6)):
        ac[v] = ac.error * 0 + val
    ac["ns_per_interaction"] = 1e9 * ac.run_time / ac.interactions
    ac = ac.drop_vars(["error", "delta"])
    p1 = _write(fx, tmp_path / "a.nc", experiment="model2_fixed", wall_time_s=3.0)
    p2 = _write(ac, tmp_path / "b.nc", experiment="model_comparison", wall_time_s=7.0,
                model_II_from="reused results/ch2/model2_ac.nc")
    out = benchmark_table([p1, p2], tmp_path / "bench" / "ch2.csv")
    assert (tmp_path / "bench" / "ch2.csv").exists()
    a = out[out.experiment == "model2_fixed"]
    assert len(a) == 6 and np.allclose(a.ns_per_interaction, 500.0)
    assert dict(zip(a.N, a.n_steps)) == {80: 40, 160: 80, 320: 160}
    b = out[out.experiment == "model_comparison"]
    assert len(b) == 2 * 3 * 2 * 3
    assert b[b.model == "II"].reused.all() and not b[b.model == "I"].reused.any()
    assert (b.experiment_wall_time_s == 7.0).all()
    back = pd.read_csv(tmp_path / "bench" / "ch2.csv")
    assert len(back) == len(out)


def test_ch3_benchmark_table(tmp_path):
    from nlsph.ch3 import benchmark

    (tmp_path / "ch3").mkdir()
    (tmp_path / "benchmarks").mkdir()
    p = _write(xr.Dataset({"x": ("i", [1.0])}), tmp_path / "ch3" / "stokes_steady.nc",
               experiment="stokes_steady", wall_time_s=1.5)
    pd.DataFrame({"s": [2.5]}).to_csv(tmp_path / "benchmarks" / "stokes_steady.tsv", sep="\t", index=False)
    out = benchmark.benchmark_table([p], tmp_path / "out" / "ch3.csv", K=3, n_count=2, deltas=[0.4],
                                    repeats=1)                # the sizes of the config entry
    exp = out[out.kind == "experiment"].iloc[0]
    assert exp["name"] == "stokes_steady" and exp.seconds == 1.5 and exp.job_seconds == 2.5
    tot = out[out.kind == "experiment_total"].iloc[0]
    assert tot.seconds == 1.5 and tot.job_seconds == 2.5
    sym = out[out.kind == "symbol"]
    from nlsph.ch3.kernels import REGISTRY

    assert sorted(sym["name"]) == sorted(REGISTRY)              # one row per registered kernel
    assert (sym.evaluations == 7 * 7 * 2).all()
    assert np.allclose(sym.per_second, sym.evaluations / sym.seconds)
    assert (out.kind == "symbol_2d_quadrature").sum() == 1


def test_ch4_2d_benchmark(tmp_path):
    from nlsph.ch4.dirichlet2d.benchmark import write_benchmark

    ds = _ch4_2d(with_map=False)
    shape = (3, 3)
    for v, val in (("n_unknowns", 1000.0), ("time_s", 2.0), ("time_coarse_s", 0.5), ("assemble_s", 0.1),
                   ("iterations", 12.0), ("iterations_coarse", 10.0)):
        ds[v] = (("method", "delta"), np.full(shape, val))
    ds["peak_rss_gib"] = ("delta", [0.1, 0.2, 0.4])
    p = _write(ds, tmp_path / "dirichlet_2d.nc")
    df = write_benchmark([p], tmp_path / "ch4_2d.csv")
    assert len(df) == 9 and np.allclose(df.unknowns_per_s_fine, 500.0)
    assert list(df[df.method == "morris"].peak_rss_gib) == [0.1, 0.2, 0.4]
    assert (df.iterations_fine == 12).all()


# ----------------------------------------------------------------------------- model_comparison
def test_model_comparison_recomputes_model_II_when_configs_differ():
    from nlsph.ch2.runs import _reuse_or_rerun, simulate_run

    cfg = {"model": "I", "kernel": "bspline_onesided", "schemes": [1], "paths": ["4h", "h2"],
           "N": [32, 64], "c_dt": 0.125}
    other = xr.Dataset(attrs={"config_json": json.dumps({**cfg, "model": "II", "kernel": "bspline",
                                                         "N": [32, 64, 128]})})
    ds2, how = _reuse_or_rerun(cfg, other)
    assert how.startswith("recomputed")
    assert list(ds2.N.values) == [32, 64] and list(ds2.path.values) == ["4h", "h2"]
    for p, R in (("4h", lambda h: 4 * h), ("h2", lambda h: h * h)):
        for N in (32, 64):
            h = 2 * np.pi / N
            ref = simulate_run("II", "bspline", 1, N, R(h), 0.125, 1.0, True)["error"]
            assert float(ds2.error.sel(path=p, scheme=1, N=N)) == ref
    # a model2_ac result with the same N, paths, schemes, c_dt, T is reused as it is
    same = ds2.assign_attrs(config_json=json.dumps({**cfg, "model": "II", "kernel": "bspline"}))
    ds3, how = _reuse_or_rerun(cfg, same)
    assert ds3 is same and how.startswith("reused")


# ----------------------------------------------------------------------------- chapter 4 (1D)
def test_fig4_error_1d_plots_the_dataset():
    from nlsph.ch4.dirichlet1d import figures as f41

    d = np.array([0.1, 0.05, 0.025])
    methods = ["proposed", "constant", "morris", "morris_capped"]
    e = RNG.uniform(1e-4, 1e-2, (4, 3))
    ebk = RNG.uniform(1e-4, 1e-2, (2, 4, 3))
    ds = xr.Dataset({"error": (("method", "delta"), e), "discretization_error": (("method", "delta"), e / 40),
                     "error_by_kernel": (("kernel", "method", "delta"), ebk),
                     "error_inhomogeneous": (("kernel", "route", "delta"), RNG.uniform(1e-4, 1e-2, (2, 2, 3)))},
                    coords={"method": methods, "delta": d, "kernel": ["constant", "linear"],
                            "route": ["lifting", "modified_gradient"]})
    fig = f41.fig4_error(ds)
    ax = fig.axes[0]
    for i, m in enumerate(methods):
        ln = _line(ax, f41.LABELS[m])
        assert np.array_equal(ln.get_xdata(), d) and np.array_equal(ln.get_ydata(), e[i])
    assert np.array_equal(_line(ax, "proposed, linear kernel").get_ydata(), ebk[1, 0])
    ys = [ln.get_ydata() for ln in ax.get_lines()]
    assert any(np.array_equal(y, e[2] / 40) for y in ys)
    assert np.array_equal(_line(ax, r"proposed, $u=e^x$ (both routes)").get_ydata(),
                          ds.error_inhomogeneous.sel(kernel="constant", route="modified_gradient").values)


def test_log_tick_labels_are_plain_text_powers_of_ten():
    from nlsph.analysis.plotting import power_of_ten

    assert [power_of_ten(v) for v in (1e-3, 1.0, 10.0, 100.0, 2e-3, 0.5, 1e-12)] == [
        "10\u207b\u00b3", "1", "10", "10\u00b2", "2\u00d710\u207b\u00b3", "5\u00d710\u207b\u00b9",
        "10\u207b\u00b9\u00b2"]
    assert power_of_ten(0.0) == power_of_ten(-1.0) == power_of_ten(np.nan) == ""


def test_save_replaces_only_the_default_log_formatter_and_solves_the_layout_once(tmp_path, monkeypatch):
    from matplotlib.ticker import FuncFormatter, ScalarFormatter

    from nlsph.analysis import plotting

    fig, (a, b) = plt.subplots(1, 2, layout="constrained")
    a.loglog([1e-3, 1.0], [1e-4, 1.0])
    b.plot([0, 1], [0, 1])
    b.set_yscale("log")
    b.yaxis.set_major_formatter(ScalarFormatter())          # a figure's own choice is kept
    calls = []
    engine = fig.get_layout_engine()
    monkeypatch.setattr(engine, "execute", lambda f, _e=engine.execute: calls.append(1) or _e(f))
    plotting.save(fig, tmp_path / "f.pdf", tmp_path / "f.png")
    assert (tmp_path / "f.pdf").stat().st_size > 0 and (tmp_path / "f.png").stat().st_size > 0
    assert isinstance(a.xaxis.get_major_formatter(), FuncFormatter)
    assert isinstance(b.yaxis.get_major_formatter(), ScalarFormatter)
    assert isinstance(b.xaxis.get_major_formatter(), ScalarFormatter)
    assert len(calls) == 1                                   # the PDF reuses the PNG's layout


def _pdf_drawing_extent(fig):
    """The figure's tight box (inches) measured with the PDF backend's text metrics."""
    from matplotlib.backend_bases import _get_renderer
    from matplotlib.backends.backend_pdf import FigureCanvasPdf

    canvas = FigureCanvasPdf(fig)
    fig.dpi = 72
    renderer = _get_renderer(fig, canvas.print_pdf)
    with renderer._draw_disabled():
        fig.draw(renderer)
    return fig.get_tightbbox(renderer)


def _plain_tight_png(fig, path):
    """The reference for plotting.save's PNG: a plain tight savefig of the same figure."""
    from nlsph.analysis import plotting

    plotting.tidy_log_axes(fig)
    fig.savefig(path, format="png", dpi=plotting.PNG_DPI, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)


def test_save_writes_the_png_of_a_tight_savefig_and_a_pdf_page_holding_its_drawing(tmp_path):
    import re

    from nlsph.analysis import plotting

    plotting.use_style()

    def make():
        fig, (a, b) = plt.subplots(1, 2, figsize=(6, 3), layout="constrained")
        a.loglog([1e-3, 1.0], [1e-4, 1.0], label="a long legend entry")
        a.set(xlabel=r"$\delta$ (horizon)", ylabel="max error, a long label")
        a.legend()
        b.plot([0, 1], [0, 1e5])
        b.set_title("right-hand panel with a long title")
        return fig

    _plain_tight_png(make(), tmp_path / "ref.png")
    fig = make()
    plotting.save(fig, tmp_path / "f.pdf", tmp_path / "f.png")
    assert (tmp_path / "f.png").read_bytes() == (tmp_path / "ref.png").read_bytes()
    # the page is the PNG's padded box; the PDF's own drawing lies inside it, keeping
    # at least half the pad on every side
    pad = plt.rcParams["savefig.pad_inches"]
    fig.dpi = plotting.PNG_DPI
    box = fig.get_tightbbox().padded(pad)
    own = _pdf_drawing_extent(fig)
    plt.close(fig)
    media = re.search(rb"/MediaBox \[ *0 0 ([0-9.]+) ([0-9.]+) *\]", (tmp_path / "f.pdf").read_bytes())
    assert media, "no MediaBox in the PDF"
    assert np.allclose([float(media[1]), float(media[2])], [72 * box.width, 72 * box.height], atol=0.01)
    margins = [own.x0 - box.x0, own.y0 - box.y0, box.x1 - own.x1, box.y1 - own.y1]
    assert min(margins) >= pad / 2, margins


def test_save_with_frozen_ticks_draws_what_a_plain_savefig_draws(tmp_path):
    # after the layout, save() fixes each axis' ticks (_freeze_ticks): a colour bar, a
    # twin axis, minor ticks over many decades and an offset text come out as without it
    from nlsph.analysis import plotting

    plotting.use_style()

    def make():
        fig, (a, b) = plt.subplots(1, 2, figsize=(7, 3), layout="constrained")
        x = np.logspace(-6, 0, 7)
        a.loglog(x, x**1.5, "o-", label=r"$\|e\|_{\ell^2}$")
        a.set_xlabel(r"$h$")
        a.legend()
        a.twinx().plot([1e-6, 1.0], [3e4, 7e4], "k:")
        mesh = b.pcolormesh(np.arange(6.0), np.arange(5.0), np.arange(20.0).reshape(4, 5) * 1e-7)
        fig.colorbar(mesh, ax=b, label="error")
        b.set_title("map")
        return fig

    _plain_tight_png(make(), tmp_path / "ref.png")
    fig = make()
    calls = []
    axis = fig.axes[0].xaxis
    real = axis._update_ticks
    axis._update_ticks = lambda: calls.append(1) or real()
    plotting.save(fig, tmp_path / "f.pdf", tmp_path / "f.png")
    assert (tmp_path / "f.png").read_bytes() == (tmp_path / "ref.png").read_bytes()
    before = len(calls)
    fig.savefig(tmp_path / "again.png", dpi=plotting.PNG_DPI)       # frozen: no new computation
    assert len(calls) == before


def test_work_precision_figure_tells_every_method_apart():
    # chapter 2 has 16 methods against an 8-colour cycle: beyond it, markers and line
    # styles change, so that no two methods share a colour, a marker and a line style
    from nlsph.analysis.plotting import work_precision

    n, levels = 17, 3
    t = np.tile(np.logspace(-3, -1, levels), (n, 1))
    ds = xr.Dataset({k: (("method", "level"), v) for k, v in
                     {"error": 1 / t, "time_s": t, "time_spread_s": 0.1 * t,
                      "baseline_time_s": np.full((n, levels), np.nan)}.items()},
                    coords={"method": [f"m{k}" for k in range(n)], "level": np.arange(levels)})
    handles, labels = work_precision(ds).axes[0].get_legend_handles_labels()
    data = {lab: h.lines[0] for h, lab in zip(handles, labels)}        # errorbar: the data line
    looks = {(ln.get_color(), ln.get_marker(), str(ln.get_linestyle())) for ln in data.values()}
    assert len(data) == n and len(looks) == n
    assert (data["m0"].get_marker(), data["m0"].get_linestyle()) == ("o", "-")   # the first 8 as before
