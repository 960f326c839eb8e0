"""Chapter 3 in 3D (Theorems 9-10): the half-ball symbols against independent evaluations,
the decomposition and div-curl identities, and fitted orders on the quick sweep."""

import numpy as np
import pytest
from scipy.special import spherical_jn

from conftest import REPO, load_config
from nlsph.analysis.rates import lsq_order
from nlsph.ch3 import fields3d, solvers3d, symbols3d
from nlsph.ch3.experiments import divcurl_3d, helmholtz_3d
from nlsph.ch3.fields import l2sq
from nlsph.ch3.kernels import REGISTRY
from nlsph.pipeline.config import ConfigError, validate_chapter

SCHEMA = REPO / "workflow" / "schemas" / "ch3.schema.yaml"
QUICK = load_config()["ch3"]
ORDER1 = (0.8, 1.25)          # least-squares order in delta accepted as "order 1" (stated here)
N_GENERIC = np.array([1.0, 2.0, 2.0]) / 3.0
RULE = (32, 32, 56)            # radial, cos(theta) and azimuth nodes of the reference quadrature
XI = np.array([[1.0, 0.0, 0.0], [0.0, -2.0, 1.0], [3.0, 1.0, -2.0], [-1.0, -1.0, -1.0], [5.0, -4.0, 2.0]])


def test_spherical_bessel_recurrence_matches_scipy():
    x = np.concatenate([[0.0, 1e-9, 0.3, 0.999, 1.0, np.pi, 2 * np.pi], np.linspace(0.05, 60.0, 301)])
    L = 120
    ours = symbols3d.spherical_jn_all(x, L)
    ref = spherical_jn(np.arange(L + 1)[:, None], x[None, :])
    assert np.max(np.abs(ours - ref)) < 5e-15


@pytest.mark.parametrize("kernel", sorted(REGISTRY))
def test_symbol_matches_direct_half_ball_quadrature(kernel):
    # series (Legendre expansion + radial moments) against Gauss x Gauss x trapezoid over the
    # half ball; delta |xi| up to 4.7
    for delta in (0.05, 0.7):
        for n in (N_GENERIC, [-0.6, 0.0, 0.8]):
            lam = symbols3d.half_ball_symbol(XI, n, kernel, delta)
            quad = symbols3d.half_ball_symbol_quadrature(XI, n, kernel, delta, *RULE)
            scale = np.abs(quad).max(axis=-1)
            assert np.all(np.abs(lam - quad).max(axis=-1) < 1e-12 * scale), (kernel, delta, n)


def test_quadrature_reference_is_converged():
    a = symbols3d.half_ball_symbol_quadrature(XI, N_GENERIC, "frac1.5", 0.7, *RULE)
    b = symbols3d.half_ball_symbol_quadrature(XI, N_GENERIC, "frac1.5", 0.7, q_r=48, q_t=48, q_phi=80)
    assert np.max(np.abs(a - b)) < 1e-13 * np.max(np.abs(b))


@pytest.mark.parametrize("k", [1.0, 3.0, 10.0, 30.0])   # the closed forms cancel below k ~ 1
def test_constant_kernel_closed_forms(k):
    n = np.array([0.0, 0.0, 1.0])
    # xi || n: Re and Im along n only, elementary closed forms
    lam = symbols3d.half_ball_symbol(k * n[None], n, "constant", 1.0)[0]
    assert abs(lam[2].imag - symbols3d.closed_form_constant(k, "im")) < 1e-13 * abs(lam[2])
    assert abs(lam[2].real - symbols3d.closed_form_constant(k, "parallel")) < 1e-13 * abs(lam[2])
    assert np.abs(lam[:2]).max() < 1e-15 * abs(lam[2])
    # xi perpendicular to n: Re along n (Struve closed form), Im along xi
    e = np.array([0.6, 0.8, 0.0])
    lam = symbols3d.half_ball_symbol(k * e[None], n, "constant", 1.0)[0]
    assert abs(lam[2].real - symbols3d.closed_form_constant(k, "perpendicular")) < 1e-13 * np.abs(lam).max()
    assert np.allclose(lam.imag, symbols3d.closed_form_constant(k, "im") * e, rtol=0, atol=1e-13 * np.abs(lam).max())
    assert np.abs(lam.real[:2]).max() < 1e-15 * np.abs(lam).max() and abs(lam[2].imag) < 1e-15


def test_local_limit_and_first_order_real_part():
    # lam -> i xi with Im = |xi| + O(delta^2 |xi|^3) and Re = O(delta |xi|^2), Re/delta converging
    for kernel in ("constant", "frac1"):
        lam = [symbols3d.half_ball_symbol(XI, N_GENERIC, kernel, d) for d in (1e-3, 5e-4)]
        for lm, d in zip(lam, (1e-3, 5e-4)):
            assert np.abs(lm.imag - XI).max() < 10 * d**2 * 125
            assert np.abs(lm.real).max() < d * 50
        assert np.allclose(lam[0].real / 1e-3, lam[1].real / 5e-4, rtol=2e-3)


