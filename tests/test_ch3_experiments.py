"""Chapter 3 experiments on the quick config: fitted orders, bounds, Lemma 15, config errors."""

import importlib

import numpy as np
import pytest

from conftest import REPO, load_config
from nlsph.pipeline.config import ConfigError, validate_chapter
from nlsph.analysis.rates import lsq_order
from nlsph.pipeline.registry import chapters

SCHEMA = REPO / "workflow" / "schemas" / "ch3.schema.yaml"
QUICK = load_config()["ch3"]
EXPERIMENTS = {e.name for e in chapters()["ch3"].experiments}

# Acceptance windows of the least-squares order in delta, stated here (not imported from the
# code under test): order 1 (Propositions 1, 3, 4, Theorem 8) and order 2 for the contrast
# cases (xi || n; lame_lambda = -mu, where M_delta = mu |lam|^2 I and |lam|^2 = |xi|^2 + O(delta^2)).
ORDER1 = (0.8, 1.25)
ORDER2 = (1.8, 2.25)


def expected_window(lame_lambda, mu):
    return ORDER2 if np.isclose(lame_lambda, -mu) else ORDER1


def run(name):
    return importlib.import_module(f"nlsph.ch3.experiments.{name}").run(QUICK[name])


@pytest.fixture(scope="module")
def results():
    return {n: run(n) for n in QUICK if n in EXPERIMENTS}     # benchmark_ch3 is a summary's entry


def test_quick_config_is_valid():
    validate_chapter(load_config(), "ch3", SCHEMA, "nlsph.ch3.experiments")


def test_stokes_steady_order_one(results):
    ds = results["stokes_steady"]
    assert list(ds.quantity.values) == ["u", "p", "div"]
    assert ds.error.dims == ("quantity", "n_angle", "delta")
    for q in ds.quantity.values:
        for th in ds.n_angle.values:
            p = lsq_order(ds.delta, ds.error.sel(quantity=q, n_angle=th))
            assert ORDER1[0] <= p <= ORDER1[1], (q, th, p)
    assert float(ds.nonlocal_divergence.max()) < 1e-14          # D_delta u_delta = 0
    assert float(ds.solve_check.max()) < 1e-12                  # closed form = 3x3 solve
    # xi || n: P_delta = P_0 and |lam|^2 = |xi|^2 + O(delta^2) -> u at order 2; p at order 1
    # with constant delta|xi|/pi (Re lam ~ -delta |xi|^2 n / pi for the constant kernel)
    par = ds.error_xi_parallel_n
    assert ORDER2[0] <= lsq_order(ds.delta, par.sel(quantity="u")) <= ORDER2[1]
    assert np.allclose(par.sel(quantity="p") / ds.delta, 1 / np.pi, rtol=0.02)
    assert float(par.sel(quantity="div").max()) < 1e-14


def test_navier_steady_order_one(results):
    ds = results["navier_steady"]
    assert ds.error.dims == ("lame_lambda", "n_angle", "delta")
    assert ds.energy_error.dims == ("lame_lambda", "n_angle", "delta")
    assert -1.0 in ds.lame_lambda.values                            # the lambda = -mu contrast
    for var in ("error", "energy_error"):
        for ll in ds.lame_lambda.values:
            window = expected_window(ll, ds.attrs["mu"])              # 1, or 2 for lambda = -mu
            for th in ds.n_angle.values:
                p = lsq_order(ds.delta, ds[var].sel(lame_lambda=ll, n_angle=th))
                assert window[0] <= p <= window[1], (var, ll, th, p)


def test_unsteady_and_dynamic_order_one(results):
    ds = results["stokes_unsteady"]
    for th in ds.n_angle.values:
        assert ORDER1[0] <= lsq_order(ds.delta, ds.error.sel(n_angle=th)) <= ORDER1[1]
    dd = results["navier_dynamic"]
    assert dd.attrs["time_quadrature_check"] < 1e-10
    for var in ("error", "velocity_error", "energy_error"):
        for ll in dd.lame_lambda.values:
            for th in dd.n_angle.values:
                # Proposition 6 states convergence only; at least first order is measured.  For
                # lame_lambda = 100 the O(delta^2) phase error of the fast pressure wave still
                # dominates at these delta, so the fitted order lies between 1 and 2 (docs/ch3.md).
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
        assert ORDER1[0] <= p <= ORDER1[1]


def _b_constant(k):
    """b(k) = 2 pi int_0^1 w r J_1(kr) dr for the constant kernel w = 3/pi (reading 12),
    by adaptive quadrature (independent of the symbol code)."""
    from scipy.integrate import quad
    from scipy.special import j1

    return np.array([6.0 * quad(lambda r: r * j1(kk * r), 0, 1, epsabs=1e-15, epsrel=1e-12, limit=400)[0]
                     for kk in np.atleast_1d(k)])


