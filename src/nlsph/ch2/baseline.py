"""Baseline a user would write for chapter 2: the same schemes as plain vectorized NumPy.

One forward-Euler step is a handful of (n, L) arrays: neighbour offsets k = 1..L
(L the largest neighbour count of the step), distances, weights from the same
cell integrals, masked sums.  Same inputs and outputs as ``schemes.simulate``;
the answers agree with it to rounding (about 1e-13 relative after a run).

A neighbour at distance d counts as inside when d <= R (1 + TIE), as in the compiled
code: on the uniform start of the delta = 4h path the fourth neighbour ties R exactly,
and ``np.arctan2`` and ``schemes.atan2`` differ by one ulp at some positions, which
with a bare d <= R changed the neighbour counts and the answers at the 1e-5 level.
"""

from __future__ import annotations

import math

import numpy as np

from .schemes import cutoff

TWO_PI = 2.0 * math.pi


def _rho(s):
    # cubic B-spline profile, as schemes._rho
    return np.where(s <= 1.0, (2.0 / 3.0) * (1.0 - 1.5 * s * s + 0.75 * s * s * s),
                    np.where(s <= 2.0, (2.0 - np.minimum(s, 2.0)) ** 3 / 6.0, 0.0))


def _rho_int(s):
    t = 2.0 - np.minimum(s, 2.0)
    return np.where(s <= 1.0, (2.0 / 3.0) * (s - 0.5 * s**3 + 0.1875 * s**4),
                    np.where(s <= 2.0, 0.6875 * (2.0 / 3.0) + (1.0 - t**4) / 24.0, 0.5))


def _moment_cdf(a, R, code):
    # P(a) = int_0^min(a,R) r eta(r) dr (Model I)
    a = np.minimum(a, R)
    if code == 0:
        return a / R
    s = a / (0.5 * R)
    return -2.0 * s * _rho(s) + 2.0 * _rho_int(s)


def _antisym_cdf(a, R):
    # F(a) = int_0^min(a,R) w (Model II)
    d = 0.5 * R
    return (2.0 / 3.0 - _rho(np.minimum(a, R) / d)) / d


def _source(c, sn, t, coef, side):
    # f_j = Re sum_k C_k(t) z_j^k, z_j = exp(i x_j)
    K = (coef.shape[1] - 1) // 2
    et = np.array([np.exp(-1j * t), 1.0, np.exp(1j * t)])
    C = coef @ et                                                   # (sides, 2K+1)
    Cj = C[side]                                                    # (n, 2K+1)
    f = Cj[:, K].real.copy()
    if K:
        zk = np.cumprod(np.repeat((c + 1j * sn)[:, None], K, axis=1), axis=1)
        f += ((Cj[:, K + 1:] * zk).real + (Cj[:, K - 1::-1] * zk.conj()).real).sum(axis=1)
    return f


def _counts(xe, n, direction, R):
    # neighbours i = j + direction k with |x_i - x_j| <= R (1 + TIE): max(count, 1), at most n - 1,
    # by the comparison the compiled schemes make (searchsorted only bounds the block)
    xj = xe[n:2 * n]
    jm = np.arange(n, 2 * n)
    if direction > 0:
        est = np.searchsorted(xe, xj + R, side="right") - jm - 1
    else:
        est = jm - np.searchsorted(xe, xj - R, side="left")
    kmax = int(min(n - 1, max(1, est.max() + 2)))
    k = np.arange(1, kmax + 1)[None, :]
    d = direction * (xe[jm[:, None] + direction * k] - xj[:, None])
    return np.maximum((d <= cutoff(R)).sum(axis=1), 1)


