"""Fourier symbols of the 3D half-ball gradient and curl (thesis section 3.2.2, Theorems 9-10).

On the periodic cell (-pi, pi)^3 the operators of (3.2) and of the nonlocal curl act
mode by mode, with the half *ball* ``{s : s.n >= 0, |s| <= delta}`` as neighbourhood:

    G^n_delta u  -> lam(xi) u_hat,         C^n_delta v -> lam(xi) x v_hat,
    D^n_delta v  -> -conj(lam)^T v_hat,    L^n_delta   -> -|lam|^2,

    lam(xi) = 2 int_{H_n} w_delta(|s|) s/|s| (exp(i xi.s) - 1) ds,

with ``w_delta(r) = delta^{-4} w(r/delta)`` and the 3D moment condition (3.3),
``int_{|x|<=1} w(|x|) |x| dx = 3`` (so the constant kernel is ``w = 3/pi`` on the unit
ball, as in 2D).  As in 2D, ``lam_delta(xi) = lam_1(delta xi)/delta``.

Radial reduction.  With ``e = xi/|xi|``, ``k = delta|xi|``, ``tau = e.n`` and the radial
moments ``m_l(k) = int_0^1 w(r) r^2 j_l(kr) dr`` (spherical Bessel functions j_l):

* the imaginary part is isotropic and independent of n (the 3D Lemma 10):
  ``Im lam_1 = 4 pi m_1(k) e`` (only l = 1 of ``sin(k r e.s)`` survives on the sphere);
* the real part follows from the Legendre expansion of ``cos(rho e.s)`` (DLMF 10.60.7)
  and the addition theorem for P_l (DLMF 14.18.1) integrated over the half sphere:

      Re lam_1 = 4 pi sum_{l even} (-1)^{l/2} (2l+1) M_l(k)
                 [A_l P_l(tau) n + B_l/(l(l+1)) P_l'(tau) (e - tau n)],

  ``M_l = m_l - [l = 0] int_0^1 w r^2 dr``, ``A_l = int_0^1 t P_l(t) dt``,
  ``B_l = int_0^1 (1 - t^2) P_l'(t) dt = 2 A_l - P_l(0)``.  Only n and ``e - tau n``
  occur, so the real part lies in the plane of n and xi, and it is parallel to xi
  exactly when xi is parallel to n (the 3D counterpart of Lemma 10's second claim).

The series is cut where ``j_l(k) < 1e-17``; the radial moments use the kernel's Gauss
rule (``Kernel.radial_rule``, smooth after ``r = u^2``).  ``half_ball_symbol_quadrature``
is an independent direct quadrature over the half ball (Gauss in ``cos theta``,
trapezoid in the azimuth) for the tests; ``closed_form_constant`` gives elementary and
Struve closed forms for the constant kernel.
"""

from __future__ import annotations

from math import factorial, pi

import numpy as np

from .kernels import Kernel, get

_SMALL = 0.5            # below this argument j_0(x) - 1 by its Taylor series


def _as_kernel(kernel) -> Kernel:
    return kernel if isinstance(kernel, Kernel) else get(kernel)


def scale3(kernel) -> float:
    """Constant c with ``w = c p`` satisfying (3.3) in 3D: ``4 pi c int_0^1 p r^3 dr = 3``."""
    return 3.0 / (4.0 * pi * _as_kernel(kernel).moment(3))


def n_terms(k_max: float) -> int:
    """Largest even Legendre degree L kept for ``k <= k_max`` (conservative: ``j_l(k) < 1e-17`` beyond)."""
    k_max = float(max(k_max, 0.0))
    L = int(np.ceil(k_max + 10.0 * k_max ** (1.0 / 3.0) + 16.0))
    return L + (L % 2)


def _j0m1(x):
    """``j_0(x) - 1 = sin(x)/x - 1`` without cancellation at small x."""
    x = np.asarray(x, float)
    out = np.empty_like(x)
    s = np.abs(x) < _SMALL
    xs2 = x[s] ** 2
    acc = np.full_like(xs2, (-1.0) ** 8 / factorial(17))
    for j in range(7, 0, -1):                     # sum_{j>=1} (-x^2)^j/(2j+1)!, Horner in x^2
        acc = acc * xs2 + (-1.0) ** j / factorial(2 * j + 1)
    acc *= xs2
    out[s] = acc
    xl = x[~s]
    out[~s] = np.sin(xl) / xl - 1.0
    return out


