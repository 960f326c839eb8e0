"""Geometry of §4.2.1: balls, lenses and extrapolation strips around the unit disk.

All regions are described in the frame of a point x at radius r > 0 with the
radial unit vector n = x/|x| (the direction n_delta(x) of reading 24) and
n_perp = (-n2, n1); a point is y = x + t n + s n_perp.  Quadrature rules
(points z = y - x in grid axes, weights) are exact to rounding for the
polynomial moments used by the moment-fitted weights: the chord direction is
Gauss-Legendre and the transverse variable s = s_max sin(theta) removes the
square-root end points.
"""

from __future__ import annotations

import numba as nb
import numpy as np
from scipy.integrate import quad

from nlsph.pipeline.runner import numbacache

numbacache.register()   # before the cache=True kernels: a cache that does not depend on the checkout's path

KERNEL_CONSTANT = 8.0 / np.pi  # w_delta = 8/(pi delta^4) on B_delta (reading 23)


def kernel_value(delta: float) -> float:
    """Constant kernel w_delta = 8/(pi delta^4) with int w |z|^2 dz = 4 (reading 23)."""
    return KERNEL_CONSTANT / delta**4


def lens_area(d, R, rho):
    """Area of the intersection of disks of radii R and rho at centre distance d (|R-rho|<d<R+rho)."""
    d = np.asarray(d, float)
    a = R * R * np.arccos((d * d + R * R - rho * rho) / (2 * d * R))
    b = rho * rho * np.arccos((d * d + rho * rho - R * R) / (2 * d * rho))
    c = 0.5 * np.sqrt((-d + R + rho) * (d + R - rho) * (d - R + rho) * (d + R + rho))
    return a + b - c


# ----------------------------------------------------------------------------- table (§4.2.1)
def table_integral_closed(delta: float, eps: float | None = None) -> float:
    """The bracket of §4.2.1 in closed form.

    int_{B∩Ω}(y1-1-eps) dy + int_{B\\Ω}(y1-1) dy with B = B_delta((1+eps, 0)).
    Since int_B (y1-1-eps) dy = 0 by symmetry, the bracket equals eps |B ∩ U|,
    eps times the area of a circular lens.
    """
    eps = delta / 3 if eps is None else eps
    return float(eps * lens_area(1.0 + eps, 1.0, delta))


def table_integral_quad(delta: float, eps: float | None = None, epsrel: float = 1e-13) -> float:
    """The same bracket by exact integration along y1 and adaptive quadrature in y2.

    Independent of the lens identity: for each y2 the chord of B is split at the
    circle y1 = sqrt(1 - y2^2) and both pieces are integrated exactly.
    """
    eps = delta / 3 if eps is None else eps
    c = 1.0 + eps
    y2s = np.sqrt(1.0 - ((1.0 + c * c - delta * delta) / (2.0 * c)) ** 2)

    def chord(y2):
        hw = np.sqrt(max(delta * delta - y2 * y2, 0.0))
        lo, hi = c - hw, c + hw
        s = min(max(np.sqrt(1.0 - y2 * y2), lo), hi)
        return 0.5 * ((s - 1) ** 2 - (lo - 1) ** 2) + 0.5 * ((hi - 1 - eps) ** 2 - (s - 1 - eps) ** 2)

    val, _ = quad(chord, -delta, delta, points=[-y2s, y2s], epsabs=0.0, epsrel=epsrel, limit=400)
    return float(val)


# ----------------------------------------------------------------------------- quadrature rules
def _gl(n):
    x, w = np.polynomial.legendre.leggauss(n)
    return x, w


def _to_grid(x, t, s):
    """z = t n + s n_perp in grid axes for nodes x (m, 2)."""
    r = np.hypot(x[:, 0], x[:, 1])
    n1, n2 = x[:, 0] / r, x[:, 1] / r
    return _rotate(np.ascontiguousarray(t), np.ascontiguousarray(s), n1, n2)


