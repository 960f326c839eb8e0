"""Generic per-mode solvers on symbols (thesis (3.11)-(3.12), Propositions 2, 5-6, Theorem 8).

Every solver takes the symbol ``lam`` of a gradient on an array of modes, shape
``(..., 2)`` complex, and Fourier coefficients of the data, and returns Fourier
coefficients.  The local problems are the same calls with ``lam = i xi``.  Modes with
``lam = 0`` (the zero mode) are set to zero (zero-mean data, reading 19).

Conventions: ``G u -> lam u_hat`` (scalar u), ``D v -> -lam^H v_hat``,
``-L -> |lam|^2``, ``G^{-n} -> -conj(lam^n)``.
"""

from __future__ import annotations

import numpy as np

J = np.array([[0.0, -1.0], [1.0, 0.0]])           # rotation by pi/2 in Theorem 8


def _abs2(lam):
    return np.sum(np.abs(lam) ** 2, axis=-1)


def _safe_inv(x):
    return np.divide(1.0, x, out=np.zeros_like(x), where=x > 0)


def leray(lam):
    """Nonlocal Leray projector ``P = I - lam lam^H/|lam|^2`` (proof of Proposition 2), shape (..., 2, 2)."""
    a = _safe_inv(_abs2(lam))
    eye = np.broadcast_to(np.eye(2), lam.shape[:-1] + (2, 2))
    return eye - a[..., None, None] * lam[..., :, None] * lam.conj()[..., None, :]


def stokes_steady(lam, f_hat):
    """Solve (3.11): ``|lam|^2 u + lam p = f``, ``lam^H u = 0`` (reading 15).

    Parameters
    ----------
    lam : ndarray, shape (..., 2), complex
        Gradient symbol on the modes.
    f_hat : ndarray, shape (..., 2), complex
        Fourier coefficients of the force.

    Returns
    -------
    u_hat : ndarray, shape (..., 2)
        ``(I - lam lam^H/|lam|^2) f/|lam|^2``.
    p_hat : ndarray, shape (...)
        ``lam^H f/|lam|^2``.
    """
    inv = _safe_inv(_abs2(lam))
    lf = np.sum(lam.conj() * f_hat, axis=-1)
    p = inv * lf
    u = inv[..., None] * (f_hat - inv[..., None] * lam * lf[..., None])
    return u, p


def stokes_matrix(lam):
    """The 3x3 matrix ``A^n_delta`` of (3.11), shape (..., 3, 3) (used to verify ``stokes_steady``)."""
    a2 = _abs2(lam)
    A = np.zeros(lam.shape[:-1] + (3, 3), complex)
    A[..., 0, 0] = a2
    A[..., 1, 1] = a2
    A[..., :2, 2] = lam
    A[..., 2, :2] = lam.conj()
    return A


def stokes_unsteady_l2(lam, lam0, u0_hat, f_hat, T: float):
    """``int_0^T |u_delta(t) - u_0(t)|^2 dt`` and ``int_0^T |u_0|^2 dt`` per mode, exactly.

    Duhamel (proof of Propositions 2-3) with time-independent ``f`` and nonlocal
    initial data ``P_delta u0``: ``u(t) = P f/a + exp(-a t)(P u0 - P f/a)``,
    ``a = |lam|^2``.  Both solutions are ``C0 + C1 exp(-a1 t) + C2 exp(-a2 t)``, and
    ``int_0^T exp(-s t) dt`` is evaluated in closed form.
    """
    def parts(lm, proj_init):
        a = _abs2(lm)
        P = leray(lm)
        Pf = np.einsum("...ij,...j->...i", P, f_hat) * _safe_inv(a)[..., None]
        v0 = np.einsum("...ij,...j->...i", P, u0_hat) if proj_init else u0_hat
        return Pf, v0 - Pf, a

    c0d, c1d, ad = parts(lam, True)
    c0l, c1l, al = parts(lam0, False)

    def eint(s):
        s = np.asarray(s, float)
        return np.where(s > 0, -np.expm1(-s * T) / np.where(s > 0, s, 1.0), T)

    def dot(x, y):
        return np.real(np.sum(x.conj() * y, axis=-1))

    C = [c0d - c0l, c1d, -c1l]
    S = [np.zeros_like(ad), ad, al]
    err = sum(dot(C[i], C[j]) * eint(S[i] + S[j]) for i in range(3) for j in range(3))
    Cl = [c0l, c1l]
    Sl = [np.zeros_like(al), al]
    ref = sum(dot(Cl[i], Cl[j]) * eint(Sl[i] + Sl[j]) for i in range(2) for j in range(2))
    return err, ref


