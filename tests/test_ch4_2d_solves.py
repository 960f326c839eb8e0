"""§4.2.1 solves: manufactured solution, discrete operator, fitted orders on the quick config."""
from pathlib import Path

import numpy as np
import pytest
import yaml

from nlsph.ch4.dirichlet2d import manufactured as mf
from nlsph.ch4.dirichlet2d.experiments import check, run
from nlsph.ch4.dirichlet2d.tables import rate_table
from nlsph.ch4.dirichlet2d.solver import Discretization
from nlsph.pipeline.config import ConfigError, validate_chapter

REPO = Path(__file__).resolve().parents[1]
SCHEMA = REPO / "workflow" / "schemas" / "ch4_2d.schema.yaml"
MOD = "nlsph.ch4.experiments"   # each experiment module checks its own block


def test_manufactured_solution():
    rng = np.random.default_rng(0)
    r = rng.uniform(1.0, 1.9, 200)
    th = rng.uniform(0, 2 * np.pi, 200)
    x1, x2 = r * np.cos(th), r * np.sin(th)
    h = 1e-3
    lap = sum((-mf.exact(x1 + 2 * a, x2 + 2 * b) + 16 * mf.exact(x1 + a, x2 + b) - 30 * mf.exact(x1, x2)
               + 16 * mf.exact(x1 - a, x2 - b) - mf.exact(x1 - 2 * a, x2 - 2 * b)) / (12 * h * h)
              for a, b in ((h, 0), (0, h)))
    assert np.abs(-lap - mf.source(x1, x2)).max() < 1e-6 * np.abs(mf.source(x1, x2)).max()
    c, s = np.cos(th), np.sin(th)
    assert np.abs(mf.exact(c, s)).max() < 1e-15                       # u = 0 on the circle
    dr = (mf.exact((1 + h) * c, (1 + h) * s) - mf.exact((1 - h) * c, (1 - h) * s)) / (2 * h)
    assert dr.min() > 1.0 and dr.max() / dr.min() > 2                 # nonzero, not radial
    t = np.linspace(-2, 2, 101)
    assert np.abs(mf.exact(np.full_like(t, 2.0), t)).max() == 0.0    # vanishes on the square edges
    assert np.abs(mf.exact(t, np.full_like(t, -2.0))).max() == 0.0


@pytest.mark.parametrize("method", ["proposed", "morris", "constant"])
def test_discrete_operator_reproduces_constants_in_bulk_and_is_consistent(method):
    D = Discretization(method, 0.2, 80)
    one = np.ones(D.idx.size)
    Au = D.matvec(one)
    bulk = D.r > 1.0 + 0.2 + 2 * D.h
    assert np.abs(Au[bulk]).max() < 1e-10 * D.d_bulk               # L_delta 1 = 0 away from the hole
    q = D.x[:, 0] ** 2 + 0.5 * D.x[:, 1] ** 2                       # -Delta q = -3 for quadratics
    far = bulk & (np.abs(D.x).max(1) < 2 - 0.3)
    assert np.abs(D.matvec(q)[far] + 3.0).max() < 1e-9 * D.d_bulk


def test_morris_ghost_exact_for_linear_data_vanishing_at_p():
    """Row i of Morris applied to u = (y·n_i - 1) (linear along n_i, zero at p(x_i)) vanishes."""
    D = Discretization("morris", 0.1, 160)
    rows = np.flatnonzero(D.r[D.near] < 1.1)[::37]
    for k in rows:
        i = D.near[k]
        n = D.x[i] / D.r[i]
        u = D.x @ n - 1.0
        val = D.S[k] @ u
        assert abs(val) < 1e-9 * D.d_bulk * 0.1


def _quick_block():
    return yaml.safe_load((REPO / "config" / "quick.yaml").read_text())["ch4_2d"]["dirichlet_2d"]


# Default: deltas 0.4, 0.24, 0.15 at h = delta/3 (grids 30..80, about 3 s of CPU); the quick
# config's 0.2, 0.1, 0.05 (grids 60..240, about a minute) runs with -m slow.
SMALL = {"deltas": [0.4, 0.24, 0.15], "h_ratio": 3, "methods": ["proposed", "morris", "constant"],
         "refine": False, "map_delta": None}


@pytest.fixture(scope="module")
def small():
    return run(SMALL)


@pytest.fixture(scope="module")
def quick():
    cfg = dict(_quick_block(), refine=False, map_delta=None)
    return run(cfg)


LEVELS = ["small", pytest.param("quick", marks=pytest.mark.slow)]


@pytest.mark.parametrize("levels", LEVELS)
@pytest.mark.parametrize("method,window", [("proposed", (1.7, 2.3)),   # Proposition 12
                                           ("morris", (1.7, 2.3)),     # measured; thesis says 1
                                           ("constant", (0.8, 1.3))])  # Proposition 10
def test_fitted_orders(request, levels, method, window):
    ds = request.getfixturevalue(levels)
    e = ds.error.sel({"method": method}).values
    fit = float(np.polyfit(np.log(ds.delta.values), np.log(e), 1)[0])
    assert window[0] <= fit <= window[1], f"{method}: fitted order {fit:.3f}"
    df = rate_table(ds)
    assert df[df.method == method].lsq_order.iloc[0] == pytest.approx(fit)
    # L2(Ω): ||e||_2 <= |Ω|^(1/2) ||e||_inf, so the uniform orders bound the L2 ones from below;
    # the same windows (Morris: measured, the thesis states no L2 order)
    e2 = ds.error_l2.sel({"method": method}).values
    fit2 = float(np.polyfit(np.log(ds.delta.values), np.log(e2), 1)[0])
    assert window[0] <= fit2 <= window[1], f"{method}: fitted L2 order {fit2:.3f}"
    assert np.all(e2 <= np.sqrt(16 - np.pi) * e)
    assert np.all(ds.error_l2_quadrature.sel({"method": method}).values < 0.02)
    row = df[(df.method == method) & (df.norm == "l2")]
    assert row.lsq_order.iloc[0] == pytest.approx(fit2)
    assert row["pass"].iloc[0] == ("as measured" if method == "morris" else True)