def test_imaginary_part_isotropic_real_part_in_plane():
    ns = [N_GENERIC, [0.0, 0.0, 1.0], [1.0, -1.0, 0.5]]
    lams = [symbols3d.half_ball_symbol(XI, n, "linear", 0.7) for n in ns]
    e = XI / np.linalg.norm(XI, axis=-1, keepdims=True)
    for lam, n in zip(lams, ns):
        assert np.allclose(lam.imag, lams[0].imag, rtol=0, atol=1e-14)     # independent of n
        assert np.abs(np.cross(lam.imag, e)).max() < 1e-14                   # parallel to xi
        normal = np.cross(np.asarray(n, float), e)                          # Re lam in span{n, xi}
        assert np.abs(np.sum(lam.real * normal, axis=-1)).max() < 1e-14
    # xi || n: Re lam || xi (3D Lemma 10)
    lam = symbols3d.half_ball_symbol(2.0 * N_GENERIC[None], N_GENERIC, "linear", 0.7)[0]
    assert np.abs(np.cross(lam.real, N_GENERIC)).max() < 1e-15 * np.abs(lam).max()


def test_upper_bound_and_conjugate_symmetry():
    xi = fields3d.modes(8).reshape(-1, 3)
    lam = symbols3d.half_ball_symbol(xi, N_GENERIC, "constant", 0.4)
    mod = np.linalg.norm(xi, axis=-1)
    nz = mod > 0
    assert np.all(np.linalg.norm(lam[nz], axis=-1) <= 2 * np.sqrt(2) * mod[nz])   # Theorem 7 bound
    assert np.allclose(symbols3d.half_ball_symbol(-xi, N_GENERIC, "constant", 0.4), lam.conj(), atol=1e-14)


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="delta must be positive, got -0.1"):
        symbols3d.half_ball_symbol(XI, N_GENERIC, "constant", -0.1)
    with pytest.raises(ValueError, match="n must be a nonzero 3-vector"):
        symbols3d.half_ball_symbol(XI, [0, 0, 0], "constant", 0.1)
    with pytest.raises(ValueError, match=r"xi must have shape \(\.\.\., 3\)"):
        symbols3d.half_ball_symbol(XI[:, :2], N_GENERIC, "constant", 0.1)


def test_decomposition_and_div_curl_identities_to_rounding():
    N = 8
    xi = fields3d.modes(N)
    u = fields3d.random_field(N, 3)
    lam = symbols3d.half_ball_symbol(xi, N_GENERIC, "frac1", 0.3)
    p, v, g, c = solvers3d.helmholtz(lam, u)
    nu = np.sqrt(l2sq(u))
    assert np.sqrt(l2sq(g + c - u)) < 1e-14 * nu                      # u = G p + C^{-n} v
    assert np.sqrt(l2sq(solvers3d.gauge(lam, v))) < 1e-14 * nu        # D^{-n} v = 0
    assert np.sqrt(l2sq(solvers3d.curl(lam, g))) < 1e-14 * nu         # C^n G^n p = 0
    assert np.sqrt(l2sq(solvers3d.divergence(lam, c))) < 1e-14 * nu   # D^n C^{-n} v = 0
    # curl part written with the printed C^{-n}: symbol -conj(lam^n) = lam^{-n}
    lam_m = symbols3d.half_ball_symbol(xi, -N_GENERIC, "frac1", 0.3)
    assert np.allclose(lam_m, -lam.conj(), atol=1e-14)
    assert np.sqrt(l2sq(solvers3d.curl(lam_m, v) - c)) < 1e-14 * nu
    # div-curl: data of a field, solution recovers it; compatible data; Lagrange identity
    f, gg = solvers3d.divergence(lam, u), solvers3d.curl(lam, u)
    assert np.sqrt(l2sq(solvers3d.gauge(lam, gg))) < 1e-14 * np.sqrt(l2sq(gg))
    assert np.sqrt(l2sq(solvers3d.div_curl(lam, f, gg) - u)) < 1e-14 * nu
    assert abs(l2sq(f) + l2sq(gg) - np.sum(solvers3d.gradient_norm2(lam, u))) < 1e-13 * l2sq(gg)
    # the projection onto D^{-n} g = 0 keeps compatible data and makes any data compatible
    assert np.sqrt(l2sq(solvers3d.compatible(lam, gg) - gg)) < 1e-14 * np.sqrt(l2sq(gg))
    assert np.sqrt(l2sq(solvers3d.gauge(lam, solvers3d.compatible(lam, u)))) < 1e-14 * nu


