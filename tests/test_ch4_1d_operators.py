"""Chapter 4 (1D): kernels, b_delta, G_delta, Morris ghosts and exactness of the discrete operators."""

import numpy as np
import pytest
import scipy.linalg as sla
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
    # reading 20: constant kernel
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
    # modified gradient with data a, b (reading 22): exact on a + c x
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


def _quadrature_band_reference(N, m, kappa, delta):
    """The band built moment by moment, (N+1, 2m+1, P), then contracted (the construction before
    quadrature_band contracted over p first); also the same sum over the absolute values of its
    terms, the scale of the rounding error of each weight."""
    P = kappa.shape[1]
    JL, JR, J0 = op._cell_moments(m, P)
    Sm, Sp, B1, B2 = op._special_moments(m, P)
    mom = np.zeros((N + 1, 2 * m + 1, P))
    valid = np.zeros((N + 1, 2 * m))
    for i in range(N + 1):
        for c, k in enumerate(range(-m, m)):
            if 0 <= i + k and i + k + 1 <= N:
                valid[i, c] = 1.0
                if k not in (-1, 0):
                    mom[i, m + k] += JL[c]
                    mom[i, m + k + 1] += JR[c]
        if 0 < i < N:
            mom[i, m - 1] += Sm
            mom[i, m + 1] += Sp
    mom[0, m + 1] += B1
    mom[0, m + 2] += B2
    mom[N, m - 1] -= B1
    mom[N, m - 2] -= B2
    off = np.arange(-m, m + 1)
    c = np.where(off != 0, 1.0 / np.where(off != 0, off, 1), 0.0) / N / delta**3
    out = []
    for f, sign in ((lambda a: a, -1.0), (np.abs, 1.0)):
        Q = np.einsum("iop,ip->io", f(mom), f(kappa)) * f(c)
        IK = np.einsum("ik,kp,ip->i", valid, f(J0), f(kappa)) / N / delta**3
        Q[:, m] = IK + sign * Q.sum(1)
        out.append(Q)
    return out


@pytest.mark.parametrize("m, N, P", [(2, 5, 1), (2, 13, 3), (3, 7, 2), (3, 20, 4), (4, 6, 2), (4, 9, 1),
                                     (4, 40, 2), (7, 30, 3), (8, 160, 2)])
def test_quadrature_band_against_the_moment_by_moment_construction(m, N, P):
    """Each weight to 1e-13 of the sum of the magnitudes of its terms (they cancel in some weights)."""
    rng = np.random.default_rng(100 * m + N + P)
    kappa = rng.standard_normal((N + 1, P)) * rng.uniform(0.1, 10.0, P)
    Q = op.quadrature_band(N, m, kappa, m / N)
    ref, scale = _quadrature_band_reference(N, m, kappa, m / N)
    assert Q.shape == (N + 1, 2 * m + 1)
    assert (np.abs(Q - ref) <= 1e-13 * scale).all()
    assert (Q[ref == 0] == 0).all()


@pytest.mark.parametrize("name", KERNEL_NAMES)
@pytest.mark.parametrize("method", ["proposed", "morris_capped"])
def test_quadrature_band_of_the_methods_against_the_moment_by_moment_construction(name, method):
    delta, m = 0.05, 8
    N = op.grid_size(delta, m)
    _, kappa = op.method_coefficients(method, np.linspace(0, 1, N + 1), delta, KERNELS[name])
    ref, scale = _quadrature_band_reference(N, m, kappa, delta)
    assert (np.abs(op.quadrature_band(N, m, kappa, delta) - ref) <= 1e-13 * scale).all()


@pytest.mark.parametrize("m, n", [(1, 2), (1, 9), (2, 3), (3, 40), (8, 17), (8, 200)])
def test_solve_band_against_a_dense_solve(m, n):
    """Random diagonally dominant band; entries of B outside the matrix (NaN here) are never read."""
    rng = np.random.default_rng(10 * m + n)
    B = rng.standard_normal((n, 2 * m + 1))
    B[:, m] = np.abs(B).sum(1) + 1.0
    j = np.arange(n)[:, None] + np.arange(-m, m + 1)
    B[(j < 0) | (j >= n)] = np.nan
    M = op.band_to_sparse(B).toarray()
    assert np.isfinite(M).all()
    for rhs in (rng.standard_normal(n), rng.standard_normal((n, 3))):
        u = op.solve_band(B, rhs)
        assert u.shape == rhs.shape
        assert np.allclose(u, sla.solve(M, rhs), rtol=0, atol=1e-13 * np.abs(u).max())


@pytest.mark.parametrize("method", op.METHODS)
def test_solve_band_of_the_methods_against_a_dense_solve(method):
    x, B = op.assemble(method, KERNELS["linear"], 0.1, 8)
    f = np.sin(3 * x)
    u = op.solve_band(B, f)
    ud = sla.solve(op.band_to_sparse(B).toarray(), f)
    assert np.allclose(u, ud, rtol=0, atol=1e-11 * np.abs(ud).max())
