"""Chapter 4 (1D): fitted orders, discretization errors and hypothesis checks on the quick config."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from nlsph.pipeline.config import ConfigError, validate_chapter
from nlsph.ch4.dirichlet1d import check, convergence, hypotheses, truncation
from nlsph.ch4.dirichlet1d.tables import hypotheses_table, rate_table, truncation_table
from nlsph.analysis.rates import lsq_order

REPO = Path(__file__).resolve().parents[1]
SCHEMA = REPO / "workflow" / "schemas" / "ch4_1d.schema.yaml"
QUICK = yaml.safe_load((REPO / "config" / "quick.yaml").read_text())["ch4_1d"]
FULL = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["ch4_1d"]


@pytest.fixture(scope="module")
def conv():
    return convergence.run(QUICK["dirichlet_1d"])


@pytest.fixture(scope="module")
def hyp():
    return hypotheses.run(QUICK["dirichlet_1d_hypotheses"])


@pytest.fixture(scope="module")
def trunc():
    return truncation.run(QUICK["dirichlet_1d_truncation"])


# (method, window of the least-squares order in delta): Props 9, 10, 11; the capped
# variant has no prediction: its window is a pin on the measured first order (its layer
# truncation is O(1/delta), which suggests order 1 but proves nothing).
ORDERS = [("proposed", (1.85, 2.15)), ("constant", (0.9, 1.2)), ("morris", (1.85, 2.15)),
          ("morris_capped", (0.9, 1.25))]


@pytest.mark.parametrize("kernel", ["constant", "linear"])
@pytest.mark.parametrize("method, window", ORDERS)
def test_fitted_orders(conv, kernel, method, window):
    e = conv["error_by_kernel"].sel({"kernel": kernel, "method": method}).values
    p = lsq_order(conv["delta"].values, e)
    assert window[0] <= p <= window[1], f"{method}/{kernel}: order {p:.3f} outside {window}"


# L2(0, 1) (Theorem 12): ||.||_2 <= ||.||_inf on (0, 1), so Props 9-11 bound the L2 orders from
# below; the windows are those of the uniform norm (the errors are not confined to the layers)
L2_ORDERS = [("proposed", (1.85, 2.15)), ("constant", (0.9, 1.2)), ("morris", (1.85, 2.15))]


@pytest.mark.parametrize("kernel", ["constant", "linear"])
@pytest.mark.parametrize("method, window", L2_ORDERS)
def test_fitted_l2_orders(conv, kernel, method, window):
    sel = {"kernel": kernel, "method": method}
    e = conv["error_l2_by_kernel"].sel(sel).values
    p = lsq_order(conv["delta"].values, e)
    assert window[0] <= p <= window[1], f"{method}/{kernel}: L2 order {p:.3f} outside {window}"
    # the quadrature error of the norm is far below the discretization error, itself < 5%
    rel_disc = conv["discretization_error_l2_by_kernel"].sel(sel).values / e
    assert np.all(rel_disc < 0.05)
    assert np.all(conv["error_l2_quadrature"].sel(sel).values < 1e-3)


def test_l2_error_recomputed(conv):
    """error_l2 is the trapezoid L2 norm of the finest-grid error (scipy's rule here), and the
    inhomogeneous one the same for u = e^x."""
    from scipy.integrate import trapezoid

    from nlsph.ch4.dirichlet1d.kernels import get_kernel
    from nlsph.ch4.dirichlet1d.problems import HOMOGENEOUS, INHOMOGENEOUS
    from nlsph.ch4.dirichlet1d.solve import solve

    m = QUICK["dirichlet_1d"]["m"][-1]
    x, u = solve("constant", get_kernel("constant"), 0.025, m, HOMOGENEOUS)
    ref = np.sqrt(trapezoid((u - HOMOGENEOUS.u(x)) ** 2, x))
    assert float(conv["error_l2"].sel({"method": "constant", "delta": 0.025})) == pytest.approx(ref, rel=1e-12)
    x, u = solve("proposed", get_kernel("linear"), 0.05, m, INHOMOGENEOUS, route="lifting")
    ref = np.sqrt(trapezoid((u - INHOMOGENEOUS.u(x)) ** 2, x))
    got = conv["error_l2_inhomogeneous"].sel({"kernel": "linear", "route": "lifting", "delta": 0.05})
    assert float(got) == pytest.approx(ref, rel=1e-12)
    df = rate_table(conv)
    l2 = df[(df.norm == "l2") & (df["pass"] != "as measured")]
    assert len(l2) and l2["pass"].astype(bool).all() and l2["disc_ok"].all()


def test_primary_variables_are_the_constant_kernel(conv):
    """error(method, delta) is the constant-kernel error on the finest grid: recomputed by a
    direct solve for two (method, delta) pairs, not read back from the dataset."""
    from nlsph.ch4.dirichlet1d.kernels import get_kernel
    from nlsph.ch4.dirichlet1d.problems import HOMOGENEOUS
    from nlsph.ch4.dirichlet1d.solve import solve

    assert conv["error"].dims == ("method", "delta")
    assert conv["discretization_error"].dims == ("method", "delta")
    m = QUICK["dirichlet_1d"]["m"]
    for method, delta in (("proposed", 0.05), ("morris", 0.0125)):
        x, u = solve(method, get_kernel("constant"), delta, m[-1], HOMOGENEOUS)
        direct = np.abs(u - HOMOGENEOUS.u(x)).max()
        assert float(conv["error"].sel({"method": method, "delta": delta})) == pytest.approx(direct, rel=1e-12)
        xc, uc = solve(method, get_kernel("constant"), delta, m[-2], HOMOGENEOUS)
        disc = np.abs(uc - u[::m[-1] // m[-2]]).max()
        assert float(conv["discretization_error"].sel({"method": method, "delta": delta})) == \
            pytest.approx(disc, rel=1e-12)


def test_discretization_error_below_5_percent(conv):
    ratio = conv["discretization_error_by_kernel"] / conv["error_by_kernel"]
    assert float(ratio.max()) < 0.05
    ratio = conv["discretization_error_inhomogeneous"] / conv["error_inhomogeneous"]
    assert float(ratio.max()) < 0.05
    # the grid differences converge at second order in h (AC quadrature)
    assert np.all(np.abs(conv["discretization_order"].values - 2) < 0.2)


def test_inhomogeneous_routes(conv):
    assert float(conv["route_difference"].max()) < 1e-9
    for kernel in conv["kernel"].values:
        e = conv["error_inhomogeneous"].sel({"kernel": kernel, "route": "modified_gradient"}).values
        assert 1.85 <= lsq_order(conv["delta"].values, e) <= 2.15


def test_endpoint_value_constant_kernel(conv):
    """Constant kernel: K(1, .) = 0, so a(1) u_delta(1) = f(1), u_delta(1) = f(1) delta^2/3 = 4e delta^2/3."""
    d = conv["delta"].values
    u1 = conv["u_profile"].sel({"kernel": "constant", "method": "proposed", "side": "right"}).isel(xi=0)
    assert np.allclose(u1.values, 4 * np.e * d**2 / 3, rtol=1e-9)


def test_rate_table_passes(conv):
    """The table's verdicts are those of the windows stated here (ORDERS), not only its own."""
    df = rate_table(conv)
    judged = df[df["pass"] != "as measured"]
    assert judged["pass"].astype(bool).all()
    assert df["disc_ok"].all()
    thesis = {"proposed": 2.0, "constant": 1.0, "morris": 2.0}         # Props 9, 10, 11
    hom = df[df.case == "homogeneous"]
    for method, window in ORDERS:
        rows = hom[hom.method == method]
        if method in thesis:
            assert (rows.expected_order == thesis[method]).all()
        fit = rows.groupby("kernel").lsq_order.first()
        assert ((fit >= window[0]) & (fit <= window[1])).all(), (method, fit)


def test_hypotheses(hyp):
    df = hypotheses_table(hyp)
    assert df["a2_ok"].all() and df["a3_ok"].all() and df["comparison_ok"].all()
    prop = df[df["method"] == "proposed"]
    assert prop["a2s_ok"].astype(bool).all()
    assert (prop["lemma19_constant"] > 0.5).all()
    dense = prop["theorem11_ok"].notna()
    assert dense.any() and prop.loc[dense, "theorem11_ok"].astype(bool).all()
    # Proposition 8: bounded uniformly in delta.  The local limit is 1/pi^2 (first Dirichlet
    # eigenvalue pi^2 of -u'' on (0, 1)); the gap closes as delta -> 0 (monotonically in delta,
    # at order >= 0.8: the operators converge at order 1 or 2).
    inv_pi2 = 1 / np.pi**2
    for (_, _), g in df.groupby(["kernel", "method"]):
        g = g.sort_values("delta")
        gap = np.abs(g["norm2_inverse"].values - inv_pi2)
        assert np.all(np.diff(gap) > 0), gap
        assert lsq_order(g["delta"].values, gap) >= 0.8
    # pin: the uniform bound of Proposition 8 has no explicit constant; 0.12 is the measured
    # maximum 0.1144 (constant method, delta = 0.1) rounded up
    assert (df["norm2_inverse"] < 0.12).all()


def test_proposition7_lemma18(hyp):
    """Proposition 7: ||P^-1|| (weighted 2-norm) finite; Theorem 11's |N^-1 f| <= P^-1 |f| gives
    ||N^-1|| <= ||P^-1|| in this lattice norm; like ||N^-1|| it approaches 1/pi^2 as delta -> 0
    (bounded uniformly, as the proof of Proposition 8 needs).  Lemma 18: rho_delta <= w~^s and
    the second moments of rho in closed form, 5/2 - 3 log 2 (constant w, case 1) and 16/81
    (linear w, rho = max(4 - 6z, 0), case 2)."""
    df = hypotheses_table(hyp)
    assert np.isfinite(df["norm2_comparison_inverse"]).all()
    assert (df["norm2_inverse"] <= df["norm2_comparison_inverse"] * (1 + 1e-9)).all()
    for _, g in df.groupby(["kernel", "method"]):
        g = g.sort_values("delta")
        assert np.all(np.diff(np.abs(g["norm2_comparison_inverse"].values - 1 / np.pi**2)) > 0)
    prop = df[df["method"] == "proposed"]
    assert prop["lemma18_ok"].astype(bool).all()
    moment = prop.groupby("kernel")["lemma18_rho_moment"].agg(["min", "max"])
    for kernel, value in (("constant", 2.5 - 3 * np.log(2)), ("linear", 16 / 81)):
        assert moment.loc[kernel, "min"] == pytest.approx(value, rel=1e-12)
        assert moment.loc[kernel, "max"] == pytest.approx(value, rel=1e-12)


# ||T||_2 on (0, 1): O(delta^(1/2)) in the proof of Theorem 12 (an O(1) error on layers of width
# delta); O(delta^(-1/2)) for the O(1/delta) layer error of the constant extension
TRUNC_L2_ORDERS = {"proposed": (0.35, 0.65), "morris": (0.35, 0.65), "constant": (-0.65, -0.35)}


def test_truncation_l2_theorem12(trunc):
    d = trunc["delta"].values
    for kernel in trunc["kernel"].values:
        for method, (lo, hi) in TRUNC_L2_ORDERS.items():
            sel = dict(kernel=kernel, method=method)
            p = lsq_order(d, trunc["truncation_l2"].sel(sel).values)
            assert lo <= p <= hi, (kernel, method, p)
    assert float(trunc["truncation_l2_quadrature"].max()) < 1e-5
    df = truncation_table(trunc)
    l2 = df[(df.region == "l2") & (df["pass"] != "as measured")]
    assert len(l2) and l2["pass"].astype(bool).all()


# order in delta of max |T|: bulk O(delta^2); layer O(1) for proposed and Morris (Lemma 20,
# section 4.2), O(1/delta) for the constant extension -- windows stated here
TRUNC_ORDERS = {"proposed": (-0.15, 0.15), "morris": (-0.15, 0.15), "constant": (-1.15, -0.75)}


def test_truncation_lemma20(trunc):
    df = truncation_table(trunc)
    judged = df[df["pass"] != "as measured"]
    assert judged["pass"].astype(bool).all()
    d = trunc["delta"].values
    for kernel in trunc["kernel"].values:
        for method, window in TRUNC_ORDERS.items():
            sel = {"kernel": kernel, "method": method}
            p = lsq_order(d, trunc["truncation_layer_max"].sel(sel).values)
            assert window[0] <= p <= window[1], (kernel, method, p)
            assert 1.85 <= lsq_order(d, trunc["truncation_bulk_max"].sel(sel).values) <= 2.15
    r = trunc["lemma20_ratio"].sel({"method": "proposed"}).values
    assert (r.max(-1) / r.min(-1) < 1.3).all()


@pytest.mark.parametrize("name", ["dirichlet_1d", "dirichlet_1d_hypotheses", "dirichlet_1d_truncation"])
def test_shipped_configs_validate(name):
    check(name, QUICK[name])
    check(name, FULL[name])


def _bad(name, **change):
    cfg = dict(QUICK[name], **change)
    return {"ch4_1d": {name: cfg}}


@pytest.mark.parametrize("change, msg", [
    (dict(deltas=[-0.1, 0.1]), r"ch4_1d\.dirichlet_1d\.deltas\[0\].*rule dirichlet_1d"),
    (dict(deltas=[1.0, 0.1]), r"ch4_1d\.dirichlet_1d: delta=1\.0 must be smaller than the domain length 1"),
    (dict(deltas=[0.625, 0.1]), r"ch4_1d\.dirichlet_1d: delta=0\.625 must be smaller than 1/2"),
    (dict(m=[2, 4]), r"minimum of 4|does not resolve"),
    (dict(deltas=[0.03, 0.01]), r"grid does not resolve delta=0\.03.*\(rule dirichlet_1d\)"),
    (dict(m=[16, 8]), r"must increase"),
    (dict(kernels=["linear"]), r"kernels"),
    (dict(methods=["mirror"]), r"methods"),
])
def test_config_errors_name_key_and_rule(change, msg):
    with pytest.raises(ConfigError, match=msg):
        validate_chapter(_bad("dirichlet_1d", **change), "ch4_1d", SCHEMA,
                         "nlsph.ch4.dirichlet1d.checks")


def test_check_rejects_delta_not_smaller_than_domain():
    with pytest.raises(ValueError, match="smaller than the domain length 1"):
        check("dirichlet_1d_truncation", dict(QUICK["dirichlet_1d_truncation"], deltas=[1.0, 0.1]))
