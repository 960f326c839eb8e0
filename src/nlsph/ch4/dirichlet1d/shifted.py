"""The 1D nonlocal Dirichlet operators of section 4.1 on nodes near the boundary.

Nodes x_i = eps h + i h', i = 0..n-1, with h' = (1 - 2 eps h)/(n - 1): the first and
last node sit at distance eps h from the boundary.  Collocation of
N u(x) = A(x) u(x) - int_Omega K(x, y) u(y) dy (coefficients of
``operators.method_coefficients``, evaluated at the actual nodes) with u replaced
by its piecewise-linear interpolant through the nodes and the Dirichlet values
u(0) = u(1) = 0; every cell integral of K (polynomial in |x - y| on each side of
x_i, cut at |x - y| = delta) times a hat function is exact (Gauss-Legendre).
NumPy in, NumPy out.
"""

from __future__ import annotations

import numpy as np

from .kernels import Kernel
from .operators import BETA_MAX, method_coefficients

_T, _W = np.polynomial.legendre.leggauss(8)


def nodes(n: int, eps: float, h: float) -> np.ndarray:
    """n nodes from eps h to 1 - eps h, uniformly spaced."""
    return np.linspace(eps * h, 1.0 - eps * h, n)


def matrix(method: str, kernel: Kernel, delta: float, x: np.ndarray, beta_max: float = BETA_MAX):
    """Dense collocation matrix M (n x n) of one method at the nodes ``x`` (homogeneous Dirichlet data)."""
    n = x.size
    A, kappa = method_coefficients(method, x, delta, kernel, beta_max)
    ends = np.concatenate([[0.0], x, [1.0]])          # cell k = [ends[k], ends[k+1]], nodes k-1 and k
    a, b = ends[:-1], ends[1:]
    M = np.diag(np.asarray(A, float))
    P = kappa.shape[1]
    for i in range(n):
        xi = x[i]
        for lo_c, hi_c in ((np.maximum(a, xi - delta), np.minimum(b, xi)),
                           (np.maximum(a, xi), np.minimum(b, xi + delta))):
            ok = hi_c > lo_c
            if not ok.any():
                continue
            k = np.flatnonzero(ok)
            mid, half = 0.5 * (lo_c[k] + hi_c[k]), 0.5 * (hi_c[k] - lo_c[k])
            y = mid[:, None] + half[:, None] * _T                # (cells, gauss)
            z = np.abs(y - xi) / delta
            K = sum(kappa[i, p] * z ** p for p in range(P)) / delta ** 3
            wq = half[:, None] * _W * K
            width = (b[k] - a[k])[:, None]
            right = (y - a[k][:, None]) / width                 # hat of node k (right end of cell k)
            left = 1.0 - right                                  # hat of node k - 1
            cl, cr = (wq * left).sum(1), (wq * right).sum(1)
            mk = (k >= 1) & (k <= n)
            np.subtract.at(M[i], k[mk] - 1, cl[mk])
            mk = k < n
            np.subtract.at(M[i], k[mk], cr[mk])
    return M
