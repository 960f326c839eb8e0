"""Chapter 4 (1D): kernels, b_delta, G_delta, Morris ghosts and exactness of the discrete operators."""

import numpy as np
import pytest
from scipy.integrate import quad

from nlsph.ch4.dirichlet1d import operators as op
from nlsph.ch4.dirichlet1d.kernels import KERNELS

KERNEL_NAMES = sorted(KERNELS)


@pytest.mark.parametrize("name", KERNEL_NAMES)
def test_kernel_satisfies_A1(name):
    k = KERNELS[name]
    assert k.second_moment() == pytest.approx(2.0, rel=1e-14)
    z = np.linspace(0, 1, 1001, endpoint=False)
    w = k.profile(z)
    assert (w > 0).all() and (np.diff(w) <= 1e-15).all()
    assert k.profile(1.0) == 0.0 and k.profile(1.5) == 0.0
    num, _ = quad(lambda z: k.profile(z) * z**2, -1, 1, points=[0])
    assert num == pytest.approx(2.0, rel=1e-12)


@pytest.mark.parametrize("delta", [0.2, 0.05, 0.00625])
def test_b_delta_closed_forms(delta):
    d = np.linspace(0, delta, 17)
    # notes item 20: constant kernel
    expect = 3 * (delta - d) / (delta**3 * (d + delta))
    assert np.allclose(op.b_delta(d, delta, KERNELS["constant"]), expect, rtol=1e-13, atol=0)
    # linear kernel 12(1 - z): (2/(d+delta)^2) (12/delta^3) [(delta^2 - d^2)/2 - (delta^3 - d^3)/(3 delta)]
    expect = 24 / (delta**3 * (d + delta) ** 2) * ((delta**2 - d**2) / 2 - (delta**3 - d**3) / (3 * delta))
    assert np.allclose(op.b_delta(d, delta, KERNELS["linear"]), expect, rtol=1e-12, atol=1e-9 / delta**2)
    # mirror at x = 1 and zero in the bulk
    assert np.allclose(op.b_delta(1 - d, delta, KERNELS["linear"]), op.b_delta(d, delta, KERNELS["linear"]))
    bulk = op.b_delta(np.array([delta, 0.5, 1 - delta]), delta, KERNELS["constant"])
    assert np.abs(bulk).max() < 1e-12 * 3 / delta**2          # 1 - (1 - delta) != delta in floating point


@pytest.mark.parametrize("name", KERNEL_NAMES)
def test_b_delta_against_its_definition(name):
    k, delta = KERNELS[name], 0.1
    for x in (0.0, 0.013, 0.05, 0.0999):
        num, _ = quad(lambda y: (x - y) * k.w_delta(x - y, delta), x - delta, 0.0)
        assert op.b_delta(x, delta, k) == pytest.approx(2 / (x + delta) ** 2 * num, rel=1e-12)


def test_nonlocal_gradient_exact_on_linear_functions_vanishing_at_the_boundary():
    delta = 0.1
    x = np.array([0.0, 0.02, 0.07, 0.0999])
    assert np.allclose(op.nonlocal_gradient(lambda y: 2.5 * y, x, delta), 2.5, rtol=1e-14)
    xr = 1 - x
    assert np.allclose(op.nonlocal_gradient(lambda y: 2.5 * (1 - y), xr, delta), -2.5, rtol=1e-14)
    # modified gradient with data a, b (notes item 22): exact on a + c x
    assert np.allclose(op.nonlocal_gradient(lambda y: 1 + 2.5 * y, x, delta, a=1.0), 2.5)
    assert np.allclose(op.nonlocal_gradient(lambda y: 1 + 2.5 * y, xr, delta, b=3.5), 2.5)
    # not a local derivative on quadratics: G(y^2) = 2(x + delta)/3
    assert np.allclose(op.nonlocal_gradient(lambda y: y**2, x, delta), 2 * (x + delta) / 3)
    assert (op.nonlocal_gradient(lambda y: y, np.array([0.2, 0.5]), delta) == 0).all()


