"""Manufactured sources and kernel transforms against independent quadrature."""

import numpy as np
import pytest
from scipy import integrate, special

from nlsph.ch2 import sources
from nlsph.ch2.kernels import (KERNELS, antisym_transform, get_kernel, upwind_symbol,
                               viscosity_symbol)

u = lambda x, t: np.cos(x - t)
ux = lambda x, t: -np.sin(x - t)
ut = lambda x, t: np.sin(x - t)
b = np.sin
db = np.cos
chat = lambda x: np.cos(2 * x) / 3 - np.sin(x)
QUAD = dict(epsabs=1e-14, epsrel=1e-13, limit=200)
POINTS = [(0.3, 0.0), (1.7, 0.4), (4.0, 0.9), (5.9, 0.25)]


def quad_pieces(f, a, b, breaks):
    edges = [a, *[p for p in breaks if a < p < b], b]
    return sum(integrate.quad(f, lo, hi, **QUAD)[0] for lo, hi in zip(edges[:-1], edges[1:]))


def test_singular_upwind_symbol_closed_form():
    """Phi(beta) = (Cin(|beta| R) + i Si(beta R)) / R, Cin(z) = gamma + log z - Ci(z)."""
    k = get_kernel("singular")
    R = 0.2
    beta = np.array([-3.5, -1.0, 0.5, 1.0, 2.0, 3.0])
    si, ci = special.sici(np.abs(beta) * R)
    cin = np.euler_gamma + np.log(np.abs(beta) * R) - ci
    exact = (cin + 1j * np.sign(beta) * si) / R
    assert np.allclose(upwind_symbol(k, R, beta), exact, rtol=1e-13, atol=0)


@pytest.mark.parametrize("name", [n for n, k in KERNELS.items() if k.model == "I"])
def test_upwind_moment(name):
    """int_0^R r eta(r) dr = 1 (eq. 2.4): Phi'(0) = i."""
    k, R, e = get_kernel(name), 0.3, 1e-6
    d = (upwind_symbol(k, R, [e]) - upwind_symbol(k, R, [-e]))[0] / (2 * e)
    assert abs(d - 1j) < 1e-8


@pytest.mark.parametrize("scheme", [1, 2])
@pytest.mark.parametrize("side", [1, -1])
@pytest.mark.parametrize("name", ["singular", "bspline_onesided"])
def test_model1_source_against_quadrature(name, side, scheme):
    k, R = get_kernel(name), 0.2
    poly = sources.model1_source(k, R, scheme, side)
    brk = [R / 2] if name.startswith("bspline") else []
    eta = (lambda r: 1 / (R * r)) if k.singular else (lambda r: k.profile(r, R))
    for x, t in POINTS:
        L = lambda g: side * quad_pieces(lambda r: (g(x) - g(x - side * r)) * eta(r), 0, R, brk)
        flux = L(lambda y: chat(y) * u(y, t))
        if scheme == 1:
            ref = ut(x, t) + db(x) * u(x, t) + b(x) * ux(x, t) + flux
        else:
            ref = ut(x, t) + b(x) * ux(x, t) + L(b) * u(x, t) + flux
        assert sources.evaluate(poly, x, t) == pytest.approx(ref, abs=1e-12)


@pytest.mark.parametrize("scheme", [1, 2])
def test_model2_source_against_quadrature(scheme):
    k, R = get_kernel("bspline"), 0.2
    poly = sources.model2_source(k, R, scheme)
    w = lambda z: np.sign(z) * k.profile(abs(z), R)
    brk = [-R / 2, 0.0, R / 2]
    for x, t in POINTS:
        A = quad_pieces(lambda z: chat(x + z / 2) * (u(x, t) + u(x + z, t)) * w(z), -R, R, brk)
        D = quad_pieces(lambda z: (u(x + z, t) - u(x, t)) * w(z) / z, -R, R, brk)
        Bn = 2 * quad_pieces(lambda z: b(x + z / 2) * w(z), -R, R, brk)
        lagr = ut(x, t) + b(x) * ux(x, t) + (db(x) if scheme == 1 else Bn) * u(x, t)
        ref = lagr + A - R * sources.MU * D
        assert sources.evaluate(poly, x, t) == pytest.approx(ref, abs=1e-12)


def test_model2_transforms_moments():
    """W_hat'(0) = i int z w = i (eq. 2.14); Psi(beta) ~ -beta^2/2 for small beta."""
    k, R, e = get_kernel("bspline"), 0.4, 1e-5
    assert abs(antisym_transform(k, R, [e])[0] / e - 1j) < 1e-8
    assert viscosity_symbol(k, R, [e])[0] == pytest.approx(-e * e / 2, rel=1e-6)


def test_local_source():
    poly = sources.local_source()
    for x, t in POINTS:
        c, dc = np.cos(2 * x) / 3, -2 * np.sin(2 * x) / 3
        ref = ut(x, t) + dc * u(x, t) + c * ux(x, t)
        assert sources.evaluate(poly, x, t) == pytest.approx(ref, abs=1e-14)


def test_mu_is_the_sup_norm_of_the_relative_velocity():
    """mu = ||c - b||_inf (reading 8), measured on the fields themselves: dense grid plus a
    bounded scalar maximisation of |c_hat|, and the CFL limits of Lemmas 2 and 6 follow from it."""
    import math

    from scipy.optimize import minimize_scalar

    from nlsph.ch2.runs import cfl_limit

    x = np.linspace(0, 2 * np.pi, 100001)
    grid = np.abs(chat(x)).max()
    x0 = x[np.abs(chat(x)).argmax()]
    best = minimize_scalar(lambda y: -abs(chat(y)), bounds=(x0 - 1e-3, x0 + 1e-3), method="bounded",
                           options={"xatol": 1e-12})
    mu = -best.fun
    assert grid <= mu <= grid + 1e-8
    assert sources.MU == pytest.approx(mu, rel=1e-12)
    # the packed c_hat polynomial the sources use is the same field
    assert np.abs(sources.evaluate(sources.C_HAT, x[::97], 0.0) - chat(x[::97])).max() < 1e-14
    assert cfl_limit("I") == pytest.approx(math.exp(-1) / mu, rel=1e-12)
    assert cfl_limit("II") == pytest.approx(math.exp(-1) / (2 * mu), rel=1e-12)
