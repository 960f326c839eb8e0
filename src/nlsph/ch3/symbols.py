"""Fourier symbols of the chapter-3 nonlocal gradients (thesis Lemma 9, Lemma 10, (3.1), (3.8)).

On the periodic cell (-pi, pi)^2 every operator is a symbol on the modes xi in Z^2:
``G^n_delta u -> lam(xi) u_hat``, ``D^n_delta v -> -conj(lam)^T v_hat``,
``L^n_delta -> -|lam|^2``.  All symbols scale as ``lam_delta(xi) = lam_1(delta xi)/delta``
(reading 13), so they are evaluated at ``k = delta |xi|`` with ``delta = 1``.

Half-disk gradient (3.2).  In the frame of ``xi`` (angle phi, ``alpha = theta_n - phi``)

    lam_1 = 2 R(phi) int_{alpha-pi/2}^{alpha+pi/2} (cos psi, sin psi) E(k cos psi) dpsi,

with the kernel function ``E(t) = int_0^1 w(r) r (e^{itr} - 1) dr``.  Expanding
``E(k cos psi)`` in its Fourier series (this is the Jacobi-Anger expansion: the
coefficients are the radial Bessel moments ``int w r J_m(kr) dr``) the angular
integral is elementary:

* odd harmonics (the sine part) give ``Im lam_1 = b(k) xi/|xi|`` with
  ``b(k) = 2 pi int_0^1 w(r) r J_1(kr) dr`` -- isotropic, independent of n (Lemma 10,
  reading 14);
* even harmonics ``F(k cos psi) = sum_m a_m(k) cos(2 m psi)`` give
  ``Re lam_1 = 2 R(phi) sum_m a_m C_m(alpha)``,
  ``C_m = (-1)^m [cos((2m+1)a)/(2m+1) - cos((2m-1)a)/(2m-1),
  sin((2m+1)a)/(2m+1) + sin((2m-1)a)/(2m-1)]``.

The coefficients ``a_m`` and ``b`` are computed by the trapezoid rule/FFT in psi,
which is spectrally accurate for the periodic analytic integrand; the number of
harmonics is chosen from ``k`` so that the neglected Bessel moments are below
1e-15.  ``half_disk_symbol_quadrature`` is an independent direct 2D polar Gauss
quadrature of Lemma 9 used to verify the expansion.
"""

from __future__ import annotations

import numpy as np

from .kernels import Kernel, get

_CHUNK = 1 << 15


def _as_kernel(kernel) -> Kernel:
    return kernel if isinstance(kernel, Kernel) else get(kernel)


def n_harmonics(k_max: float) -> int:
    """Number M of even harmonics kept for ``k <= k_max`` (J_{2m}(k) < 1e-16 beyond)."""
    k_max = float(max(k_max, 0.0))
    return int(np.ceil(0.5 * (k_max + 12.0 * k_max ** (1.0 / 3.0) + 14.0)))


