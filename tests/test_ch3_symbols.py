"""Chapter 3 operator layer: kernels (3.3), symbols (Lemmas 8-10, (3.5)), solvers."""

import numpy as np
import pytest

from nlsph.ch3 import fields, solvers, symbols
from nlsph.ch3.kernels import REGISTRY, get

KERNELS = sorted(REGISTRY)
RNG = np.random.default_rng(12345)


@pytest.mark.parametrize("name", KERNELS)
def test_moment_condition_33(name):
    k = get(name)
    r, w = k.radial_rule(60)
    # int_{|x|<=1} w(|x|)|x| dx = 2 pi int_0^1 w r^2 dr = 2 (2D); 2 int_0^1 w r dr = 1 (1D)
    assert abs(2 * np.pi * k.scale(2) * np.sum(w * r) - 2.0) < 1e-13
    assert abs(2 * k.scale(1) * np.sum(w) - 1.0) < 1e-13


def test_constant_kernel_is_3_over_pi():
    assert abs(get("constant").w(0.5) - 3 / np.pi) < 1e-15


@pytest.mark.parametrize("name", KERNELS)
def test_E_closed_form_against_quadrature(name):
    k = get(name)
    t = np.array([-40.0, -7.0, -2.0001, -1.9999, -0.3, 1e-4, 0.7, 1.9999, 2.0001, 5.0, 33.0])
    r, w = k.radial_rule(160)
    ref = k.scale(2) * ((np.exp(1j * np.outer(t, r)) - 1) @ w)
    assert np.max(np.abs(k.E(t) - ref) / np.abs(ref)) < 1e-13


@pytest.mark.parametrize("name", KERNELS)
def test_imaginary_part_closed_form(name):
    kk = np.linspace(0.05, 8.0, 40)
    _, b = symbols.radial_tables(name, kk)
    assert np.max(np.abs(b - symbols.b_closed_form(name, kk)) / np.abs(b)) < 1e-12


@pytest.mark.parametrize("name", ["constant", "linear", "frac1"])
def test_real_part_struve_closed_form_xi_parallel_n(name):
    kk = np.linspace(0.3, 10.0, 30)
    lam = symbols.half_disk_symbol(np.stack([kk, 0 * kk], -1), 0.0, name, 1.0)
    ref = symbols.re_parallel_closed_form(name, kk)
    assert np.max(np.abs(lam[:, 0].real - ref) / np.abs(lam).max(axis=1)) < 1e-12
    assert np.max(np.abs(lam[:, 1].real)) < 1e-13       # Re lam is parallel to n when xi || n


@pytest.mark.parametrize("name", KERNELS)
def test_symbol_against_direct_2d_quadrature(name):
    xi = RNG.integers(-30, 31, size=(12, 2)).astype(float)
    xi[np.all(xi == 0, axis=1)] = (2.0, 1.0)
    th = RNG.uniform(0, 2 * np.pi, 12)
    for delta in (0.025, 0.3, 1.3):
        lj = symbols.half_disk_symbol(xi, th, name, delta)
        lq = symbols.half_disk_symbol_quadrature(xi, th, name, delta, q_r=140, q_theta=180)
        rel = np.abs(lj - lq).max(axis=1) / np.linalg.norm(lq, axis=1)
        assert rel.max() < 1e-12


@pytest.mark.parametrize("name", KERNELS)
def test_scaling_and_imaginary_isotropy(name):
    xi = np.array([[3.0, -4.0], [1.0, 7.0]])
    d = 0.17
    a = symbols.half_disk_symbol(xi, 0.4, name, d)
    b = symbols.half_disk_symbol(d * xi, 0.4, name, 1.0) / d
    assert np.allclose(a, b, rtol=1e-13, atol=0)
    # Lemma 10: Im lam independent of n and parallel to xi
    ims = np.stack([symbols.half_disk_symbol(xi, th, name, d).imag for th in np.linspace(0, 6, 7)])
    assert np.abs(ims - ims[0]).max() < 1e-13 * np.abs(ims).max()
    assert abs(ims[0][0][0] * xi[0][1] - ims[0][0][1] * xi[0][0]) < 1e-12 * np.abs(ims).max()


@pytest.mark.parametrize("name", KERNELS)
def test_local_limit_order_one(name):
    xi = np.array([[1.0, 2.0], [3.0, -1.0]])
    deltas = np.array([1e-2, 1e-3, 1e-4])
    err = [np.abs(symbols.half_disk_symbol(xi, 0.3, name, d) - 1j * xi).max() for d in deltas]
    order = np.polyfit(np.log(deltas), np.log(err), 1)[0]
    assert 0.98 < order < 1.02