@nb.njit(cache=True)
def _rotate(t, s, n1, n2):
    m, k = t.shape
    z1 = np.empty((m, k))
    z2 = np.empty((m, k))
    for i in range(m):
        for j in range(k):
            z1[i, j] = t[i, j] * n1[i] - s[i, j] * n2[i]
            z2[i, j] = t[i, j] * n2[i] + s[i, j] * n1[i]
    return z1, z2


LENS, STRIP = 0, 1


@nb.njit(cache=True)
def _chord_compiled(kind, r, delta, sin_th, cos_th, wth, xt, wt):
    """Points (t, s) and weights of the lens (kind LENS) or the strip (kind STRIP)
    {|s| < s_max, t_lo(s) < t < t_hi(s)}: per node i and angle node k, s = s_max sin(th_k),
    ds = s_max cos(th_k) w_k, the chord [t_lo(s), t_hi(s)] and its n_t Gauss points.
    Returns t, s, w (m, k n_t) and (strip) t - t0(s).  The operations are those of the
    vectorised NumPy form it replaced, in the same order (the same bits: tested)."""
    m, k, q = r.shape[0], sin_th.shape[0], xt.shape[0]
    t = np.empty((m, k * q))
    s_out = np.empty((m, k * q))
    w = np.empty((m, k * q))
    dist = np.empty((m, k * q) if kind == STRIP else (0, 0))
    d2 = delta**2
    for i in range(m):
        ri = r[i]
        if kind == LENS:
            t_star = (1.0 - d2 - ri**2) / (2.0 * ri)
            s_max = np.sqrt(max(d2 - t_star**2, 0.0))
        else:
            s_max = delta
        for j in range(k):
            sj = s_max * sin_th[j]
            dsj = s_max * cos_th[j] * wth[j]
            circ = np.sqrt(1.0 - sj**2) - ri          # t0(s): the circle
            far = np.sqrt(d2 - sj**2)                # the far side of the ball
            a, b = (-far, circ) if kind == LENS else (circ, far)
            L = max(b - a, 0.0)
            for p in range(q):
                c = j * q + p
                tt = a + 0.5 * L * (xt[p] + 1.0)
                t[i, c] = tt
                s_out[i, c] = sj
                w[i, c] = dsj * 0.5 * L * wt[p]
                if kind == STRIP:
                    dist[i, c] = tt - circ
    return t, s_out, w, dist


def _chord_nodes(n_theta, n_t):
    th, wth = _gl(n_theta)
    th = th * (np.pi / 2)
    wth = wth * (np.pi / 2)
    xt, wt = _gl(n_t)
    return np.sin(th), np.cos(th), wth, xt, wt


def lens_rule(x, delta, n_theta=64, n_t=8):
    """Quadrature of the lens B_delta(x) ∩ U for nodes with 1 < |x| < 1 + delta.

    Returns z1, z2, w (m, q) with z = y - x in grid axes: ``_chord_compiled`` with
    t_lo = -sqrt(delta^2 - s^2), t_hi = sqrt(1 - s^2) - |x| (compiled: the same bits as
    the NumPy form it replaced, about 2x faster with the rotation).
    """
    x = np.atleast_2d(np.asarray(x, float))
    r = np.hypot(x[:, 0], x[:, 1])
    t, s, w, _ = _chord_compiled(LENS, r, float(delta), *_chord_nodes(n_theta, n_t))
    z1, z2 = _to_grid(x, t, s)
    return z1, z2, w


def strip_rule(x, delta, n_theta=64, n_t=8):
    """Quadrature of the extrapolation region I_delta(x) ∩ Ω (reading 24).

    I_delta(x) = {|s| < delta, t0(s) < t < sqrt(delta^2 - s^2)}, t0(s) = sqrt(1-s^2) - |x|:
    the strip of half-width delta about the line through x along n, between the
    circle and the far half of the circle ∂B_delta(x).  Also returns t - t0(s),
    the distance |q_n(y) - y| along n to the circle.  Compiled like ``lens_rule``.
    """
    x = np.atleast_2d(np.asarray(x, float))
    r = np.hypot(x[:, 0], x[:, 1])
    t, s, w, dist = _chord_compiled(STRIP, r, float(delta), *_chord_nodes(n_theta, n_t))
    z1, z2 = _to_grid(x, t, s)
    return z1, z2, w, dist


