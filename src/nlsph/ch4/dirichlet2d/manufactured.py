"""Manufactured solution of (4.9): periodic, zero on the unit circle, not radial.

u(x) = A psi(|x|^2) g(x),  psi(s) = (s - 1)(1 - s/4)^5 for s < 4 and 0 otherwise,
g(x) = 1 + x1/2 + x1 x2/4 (harmonic, positive on the unit circle).  u vanishes with
its first four derivatives on |x| = 2, so its periodic extension from the square
[-2, 2]^2 is C^4; on |x| = 1, du/dr = 2 A psi'(1) g = 2 A (3/4)^5 g != 0.
"""

from __future__ import annotations

import numpy as np

AMPLITUDE = 10.0


def _psi(s):
    q = np.clip(1.0 - s / 4.0, 0.0, None)
    p0 = (s - 1.0) * q**5
    p1 = q**5 - 1.25 * (s - 1.0) * q**4
    p2 = -2.5 * q**4 + 1.25 * (s - 1.0) * q**3
    return p0, p1, p2


def exact(x1, x2):
    """u(x) of the module docstring."""
    s = x1 * x1 + x2 * x2
    p0, _, _ = _psi(s)
    return AMPLITUDE * p0 * (1.0 + 0.5 * x1 + 0.25 * x1 * x2)


def d1(x1, x2):
    """du/dx1 = A (2 x1 psi' g + psi (1/2 + x2/4))."""
    s = x1 * x1 + x2 * x2
    p0, p1, _ = _psi(s)
    g = 1.0 + 0.5 * x1 + 0.25 * x1 * x2
    return AMPLITUDE * (2.0 * x1 * p1 * g + p0 * (0.5 + 0.25 * x2))


def source(x1, x2):
    """f = -Delta u, exactly: -[g (4 psi' + 4 s psi'') + 4 psi' (x · grad g)] (Delta g = 0)."""
    s = x1 * x1 + x2 * x2
    _, p1, p2 = _psi(s)
    g = 1.0 + 0.5 * x1 + 0.25 * x1 * x2
    xgradg = 0.5 * x1 + 0.5 * x1 * x2
    return -AMPLITUDE * (g * (4.0 * p1 + 4.0 * s * p2) + 4.0 * p1 * xgradg)
