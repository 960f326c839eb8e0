"""Interaction kernels of chapter 2, registered by name.

Every kernel is parameterised by its support radius ``R``: R = delta for the
singular kernel, R = delta_bar = 2*delta for the B-spline kernels (reading 4).

Model I (upwind) kernels are one-sided profiles eta(r), r in (0, R), with the
moment condition int_0^R r eta(r) dr = 1 (thesis eq. 2.4).  Model II kernels are
antisymmetric w(z) on (-R, R), w >= 0 for z > 0, with int z w(z) dz = 1 (eq. 2.14).

Each kernel supplies
- ``code``: the integer used by the compiled schemes (``schemes.py``) to select
  the exact cell integrals (``moment_cdf`` for Model I, ``cdf`` for Model II);
- ``profile(r, R)``: the kernel itself, for quadrature and tests;
- ``breaks``: breakpoints of the polynomial pieces in units of R, so that
  Gauss-Legendre per piece is exact to rounding on smooth integrands.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

# cubic B-spline rho on [0, 2] (reading 4); rho itself lives in schemes.py (compiled)
def drho(s):
    """rho'(s) for s >= 0 of the cubic B-spline (thesis section 2.3.2)."""
    s = np.asarray(s, float)
    inner = (2.0 / 3.0) * (-3.0 * s + 2.25 * s**2)
    outer = -0.5 * (2.0 - np.minimum(s, 2.0)) ** 2
    return np.where(s <= 1.0, inner, np.where(s <= 2.0, outer, 0.0))


@dataclass(frozen=True)
class Kernel:
    """A chapter-2 interaction kernel (see module docstring)."""

    name: str
    model: str              # "I" (one-sided eta) or "II" (antisymmetric w)
    code: int               # selector for the compiled cell integrals
    profile: Callable       # eta(r, R) for r > 0  or  w(z, R) for z > 0
    breaks: tuple           # polynomial pieces on (0, 1] in units of R
    singular: bool = False  # r*eta(r) is integrable but eta is not


def _eta_singular(r, R):
    r = np.asarray(r, float)
    return np.where((r > 0) & (r < R), 1.0 / (R * np.where(r > 0, r, 1.0)), 0.0)


def _eta_bspline_onesided(r, R):
    # -2 d/dr (rho(r/delta)/delta), delta = R/2 (thesis section 2.3.3)
    d = R / 2.0
    return -2.0 / d**2 * drho(np.asarray(r, float) / d)


def _w_bspline(z, R):
    # w^delta(z) = -(1/delta^2) rho'(z/delta) for z > 0, delta = R/2 (section 2.3.2)
    d = R / 2.0
    return -1.0 / d**2 * drho(np.asarray(z, float) / d)


KERNELS: dict[str, Kernel] = {
    k.name: k
    for k in (
        Kernel("singular", "I", 0, _eta_singular, (1.0,), singular=True),
        Kernel("bspline_onesided", "I", 1, _eta_bspline_onesided, (0.5, 1.0)),
        Kernel("bspline", "II", 2, _w_bspline, (0.5, 1.0)),
    )
}


def get_kernel(name: str) -> Kernel:
    """Kernel by registry name, with a clear error for unknown names."""
    try:
        return KERNELS[name]
    except KeyError:
        raise ValueError(f"unknown kernel {name!r}; known: {sorted(KERNELS)}") from None


_GL_X, _GL_W = np.polynomial.legendre.leggauss(40)


def piecewise_quad(fun, R, breaks):
    """Integral of fun over (0, R) by 40-point Gauss-Legendre on each polynomial piece.

    ``fun`` is evaluated on a (n_nodes,) array of r; it may return (..., n_nodes)."""
    edges = np.concatenate([[0.0], np.asarray(breaks) * R])
    total = 0.0
    for a, b in zip(edges[:-1], edges[1:]):
        r = 0.5 * (b - a) * _GL_X + 0.5 * (a + b)
        total = total + 0.5 * (b - a) * (fun(r) @ _GL_W)
    return total


def upwind_symbol(kernel: Kernel, R: float, beta) -> np.ndarray:
    """Phi(beta) = int_0^R (1 - exp(-i beta r)) eta(r) dr for Model I kernels.

    Applied to g = exp(i beta x), the left-sided operator of eq. (2.3) gives
    exp(i beta x) Phi(beta); the right-sided one gives -exp(i beta x) Phi(-beta).
    (1 - exp(-i beta r)) eta(r) is smooth even for the singular kernel."""
    beta = np.atleast_1d(np.asarray(beta, float))[:, None]
    if kernel.singular:
        # (1 - exp(-i beta r)) / (R r), written without cancellation via expm1
        f = lambda r: -np.expm1(-1j * beta * r) / (R * r)
    else:
        f = lambda r: (1.0 - np.exp(-1j * beta * r)) * kernel.profile(r, R)
    return piecewise_quad(f, R, kernel.breaks)


def antisym_transform(kernel: Kernel, R: float, beta) -> np.ndarray:
    """W_hat(beta) = int_{-R}^{R} w(z) exp(i beta z) dz = 2i int_0^R w sin(beta z) dz."""
    beta = np.atleast_1d(np.asarray(beta, float))[:, None]
    return 2j * piecewise_quad(lambda z: kernel.profile(z, R) * np.sin(beta * z), R, kernel.breaks)


def viscosity_symbol(kernel: Kernel, R: float, beta) -> np.ndarray:
    """Psi(beta) = int_{-R}^{R} (exp(i beta z) - 1) w(z)/z dz = 2 int_0^R (cos(beta z) - 1) w/z dz."""
    beta = np.atleast_1d(np.asarray(beta, float))[:, None]
    # cos t - 1 = -2 sin^2(t/2), free of cancellation for small t
    return -4.0 * piecewise_quad(lambda z: np.sin(0.5 * beta * z) ** 2 * kernel.profile(z, R) / z,
                                 R, kernel.breaks)
