"""§4.2.1 geometry: the table bracket, lens/strip/ball rules, n_delta, grid weights near the circle."""
import numpy as np
import pytest
from scipy.integrate import quad

from nlsph.ch4.dirichlet2d import geometry as geo
from nlsph.ch4.dirichlet2d.experiments import PAPER_TABLE, run_table
from nlsph.ch4.dirichlet2d.solver import Discretization
from nlsph.ch4.dirichlet2d.weights import REGION_BALL, REGION_BALL_OMEGA, REGION_STRIP, base_weights, fit_weights, offsets

DELTAS = [0.1, 0.05, 0.025, 0.0125]


@pytest.mark.parametrize("delta", DELTAS)
def test_table_two_methods_agree(delta):
    v, vq = geo.table_integral_closed(delta), geo.table_integral_quad(delta)
    assert abs(v - vq) <= 1e-10 * abs(v)


def test_table_scaling_and_printed_values():
    ds = run_table({"deltas": DELTAS})
    s = ds.scaled_value.values                      # value / delta^3 -> a constant
    assert np.all(np.abs(np.diff(s)) / s[1:] < 0.02)
    rel = ds.relative_difference.values             # (printed - ours)/ours
    rounding = 0.5e-4 / np.array([PAPER_TABLE[d] for d in DELTAS]) * np.array([1e-4, 1e-5, 1e-6, 1e-7])
    assert rel[0] > 10 * rounding[0]                # the printed 2.9749e-4 is not a rounding of ours
    # pin (no theory for the printed numbers): they exceed ours by 0.342-0.356 delta^2 relative
    # (measured); the window 0.33-0.37 would catch a change of the bracket by 1e-4 relative at
    # delta = 0.1
    assert np.all((rel / np.array(DELTAS) ** 2 > 0.33) & (rel / np.array(DELTAS) ** 2 < 0.37))
    assert np.all(np.diff(np.log(np.abs(rel))) / np.diff(np.log(DELTAS)) > 1.8)


def _polar_moment(x, delta, a, b):
    """int_{B_delta(x) ∩ Ω} z1^a z2^b dz by rays from x (independent of the lens rule)."""
    def ray(phi):
        e = np.array([np.cos(phi), np.sin(phi)])
        p, c = x @ e, x @ x - 1.0
        disc = p * p - c
        ivs = [(0.0, delta)]
        if disc > 0:
            lo, hi = -p - np.sqrt(disc), -p + np.sqrt(disc)   # |x + rho e| <= 1 on (lo, hi)
            ivs = [(0.0, min(max(lo, 0.0), delta)), (min(max(hi, 0.0), delta), delta)]
        k = a + b + 2
        rad = sum((t1**k - t0**k) / k for t0, t1 in ivs)
        return rad * e[0] ** a * e[1] ** b
    pts = np.linspace(0, 2 * np.pi, 65)
    return sum(quad(ray, pts[i], pts[i + 1], epsabs=0, epsrel=1e-12)[0] for i in range(64))


@pytest.mark.parametrize("rho", [1.0005, 1.03, 1.09])
def test_region_moments_against_polar_rays(rho):
    delta = 0.1
    x = rho * np.array([np.cos(0.7), np.sin(0.7)])
    m = geo.region_moments(x[None], delta, 2)[0]
    for k, (a, b) in enumerate(geo.monomial_exponents(2)):
        ref = _polar_moment(x, delta, a, b) / delta ** (a + b)
        assert abs(m[k] - ref) < 1e-10 * abs(m[0])


def test_lens_rule_area_and_strip_normalisation():
    delta = 0.1
    r = np.array([1.001, 1.05, 1.099])
    x = np.stack([r, np.zeros(3)], 1)
    _, _, w = geo.lens_rule(x, delta)
    # the closed form loses digits to cancellation for thin lenses (r -> 1 + delta)
    assert np.allclose(w.sum(1), geo.lens_area(r, 1.0, delta), rtol=1e-9, atol=0)
    # int_I |q_n(y) - y| dy equals the printed far-arc form int_I (t1(s) - t) dy (reading 24)
    z1, z2, w, dist = geo.strip_rule(x, delta)
    far = np.sqrt(delta**2 - z2**2) - z1
    assert np.allclose((w * dist).sum(1), (w * far).sum(1), rtol=1e-12)


def test_n_delta_is_radial():
    rng = np.random.default_rng(1)
    th = rng.uniform(0, 2 * np.pi, 20)
    r = 1 + rng.uniform(0, 0.1, 20)
    x = np.stack([r * np.cos(th), r * np.sin(th)], 1)
    n = geo.n_delta(x, 0.1)
    assert np.abs(n - x / r[:, None]).max() < 1e-12