@pytest.mark.parametrize("name", KERNELS)
def test_lemma8_affine_exactness(name):
    """G u(0) = 2 int_H w s (a.s)/|s| ds = a for u = a.x + c (physical-space quadrature)."""
    k = get(name)
    r, wr = k.radial_rule(20)
    x, wx = np.polynomial.legendre.leggauss(20)
    a = np.array([0.7, -1.3])
    for th in (0.0, 1.0, 2.5):
        theta = th + 0.5 * np.pi * x
        e = np.stack([np.cos(theta), np.sin(theta)])
        # s = r e, (u(s) - u(0))/|s| = a.e
        g = 2 * k.scale(2) * np.einsum("r,t,it,t->i", wr * r, 0.5 * np.pi * wx, e, a @ e)
        assert np.abs(g - a).max() < 1e-14
    # ... and via the symbol: lam(eps xi)/eps -> i xi linearly (first-order Taylor coefficient i I)
    xi = np.array([[1.0, 0.0], [0.0, 1.0]])
    e1 = np.abs(symbols.half_disk_symbol(1e-3 * xi, 0.7, name, 1.0) / 1e-3 - 1j * xi).max()
    e2 = np.abs(symbols.half_disk_symbol(1e-4 * xi, 0.7, name, 1.0) / 1e-4 - 1j * xi).max()
    assert 9.5 < e1 / e2 < 10.5


@pytest.mark.parametrize("name", KERNELS)
def test_full_disk_gradient_exact_on_affine_functions(name):
    """(3.1) with omega = w/2 (w normalised by (3.3)) is exact on affine functions.

    Physical space: G u(0) = 2 int_B (w/2) s (a.s)/|s| ds = (int_0^1 w r^2 dr) pi a = a,
    since 2 pi int w r^2 dr = 2.  Symbol: lam(xi) = i b(delta|xi|)/delta xi/|xi| with
    b(k) = 2 pi int w r J_1(kr) dr and k/2 - k^3/16 <= J_1(k) <= k/2, so
    0 <= 1 - b(k)/k <= k^2/8: |lam(eps xi)/eps - i xi| <= eps^2 |xi|^3/8 (Taylor coefficient i I)."""
    k = get(name)
    r, wr = k.radial_rule(20)
    wr = wr * k.scale(2)
    t, wt = np.polynomial.legendre.leggauss(40)
    theta = np.pi * (t + 1)
    e = np.stack([np.cos(theta), np.sin(theta)])
    a = np.array([0.7, -1.3])
    # s = r e: s (u(s) - u(0))/|s| = r e (a.e), ds = r dr dtheta, radial rule carries one r
    g = np.sum(wr * r) * np.einsum("t,it,t->i", np.pi * wt, e, a @ e)
    assert np.abs(g - a).max() < 1e-14
    xi = np.array([[1.0, 0.0], [0.6, -0.8], [-2.0, 1.0]])
    for eps in (1e-2, 1e-3):
        err = np.abs(symbols.full_disk_symbol(eps * xi, name, 1.0) / eps - 1j * xi).max(axis=1)
        assert np.all(err <= eps**2 * np.linalg.norm(xi, axis=1) ** 3 / 8 + 1e-13)


@pytest.mark.parametrize("name", KERNELS)
def test_full_disk_symbol_against_direct_quadrature(name):
    """full_disk_symbol = 2 int_B (w_delta/2) s/|s| (exp(i xi.s) - 1) ds, polar Gauss quadrature."""
    k = get(name)
    r, wr = k.radial_rule(140)
    wr = wr * k.scale(2)
    t, wt = np.polynomial.legendre.leggauss(200)
    theta = np.pi * (t + 1)
    e = np.stack([np.cos(theta), np.sin(theta)])
    xi = np.array([[1.0, 2.0], [7.0, -3.0], [0.0, 15.0], [-22.0, 5.0]])
    for delta in (0.05, 0.3, 1.1):
        phase = delta * r[:, None, None] * np.einsum("mi,it->mt", xi, e)[None]   # (r, m, t)
        ref = np.einsum("r,t,it,rmt->mi", wr, np.pi * wt, e, np.exp(1j * phase) - 1) / delta
        got = symbols.full_disk_symbol(xi, name, delta)
        assert np.abs(got - ref).max() < 1e-12 * np.abs(ref).max()


def _D_physical(u, x, th, kernel, delta, q=32):
    """D^n u(x) = 2 int_{H_n} w_delta(|s|) s/|s| . (u(x) - u(x - s)) ds (section 3.1.2),
    by polar Gauss quadrature with u evaluated at x - s (no symbol involved)."""
    k = get(kernel)
    r, wr = k.radial_rule(q)
    wr = wr * k.scale(2)
    t, wt = np.polynomial.legendre.leggauss(q)
    theta = th + 0.5 * np.pi * t
    e = np.stack([np.cos(theta), np.sin(theta)], -1)                      # (q_theta, 2)
    s = delta * r[:, None, None] * e[None]                                 # (q_r, q_theta, 2)
    out = np.zeros(len(x))
    for j, xj in enumerate(x):
        diff = u(xj)[None, None] - u(xj - s)                               # u(x) - u(x - s)
        out[j] = 2 * np.einsum("r,t,ti,rti->", wr, 0.5 * np.pi * wt, e, diff) / delta
    return out