def test_modes_parallel_to_n_give_the_local_parts_exactly():
    # Re lam || xi for xi || n: lam lam^H/|lam|^2 = xi xi^T/|xi|^2, so both parts are local,
    # while the potential p_delta still differs from p_0 at order delta
    N = 8
    x1, x2, x3 = fields3d.grid(N)
    u = fields3d.vector_coefficients([np.sin(x3), np.cos(2 * x3), np.sin(x3) + np.cos(3 * x3)])
    xi = fields3d.modes(N)
    lam0 = symbols3d.local_symbol(xi)
    p0, _, g0, c0 = solvers3d.helmholtz(lam0, u)
    errs = []
    for d in (0.1, 0.05):
        lam = symbols3d.half_ball_symbol(xi, [0.0, 0.0, 1.0], "constant", d)
        p, _, g, c = solvers3d.helmholtz(lam, u)
        assert np.sqrt(l2sq(g - g0) / l2sq(g0)) < 1e-14 and np.sqrt(l2sq(c - c0) / l2sq(c0)) < 1e-14
        errs.append(np.sqrt(l2sq(lam0 * (p - p0)[..., None]) / l2sq(lam0 * p0[..., None])))
    assert ORDER1[0] <= np.log2(errs[0] / errs[1]) <= ORDER1[1]


@pytest.fixture(scope="module")
def quick_runs():
    return {"helmholtz_3d": helmholtz_3d.run(QUICK["helmholtz_3d"]),
            "divcurl_3d": divcurl_3d.run(QUICK["divcurl_3d"])}


def test_helmholtz_3d_checks_and_order_one(quick_runs):
    ds = quick_runs["helmholtz_3d"]
    for var in ("reconstruction_error", "gauge_residual", "curl_of_gradient", "div_of_curl"):
        assert float(ds[var].max()) < 1e-14, var
    assert float(ds.symbol_check.max()) < 1e-12
    pb = ds.potential_bound.values
    assert pb.min() > 1.0 and pb.max() < 1.5 and np.ptp(pb, axis=-1).max() < 1e-2   # uniform in delta
    for var in ("gradient_part_error", "curl_part_error", "p_error", "v_error"):
        for fld in ds.field.values:
            for i in ds.n_dir.values:
                p = lsq_order(ds.delta, ds[var].sel(field=fld, n_dir=i))
                assert ORDER1[0] <= p <= ORDER1[1], (var, fld, i, p)


def test_divcurl_3d_order_one_and_the_constant_of_3_18(quick_runs):
    ds = quick_runs["divcurl_3d"]
    assert float(ds.residual.max()) < 1e-14 and float(ds.compatibility.max()) < 1e-14
    assert ds.attrs["lagrange_check"] < 1e-13
    for var in ("error", "data_projection_error"):
        for fld in ds.field.values:
            for i in ds.n_dir.values:
                p = lsq_order(ds.delta, ds[var].sel(field=fld, n_dir=i))
                assert ORDER1[0] <= p <= ORDER1[1], (var, fld, i, p)
    # seminorm: ||G u||^2 = ||f||^2 + ||g||^2, so the ratio lies in [1/sqrt 2, 1]
    r = ds.estimate_ratio_seminorm.values
    assert r.min() >= 1 / np.sqrt(2) - 1e-14 and r.max() <= 1 + 1e-14
    # full norm: the best constant sqrt(1 + 1/min|lam|^2), attained by the solver's worst datum,
    # no data ratio above it, close to the local sqrt(2) (min at |xi| = 1)
    C = ds.estimate_constant.values
    assert np.allclose(ds.estimate_attained.values, C, rtol=1e-13)
    assert np.allclose(C, np.sqrt(1 + 1 / ds.min_abs_lambda.values ** 2), rtol=1e-14)
    assert np.all(ds.estimate_ratio.values <= C.min() + 1e-12)
    assert np.all(np.abs(C - np.sqrt(2)) < 0.01)
    assert np.all(np.abs(ds.argmin_xi.values).sum(axis=-1) == 1)


def test_3d_tables_pass_and_carry_the_checks(quick_runs):
    from nlsph.ch3 import tables

    th = tables.helmholtz_3d(quick_runs["helmholtz_3d"])
    td = tables.divcurl_3d(quick_runs["divcurl_3d"])
    for df in (th, td):
        assert {"lsq_order", "expected_order", "window_low", "window_high", "pass", "fit"} <= set(df.columns)
        assert df["pass"].all() and (df["expected_order"] == 1.0).all()
    assert {"reconstruction_error", "potential_bound", "symbol_check"} <= set(th.columns)
    assert {"estimate_constant", "estimate_attained", "estimate_ratio", "min_abs_lambda"} <= set(td.columns)


@pytest.mark.parametrize("rule,key,value,message", [
    ("helmholtz_3d", "n", [[0, 0, 1], [0, 0, 0]], r"ch3.helmholtz_3d: n must list nonzero 3-vectors .*\(rule helmholtz_3d\)"),
    ("helmholtz_3d", "n", [[0, 1]], r"ch3.helmholtz_3d.n\[0\]: \[0, 1\] is too short"),
    ("divcurl_3d", "N", 6, r"ch3.divcurl_3d.N: 6 is less than the minimum of 8"),
    ("divcurl_3d", "delta", [7.0, 0.1], r"ch3.divcurl_3d: delta=7.0 must be smaller than the cell length 2\*pi \(rule divcurl_3d\)"),
])
def test_bad_3d_values_name_key_and_rule(rule, key, value, message):
    cfg = load_config()
    cfg["ch3"][rule][key] = value
    with pytest.raises(ConfigError, match=message):
        validate_chapter(cfg, "ch3", SCHEMA, "nlsph.ch3.experiments")