def _near_weights(region, x, delta, h, degree=3):
    I, Z = offsets((1.6 if region == REGION_STRIP else 1.0) * delta + h, h)
    W0 = base_weights(region, x, Z, h, delta, 6)
    if region == REGION_STRIP:
        z1, z2, w, _ = geo.strip_rule(x, delta)
        M = geo.moments(z1, z2, w, delta, degree)
    else:
        M = geo.region_moments(x, delta, degree)
    W, res = fit_weights(W0, Z, M, delta, degree)
    return Z, W, res


def test_grid_weights_near_circle_integrate_quadratics_and_smooth_functions():
    delta, h = 0.1, 0.1 / 8
    # grid nodes within delta of the circle
    g = -2 + h * np.arange(int(4 / h))
    X1, X2 = np.meshgrid(g, g, indexing="ij")
    r = np.hypot(X1, X2)
    sel = (r > 1 + 1e-12) & (r < 1 + delta) & (X2 > 0) & (X1 > 0)
    x = np.stack([X1[sel], X2[sel]], 1)[::7]
    Z, W, res = _near_weights(REGION_BALL_OMEGA, x, delta, h)
    assert res.max() < 1e-12
    # constants and quadratics against independent polar rays
    for (a, b) in [(0, 0), (2, 0), (1, 1), (0, 2)]:
        for i in range(0, len(x), max(1, len(x) // 3)):
            ref = _polar_moment(x[i], delta, a, b)
            got = np.sum(W[i] * Z[:, 0] ** a * Z[:, 1] ** b)
            assert abs(got - ref) <= 1e-12 * delta ** (a + b + 2)
    # a smooth non-polynomial integrand: relative error far below delta^2 = 1e-2
    for i in range(0, len(x), max(1, len(x) // 3)):
        fz = lambda z1, z2: np.exp(z1 + x[i, 0]) * np.cos(2 * (z2 + x[i, 1]))  # noqa: E731
        zq1, zq2, wq = geo.ball_rule(delta, n_r=30, n_theta=120)
        lz1, lz2, lw = geo.lens_rule(x[i:i + 1], delta, n_theta=80, n_t=20)
        ref = np.sum(wq * fz(zq1, zq2)) - np.sum(lw * fz(lz1, lz2))
        got = np.sum(W[i] * fz(Z[:, 0], Z[:, 1]))
        assert abs(got - ref) < 1e-6 * abs(ref)  # plain cell areas give ~1e-2


def _chords(x, delta):
    """Chord integrals over I_delta(x) (reading 24) and B_delta(x) ∩ Ω in the frame
    (t along n, s across), by 1D quadrature in s; independent of geometry.py.

    Chords of I run from the circle t0(s) = sqrt(1 - s^2) - |x| to the far arc
    t2(s) = sqrt(delta^2 - s^2); chords of B ∩ Ω from max(t0, -t2) to t2."""
    r = float(np.hypot(*x))
    t0 = lambda s: np.sqrt(1 - s * s) - r                    # noqa: E731
    t2 = lambda s: np.sqrt(delta**2 - s * s)                 # noqa: E731
    opt = dict(epsabs=0, epsrel=1e-13, limit=200)
    q = lambda f: quad(f, -delta, delta, **opt)[0]          # noqa: E731
    area_I = q(lambda s: t2(s) - t0(s))                       # |I|
    t_I = q(lambda s: (t2(s) ** 2 - t0(s) ** 2) / 2)          # int_I t dy
    dist_I = q(lambda s: (t2(s) - t0(s)) ** 2 / 2)            # int_I |q_n(y) - y| dy
    t_B = q(lambda s: (t2(s) ** 2 - max(t0(s), -t2(s)) ** 2) / 2)   # int_{B ∩ Ω} (y - x).n dy
    return r, area_I, t_I, dist_I, t_B


def test_strip_rule_against_chord_integrals():
    """geometry.strip_rule integrates 1, t and the distance |q_n(y) - y| over I_delta(x)."""
    delta = 0.1
    x = np.array([[1.02 * np.cos(0.4), 1.02 * np.sin(0.4)], [1.07, 0.0], [1.0004, 0.0]])
    z1, z2, w, dist = geo.strip_rule(x, delta)
    for i in range(len(x)):
        _, area_I, t_I, dist_I, _ = _chords(x[i], delta)
        n = x[i] / np.linalg.norm(x[i])
        assert abs(w[i].sum() - area_I) < 1e-12 * area_I
        assert abs((w[i] * (z1[i] * n[0] + z2[i] * n[1])).sum() - t_I) < 1e-12 * delta * area_I
        assert abs((w[i] * dist[i]).sum() - dist_I) < 1e-12 * dist_I


def test_proposed_rows_exact_for_data_linear_along_n():
    """The 2D analogue of the 1D extrapolation test, on the solver's own rows.

    For u(y) = c (y.n - 1) (linear along n = x/|x|, zero where the line through x meets
    the circle), row x of (4.10) is, with W exact on linear functions over B ∩ Ω and V
    over I (moment fitting):  a u(x) - int_{B∩Ω} w u + bhat int_I u
      = c [ -m1 + bhat (int_I t + (|x| - 1) |I|) ],   m1 = w int_{B∩Ω} (y - x).n,
    bhat = m1 / int_I |q_n(y) - y| (4.10).  On a flat wall the bracket vanishes; the
    circle leaves bhat c int_I (1 - sqrt(1 - s^2)) = O(delta^2) relative.  Dropping or
    scaling bhat changes the row by O(1) relative to c m1."""
    delta, c = 0.2, 2.5
    D = Discretization("proposed", delta, 60)                  # h = delta/3, as the quick config
    w = geo.kernel_value(delta)
    rows = np.flatnonzero(D.r[D.near] < 1 + delta)
    assert rows.size > 50
    for k in rows:
        i = D.near[k]
        r, area_I, t_I, dist_I, t_B = _chords(D.x[i], delta)
        n = D.x[i] / r
        m1 = w * t_B
        expect = c * (-m1 + m1 / dist_I * (t_I + (r - 1) * area_I))
        got = D.S[k] @ (c * (D.x @ n - 1.0))
        assert abs(got[0] - expect) < 1e-9 * c * m1, (r, got, expect)
        # the flat-wall identity holds up to the curvature term
        assert abs(expect) < 0.1 * c * m1


def test_morris_truncation_at_xstar_is_bounded():
    """§4.2.1 claims O(1/delta) at x* = (1 + delta/3, 0); the full truncation error stays O(1)."""
    from nlsph.ch4.dirichlet2d.experiments import morris_truncation_at_xstar

    T = np.array([morris_truncation_at_xstar(d, d / 3) for d in DELTAS])
    assert np.all(np.abs(T[:, 1][1:] / T[:, 1][:-1] - 2) < 0.25)     # the thesis' term doubles
    assert np.all(np.abs(T[:, 0][1:] / T[:, 0][:-1] - 1) < 0.05)     # the real one does not


def _chord_rule_numpy(s_max, t_lo, t_hi, n_theta=64, n_t=8):
    # the vectorised NumPy chord rule that lens_rule and strip_rule ran before they were
    # compiled: the reference their bits must equal
    th, wth = geo._gl(n_theta)
    th = th * (np.pi / 2)
    wth = wth * (np.pi / 2)
    s = s_max[:, None] * np.sin(th)[None, :]                  # (m, k)
    ds = s_max[:, None] * np.cos(th)[None, :] * wth[None, :]
    a, b = t_lo(s), t_hi(s)
    L = np.clip(b - a, 0.0, None)
    xt, wt = geo._gl(n_t)
    t = a[..., None] + 0.5 * L[..., None] * (xt + 1.0)        # (m, k, n_t)
    w = (ds * 0.5 * L)[..., None] * wt
    m = s_max.shape[0]
    return t.reshape(m, -1), np.broadcast_to(s[..., None], t.shape).reshape(m, -1), w.reshape(m, -1)


@pytest.mark.parametrize("delta", [0.4, 0.05])
def test_compiled_lens_and_strip_rules_equal_the_numpy_chord_rule_bit_for_bit(delta):
    # lens_rule / strip_rule run _chord_compiled; _chord_rule_numpy is the vectorised NumPy form
    h = delta / 8
    g = np.arange(-1.6, 1.6, h)
    x = np.stack(np.meshgrid(g, g, indexing="ij"), -1).reshape(-1, 2)
    r = np.hypot(x[:, 0], x[:, 1])
    x, r = x[(r > 1) & (r < 1 + delta)], r[(r > 1) & (r < 1 + delta)]
    t_star = (1.0 - delta**2 - r**2) / (2.0 * r)
    s_max = np.sqrt(np.clip(delta**2 - t_star**2, 0.0, None))
    circle = lambda s: np.sqrt(1.0 - s**2) - r[:, None]  # noqa: E731
    far = lambda s: np.sqrt(delta**2 - s**2)  # noqa: E731
    t, s, w = _chord_rule_numpy(s_max, lambda s: -far(s), circle)
    z1, z2 = geo._to_grid(x, t, s)
    for a, b in zip((z1, z2, w), geo.lens_rule(x, delta)):
        assert np.array_equal(a, b)
    t, s, w = _chord_rule_numpy(np.full(len(r), delta), circle, far)
    z1, z2 = geo._to_grid(x, t, s)
    for a, b in zip((z1, z2, w, t - circle(s)), geo.strip_rule(x, delta)):
        assert np.array_equal(a, b)


def _base_weights_numpy(region, X, Z, h, delta, q):
    """Every midpoint of every cell tested (the definition of base_weights), vectorised."""
    a = h / q
    out = np.zeros((len(X), len(Z)))
    for i, (x1, x2) in enumerate(X):
        r = np.hypot(x1, x2)
        n1, n2 = (x1 / r, x2 / r) if r > 0 else (1.0, 0.0)
        c1, c2 = x1 + Z[:, 0], x2 + Z[:, 1]
        p = (np.arange(q) + 0.5) * a
        y1 = (c1 - 0.5 * h)[:, None, None] + p[None, :, None]
        y2 = (c2 - 0.5 * h)[:, None, None] + p[None, None, :]
        z1, z2 = y1 - x1, y2 - x2
        if region == REGION_STRIP:
            t, s = z1 * n1 + z2 * n2, -z1 * n2 + z2 * n1
            with np.errstate(invalid="ignore"):
                ok = (np.abs(s) < delta) & (t < np.sqrt(delta * delta - s * s))
        else:
            ok = z1 * z1 + z2 * z2 < delta * delta
        if region != REGION_BALL:
            ok &= y1 * y1 + y2 * y2 > 1.0
            c0 = c1 * c1 + c2 * c2 <= 1.0 + 1e-12
            ok[c0] = False
        out[i] = ok.sum(axis=(1, 2)) * a * a
    return out


@pytest.mark.parametrize("region", [REGION_BALL, REGION_BALL_OMEGA, REGION_STRIP])
@pytest.mark.parametrize("delta,ratio", [(0.4, 3), (0.1, 8), (0.05, 4.5)])
def test_base_weights_count_every_midpoint(region, delta, ratio):
    # the compiled kernel counts whole cells without testing their midpoints (when its
    # extreme midpoints are well inside): the counts must be exactly the midpoints' own
    h = delta / ratio
    rng = np.random.default_rng(3)
    th = rng.uniform(0, 2 * np.pi, 40)
    r = 1.0 + rng.uniform(0, 1.2 * delta, 40)
    r[:3] = 1.0 + np.array([0.0, 1e-13, delta])                     # on the circle and the layer's edge
    X = np.stack([r * np.cos(th), r * np.sin(th)], 1)
    if region == REGION_BALL:
        X = np.vstack([np.zeros((1, 2)), X])
    _, Z = offsets((1.6 if region == REGION_STRIP else 1.0) * delta + h, h)
    for q in (6, 8):
        got = base_weights(region, X, Z, h, delta, q)
        ref = _base_weights_numpy(region, X, Z, h, delta, q)
        assert np.array_equal(got, ref)
        a = h / q
        cells = got[got > 0]
        assert 0.3 < (cells == q * q * a * a).mean() < 0.95            # many whole cells, and partial ones


def test_small_solve_agrees_with_lapack_and_refuses_singular_matrices():
    """_fit's Gaussian elimination (in place of np.linalg.solve, for its compile time)
    solves the moment systems to the accuracy of LAPACK's gesv, pivots, and refuses
    what gesv refuses."""
    from nlsph.ch4.dirichlet2d.weights import _solve_small

    rng = np.random.default_rng(3)
    eps = np.finfo(float).eps
    for degree in (1, 2, 3):
        ea, eb = np.array(geo.monomial_exponents(degree)).T
        for _ in range(20):
            z = rng.uniform(-1, 1, (60, 2))
            V = z[:, :1] ** ea * z[:, 1:] ** eb
            G = V.T @ (rng.uniform(0.1, 1, 60)[:, None] * V)      # a Gram matrix, as in _fit
            b = rng.standard_normal(G.shape[0])
            ref = np.linalg.solve(G, b)
            x = _solve_small(G.copy(), b.copy())
            n = G.shape[0]
            assert np.linalg.norm(G @ x - b) <= 10 * n * eps * np.linalg.norm(G, 2) * np.linalg.norm(x)
            assert np.linalg.norm(x - ref) <= 10 * n * eps * np.linalg.cond(G) * np.linalg.norm(ref)
    perm = np.array([[0.0, 2.0], [3.0, 0.0]])                     # needs a row exchange
    np.testing.assert_allclose(_solve_small(perm.copy(), np.array([4.0, 6.0])), [2.0, 2.0])
    with pytest.raises(ValueError, match="singular"):
        _solve_small(np.array([[1.0, 0.0], [2.0, 0.0]]), np.ones(2))
    with pytest.raises(ValueError, match="non-finite"):
        _solve_small(np.array([[1.0, np.nan], [0.0, 1.0]]), np.ones(2))
