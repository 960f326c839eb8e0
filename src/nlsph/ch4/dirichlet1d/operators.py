"""Nonlocal Dirichlet operators on (0, 1) and their discretization (thesis section 4.1-4.2).

Every method is written as  N u(x) = A(x) u(x) - int_Omega K(x, y) u(y) dy  with a
kernel K(x, y) = delta^-3 sum_p kappa_p(x) (|x - y|/delta)^p on |x - y| < delta:

* ``proposed`` (4.2)/(4.3): A = a_delta, K = w_delta - b_delta chi (gradient
  extrapolation u(y) = u(x) + G_delta u(x) (y - x) in the exterior layer);
* ``constant`` (4.5): u = 0 in the exterior layer, A = int_{B_delta(x)} w_delta;
* ``morris`` (4.6)/(4.7): ghost value u(y) = -(d_ghost/d_fluid) u(x), i.e.
  A = a_delta + int_{B\\Omega} (1 + |y - p|/|x - p|) w_delta, no cap (reading 21);
* ``morris_capped``: the SPH practice, beta = min(beta_max, 1 + d_ghost/d_fluid).

Discretization (collocation at the nodes x_i = i h, h = delta/m, m integer):
int_Omega K(x_i, y) u(y) dy = u_i int K + int K(x_i, y) g_i(y) (y - x_i) dy with the
difference quotient g_i(y) = (u(y) - u_i)/(y - x_i) replaced by its piecewise linear
interpolant through the nodes y_j != x_i; on the two cells next to x_i the line
through g_{i-1}, g_{i+1} is used (one-sided line through g_{i+-1}, g_{i+-2} at the
end nodes).  All cell integrals are exact (Gauss-Legendre on polynomials), so the
discrete operators are exact on quadratics, everywhere, for every delta and h
(the quadrature-based, asymptotically compatible idea of Tian & Du, 2013).
"""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from .kernels import Kernel

if TYPE_CHECKING:  # scipy is imported where used: the parse imports this module (checks)
    import scipy.sparse as sp

METHODS = ("proposed", "constant", "morris", "morris_capped")
BETA_MAX = 1.5  # Morris, Fox & Zhu (1997), reading 21