@pytest.mark.parametrize("levels", LEVELS)
def test_max_error_location(request, levels):
    ds = request.getfixturevalue(levels)
    s = ds.sel({"method": "proposed"})
    h = ds.delta.values / ds.attrs["h_ratio"]
    assert np.all(s.r_max.values - 1.0 < 2 * h)                     # at the nodes next to the circle
    m = ds.sel({"method": "morris"})
    assert np.all(m.r_max.values - 1.0 > 0.1 * ds.delta.values)     # inside the layer, off the circle


def test_refined_level_and_error_map():
    """run_level with refine=True and a map window, against solves done here on both grids."""
    from nlsph.ch4.dirichlet2d.experiments import merge, run_level

    lv = {"method": "proposed", "delta": 0.5, "h_ratio": 3, "refine": True, "map_window": 1.5}
    ds = run_level(lv)
    sols = {}
    for N in (24, 48):
        D = Discretization("proposed", 0.5, N)
        u = D.solve(mf.source(D.x[:, 0], D.x[:, 1]))
        full = np.full(N * N, np.nan)
        full[D.idx] = u - mf.exact(D.x[:, 0], D.x[:, 1])
        sols[N] = (D, u, full.reshape(N, N))
    (Dc, uc, ec), (_, _, ef) = sols[24], sols[48]
    assert float(ds.error) == pytest.approx(np.nanmax(np.abs(ef)), rel=1e-6)
    assert float(ds.error_coarse) == pytest.approx(np.nanmax(np.abs(ec)), rel=1e-6)
    # discretization error: |u_h - u_{h/2}| on the coarse nodes (every other fine node)
    common = (ef[::2, ::2] + mf.exact(*np.meshgrid(-2 + Dc.h * np.arange(24), -2 + Dc.h * np.arange(24),
                                                   indexing="ij")))
    disc = np.nanmax(np.abs(common.ravel()[Dc.idx] - uc))
    assert float(ds.discretization_error) == pytest.approx(disc, rel=1e-6)
    # L2 errors: the cut-cell rule of the nodal errors on each grid and of u_h - u_{h/2}
    from nlsph.ch4.norms import l2_cells_2d
    D48 = sols[48][0]
    assert float(ds.error_l2) == pytest.approx(l2_cells_2d(ef.ravel()[D48.idx], D48.idx, 48, D48.h)[0],
                                               rel=1e-6)
    assert float(ds.error_l2_coarse) == pytest.approx(l2_cells_2d(ec.ravel()[Dc.idx], Dc.idx, 24, Dc.h)[0],
                                                      rel=1e-6)
    l2d = l2_cells_2d(common.ravel()[Dc.idx] - uc, Dc.idx, 24, Dc.h)[0]
    assert float(ds.discretization_error_l2) == pytest.approx(l2d, rel=1e-6)
    assert 0 < float(ds.discretization_error) < float(ds.error_coarse)
    # the map is the coarse-grid error on |x_i| <= 1.5, NaN in the hole
    x = -2 + Dc.h * np.arange(24)
    sel = np.abs(x) <= 1.5 + 1e-12
    assert np.allclose(ds.map_x1.values, x[sel]) and np.allclose(ds.map_x2.values, x[sel])
    ref = ec[np.ix_(sel, sel)]
    got = ds.error_map.values
    assert np.array_equal(np.isnan(got), np.isnan(ref))
    assert np.allclose(got[~np.isnan(got)], ref[~np.isnan(ref)], rtol=1e-5, atol=1e-7)   # float32
    merged = merge({"deltas": [0.5], "h_ratio": 3, "methods": ["proposed"], "map_delta": 0.5}, [ds])
    assert merged.error_map.dims == ("method", "map_x1", "map_x2")
    assert np.array_equal(merged.error_map.sel({"method": "proposed"}).values, got, equal_nan=True)
    assert float(merged.discretization_error.sel({"method": "proposed", "delta": 0.5})) == \
        float(ds.discretization_error)


def test_config_errors_name_key_and_rule():
    bad = {"ch4_2d": {"dirichlet_2d": {"deltas": [0.2, 1.5], "h_ratio": 4}}}
    with pytest.raises(ConfigError, match=r"ch4_2d\.dirichlet_2d\.deltas.*rule dirichlet_2d"):
        validate_chapter(bad, "ch4_2d", SCHEMA, MOD)
    bad = {"ch4_2d": {"dirichlet_2d": {"deltas": [0.2, 0.03], "h_ratio": 4}}}
    with pytest.raises(ConfigError, match=r"delta=0.03.*not an integer.*rule dirichlet_2d"):
        validate_chapter(bad, "ch4_2d", SCHEMA, MOD)
    with pytest.raises(ValueError, match="map_delta"):
        check("dirichlet_2d", {"deltas": [0.2, 0.1], "h_ratio": 4, "map_delta": 0.05})
    for f in ("config.yaml", "quick.yaml"):   # every block, each by its own experiment's check
        validate_chapter(yaml.safe_load((REPO / "config" / f).read_text()), "ch4_2d", SCHEMA,
                         "nlsph.ch4.experiments")
