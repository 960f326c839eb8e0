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


def test_adjoint_relation_35():
    """int u.G v = -int (D u) v with D from its own formula, on random trig polynomials."""
    N = 16
    xi = fields.modes(N).reshape(-1, 2)
    sel = np.flatnonzero((np.abs(xi).max(axis=1) <= 3) & (np.abs(xi).sum(axis=1) > 0))
    for name in ("constant", "frac1.5"):
        for th in (0.0, 2.0):
            v_hat = np.zeros(N * N, complex)
            u_hat = np.zeros((N * N, 2), complex)
            v_hat[sel] = RNG.standard_normal(sel.size) + 1j * RNG.standard_normal(sel.size)
            u_hat[sel] = RNG.standard_normal((sel.size, 2)) + 1j * RNG.standard_normal((sel.size, 2))
            lam = symbols.half_disk_symbol_quadrature(xi[sel], th, name, 0.4)
            dsym = symbols.half_disk_symbol_quadrature(xi[sel], th, name, 0.4, divergence=True)
            Gv = np.zeros((N * N, 2), complex)
            Gv[sel] = lam * v_hat[sel][:, None]
            Du = np.zeros(N * N, complex)
            Du[sel] = np.sum(dsym * u_hat[sel], axis=1)
            to_x = lambda c: np.fft.ifft2(c.reshape(N, N)) * N * N          # complex fields are fine
            lhs = sum(np.sum(np.conj(to_x(u_hat[:, i])) * to_x(Gv[:, i])) for i in range(2))
            rhs = -np.sum(np.conj(to_x(Du)) * to_x(v_hat))
            # D has a real kernel, so (3.5) holds for complex fields with the pairing <a, b> = int conj(a) b
            assert abs(lhs - rhs) < 1e-12 * abs(lhs)
            # the printed symbol identity D = -conj(lam)^T = lam^{-n}^T
            assert np.abs(dsym + lam.conj()).max() < 1e-13 * np.abs(lam).max()
            lm = symbols.half_disk_symbol_quadrature(xi[sel], th + np.pi, name, 0.4)
            assert np.abs(dsym - lm).max() < 1e-13 * np.abs(lam).max()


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
        # printed p of Theorem 8: -lam^{-n}^T u / |lam|^2
        a2 = np.sum(np.abs(lam) ** 2, -1)
        p_print = np.divide(-np.sum(-lam.conj() * u, -1), a2, out=np.zeros(a2.shape, complex), where=a2 > 0)
        assert np.abs(p - p_print).max() < 1e-14 * np.abs(p).max()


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
