"""Per-mode solvers of the 3D nonlocal vector calculus (thesis Theorems 9 and 10).

Symbols (``nlsph.ch3.symbols3d``) on an array of modes, shape ``(..., 3)`` complex:
``G^n u -> lam u_hat`` (scalar u), ``C^n v -> lam x v_hat``, ``D^n v -> -lam^H v_hat``,
``-L^n -> |lam|^2``; for the direction -n, ``lam^{-n} = -conj(lam^n)``, so
``C^{-n} v -> -conj(lam) x v_hat`` and ``D^{-n} v -> lam^T v_hat``.  The local problems are
the same calls with ``lam = i xi``.  Modes with ``lam = 0`` (the zero mode) give zero.

Two identities make the solutions exact per mode: ``lam x (lam p) = 0`` and
``lam . (lam x v) = 0`` (so ``C G = 0`` and ``D C^{-n} = 0``: the determinant of
``lam, lam, v`` vanishes for complex vectors too), and the complex Lagrange identity
``|lam^H u|^2 + |lam x u|^2 = |lam|^2 |u|^2`` (Binet-Cauchy with ``conj``).
"""

from __future__ import annotations

import numpy as np


def abs2(lam):
    """``|lam|^2`` per mode."""
    return np.sum(np.abs(lam) ** 2, axis=-1)


def _safe_inv(x):
    return np.divide(1.0, x, out=np.zeros_like(x), where=x > 0)


def curl(lam, v_hat):
    """Nonlocal curl ``C v -> lam x v`` (``lam = lam^n`` for C^n; pass ``-conj(lam)`` for C^{-n})."""
    return np.cross(lam, v_hat)


def divergence(lam, v_hat):
    """Nonlocal divergence ``D^n v -> -lam^H v`` (Lemma 9)."""
    return -np.sum(lam.conj() * v_hat, axis=-1)


def gauge(lam, v_hat):
    """``D^{-n} v -> lam^T v`` (the gauge condition of Theorem 9, compatibility of Theorem 10)."""
    return np.sum(lam * v_hat, axis=-1)


def helmholtz(lam, u_hat):
    """Potentials of Theorem 9: ``u = G^n p + C^{-n} v`` with ``D^{-n} v = 0``.

    ``p = conj(lam).u/|lam|^2`` (the printed ``-lam^{-n T} u/|lam|^2``) and
    ``v = lam x u/|lam|^2``; then ``lam p - conj(lam) x v = u`` by
    ``a x (b x c) = b (a.c) - c (a.b)``.

    Returns
    -------
    p_hat : ndarray, shape (...)
    v_hat : ndarray, shape (..., 3)
    grad_part, curl_part : ndarray, shape (..., 3)
        ``G^n p`` and ``C^{-n} v``; their sum reconstructs ``u_hat``.
    """
    inv = _safe_inv(abs2(lam))
    p = inv * np.sum(lam.conj() * u_hat, axis=-1)
    v = inv[..., None] * np.cross(lam, u_hat)
    return p, v, lam * p[..., None], np.cross(-lam.conj(), v)


def compatible(lam, g_hat):
    """Project ``g`` onto ``D^{-n} g = 0``: ``g - conj(lam) (lam^T g)/|lam|^2`` (data of Theorem 10)."""
    inv = _safe_inv(abs2(lam))
    return g_hat - lam.conj() * (inv * np.sum(lam * g_hat, axis=-1))[..., None]


def div_curl(lam, f_hat, g_hat):
    """Solve the nonlocal div-curl system (3.17): ``D^n u = f``, ``C^n u = g`` (``D^{-n} g = 0``).

    ``u = -(f lam + conj(lam) x g)/|lam|^2``: ``-lam^H u = f`` since ``conj(lam).(conj(lam) x g) = 0``,
    and ``lam x u = g`` since ``lam x (conj(lam) x g) = conj(lam)(lam.g) - g |lam|^2``.
    """
    inv = _safe_inv(abs2(lam))
    return -inv[..., None] * (f_hat[..., None] * lam + np.cross(lam.conj(), g_hat))


def gradient_norm2(lam, u_hat):
    """``||G^n u||^2/(2 pi)^3 = sum |lam|^2 |u_hat|^2`` (Frobenius norm of ``lam u_hat^T``) per mode."""
    return abs2(lam) * np.sum(np.abs(u_hat) ** 2, axis=-1) if u_hat.ndim == lam.ndim else abs2(lam) * np.abs(u_hat) ** 2