def test_theorem7_bounds_and_full_disk_degeneracy(results):
    ds = results["symbol_bounds"]
    cfg = QUICK["symbol_bounds"]
    d = ds.delta.values
    # Upper bound, derived (sharper than the printed 2 sqrt 2): for w >= 0 and any unit
    # v in C^2, |v.lam| <= 2 int_H w |s.v| |xi.s|/|s| ds (|e^{it} - 1| <= |t|) <= |xi| by
    # Cauchy-Schwarz with int_H w |s| (s/|s|.v)^2 ds = 1/2; so |lam| <= |xi| for half and full disk.
    # Lower bound on the max over the lattice: at |xi| = 1, |lam| >= |Im lam| = b(delta)/delta
    # >= 1 - delta^2/8 (J_1(k) >= k/2 - k^3/16).  Together: 1 - delta^2/8 <= max_ratio <= 1.
    for op in ("half", "full"):
        mr = ds.max_ratio.sel(op=op).values                                    # (kernel, delta)
        assert np.all(mr <= 1 + 1e-12), (op, mr)
        assert np.all(mr >= 1 - d**2 / 8 - 1e-12), (op, mr)
    # G^{*,k}: |lam*|^2 = b^2 + (2 pi a0 |k|)^2 / delta^2 with |2 pi a0(kk)| <= kk^2/2
    # (1 - J_0(x) <= x^2/4, r <= 1), so |lam*|/|xi| <= sqrt(1 + (delta |xi| |k|)^2 / 4)
    kmax = d * cfg["K"] * np.sqrt(2)
    star = ds.max_ratio.sel(op="star").values
    assert np.all(star <= np.sqrt(1 + kmax**2 * np.sum(np.square(cfg["star_k"])) / 4) + 1e-12)
    # Lower bound of Theorem 7: min |lam| <= |lam((1, 0))| <= 1 by the bound above; the
    # constant C of Theorem 7 is not explicit -- 0.9 is a pin (measured about 0.99, attained
    # near |xi| = 1).
    half = ds.sel(op="half")
    assert np.all(half.min_abs.values <= 1 + 1e-12)
    assert float(half.min_abs.min()) > 0.9                                    # pin, see above
    assert float(half.lower_envelope.min()) > 0.9                             # pin, as min_abs
    # The full disk loses the lower bound: its profile is |b(k)| (Lemma 10), and the envelope is
    # min over the profile grid k >= delta (and k = delta) of |b(k)|/delta; b(k) ~ -6 J_0(k)/k
    # has zeros, so the envelope is small.  Recomputed here from an independent b.
    kp = np.geomspace(cfg["k_profile_min"], cfg["k_profile_max"], cfg["k_profile_count"])
    bk = np.abs(_b_constant(kp))
    prof = ds.profile.sel(op="full", kernel="constant").values
    assert np.allclose(prof, bk, rtol=1e-9, atol=1e-14)
    for j, dj in enumerate(d):
        env = min(bk[kp >= dj].min(initial=np.inf), abs(_b_constant(dj)[0])) / dj
        got = float(ds.lower_envelope.sel(op="full", kernel="constant").isel(delta=j))
        assert got == pytest.approx(env, rel=1e-9)
    assert float(ds.lower_envelope.sel(op="full", kernel="constant").min()) < 0.1   # no uniform bound
    assert float(ds.quadrature_check.max()) < 1e-12
    assert float(ds.im_anisotropy.max()) < 1e-12


def _energy_minus(kernel, delta, n_x=32):
    """E-(u) = int_0^{2 pi} |G^- u|^2 dx for u = sin x + cos(3x)/2 + sin(7x)/4 (Lemma 16),
    the one-sided gradient with the 1D-normalised kernel, by quadrature in s at each x."""
    from scipy.integrate import quad

    from nlsph.ch3.experiments.lemma15_kernel import kernel_1d

    k = kernel_1d(kernel)
    u = lambda y: np.sin(y) + np.cos(3 * y) / 2 + np.sin(7 * y) / 4          # noqa: E731
    x = 2 * np.pi * np.arange(n_x) / n_x
    beta = float(k.singular_power)                                        # w ~ r^-beta at 0
    # integrand = s^(1 - beta) * [w s^beta] * [(u(x - s) - u(x))/s], the brackets smooth
    du = lambda y: np.cos(y) - 1.5 * np.sin(3 * y) + 1.75 * np.cos(7 * y)   # noqa: E731
    dq = lambda s, xj: (u(xj - s) - u(xj)) / s if s > 0 else -du(xj)         # noqa: E731
    wb = lambda s: float(k.w(max(s, 1e-12 * delta) / delta, d=1)) * max(s, 1e-12 * delta) ** beta / delta**2  # noqa: E731
    g = [-2 * quad(lambda s: wb(s) * dq(s, xj), 0, delta, weight="alg",
                   wvar=(1.0 - beta, 0.0), epsabs=1e-13, epsrel=1e-12, limit=200)[0] for xj in x]
    return 2 * np.pi / n_x * np.sum(np.square(g))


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
        # E- recomputed in physical space: G^- u(x) = -2 int_0^delta w_delta(s)(u(x - s) - u(x)) ds
        # on a grid that resolves |G^- u|^2 (degree 14), not from the symbol |lam^-|^2
        assert np.allclose(s.E_minus.values, [_energy_minus(str(kern), dd) for dd in ds.delta.values],
                           rtol=1e-8)
    cf = ds.closed_form_error.values
    assert np.nanmax(cf) < 1e-12 and np.isfinite(cf).sum() >= 3


def test_spectral_modes(results):
    ds = results["spectral_modes"]
    e = ds.error_N.values
    assert np.all(np.diff(np.log(e)) < 0) and e[-1] < 1e-10      # exponential in N
    assert ds.attrs["reference_check"] < 1e-13
    assert ORDER1[0] <= lsq_order(ds.path_delta, ds.path_error) <= ORDER1[1]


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