def simulate_numpy(x0, u0, n_steps, dt, model, scheme, R, code, mu, coef, fields):
    """NumPy twin of :func:`nlsph.ch2.schemes.simulate` (Model I (2.10)/(2.12), Model II (2.21)/(2.23)).

    Parameters
    ----------
    x0, u0 : ndarray, shape (n,)
        Ordered initial positions in [0, 2 pi) and data.
    n_steps : int
        Forward-Euler steps of size ``dt``.
    model, scheme : int
        1 or 2 each, as in ``schemes.simulate``.
    R : float
        Support radius delta (Model I) or delta_bar (Model II).
    code : int
        Kernel code (``kernels.get_kernel(name).code``).
    mu : float
        Viscosity constant of Model II.
    coef : ndarray, shape (sides, 2K+1, 3)
        Source coefficients (``sources.coefficients``).
    fields : ndarray, shape (3,)
        (c0, c2, b1): c = c0 + c2 cos 2x, b = b1 sin x.

    Returns
    -------
    x : ndarray, shape (n,)
        Positions at t = n_steps dt.
    u : ndarray, shape (n,)
        U at t = n_steps dt.
    interactions : int
        Particle-neighbour interactions summed over the steps.

    Notes
    -----
    Model I: W^L_{k,j} d_k = P(d_k) - P(d_{k-1}), P(d_L) = 1 (thesis eq. 2.5).
    Model II: W_{j,j+sk} = s (F(d_k) - F(d_{k-1})), F(d_K) = F(delta_bar) (section 2.2.2).
    The neighbour sums are over a rectangular (n, L) block with masked entries.

    Examples
    --------
    >>> import numpy as np
    >>> x0 = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    >>> x, u, count = simulate_numpy(x0, np.cos(x0), 10, 1e-3, 1, 1, 0.3, 0,
    ...                              4 / 3, np.zeros((2, 3, 3), complex), np.array([0.0, 1 / 3, 1.0]))
    """
    c0, c2, b1 = (float(v) for v in fields)
    x0 = np.asarray(x0, float)
    n = x0.size
    s0, h0 = np.sin(0.5 * x0), np.cos(0.5 * x0)
    u = np.asarray(u0, float).copy()
    count = 0
    jm = np.arange(n, 2 * n)
    for step in range(n_steps):
        t = step * dt
        eb = math.exp(b1 * t)
        x = 2.0 * np.arctan2(s0 * eb, h0)
        hs, hc = s0 * eb, h0.copy()
        rinv = 1.0 / np.sqrt(hs * hs + hc * hc)
        hs, hc = hs * rinv, hc * rinv
        c, sn = hc * hc - hs * hs, 2.0 * hs * hc
        chat = c0 + c2 * (2.0 * c * c - 1.0) - b1 * sn
        side = np.where((model == 2) | (chat > 0.0), 0, 1)
        f = _source(c, sn, t, coef, side)
        xe = np.concatenate([x - TWO_PI, x, x + TWO_PI])
        ue = np.tile(u, 3)
        if model == 1:
            s = np.where(side == 0, 1, -1)
            L = np.where(s > 0, _counts(xe, n, -1, R), _counts(xe, n, 1, R))  # s = +1: left
            k = np.arange(1, L.max() + 1)[None, :]
            valid = k <= L[:, None]
            i = np.where(valid, jm[:, None] - s[:, None] * k, jm[:, None])
            d = np.where(valid, s[:, None] * (xe[jm][:, None] - xe[i]), 1.0)
            P = np.where(k < L[:, None], _moment_cdf(d, R, code), 1.0)
            Pprev = np.concatenate([np.zeros((n, 1)), P[:, :-1]], axis=1)
            W = np.where(valid, (P - Pprev) / d, 0.0)
            be, che = np.tile(b1 * sn, 3), np.tile(chat, 3)
            flux = che[jm][:, None] * u[:, None] - che[i] * ue[i]
            if scheme == 2:
                flux = (b1 * sn[:, None] - be[i]) * u[:, None] + flux
            acc = s * (flux * W).sum(axis=1)
            if scheme == 1:
                acc += b1 * c * u                                # b'(x_j) u_j
            count += int(L.sum())
            u = u - dt * acc + dt * f
        else:
            sgn = np.repeat([-1.0, 1.0, -1.0], n)                 # half angle of x -+ 2 pi
            hce, hse = np.tile(hc, 3) * sgn, np.tile(hs, 3) * sgn
            FR = _antisym_cdf(R, R)
            A = np.zeros(n)
            B = np.zeros(n)
            D = np.zeros(n)
            Nj = np.zeros(n)
            reach = np.zeros(n)
            for sd in (1, -1):
                K = _counts(xe, n, sd, R)
                k = np.arange(1, K.max() + 1)[None, :]
                valid = k <= K[:, None]
                i = np.where(valid, jm[:, None] + sd * k, jm[:, None])
                dx = xe[i] - x[:, None]
                F = np.where(k < K[:, None], _antisym_cdf(np.where(valid, sd * dx, R), R), FR)
                Fprev = np.concatenate([np.zeros((n, 1)), F[:, :-1]], axis=1)
                W = np.where(valid, sd * (F - Fprev), 0.0)
                dx = np.where(valid, dx, 1.0)
                sm = hs[:, None] * hce[i] + hc[:, None] * hse[i]    # sin of the midpoint
                bm = b1 * sm
                chm = c0 + c2 * (1.0 - 2.0 * sm * sm) - bm
                A += (chm * (u[:, None] + ue[i]) * W).sum(axis=1)
                B += (bm * W).sum(axis=1)
                D += ((ue[i] - u[:, None]) / dx * W).sum(axis=1)
                Nj += (dx * W).sum(axis=1)
                count += int(K.sum())
                reach = np.maximum(reach, sd * (xe[jm + sd * K] - x))
            visc = mu * np.maximum(R, reach)
            if scheme == 1:
                op = b1 * c * u + (A - visc * D) / Nj
            else:
                op = 2.0 * B / Nj * u + (A - visc * D) / Nj
            u = u - dt * op + dt * f
    x = 2.0 * np.arctan2(s0 * math.exp(b1 * n_steps * dt), h0)
    return x, u, count