def _legendre_constants(L: int):
    """``A_l = int_0^1 t P_l dt`` and ``B_l = int_0^1 (1 - t^2) P_l' dt`` for l = 0..L (exact Gauss)."""
    from scipy.special import roots_legendre

    x, wx = roots_legendre(L // 2 + 4)
    t, wt = 0.5 * (1.0 + x), 0.5 * wx
    P, dP = _legendre_all(t, L)
    A = (P * t) @ wt
    B = (dP * (1.0 - t * t)) @ wt
    return A, B


def _legendre_all(t, L: int):
    """``P_l(t)`` and ``P_l'(t)`` for l = 0..L, shape (L+1, t.size), by the three-term recurrences."""
    t = np.asarray(t, float).ravel()
    P = np.empty((L + 1, t.size))
    dP = np.empty((L + 1, t.size))
    P[0], dP[0] = 1.0, 0.0
    if L >= 1:
        P[1], dP[1] = t, 1.0
    for l in range(1, L):
        P[l + 1] = ((2 * l + 1) * t * P[l] - l * P[l - 1]) / (l + 1)
        dP[l + 1] = dP[l - 1] + (2 * l + 1) * P[l]
    return P, dP


def spherical_jn_all(x, L: int):
    """``j_l(x)`` for l = 0..L at once, shape (L + 1,) + x.shape (x >= 0).

    Power series for ``x < 1``; Miller's downward recurrence
    ``j_{l-1} = (2l+1)/x j_l - j_{l+1}`` from ``l = L + 25 + x`` for ``x >= 1``, rescaled
    against overflow and normalised by ``sum_l (2l+1) j_l^2 = 1`` (DLMF 10.60.E1) with the
    sign of ``j_0`` or ``j_1`` (whichever is larger).  Vectorised over x; agrees with
    ``scipy.special.spherical_jn`` to a few ulps (tests), at a fraction of its cost.
    """
    x = np.asarray(x, float)
    shape = x.shape
    x = x.ravel()
    out = np.zeros((L + 1, x.size))
    small = x < 1.0
    xs = x[small]
    if xs.size:
        h = -0.5 * xs * xs
        l2 = 2.0 * np.arange(L + 1)[:, None]
        term = np.ones((L + 1, xs.size))
        acc = np.ones((L + 1, xs.size))
        for m in range(1, 12):                        # sum_m (-x^2/2)^m/(m! prod_i (2l+2i+1))
            term *= h / (m * (l2 + 2 * m + 1))
            acc += term
        lead = np.empty((L + 1, xs.size))             # x^l/(2l+1)!!
        lead[0] = 1.0
        for l in range(1, L + 1):
            lead[l] = lead[l - 1] * xs / (2 * l + 1)
        out[:, small] = lead * acc
    xl = x[~small]
    if xl.size:
        top = L + 25 + int(np.ceil(xl.max()))
        nxt = np.zeros_like(xl)                        # j_{l+1}
        cur = np.full_like(xl, 1e-280)                 # j_l, l = top
        big = np.zeros((L + 1, xl.size))
        for l in range(top, 0, -1):
            prev = (2 * l + 1) / xl * cur - nxt        # j_{l-1}
            nxt, cur = cur, prev
            if l - 1 <= L:
                big[l - 1] = cur
            over = np.abs(cur) > 1e250
            if over.any():
                cur[over] *= 1e-250
                nxt[over] *= 1e-250
                big[l - 1:, over] *= 1e-250
        big /= np.abs(big).max(axis=0)
        norm = np.sqrt(np.einsum("l,lp->p", 2.0 * np.arange(L + 1) + 1.0, big * big))
        sx, cx = np.sin(xl), np.cos(xl)
        j0 = sx / xl
        j1 = (sx / xl - cx) / xl
        use0 = np.abs(j0) >= np.abs(j1)
        sign = np.where(use0, np.sign(j0) * np.sign(big[0]), np.sign(j1) * np.sign(big[1] if L >= 1 else 1))
        out[:, ~small] = big * (sign / norm)
    return out.reshape((L + 1,) + shape)


def radial_moments(kernel, k, L: int, q: int | None = None):
    """``m_l(k) = int_0^1 w(r) r^2 j_l(kr) dr`` (3D normalisation) for l = 0..L.

    Parameters
    ----------
    kernel : Kernel or str
    k : array_like, shape (nk,)
        Values of ``delta |xi|``.
    L : int
        Largest degree.
    q : int, optional
        Gauss nodes of the radial rule; default ``40 + 2 max(k)`` (the integrand is
        entire in ``u = sqrt(r)``, so this is exact to rounding).

    Returns
    -------
    m : ndarray, shape (nk, L + 1)
        Column 0 holds ``M_0 = int w r^2 (j_0(kr) - 1) dr`` (the ``-1`` of
        ``exp(i xi.s) - 1`` folded in without cancellation).
    """
    kern = _as_kernel(kernel)
    k = np.asarray(k, float).ravel()
    if q is None:
        q = 40 + int(np.ceil(2.0 * k.max(initial=0.0)))
    r, wr = kern.radial_rule(q)                     # sum wr g(r) ~ int p(r) r g(r) dr
    wr = wr * scale3(kern) * r                      # -> int w(r) r^2 g(r) dr
    x = k[:, None] * r[None, :]
    jl = spherical_jn_all(x, L)                                   # (L+1, nk, q)
    jl[0] = _j0m1(x)
    return np.einsum("lkq,q->kl", jl, wr)


def _prepare(xi, n, delta):
    xi = np.asarray(xi, float)
    if xi.shape[-1] != 3:
        raise ValueError(f"xi must have shape (..., 3), got {xi.shape}")
    n = np.asarray(n, float)
    if n.shape != (3,):
        raise ValueError(f"n must be one 3-vector, got shape {n.shape}")
    nn = np.linalg.norm(n)
    if not nn > 0:
        raise ValueError("n must be a nonzero 3-vector")
    if not delta > 0:
        raise ValueError(f"delta must be positive, got {delta}")
    return xi, n / nn


def half_ball_symbol(xi, n, kernel, delta: float):
    """Symbol ``lam^n_delta(xi)`` of the 3D half-ball gradient (3.2) (module docstring).

    Parameters
    ----------
    xi : array_like, shape (..., 3)
        Modes (integer vectors on the periodic cell; any real vectors work).
    n : array_like, shape (3,)
        Direction of the half ball (normalised here).
    kernel : Kernel or str
        Registered kernel; normalised by the 3D moment condition (3.3).
    delta : float
        Horizon.

    Returns
    -------
    lam : ndarray, shape (..., 3), complex
        ``2 int_{H_n} w_delta(|s|) s/|s| (exp(i xi.s) - 1) ds``; 0 at ``xi = 0``.

    Examples
    --------
    >>> lam = half_ball_symbol([[1.0, 2.0, 2.0]], [0.0, 0.0, 1.0], "constant", 0.01)
    >>> bool(abs(lam[0, 2] - 2j) < 0.05)
    True
    """
    xi, n = _prepare(xi, n, delta)
    shape = xi.shape[:-1]
    xf = xi.reshape(-1, 3)
    mod = np.linalg.norm(xf, axis=-1)
    out = np.zeros((mod.size, 3), complex)
    nz = mod > 0
    if not nz.any():
        return out.reshape(shape + (3,))
    k = delta * mod[nz]
    ku, inv = np.unique(k, return_inverse=True)
    L = n_terms(ku.max())
    m = radial_moments(kernel, ku, L)                          # (nk, L+1)
    A, B = _legendre_constants(L)
    e = xf[nz] / mod[nz, None]
    tau = np.clip(e @ n, -1.0, 1.0)
    ls = np.arange(0, L + 1, 2)
    sgn = (-1.0) ** (ls // 2) * (2 * ls + 1)
    cn = m[:, ls] * (sgn * A[ls])                              # per radius, per even l
    with np.errstate(divide="ignore", invalid="ignore"):
        ce = m[:, ls] * np.where(ls > 0, sgn * B[ls] / (ls * (ls + 1.0)), 0.0)
    # sum over l by the recurrences in tau (P_l, P_l' for all l; the even ones weighted)
    sn = np.zeros(tau.size)
    se = np.zeros(tau.size)
    p_prev, p_cur = np.ones_like(tau), tau.copy()
    d_prev, d_cur = np.zeros_like(tau), np.ones_like(tau)
    sn += cn[inv, 0]                                           # l = 0: P_0 = 1, P_0' = 0
    for l in range(1, L):
        p_next = ((2 * l + 1) * tau * p_cur - l * p_prev) / (l + 1)
        d_next = d_prev + (2 * l + 1) * p_cur
        p_prev, p_cur, d_prev, d_cur = p_cur, p_next, d_cur, d_next
        if (l + 1) % 2 == 0:
            j = (l + 1) // 2
            sn += cn[inv, j] * p_cur
            se += ce[inv, j] * d_cur
    re = 4.0 * pi * (sn[:, None] * n[None, :] + se[:, None] * (e - tau[:, None] * n[None, :]))
    im = 4.0 * pi * m[inv, 1][:, None] * e
    out[nz] = (re + 1j * im) / delta
    return out.reshape(shape + (3,))


def local_symbol(xi):
    """Symbol ``i xi`` of the local gradient (the delta -> 0 limit)."""
    return 1j * np.asarray(xi, float)


def half_ball_symbol_quadrature(xi, n, kernel, delta: float, q_r: int = 60, q_t: int = 60,
                                q_phi: int = 96):
    """Direct quadrature of ``lam^n_delta(xi)`` over the half ball (reference for tests).

    Spherical coordinates about n: the kernel's radial Gauss rule in r, Gauss-Legendre
    in ``t = cos theta`` on [0, 1] and the trapezoid rule in the azimuth (periodic,
    spectrally accurate); no expansion of the integrand.
    """
    from scipy.special import roots_legendre

    xi_in = np.asarray(xi, float)
    xs, n = _prepare(xi_in, n, delta)
    xs = xs.reshape(-1, 3) * delta
    kern = _as_kernel(kernel)
    r, wr = kern.radial_rule(q_r)
    wr = wr * scale3(kern) * r                                 # int w r^2 g dr
    x, wx = roots_legendre(q_t)
    t, wt = 0.5 * (1.0 + x), 0.5 * wx
    phi = 2.0 * pi * np.arange(q_phi) / q_phi
    a = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = a - (a @ n) * n
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    st = np.sqrt(1.0 - t * t)
    dirs = (t[:, None, None] * n + (st[:, None] * np.cos(phi)[None, :])[..., None] * e1
            + (st[:, None] * np.sin(phi)[None, :])[..., None] * e2).reshape(-1, 3)
    wdir = np.repeat(wt * (2.0 * pi / q_phi), q_phi)
    out = np.empty((xs.shape[0], 3), complex)
    for i, kv in enumerate(xs):
        ph = r[:, None] * (dirs @ kv)[None, :]                  # xi.s, s = r theta_hat
        sh = np.sin(0.5 * ph)
        g_re, g_im = -2.0 * sh * sh, np.sin(ph)                # exp(i ph) - 1, no cancellation
        out[i] = 2.0 * ((wr @ g_re) * wdir + 1j * (wr @ g_im) * wdir) @ dirs
    return out.reshape(xi_in.shape) / delta


def closed_form_constant(k, case: str):
    """Closed forms of ``lam_1`` for the constant kernel ``w = 3/pi`` (test references).

    ``case="im"``: ``|Im lam_1| = 12 (2 - 2 cos k - k sin k)/k^3`` (any direction);
    ``case="parallel"``: ``n . Re lam_1 = 12 [(2 sin k - k cos k - k)/k^3 - 1/6]`` for
    ``xi = k n`` (elementary, from ``int_0^1 t cos(rho t) dt``);
    ``case="perpendicular"``: ``n . Re lam_1 = 6 [(pi/k^2)(J_1 H_0 - J_0 H_1)(k) - 1/3]``
    for ``xi . n = 0`` (the hemisphere integral is ``2 pi J_1(rho)/rho`` and
    ``int_0^1 r J_1(kr) dr`` is a Struve expression); the other components vanish.
    """
    from scipy.special import j0, j1, struve

    k = np.asarray(k, float)
    if case == "im":
        return 12.0 * (2.0 - 2.0 * np.cos(k) - k * np.sin(k)) / k**3
    if case == "parallel":
        return 12.0 * ((2.0 * np.sin(k) - k * np.cos(k) - k) / k**3 - 1.0 / 6.0)
    if case == "perpendicular":
        return 6.0 * (pi / k**2 * (j1(k) * struve(0, k) - j0(k) * struve(1, k)) - 1.0 / 3.0)
    raise ValueError(f"case must be 'im', 'parallel' or 'perpendicular', got {case!r}")