def radial_tables(kernel, k, M: int | None = None):
    """Harmonic coefficients of ``E(k cos psi)`` for each radius ``k`` (delta = 1).

    Parameters
    ----------
    kernel : Kernel or str
        Registered kernel (2D normalisation (3.3)).
    k : array_like, shape (nk,)
        Values of ``delta |xi|`` (nonnegative).
    M : int, optional
        Number of even harmonics; default from ``n_harmonics(max(k))``.

    Returns
    -------
    a : ndarray, shape (nk, M + 1)
        ``F(k cos psi) = sum_m a_m cos(2 m psi)``, ``F = Re E``.
    b : ndarray, shape (nk,)
        ``b(k) = int_0^{2pi} cos psi Im E(k cos psi) dpsi = 2 pi int_0^1 w r J_1(kr) dr``.

    Notes
    -----
    ``a_0 = int_0^1 w r (J_0(kr) - 1) dr``, ``a_m = 2 (-1)^m int_0^1 w r J_{2m}(kr) dr``.
    """
    kern = _as_kernel(kernel)
    k = np.asarray(k, float).ravel()
    if M is None:
        M = n_harmonics(k.max(initial=0.0))
    P = 4 * M + 8                                   # multiple of 4
    psi = 2.0 * np.pi * np.arange(P) / P
    c = np.cos(psi)
    # E(k cos psi) from the quarter period: F is even and S odd in t = k cos psi
    q = np.arange(P // 4 + 1)
    Eq = kern.E(k[:, None] * np.cos(2.0 * np.pi * q / P)[None, :])
    j = np.arange(P)
    jq = np.minimum(j % (P // 2), P // 2 - j % (P // 2))   # |cos psi_j| = cos psi_{jq}
    sgn = np.where(c < 0, -1.0, 1.0)
    F = Eq.real[:, jq]
    S = Eq.imag[:, jq] * sgn
    Fh = np.fft.rfft(F, axis=1) / P                 # F = sum_l Fh_l e^{i l psi} (+ c.c.)
    a = 2.0 * Fh.real[:, 0:2 * M + 1:2]
    a[:, 0] *= 0.5
    b = (2.0 * np.pi / P) * (S @ c)
    return a, b


def _re_frame(a, inv, alpha):
    """``sum_m a_m C_m(alpha)`` for table rows ``a[inv]`` (a: (nk, M+1)) and alpha (npairs,).

    With ``z = exp(2 i alpha)``: ``A = e^{i alpha} sum_m s_m z^m/(2m+1)``,
    ``B = e^{-i alpha} sum_m s_m z^m/(2m-1)``, ``s_m = (-1)^m a_m`` (Horner in z);
    then ``C = (Re A - Re B, Im A + Im B)``.
    """
    M = a.shape[1] - 1
    m = np.arange(M + 1)
    s = a * (-1.0) ** m
    ca = np.ascontiguousarray((s / (2 * m + 1)).T)
    cb = np.ascontiguousarray((s / (2 * m - 1)).T)
    z = np.exp(2j * alpha)
    A = ca[M][inv].astype(complex)
    B = cb[M][inv].astype(complex)
    for j in range(M - 1, -1, -1):
        A *= z
        A += ca[j][inv]
        B *= z
        B += cb[j][inv]
    e = np.exp(1j * alpha)
    A *= e
    B /= e
    return A.real - B.real, A.imag + B.imag


def _prepare(xi, delta):
    xi = np.asarray(xi, float)
    if xi.shape[-1] != 2:
        raise ValueError(f"xi must have shape (..., 2), got {xi.shape}")
    if not delta > 0:
        raise ValueError(f"delta must be positive, got {delta}")
    mod = np.hypot(xi[..., 0], xi[..., 1])
    k = delta * mod
    return xi, mod, k


def half_disk_symbol(xi, n_angle, kernel, delta: float):
    """Symbol ``lam^n_delta(xi)`` of the half-disk gradient (thesis (3.2), Lemma 9).

    Parameters
    ----------
    xi : array_like, shape (..., 2)
        Modes (integer vectors on the periodic cell; any real vectors work).
    n_angle : float or array_like broadcastable to ``xi.shape[:-1]``
        Angle of the unit vector ``n = (cos, sin)``.
    kernel : Kernel or str
        Kernel normalised by (3.3).
    delta : float
        Horizon.

    Returns
    -------
    lam : ndarray, shape (..., 2), complex
        ``lam = 2 int_{H_n} w_delta(|s|) s/|s| (exp(i xi.s) - 1) ds``; 0 at ``xi = 0``.

    Notes
    -----
    ``lam_delta(xi) = lam_1(delta xi)/delta``; the real part by the Jacobi-Anger
    expansion, the imaginary part ``b(delta|xi|)/delta xi/|xi|`` (Lemma 10).

    Examples
    --------
    >>> lam = half_disk_symbol([[1.0, 2.0]], 0.0, "constant", 0.01)
    >>> bool(abs(lam[0, 1] - 2j) < 0.1)
    True
    """
    xi, mod, k = _prepare(xi, delta)
    th = np.asarray(n_angle, float)
    shape = np.broadcast_shapes(mod.shape, th.shape)
    th = np.broadcast_to(th, shape).ravel()
    k = np.broadcast_to(k, shape).ravel()
    mod = np.broadcast_to(mod, shape).ravel()
    xf = np.broadcast_to(xi, shape + (2,)).reshape(-1, 2)
    out = np.zeros((k.size, 2), complex)
    nz = mod > 0
    if not nz.any():
        return out.reshape(shape + (2,))
    ku, inv = np.unique(k[nz], return_inverse=True)
    a, b = radial_tables(kernel, ku)
    phi = np.arctan2(xf[nz, 1], xf[nz, 0])
    alpha = th[nz] - phi
    cx = np.empty(alpha.size)
    cy = np.empty(alpha.size)
    for s in range(0, alpha.size, _CHUNK):
        sl = slice(s, s + _CHUNK)
        cx[sl], cy[sl] = _re_frame(a, inv[sl], alpha[sl])
    c, sn = np.cos(phi), np.sin(phi)
    re = 2.0 * np.stack([c * cx - sn * cy, sn * cx + c * cy], axis=-1)
    im = b[inv][:, None] * np.stack([c, sn], axis=-1)
    out[nz] = (re + 1j * im) / delta
    return out.reshape(shape + (2,))


def full_disk_symbol(xi, kernel, delta: float):
    """Symbol of the symmetric full-disk gradient (3.1) with ``omega = w/2``.

    With half the (3.3)-normalised kernel, (3.1) is exact on affine functions and its
    symbol is ``i b(delta|xi|)/delta xi/|xi|`` -- the imaginary part of the half-disk
    symbol.  For nonsingular (and weakly singular) kernels ``b(k) -> 0`` as ``k -> oo``,
    so no uniform lower bound holds (the contrast to Theorem 7).
    """
    xi, mod, k = _prepare(xi, delta)
    out = np.zeros(mod.shape + (2,), complex)
    nz = mod > 0
    if nz.any():
        ku, inv = np.unique(k[nz], return_inverse=True)
        _, b = radial_tables(kernel, ku, M=n_harmonics(ku.max()))
        out[nz] = 1j * (b[inv] / (delta * mod[nz]))[:, None] * xi[nz]
    return out


def star_symbol(xi, kvec, kernel, delta: float):
    """Symbol of the modified gradient ``G^{*,k}`` of (3.8).

    ``i b(delta|xi|)/delta xi/|xi| + (2 pi a_0(delta|xi|)/delta) kvec`` where
    ``2 pi a_0 = int_{|s|<1} w(|s|)(cos(k e.s) - 1) ds <= 0``.
    """
    xi, mod, k = _prepare(xi, delta)
    kvec = np.asarray(kvec, float)
    out = np.zeros(mod.shape + (2,), complex)
    nz = mod > 0
    if nz.any():
        ku, inv = np.unique(k[nz], return_inverse=True)
        a, b = radial_tables(kernel, ku)
        out[nz] = (1j * (b[inv] / (delta * mod[nz]))[:, None] * xi[nz]
                   + (2.0 * np.pi * a[inv, 0] / delta)[:, None] * kvec)
    return out


def local_symbol(xi):
    """Symbol ``i xi`` of the local gradient (the delta -> 0 limit)."""
    return 1j * np.asarray(xi, float)


def half_disk_symbol_quadrature(xi, n_angle, kernel, delta: float, q_r: int = 80,
                                q_theta: int = 80, divergence: bool = False):
    """Direct 2D polar Gauss quadrature of Lemma 9 (reference for tests).

    Radial Gauss rule of the kernel (``Kernel.radial_rule``) times Gauss-Legendre in the angle over
    the half circle ``[theta_n - pi/2, theta_n + pi/2]``.  With ``divergence=True``
    returns the vector ``d`` of the explicit adjoint ``D^n_delta u -> d . u_hat``,
    ``D u(x) = 2 int_H w_delta s/|s| . (u(x) - u(x-s)) ds`` (section 3.1.2).
    """
    from scipy.special import roots_legendre     # here, not at the parse (nlsph.ch3.kernels)

    kern = _as_kernel(kernel)
    xi_in = np.asarray(xi, float)
    xs = xi_in.reshape(-1, 2) * delta
    th = np.broadcast_to(np.asarray(n_angle, float), xi_in.shape[:-1]).ravel()
    r, wr = kern.radial_rule(q_r)
    wr = wr * kern.scale(2)
    x, wx = roots_legendre(q_theta)
    out = np.empty((xs.shape[0], 2), complex)
    for i, (kx, ky) in enumerate(xs):
        theta = th[i] + 0.5 * np.pi * x
        e = np.stack([np.cos(theta), np.sin(theta)])                 # (2, q_theta)
        phase = r[:, None] * (kx * e[0] + ky * e[1])[None, :]      # xi.s, s = r e_theta
        g = (1.0 - np.exp(-1j * phase)) if divergence else (np.exp(1j * phase) - 1.0)
        w2 = (wr[:, None] * (0.5 * np.pi * wx)[None, :]) * g
        out[i] = 2.0 * (w2.sum(axis=0) @ e.T)
    return out.reshape(xi_in.shape) / delta


def b_closed_form(kernel_name: str, k):
    """Closed forms of ``b(k) = 2 pi int_0^1 w r J_1(kr) dr`` (test reference, reading 14).

    constant: ``(3 pi/k)(J_1 H_0 - J_0 H_1)``; linear: ``24[(pi/2k)(J_1H_0 - J_0H_1) - J_2/k]``;
    frac1: ``4(1 - J_0(k))/k``; frac1.5: the 1F2 series ``3 sum_j (-1)^j (k/2)^{2j+1}/(j!(j+1)!(2j+3/2))``.
    """
    from math import factorial

    from scipy.special import j0, j1, jv, struve

    k = np.asarray(k, float)
    if kernel_name == "constant":
        return 3 * np.pi / k * (j1(k) * struve(0, k) - j0(k) * struve(1, k))
    if kernel_name == "linear":
        return 24 * (np.pi / (2 * k) * (j1(k) * struve(0, k) - j0(k) * struve(1, k)) - jv(2, k) / k)
    if kernel_name == "frac1":
        return 4 * (1 - j0(k)) / k
    if kernel_name == "frac1.5":
        out = np.zeros_like(k)
        for j in range(60):
            out += (-1) ** j * (k / 2) ** (2 * j + 1) / (factorial(j) * factorial(j + 1) * (2 * j + 1.5))
        return 3 * out
    raise ValueError(f"no closed form for kernel {kernel_name!r}")


def re_parallel_closed_form(kernel_name: str, k):
    """Closed form of ``n . Re lam_1`` for ``xi = k n`` (Struve functions, reading 14).

    ``n . Re lam_1 = -2 pi int_0^1 w r H_1(kr) dr``: constant ``-(6/k^2)(k^2/pi - k H_0 + int_0^k H_0)``;
    linear ``-24[(1/k^2)(k^2/pi - k H_0 + int_0^k H_0) - H_2(k)/k]``; frac1 ``-4(2/pi - H_0(k)/k)``.
    """
    from scipy.special import itstruve0, struve

    k = np.asarray(k, float)
    tH1 = k**2 / np.pi - k * struve(0, k) + itstruve0(k)          # int_0^k t H_1(t) dt
    if kernel_name == "constant":
        return -6.0 / k**2 * tH1
    if kernel_name == "linear":
        return -24.0 * (tH1 / k**2 - struve(2, k) / k)
    if kernel_name == "frac1":
        return -4.0 * (2.0 / np.pi - struve(0, k) / k)
    raise ValueError(f"no closed form for kernel {kernel_name!r}")
