"""Periodic fields on (-pi, pi)^2 as Fourier coefficients (reading 19).

``u(x) = sum_xi u_hat(xi) exp(i xi.x)``; ``||u||_2^2 = (2 pi)^2 sum |u_hat|^2`` (Parseval),
so relative L2 errors are ratios of coefficient sums.  Coefficients come from
samples on an N x N grid by the FFT (exact for trigonometric polynomials of degree < N/2).
"""

from __future__ import annotations

import numpy as np


def modes(N: int) -> np.ndarray:
    """Integer modes of an N x N grid in FFT order, shape (N, N, 2)."""
    k = np.fft.fftfreq(N, 1.0 / N)
    k1, k2 = np.meshgrid(k, k, indexing="ij")
    return np.stack([k1, k2], axis=-1)


def grid(N: int):
    """Grid points x1, x2 (indexing ij) of the cell (-pi, pi)^2."""
    x = -np.pi + 2.0 * np.pi * np.arange(N) / N
    return np.meshgrid(x, x, indexing="ij")


def coefficients(values) -> np.ndarray:
    """Fourier coefficients of samples on the grid of ``grid(N)``, last two axes (N, N).

    The shift of the grid to -pi is folded into the phase, so that
    ``u(x) = sum u_hat exp(i xi.x)`` holds at the grid points.
    """
    values = np.asarray(values)
    N = values.shape[-1]
    xi = modes(N)
    c = np.fft.fft2(values, axes=(-2, -1)) / N**2
    return c * np.exp(1j * np.pi * (xi[..., 0] + xi[..., 1]))


def vector_coefficients(components) -> np.ndarray:
    """Coefficients of a vector field given as a list of sampled components, shape (N, N, 2)."""
    return np.stack([coefficients(c) for c in components], axis=-1)


def l2sq(u_hat) -> float:
    """Squared L2 norm divided by (2 pi)^2: ``sum |u_hat|^2`` over all modes and components."""
    return float(np.sum(np.abs(u_hat) ** 2))


def fixed_force(N: int) -> np.ndarray:
    """The fixed field: f = (sin(x1 + 2 x2), cos(3 x1 - x2)), coefficients (N, N, 2)."""
    x1, x2 = grid(N)
    return clean(vector_coefficients([np.sin(x1 + 2 * x2), np.cos(3 * x1 - x2)]))


def clean(c, tol: float = 1e-13) -> np.ndarray:
    """Set FFT rounding (coefficients below tol * max) of a trigonometric polynomial to zero."""
    c = np.array(c)
    c[np.abs(c) < tol * np.abs(c).max()] = 0.0
    return c


def n_angles(cfg) -> np.ndarray:
    """Angles of n in radians from ``n_angle_over_pi`` of an experiment block."""
    return np.pi * np.asarray(cfg["n_angle_over_pi"], float)
