"""Periodic fields on (-pi, pi)^3 as Fourier coefficients (the 3D setting of Theorems 9-10).

``u(x) = sum_xi u_hat(xi) exp(i xi.x)`` over ``xi in Z^3``; ``||u||_2^2 = (2 pi)^3 sum
|u_hat|^2`` (Parseval), so relative L2 errors are ratios of coefficient sums
(``nlsph.ch3.fields.l2sq``).  Coefficients come from samples on an N x N x N grid by the
FFT, exact for trigonometric polynomials of degree < N/2: the test fields here are such
polynomials, so every per-mode result is the continuum one (no discretisation error).
"""

from __future__ import annotations

import numpy as np

from .fields import clean


def modes(N: int) -> np.ndarray:
    """Integer modes of an N^3 grid in FFT order, shape (N, N, N, 3)."""
    k = np.fft.fftfreq(N, 1.0 / N)
    return np.stack(np.meshgrid(k, k, k, indexing="ij"), axis=-1)


def grid(N: int):
    """Grid points x1, x2, x3 (indexing ij) of the cell (-pi, pi)^3."""
    x = -np.pi + 2.0 * np.pi * np.arange(N) / N
    return np.meshgrid(x, x, x, indexing="ij")


def coefficients(values) -> np.ndarray:
    """Fourier coefficients of samples on ``grid(N)`` (last three axes (N, N, N)).

    The shift of the grid to -pi is folded into the phase, so that
    ``u(x) = sum u_hat exp(i xi.x)`` holds at the grid points.
    """
    values = np.asarray(values)
    N = values.shape[-1]
    xi = modes(N)
    c = np.fft.fftn(values, axes=(-3, -2, -1)) / N**3
    return c * np.exp(1j * np.pi * xi.sum(axis=-1))


def vector_coefficients(components) -> np.ndarray:
    """Coefficients of a vector field given as sampled components, shape (N, N, N, 3)."""
    return np.stack([coefficients(c) for c in components], axis=-1)


def fixed_field(N: int) -> np.ndarray:
    """The fixed 3D test field (wave numbers <= 3, so N >= 8 represents it exactly)::

        u = (sin(x1 + 2 x2) + cos(x2 - x3),
             cos(3 x1 - x3) + sin(2 x2 + x3),
             sin(x1 - x2 + 2 x3) + cos(x3)).

    It has both a gradient and a curl part; its mode (0, 0, 1) is parallel to n = e3.
    """
    if N < 8:
        raise ValueError(f"N must be at least 8 for the fixed 3D field (wave number 3), got {N}")
    x1, x2, x3 = grid(N)
    return clean(vector_coefficients([np.sin(x1 + 2 * x2) + np.cos(x2 - x3),
                                      np.cos(3 * x1 - x3) + np.sin(2 * x2 + x3),
                                      np.sin(x1 - x2 + 2 * x3) + np.cos(x3)]))


def random_field(N: int, seed: int, decay: float = 0.5) -> np.ndarray:
    """Real random zero-mean vector field with ``|u_hat| ~ exp(-decay |xi|)``, shape (N, N, N, 3).

    A trigonometric polynomial by construction (the Nyquist planes are zeroed, which
    keeps it real), so results on it are exact per mode.
    """
    rng = np.random.default_rng(seed)
    c = vector_coefficients(rng.standard_normal((3, N, N, N)))
    xi = modes(N)
    c *= np.exp(-decay * np.linalg.norm(xi, axis=-1))[..., None]
    c[0, 0, 0] = 0.0
    c[N // 2] = 0.0
    c[:, N // 2] = 0.0
    c[:, :, N // 2] = 0.0
    return c


def normalised_directions(cfg) -> np.ndarray:
    """Unit vectors n from the list ``n`` of an experiment block, shape (n_count, 3)."""
    n = np.asarray(cfg["n"], float).reshape(-1, 3)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)