def test_adjoint_relation_35():
    """int u.G v = -int (D u) v (3.5), with G from the code's symbol and D computed in
    physical space from its definition; the code's divergence symbol matches that D."""
    N, delta = 8, 0.4
    g = -np.pi + 2 * np.pi * np.arange(N) / N
    X = np.stack(np.meshgrid(g, g, indexing="ij"), -1).reshape(-1, 2)
    xi = fields.modes(N).reshape(-1, 2)
    rng = np.random.default_rng(7)
    ks = xi[(np.abs(xi).max(axis=1) <= 2) & (np.abs(xi).sum(axis=1) > 0)]
    cv, cu = rng.standard_normal(len(ks)), rng.standard_normal((2, len(ks)))
    ph = rng.uniform(0, 2 * np.pi, (3, len(ks)))
    # real trigonometric polynomials of degree <= 2: products are resolved by the N = 8 grid
    v = lambda y: np.cos(y @ ks.T + ph[0]) @ cv                                        # noqa: E731
    u = lambda y: np.stack([np.cos(y @ ks.T + ph[1 + i]) @ cu[i] for i in range(2)], -1)  # noqa: E731
    to_hat = lambda f: np.fft.fft2(f.reshape(N, N)).ravel() / N**2                      # noqa: E731
    to_x = lambda c: np.real(np.fft.ifft2(c.reshape(N, N)).ravel() * N**2)              # noqa: E731
    uX, vX = u(X), v(X)
    for name in ("constant", "frac1.5"):
        for th in (0.0, 2.0):
            lam = symbols.half_disk_symbol(xi, th, name, delta)
            Gv = np.stack([to_x(lam[:, i] * to_hat(vX)) for i in range(2)], -1)
            Du = _D_physical(u, X, th, name, delta)
            lhs, rhs = np.sum(uX * Gv), -np.sum(Du * vX)
            assert abs(lhs - rhs) < 1e-10 * np.abs(uX * Gv).sum()
            # the solvers' divergence (-lam^H u_hat) is this D, pointwise
            Dsym = to_x(solvers.divergence(lam, np.stack([to_hat(uX[:, i]) for i in range(2)], -1)))
            assert np.abs(Dsym - Du).max() < 1e-10 * np.abs(Du).max()


def test_stokes_closed_form_and_leray():
    xi = RNG.integers(-9, 10, size=(50, 2)).astype(float)
    xi[np.all(xi == 0, axis=1)] = (1.0, 1.0)
    lam = symbols.half_disk_symbol(xi, 0.9, "linear", 0.3)
    f = RNG.standard_normal((50, 2)) + 1j * RNG.standard_normal((50, 2))
    u, p = solvers.stokes_steady(lam, f)
    x = np.linalg.solve(solvers.stokes_matrix(lam), np.concatenate([f, np.zeros((50, 1))], 1)[..., None])[..., 0]
    assert np.abs(x[:, :2] - u).max() < 1e-13 * np.abs(u).max()
    assert np.abs(x[:, 2] - p).max() < 1e-13 * np.abs(p).max()
    P = solvers.leray(lam)
    assert np.abs(P @ P - P).max() < 1e-14
    assert np.abs(np.einsum("mij,mj->mi", P, lam)).max() < 1e-13


def test_helmholtz_reconstruction_to_rounding():
    N = 32
    xi = fields.modes(N)
    from nlsph.ch3.experiments.helmholtz import random_field

    u = random_field(N, 3)
    for name in KERNELS:
        lam = symbols.half_disk_symbol(xi, 1.1, name, 0.3)
        p, q, g, r = solvers.helmholtz(lam, u)
        nu = np.sqrt(fields.l2sq(u))
        assert np.sqrt(fields.l2sq(g + r - u)) < 1e-14 * nu
        assert np.sqrt(fields.l2sq(solvers.divergence(lam, r))) < 1e-14 * nu
        # Theorem 8: u = G^n p + J G^{-n} q, with G^{-n} the half-disk gradient of the opposite
        # normal evaluated by the symbol code (not via the identity lam^{-n} = -conj(lam^n))
        lam_m = symbols.half_disk_symbol(xi, 1.1 + np.pi, name, 0.3)
        assert np.abs(g - lam * p[..., None]).max() < 1e-14 * np.abs(u).max()
        rot = np.einsum("ij,...j->...i", solvers.J, lam_m) * q[..., None]
        assert np.sqrt(fields.l2sq(r - rot)) < 1e-13 * nu


def test_wave_solution_solves_ode():
    xi = np.array([[1.0, 2.0], [3.0, -1.0]])
    lam = symbols.half_disk_symbol(xi, 0.2, "constant", 0.2)
    M = solvers.navier_matrix(lam, 1.0, 100.0)
    g, h, f = (RNG.standard_normal((2, 2)) + 0j for _ in range(3))
    t = np.array([0.0, 0.3, 0.3 + 1e-4, 0.3 - 1e-4])
    u, ut = solvers.wave_solution(M, g, h, f, t)
    assert np.allclose(u[0], g, atol=1e-13) and np.allclose(ut[0], h, atol=1e-12)
    utt = (u[2] - 2 * u[1] + u[3]) / 1e-8
    res = utt + np.einsum("mij,mj->mi", M, u[1]) - f
    assert np.abs(res).max() < 1e-3 * np.abs(np.einsum("mij,mj->mi", M, u[1])).max()
