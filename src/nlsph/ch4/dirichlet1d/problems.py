"""Manufactured problems on Omega = (0, 1), -u'' = f (thesis chapter 4, 1D)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np


@dataclass(frozen=True)
class Problem:
    """Exact solution, source and Dirichlet data u(0) = left, u(1) = right."""

    name: str
    u: Callable
    f: Callable
    left: float
    right: float


# u''(0) = 2 != 0: odd data would hide the boundary error
HOMOGENEOUS = Problem("homogeneous",
                      u=lambda x: x * (1 - x) * np.exp(x),
                      f=lambda x: np.exp(x) * (x**2 + 3 * x),
                      left=0.0, right=0.0)

INHOMOGENEOUS = Problem("inhomogeneous",
                        u=lambda x: np.exp(x),
                        f=lambda x: -np.exp(x),
                        left=1.0, right=float(np.e))