def navier_matrix(lam, mu: float, lame_lambda: float):
    """Navier symbol (3.21): ``mu |lam|^2 I + (lame_lambda + mu) lam lam^H`` (reading 16)."""
    eye = np.broadcast_to(np.eye(2), lam.shape[:-1] + (2, 2))
    return (mu * _abs2(lam))[..., None, None] * eye + (lame_lambda + mu) * (
        lam[..., :, None] * lam.conj()[..., None, :])


def navier_steady(lam, f_hat, mu: float, lame_lambda: float):
    """Solve ``M_delta u = f`` (3.22) per mode; zero at modes where ``lam = 0``."""
    M = navier_matrix(lam, mu, lame_lambda)
    nz = _abs2(lam) > 0
    u = np.zeros_like(f_hat)
    u[nz] = np.linalg.solve(M[nz], f_hat[nz][..., None])[..., 0]
    return u


def hermitian_energy(M, v):
    """``v^H M v`` per mode (real)."""
    return np.real(np.einsum("...i,...ij,...j->...", v.conj(), M, v))


def wave_solution(M, g_hat, h_hat, f_hat, t):
    """Solution of ``u_tt + M u = f`` (3.23)-(3.24) with constant ``f`` (reading 17).

    ``u(t) = cos(sqrt(M) t) g + sin(sqrt(M) t)/sqrt(M) h + (I - cos(sqrt(M) t)) M^{-1} f``
    by the eigen-decomposition of the Hermitian positive definite ``M`` per mode.

    Parameters
    ----------
    M : ndarray, shape (nm, 2, 2)
    g_hat, h_hat, f_hat : ndarray, shape (nm, 2)
    t : ndarray, shape (nt,)

    Returns
    -------
    u, u_t : ndarray, shape (nt, nm, 2)
    """
    ev, V = np.linalg.eigh(M)
    om = np.sqrt(ev)                                         # (nm, 2)
    Vh = np.conj(np.swapaxes(V, -1, -2))
    g = np.einsum("mij,mj->mi", Vh, g_hat)
    h = np.einsum("mij,mj->mi", Vh, h_hat)
    f = np.einsum("mij,mj->mi", Vh, f_hat) / ev
    wt = om[None] * np.asarray(t, float)[:, None, None]    # (nt, nm, 2)
    c, s = np.cos(wt), np.sin(wt)
    y = c * (g - f)[None] + s * (h / om)[None] + f[None]
    yt = -om[None] * s * (g - f)[None] + c * h[None]
    return np.einsum("mij,tmj->tmi", V, y), np.einsum("mij,tmj->tmi", V, yt)


def helmholtz(lam, u_hat):
    """Potentials of Theorem 8: ``u = G^n p + J G^{-n} q`` (reading 18).

    With ``m = lam^{-n} = -conj(lam)`` the 2x2 system ``[lam, J m] [p; q] = u`` has
    determinant ``-|lam|^2``, so ``p = -m.u/|lam|^2`` (the printed formula) and
    ``q = -(lam_1 u_2 - lam_2 u_1)/|lam|^2``.

    Returns
    -------
    p_hat, q_hat : ndarray, shape (...)
    grad_part, rot_part : ndarray, shape (..., 2)
        ``lam p`` and ``J m q``; their sum reconstructs ``u_hat``.
    """
    inv = _safe_inv(_abs2(lam))
    m = -lam.conj()
    p = -inv * np.sum(m * u_hat, axis=-1)
    q = -inv * (lam[..., 0] * u_hat[..., 1] - lam[..., 1] * u_hat[..., 0])
    grad = lam * p[..., None]
    rot = np.einsum("ij,...j->...i", J, m) * q[..., None]
    return p, q, grad, rot


def divergence(lam, v_hat):
    """Nonlocal divergence ``D v -> -lam^H v`` (Lemma 9)."""
    return -np.sum(lam.conj() * v_hat, axis=-1)