@lru_cache(maxsize=None)
def gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights of the n-point Gauss-Legendre rule on [-1, 1], computed once per n
    (numpy's leggauss solves an eigenproblem at every call); read-only arrays."""
    t, w = np.polynomial.legendre.leggauss(n)
    t.flags.writeable = False
    w.flags.writeable = False
    return t, w


def check_delta(delta: float) -> None:
    """Raise ValueError unless 0 < delta < 1/2 (boundary layers of (4.2) disjoint)."""
    if not delta > 0:
        raise ValueError(f"delta must be positive, got {delta}")
    if delta >= 1.0:
        raise ValueError(f"delta={delta} must be smaller than the domain length 1 of Omega = (0, 1)")
    if delta >= 0.5:
        raise ValueError(f"delta={delta} must be smaller than 1/2, half the domain length 1: "
                         "the layers (0, delta) and (1 - delta, 1) of (4.2) must not overlap")


def grid_size(delta: float, m: int) -> int:
    """N = 1/h for h = delta/m; ValueError unless the grid resolves delta with a node at x = delta."""
    check_delta(delta)
    if int(m) != m or m < 4:
        raise ValueError(f"grid does not resolve delta={delta}: m = delta/h = {m} must be an "
                         "integer >= 4 (nodes per horizon)")
    n = m / delta
    N = int(round(n))
    if abs(n - N) > 1e-9 * n:
        raise ValueError(f"grid does not resolve delta={delta}: N = m/delta = {m}/{delta} = {n:.6g} "
                         "must be an integer so that x = delta, 1 - delta are nodes")
    return N


# ----------------------------------------------------------------------------- continuum

def _dist(x):
    x = np.asarray(x, float)
    return np.minimum(x, 1.0 - x)


def a_delta(x, delta, kernel: Kernel):
    """a_delta(x) = int_Omega w_delta(x, y) dy (thesis, below (4.3))."""
    x = np.asarray(x, float)
    return kernel.moment(0, 0.0, np.minimum(x, delta), delta) + \
        kernel.moment(0, 0.0, np.minimum(1.0 - x, delta), delta)


def a_full(delta, kernel: Kernel) -> float:
    """int_{B_delta(x)} w_delta(x, y) dy (the whole ball)."""
    return float(2 * kernel.moment(0, 0.0, delta, delta))


def b_delta(x, delta, kernel: Kernel):
    """b_delta(x) = 2/(d + delta)^2 int_{B_delta(x) \\ Omega} |x - y| w_delta dy, d = dist(x, dOmega).

    Notes
    -----
    Thesis definition below (4.3); for the constant kernel 3(delta - d)/(delta^3 (d + delta))
    (reading 20).  Zero for d >= delta.
    """
    d = np.minimum(_dist(x), delta)
    return 2.0 / (d + delta) ** 2 * kernel.moment(1, d, delta, delta)


def morris_coefficient(x, delta, kernel: Kernel):
    """F_delta u(x) / u(x) of (4.6): (1/d) int_{B\\Omega} |p(x) - y| w_delta dy (infinite at d = 0)."""
    d = np.minimum(_dist(x), delta)
    with np.errstate(divide="ignore", invalid="ignore"):
        return (kernel.moment(1, d, delta, delta) - d * kernel.moment(0, d, delta, delta)) / d


def morris_capped_exterior(x, delta, kernel: Kernel, beta_max: float = BETA_MAX):
    """int_{B\\Omega} beta w_delta dy with beta = min(beta_max, 1 + d_ghost/d_fluid).

    With s = |x - y| = d + d_ghost, 1 + d_ghost/d = s/d, so beta = min(beta_max, s/d).
    """
    d = np.minimum(_dist(x), delta)
    sc = np.clip(beta_max * d, d, delta)
    with np.errstate(divide="ignore", invalid="ignore"):
        uncapped = np.where(d > 0, kernel.moment(1, d, sc, delta) / d, 0.0)
    return uncapped + beta_max * kernel.moment(0, sc, delta, delta)


def morris_ghost(u_fluid, d_fluid, d_ghost, beta_max=None):
    """Ghost value of Morris et al.: -(d_ghost/d_fluid) u_fluid, or (1 - beta) u_fluid with the cap.

    Parameters
    ----------
    u_fluid : array_like
        Value at the fluid point, at distance ``d_fluid`` > 0 from the wall.
    d_ghost : array_like
        Distance of the ghost point from the wall (on the other side).
    beta_max : float, optional
        Cap of beta = 1 + d_ghost/d_fluid (None: the continuum method (4.6), no cap).
    """
    beta = 1.0 + np.asarray(d_ghost, float) / np.asarray(d_fluid, float)
    if beta_max is not None:
        beta = np.minimum(beta, beta_max)
    return (1.0 - beta) * np.asarray(u_fluid, float)


def nonlocal_gradient(u, x, delta, a=0.0, b=0.0, n_gl: int = 24):
    """G_delta u(x) with rho = 1 (thesis section 4.1), modified form with data a, b (reading 22).

    ``u`` is a callable; the integral over (0, x + delta) or (x - delta, 1) is done by
    Gauss-Legendre with ``n_gl`` points.  Zero outside the layers.
    """
    x = np.atleast_1d(np.asarray(x, float))
    t, wt = gauss_legendre(n_gl)
    out = np.zeros_like(x)
    left, right = x < delta, x > 1 - delta
    L = x[left] + delta
    y = 0.5 * L[:, None] * (t + 1)
    out[left] = (0.5 * L[:, None] * wt * (u(y) - a)).sum(1) / (L**2 / 2)
    R = 1 - x[right] + delta
    y = 1 - 0.5 * R[:, None] * (t + 1)
    out[right] = (0.5 * R[:, None] * wt * (b - u(y))).sum(1) / (R**2 / 2)
    return out


def method_coefficients(method: str, x, delta, kernel: Kernel, beta_max: float = BETA_MAX):
    """Diagonal A(x) and kernel coefficients kappa(x) (shape (n, P)) of one method.

    K(x, y) = delta^-3 sum_p kappa_p(x) (|x - y|/delta)^p; N u = A u - int_Omega K u.
    """
    x = np.asarray(x, float)
    kappa = np.tile(kernel.c, (x.size, 1))
    if method == "proposed":
        kappa[:, 0] -= b_delta(x, delta, kernel) * delta**3
        A = a_delta(x, delta, kernel)
    elif method == "constant":
        A = np.full(x.size, a_full(delta, kernel))
    elif method == "morris":
        A = a_full(delta, kernel) + morris_coefficient(x, delta, kernel)
    elif method == "morris_capped":
        A = a_delta(x, delta, kernel) + morris_capped_exterior(x, delta, kernel, beta_max)
    else:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    return A, kappa


# ----------------------------------------------------------------------------- discrete

def _cell_moments(m: int, P: int, n_gl: int = 6):
    """Exact cell moments in units t = (y - x_i)/h, z = |t|/m.

    Returns JL, JR, J0 of shape (2m, P) for cells [k, k+1], k = -m..m-1:
    int t (k+1-t) z^p, int t (t-k) z^p, int z^p.
    """
    g, wg = np.polynomial.legendre.leggauss(n_gl)
    k = np.arange(-m, m)[:, None]
    t = k + 0.5 * (g + 1)                       # (2m, n_gl)
    wt = 0.5 * wg
    zp = (np.abs(t) / m)[..., None] ** np.arange(P)   # (2m, n_gl, P)
    JL = np.einsum("kg,kgp->kp", wt * t * (k + 1 - t), zp)
    JR = np.einsum("kg,kgp->kp", wt * t * (t - k), zp)
    J0 = np.einsum("g,kgp->kp", wt, zp)
    return JL, JR, J0


def _special_moments(m: int, P: int, n_gl: int = 6):
    """Moments of the next-to-x_i interpolation: interior line through g_{-1}, g_{+1}; end-node lines."""
    g, wg = np.polynomial.legendre.leggauss(n_gl)
    def integ(f, lo, hi):
        t = lo + (hi - lo) * 0.5 * (g + 1)
        zp = (np.abs(t) / m)[:, None] ** np.arange(P)
        return ((hi - lo) * 0.5 * wg * f(t)) @ zp
    # interior: g(t) ~ g_{-1} (1 - t)/2 + g_{+1} (1 + t)/2 on [-1, 1] (split at 0 for |t|)
    Sm = integ(lambda t: t * (1 - t) / 2, -1, 0) + integ(lambda t: t * (1 - t) / 2, 0, 1)
    Sp = integ(lambda t: t * (1 + t) / 2, -1, 0) + integ(lambda t: t * (1 + t) / 2, 0, 1)
    # left end node: g(t) ~ g_1 (2 - t) + g_2 (t - 1) on [0, 1]
    B1 = integ(lambda t: t * (2 - t), 0, 1)
    B2 = integ(lambda t: t * (t - 1), 0, 1)
    return Sm, Sp, B1, B2


def quadrature_band(N: int, m: int, kappa: np.ndarray, delta: float) -> np.ndarray:
    """Band of the discrete functional u -> int_Omega K(x_i, y) u(y) dy at all nodes.

    Parameters
    ----------
    N : int
        Number of cells, h = 1/N; nodes x_i = i h, i = 0..N.
    m : int
        delta/h (integer).
    kappa : ndarray, shape (N+1, P)
        Kernel coefficients per row, K = delta^-3 sum_p kappa_p (|x - y|/delta)^p.

    Returns
    -------
    Q : ndarray, shape (N+1, 2m+1)
        Q[i, m + o] is the weight of u_{i+o}; exact when u is quadratic on the ball.
    """
    P = kappa.shape[1]
    c = (1.0 / N) / delta**3                                         # h/delta^3
    JL, JR, J0 = _cell_moments(m, P)
    Sm, Sp, B1, B2 = _special_moments(m, P)
    k = np.arange(-m, m)
    regular = ((k != -1) & (k != 0))[:, None]                        # cells k = -1, 0: special lines
    # A row whose ball lies in [0, 1] (m <= i <= N - m) has the same moments W[o] of g_{i+o} as
    # every other: left node of cell o, right node of cell o - 1, and the lines through g_{i-+1}.
    # Contracting over p first gives the band in N x (2m+1) work and memory.
    W = np.zeros((2 * m + 1, P))
    W[:-1] += regular * JL
    W[1:] += regular * JR
    W[m - 1] += Sm
    W[m + 1] += Sp
    gam = kappa @ W.T                                                # weights of g_{i+o}, units h^2/delta^3
    IK = kappa @ J0.sum(0)                                           # int K, units h/delta^3
    # the (at most 2m) rows whose ball leaves [0, 1]: drop the cells outside, end-node lines
    rows = np.arange(N + 1)
    e = rows[(rows < m) | (rows > N - m)]
    valid = ((e[:, None] + k) >= 0) & ((e[:, None] + k + 1) <= N)   # (len(e), 2m)
    ke = kappa[e]
    ge = np.zeros((e.size, 2 * m + 1))
    ge[:, :-1] += (valid & regular.T) * (ke @ JL.T)
    ge[:, 1:] += (valid & regular.T) * (ke @ JR.T)
    inner = (e >= 1) & (e <= N - 1)
    ge[inner, m - 1] += ke[inner] @ Sm
    ge[inner, m + 1] += ke[inner] @ Sp
    gam[e] = ge
    IK[e] = (valid * (ke @ J0.T)).sum(1)
    gam[0, m + 1] += kappa[0] @ B1
    gam[0, m + 2] += kappa[0] @ B2
    gam[N, m - 1] -= kappa[N] @ B1                                   # mirror t -> -t
    gam[N, m - 2] -= kappa[N] @ B2
    off = np.arange(-m, m + 1)
    scale = np.zeros(2 * m + 1)
    scale[off != 0] = c / off[off != 0]                              # g_j = (u_j - u_i)/((j - i) h)
    Q = np.multiply(gam, scale, out=gam)
    Q[:, m] = IK * c - Q.sum(1)
    return Q


def band_to_sparse(B: np.ndarray) -> sp.csr_matrix:
    """CSR matrix of a row band B[i, m + o] = M[i, i + o]."""
    import scipy.sparse as sp

    n, w = B.shape
    m = (w - 1) // 2
    i = np.repeat(np.arange(n), w)
    j = i + np.tile(np.arange(-m, m + 1), n)
    ok = (j >= 0) & (j < n)
    return sp.csr_matrix((B.ravel()[ok], (i[ok], j[ok])), shape=(n, n))


def solve_band(B: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Direct banded LU solve of M u = rhs, M given by its row band (scipy.linalg.solve_banded)."""
    import scipy.linalg as sla

    n, w = B.shape
    m = (w - 1) // 2
    # ab[u + i - j, j] = M[i, j], i.e. ab[r, j] = B[j + r - m, 2m - r]: with m zero rows above and
    # below B that is Bp[j + r, 2m - r], a strided view of Bp (strides w - 1 and w elements) instead
    # of a loop over the 2m+1 offsets; the zero rows fill the unused corners of ab and the
    # entries of B outside M are never read
    Bp = np.zeros((n + 2 * m, w))
    Bp[m:m + n] = B
    s = Bp.itemsize
    ab = np.lib.stride_tricks.as_strided(Bp.ravel()[2 * m:], shape=(w, n), strides=((w - 1) * s, w * s),
                                         writeable=False)
    return sla.solve_banded((m, m), ab, rhs, check_finite=False)


def assemble(method: str, kernel: Kernel, delta: float, m: int, beta_max: float = BETA_MAX):
    """Discrete operator of one method as a row band, and the nodes.

    Parameters
    ----------
    method : {"proposed", "constant", "morris", "morris_capped"}
    kernel : Kernel
    delta : float
        Horizon, 0 < delta < 1/2.
    m : int
        Nodes per horizon, h = delta/m; m/delta must be an integer.

    Returns
    -------
    x : ndarray, shape (N+1,)
    B : ndarray, shape (N+1, 2m+1)
        B[i, m + o] = N_h[i, i + o].  For ``morris`` the end rows are u = 0, the limit of
        (4.7) where the ghost ratio d_ghost/d_fluid is unbounded.
    """
    N = grid_size(delta, m)
    x = np.linspace(0.0, 1.0, N + 1)
    A, kappa = method_coefficients(method, x, delta, kernel, beta_max)
    B = -quadrature_band(N, m, kappa, delta)
    if method == "morris":
        A[0] = A[-1] = 0.0
        B[[0, -1], :] = 0.0
        B[[0, -1], m] = 1.0
    B[:, m] += A
    return x, B


def boundary_source(x, delta, kernel: Kernel, u_left: float, u_right: float):
    """Source of the modified gradient (end of section 4.1): u_left b_delta (d + delta) in the layers.

    With G replaced by (2/(d+delta)^2) int (u - a), (4.3) becomes N u = f + this term.
    """
    x = np.asarray(x, float)
    d = np.minimum(_dist(x), delta)
    val = np.where(x <= 0.5, u_left, u_right)
    return val * b_delta(x, delta, kernel) * (d + delta)


def continuum_apply(method: str, kernel: Kernel, delta: float, u, x, beta_max: float = BETA_MAX,
                    n_gl: int = 24):
    """N u(x) of the continuum operator for a smooth callable u (Gauss-Legendre per half-ball).

    Computed as (A - int K) u(x) + int K (u(x) - u(y)) dy so that the O(delta^-2) parts cancel
    exactly.  ``x`` must avoid the end points for ``morris`` (the ghost ratio is infinite there).
    """
    x = np.atleast_1d(np.asarray(x, float))
    A, kappa = method_coefficients(method, x, delta, kernel, beta_max)
    t, wt = gauss_legendre(n_gl)
    ux = u(x)
    total = np.zeros_like(x)
    intK = np.zeros_like(x)
    for lo, hi in ((np.maximum(0.0, x - delta), x), (x, np.minimum(1.0, x + delta))):
        L = (hi - lo)[:, None]
        y = lo[:, None] + 0.5 * L * (t + 1)
        z = np.abs(y - x[:, None]) / delta
        K = np.einsum("ip,igp->ig", kappa, z[..., None] ** np.arange(kappa.shape[1])) / delta**3
        wq = 0.5 * L * wt
        total += (wq * K * (ux[:, None] - u(y))).sum(1)
        intK += (wq * K).sum(1)
    return (A - intK) * ux + total
