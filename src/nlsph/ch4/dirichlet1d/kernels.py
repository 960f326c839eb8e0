"""Kernels of the 1D nonlocal diffusion operator, as data (thesis assumption (A1)).

A kernel is the profile w(z) = sum_p c_p z^p on 0 <= z < 1 (zero outside), scaled
as w_delta(s) = delta^-3 w(|s| / delta).  Everything the schemes need (b_delta,
a_delta, exterior moments) is an exact polynomial moment of the profile, so a new
kernel is one registry entry and is tested the moment it is registered.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Kernel:
    """Polynomial kernel profile w(z) = sum_p coeffs[p] z^p on [0, 1).

    Parameters
    ----------
    name : str
        Registry name.
    coeffs : tuple of float
        Monomial coefficients of the profile in z = |x - y| / delta.
    """

    name: str
    coeffs: tuple

    @property
    def c(self) -> np.ndarray:
        return np.asarray(self.coeffs, float)

    def profile(self, z):
        """w(z) for z in [0, 1), zero outside."""
        z = np.abs(np.asarray(z, float))
        return np.where(z < 1.0, np.polynomial.polynomial.polyval(z, self.c), 0.0)

    def w_delta(self, s, delta):
        """Scaled kernel w_delta(s) = delta^-3 w(|s| / delta)."""
        return self.profile(np.asarray(s, float) / delta) / delta**3

    def second_moment(self) -> float:
        """int_R w(|z|) z^2 dz, equal to 2 under (A1)."""
        return float(2 * sum(cp / (p + 3) for p, cp in enumerate(self.coeffs)))

    def moment(self, q: int, lo, hi, delta):
        """int_lo^hi s^q w_delta(s) ds for 0 <= lo <= hi <= delta (exact, vectorised)."""
        zlo, zhi = np.asarray(lo, float) / delta, np.asarray(hi, float) / delta
        out = 0.0
        for p, cp in enumerate(self.coeffs):
            out = out + cp * (zhi ** (p + q + 1) - zlo ** (p + q + 1)) / (p + q + 1)
        return out * delta ** (q + 1 - 3)


KERNELS = {
    # 3/delta^3 chi(|s| < delta): reading 20
    "constant": Kernel("constant", (3.0,)),
    # c (1 - z) with int c(1 - |z|) z^2 dz = c/6 = 2
    "linear": Kernel("linear", (12.0, -12.0)),
}


def get_kernel(name: str) -> Kernel:
    """Kernel from the registry; ValueError naming the choices otherwise."""
    try:
        return KERNELS[name]
    except KeyError:
        raise ValueError(f"kernel must be one of {sorted(KERNELS)}, got {name!r}") from None
