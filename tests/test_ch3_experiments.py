"""Chapter 3 experiments on the quick config: fitted orders, bounds, Lemma 15, config errors."""

import importlib

import numpy as np
import pytest

from conftest import REPO, load_config
from nlsph.ch3.tables import ORDER_WINDOW, expected_order
from nlsph.config import ConfigError, validate_chapter
from nlsph.rates import lsq_order

SCHEMA = REPO / "workflow" / "schemas" / "ch3.schema.yaml"
QUICK = load_config()["ch3"]


def run(name):
    return importlib.import_module(f"nlsph.ch3.experiments.{name}").run(QUICK[name])


@pytest.fixture(scope="module")
def results():
    return {n: run(n) for n in QUICK}


def test_quick_config_is_valid():
    validate_chapter(load_config(), "ch3", SCHEMA, "nlsph.ch3.experiments")


def test_stokes_steady_order_one(results):
    ds = results["stokes_steady"]
    assert list(ds.quantity.values) == ["u", "p", "div"]
    assert ds.error.dims == ("quantity", "n_angle", "delta")
    for q in ds.quantity.values:
        for th in ds.n_angle.values:
            p = lsq_order(ds.delta, ds.error.sel(quantity=q, n_angle=th))
            assert ORDER_WINDOW[0] <= p <= ORDER_WINDOW[1], (q, th, p)
    assert float(ds.nonlocal_divergence.max()) < 1e-14          # D_delta u_delta = 0
    assert float(ds.solve_check.max()) < 1e-12                  # closed form = 3x3 solve
    # xi || n: P_delta = P_0 and |lam|^2 = |xi|^2 + O(delta^2) -> u at order 2; p at order 1
    # with constant delta|xi|/pi (Re lam ~ -delta |xi|^2 n / pi for the constant kernel)
    par = ds.error_xi_parallel_n
    assert 1.9 <= lsq_order(ds.delta, par.sel(quantity="u")) <= 2.1
    assert np.allclose(par.sel(quantity="p") / ds.delta, 1 / np.pi, rtol=0.02)
    assert float(par.sel(quantity="div").max()) < 1e-14


def test_navier_steady_order_one(results):
    ds = results["navier_steady"]
    assert ds.error.dims == ("lame_lambda", "n_angle", "delta")
    assert ds.energy_error.dims == ("lame_lambda", "n_angle", "delta")
    assert -1.0 in ds.lame_lambda.values                            # the lambda = -mu contrast
    for var in ("error", "energy_error"):
        for ll in ds.lame_lambda.values:
            _, window = expected_order(ll, ds.attrs["mu"])            # 1, or 2 for lambda = -mu
            for th in ds.n_angle.values:
                p = lsq_order(ds.delta, ds[var].sel(lame_lambda=ll, n_angle=th))
                assert window[0] <= p <= window[1], (var, ll, th, p)


def test_unsteady_and_dynamic_order_one(results):
    ds = results["stokes_unsteady"]
    for th in ds.n_angle.values:
        assert ORDER_WINDOW[0] <= lsq_order(ds.delta, ds.error.sel(n_angle=th)) <= ORDER_WINDOW[1]
    dd = results["navier_dynamic"]
    assert dd.attrs["time_quadrature_check"] < 1e-10
    for var in ("error", "velocity_error", "energy_error"):
        for ll in dd.lame_lambda.values:
            for th in dd.n_angle.values:
                # Proposition 6 states convergence only; at least first order is measured.  For
                # lame_lambda = 100 the O(delta^2) phase error of the fast pressure wave still
                # dominates at these delta, so the fitted order lies between 1 and 2 (README).
                e = dd[var].sel(lame_lambda=ll, n_angle=th).values
                assert np.all(np.diff(e) < 0)
                assert lsq_order(dd.delta, e) >= 0.9, (var, ll, th)


def test_helmholtz_checks(results):
    ds = results["helmholtz"]
    assert float(ds.reconstruction_error.max()) < 1e-14
    assert float(ds.rotational_divergence.max()) < 1e-14
    b = ds.potential_bound.values
    assert b.max() < 1.5 and b.max() / b.min() < 1.2                  # bounded uniformly in delta
    for fld in ds.field.values:
        p = lsq_order(ds.delta, ds.p_error.sel(field=fld).isel(n_angle=0))
        assert ORDER_WINDOW[0] <= p <= ORDER_WINDOW[1]


def test_theorem7_bounds_and_full_disk_degeneracy(results):
    ds = results["symbol_bounds"]
    half = ds.sel(op="half")
    assert float(half.min_abs.min()) > 0.9                       # C <= |lam| (attained near |xi| = 1)
    assert float(ds.max_ratio.max()) <= 2 * np.sqrt(2)           # |lam| <= 2 sqrt 2 |xi|
    assert float(half.lower_envelope.min()) > 0.9
    # the symmetric operator loses the lower bound for the nonsingular kernel
    assert float(ds.lower_envelope.sel(op="full", kernel="constant").max()) < 1e-2
    assert float(ds.quadrature_check.max()) < 1e-12
    assert float(ds.im_anisotropy.max()) < 1e-12


def test_lemma15_kernels(results):
    ds = results["lemma15_kernel"]
    assert np.all(np.abs(ds.mass.values - 1) < 1e-9)
    for kern in ds.kernel.values:
        s = ds.sel(kernel=kern)
        if bool(s.nonincreasing):
            assert float(s.rho_min) >= 0
        else:
            assert float(s.rho_min) < 0                               # the sine example changes sign
        assert np.all(np.abs(s.E_bond / s.E_plus - 1) < 1e-7)
        assert np.all(np.abs(s.E_minus / s.E_plus - 1) < 1e-12)
    cf = ds.closed_form_error.values
    assert np.nanmax(cf) < 1e-12 and np.isfinite(cf).sum() >= 3


def test_spectral_modes(results):
    ds = results["spectral_modes"]
    e = ds.error_N.values
    assert np.all(np.diff(np.log(e)) < 0) and e[-1] < 1e-10      # exponential in N
    assert ds.attrs["reference_check"] < 1e-13
    assert ORDER_WINDOW[0] <= lsq_order(ds.path_delta, ds.path_error) <= ORDER_WINDOW[1]


@pytest.mark.parametrize("rule,key,value,message", [
    ("stokes_steady", "delta", [0.1, -0.05], r"ch3.stokes_steady.delta\[1\]: -0.05 is less than or equal to the minimum of 0 \(rule stokes_steady\)"),
    ("stokes_steady", "kernel", "gauss", r"ch3.stokes_steady.kernel: 'gauss' is not one of"),
    ("navier_steady", "lame_lambda", [1.0, -3.0], r"ch3.navier_steady: lame_lambda=-3.0 violates lame_lambda \+ 2 mu > 0 .*\(rule navier_steady\)"),
    ("helmholtz", "delta", [7.0, 0.1], r"ch3.helmholtz: delta=7.0 must be smaller than the cell length 2\*pi \(rule helmholtz\)"),
    ("spectral_modes", "N_ref", 16, r"ch3.spectral_modes: N_ref=16 must exceed every N"),
    ("navier_dynamic", "n_time", 2, r"ch3.navier_dynamic.n_time: 2 is less than the minimum of 8"),
])
def test_bad_values_name_key_and_rule(rule, key, value, message):
    cfg = load_config()
    cfg["ch3"][rule][key] = value
    with pytest.raises(ConfigError, match=message):
        validate_chapter(cfg, "ch3", SCHEMA, "nlsph.ch3.experiments")