def ball_rule(delta, n_r=10, n_theta=48):
    """Polar rule for B_delta(0): exact for polynomials of degree < n_theta."""
    xr, wr = _gl(n_r)
    rho = 0.5 * delta * (xr + 1.0)
    wrho = 0.5 * delta * wr * rho
    th = 2 * np.pi * np.arange(n_theta) / n_theta
    z1 = (rho[:, None] * np.cos(th)).ravel()
    z2 = (rho[:, None] * np.sin(th)).ravel()
    w = (wrho[:, None] * np.full(n_theta, 2 * np.pi / n_theta)).ravel()
    return z1, z2, w


def monomial_exponents(degree: int):
    """Exponents (a, b) of z1^a z2^b with a + b <= degree."""
    return [(a, d - a) for d in range(degree + 1) for a in range(d, -1, -1)]


def moments(z1, z2, w, delta, degree):
    """Scaled moments sum w (z1/delta)^a (z2/delta)^b, shape (m, n_monomials).

    z1, z2, w: (m, q) (or broadcastable to it); monomials in ``monomial_exponents`` order.
    """
    z1, z2, w = np.broadcast_arrays(*(np.atleast_2d(np.asarray(a, float)) for a in (z1, z2, w)))
    exps = np.array(monomial_exponents(degree), dtype=np.int64)
    return _moments(np.ascontiguousarray(z1), np.ascontiguousarray(z2), np.ascontiguousarray(w),
                    float(delta), int(degree), exps[:, 0].copy(), exps[:, 1].copy())


@nb.njit(cache=True)
def _moments(z1, z2, w, delta, degree, ea, eb):
    m, q = z1.shape
    nm = ea.shape[0]
    out = np.zeros((m, nm))
    p1 = np.empty(degree + 1)
    p2 = np.empty(degree + 1)
    # accumulated in out itself: a row assignment out[i] = acc compiles numba's
    # shape-mismatch error message, string formatting that (with np.linalg.solve,
    # which needs it too, see weights._solve_small) was half of this group's compile
    for i in range(m):
        for j in range(q):
            u1, u2 = z1[i, j] / delta, z2[i, j] / delta
            p1[0] = 1.0
            p2[0] = 1.0
            for a in range(1, degree + 1):
                p1[a] = p1[a - 1] * u1
                p2[a] = p2[a - 1] * u2
            for a in range(nm):
                out[i, a] += w[i, j] * p1[ea[a]] * p2[eb[a]]
    return out


def region_moments(x, delta, degree, lens=None):
    """Moments of B_delta(x) ∩ Ω (ball minus lens) for nodes x (m, 2).

    ``lens``: ``lens_rule(x[cut], delta)`` for the nodes with |x| < 1 + delta, if the
    caller has it already (the Morris closures integrate over the lens as well)."""
    x = np.atleast_2d(np.asarray(x, float))
    bz1, bz2, bw = ball_rule(delta)
    mb = moments(bz1[None], bz2[None], bw[None], delta, degree)
    out = np.repeat(mb, len(x), axis=0)
    r = np.hypot(x[:, 0], x[:, 1])
    cut = r < 1.0 + delta
    if cut.any():
        lz1, lz2, lw = lens_rule(x[cut], delta) if lens is None else lens
        out[cut] -= moments(lz1, lz2, lw, delta, degree)
    return out


def n_delta(x, delta):
    """Unit vector of int_{Ω∩B_delta(x)} (y - x) dy (reading 24), by quadrature."""
    m = region_moments(x, delta, 1)
    v = m[:, 1:3]
    return v / np.linalg.norm(v, axis=1, keepdims=True)