@pytest.mark.parametrize("name", KERNEL_NAMES)
def test_discrete_extrapolation_exact_on_linear_data(name):
    """N_h phi = u_bc b_delta (d + delta) for linear phi: the two inhomogeneous routes coincide."""
    k, delta = KERNELS[name], 0.05
    x, B = op.assemble("proposed", k, delta, 8)
    phi = 1.0 + (np.e - 1.0) * x
    S = op.band_to_sparse(B)
    src = op.boundary_source(x, delta, k, 1.0, np.e)
    assert np.abs(S @ phi - src).max() < 1e-10 * np.abs(src).max()


def test_morris_ghost_values():
    u, d = 0.3, 0.02
    g = np.array([0.0, 0.005, 0.01, 0.03, 0.08])
    assert np.allclose(op.morris_ghost(u, d, g), -g / d * u)
    # linear function vanishing at the wall: the ghost is its linear extension c * (-g)
    c = 1.7
    assert np.allclose(op.morris_ghost(c * d, d, g), -c * g)
    beta = np.minimum(1.5, 1 + g / d)
    assert np.allclose(op.morris_ghost(u, d, g, beta_max=1.5), (1 - beta) * u)
    assert np.allclose(op.morris_ghost(u, d, g[g >= d / 2], beta_max=1.5), -0.5 * u)


@pytest.mark.parametrize("name", KERNEL_NAMES)
@pytest.mark.parametrize("x", [1e-3, 0.02, 0.06, 0.099])
def test_morris_coefficients_are_the_ghost_integrals(name, x):
    k, delta = KERNELS[name], 0.1
    u = 1.0
    wd = lambda y: k.w_delta(x - y, delta)
    exterior, _ = quad(lambda y: (u - op.morris_ghost(u, x, -y)) * wd(y), x - delta, 0)
    A, _ = op.method_coefficients("morris", np.array([x]), delta, k)
    assert A[0] == pytest.approx(op.a_delta(x, delta, k) + exterior, rel=1e-12)
    brk = [-x / 2] if -x / 2 > x - delta else None
    exterior, _ = quad(lambda y: (u - op.morris_ghost(u, x, -y, 1.5)) * wd(y), x - delta, 0, points=brk)
    A, _ = op.method_coefficients("morris_capped", np.array([x]), delta, k)
    assert A[0] == pytest.approx(op.a_delta(x, delta, k) + exterior, rel=1e-10)


@pytest.mark.parametrize("name", KERNEL_NAMES)
@pytest.mark.parametrize("method", op.METHODS)
def test_discrete_operators_exact_on_quadratics(name, method):
    """Bulk rows give -q'' exactly; every interior row equals the continuum operator on q."""
    k, delta, m = KERNELS[name], 0.1, 8
    x, B = op.assemble(method, k, delta, m)
    q = lambda y: 0.3 + 0.7 * y - 1.3 * y**2
    Nq = op.band_to_sparse(B) @ q(x)
    bulk = (x >= delta) & (x <= 1 - delta)
    assert np.abs(Nq[bulk] - 2.6).max() < 1e-11
    cont = op.continuum_apply(method, k, delta, q, x[1:-1])
    assert np.abs(Nq[1:-1] - cont).max() < 1e-11 * np.abs(cont).max()


def test_discrete_operator_not_exact_on_quartics():
    """The exactness test above can fail: a quartic has an O(h^2) quadrature error."""
    k, delta, m = KERNELS["constant"], 0.1, 8
    x, B = op.assemble("proposed", k, delta, m)
    q = lambda y: y**4
    Nq = op.band_to_sparse(B) @ q(x)
    cont = op.continuum_apply("proposed", k, delta, q, x[1:-1])
    assert np.abs(Nq[1:-1] - cont).max() > 1e-8


@pytest.mark.parametrize("delta, msg", [(1.0, "smaller than the domain length 1"),
                                        (1.5, "smaller than the domain length 1"),
                                        (0.6, "smaller than 1/2"),
                                        (-0.1, "must be positive")])
def test_bad_delta(delta, msg):
    with pytest.raises(ValueError, match=msg):
        op.assemble("proposed", KERNELS["constant"], delta, 8)


@pytest.mark.parametrize("delta, m, msg", [(0.1, 2, "does not resolve"), (0.1, 3.5, "does not resolve"),
                                           (0.03, 16, "must be an integer")])
def test_grid_must_resolve_delta(delta, m, msg):
    with pytest.raises(ValueError, match=msg):
        op.grid_size(delta, m)
