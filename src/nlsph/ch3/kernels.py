"""Radial kernels of chapter 3 as registered data (thesis (3.2)-(3.3), Lemmas 15-16).

A kernel is a profile ``p(r)`` on the unit ball, scaled so that the moment
condition (3.3) holds in dimension ``d``: ``int_{|x|<=1} w(|x|)|x| dx = d``.  In 2D
this gives ``w = 3/pi`` for the constant profile (reading 12); in 1D (the
one-sided operators (3.4) of Lemma 15) it gives ``2 int_0^1 w(r) r dr = 1``.
The scaled kernel is ``w_delta(r) = delta^{-(d+1)} w(r/delta)``.

The symbol layer needs only one function of a kernel,

    E(t) = int_0^1 w(r) r (exp(i t r) - 1) dr,

which each profile supplies in closed form for ``|t| > 2`` and by its Taylor series
(built from the radial moments ``mu_p = int_0^1 p(r) r^p dr``) for ``|t| <= 2``.
``radial_rule`` gives a Gauss rule for ``int_0^1 p(r) r g(r) dr`` with smooth ``g``
(Gauss-Legendre in u = sqrt(r), which smooths the r^{-beta} singularity); it is used
to verify the closed forms and for the 2D reference quadrature.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from math import factorial, pi
from typing import Callable

import numpy as np

# scipy.special is imported where used (radial_rule, _exp_moment_frac15): the parse imports
# this module for the kernel names (nlsph.ch3.experiments.check).

_T_SERIES = 2.0
_N_SERIES = 17


@dataclass(frozen=True)
class Kernel:
    """A radial kernel profile with the data the schemes need.

    Parameters
    ----------
    name : str
        Registry name.
    profile : callable
        ``p(r)`` on ``0 < r <= 1`` (unnormalised).
    moment : callable
        ``mu(p) = int_0^1 p(r) r^p dr`` in closed form (``p > beta - 1``).
    singular_power : float
        ``beta`` if ``p(r) ~ r^{-beta}`` at 0 (0 for bounded profiles).
    nonincreasing : bool
        Whether the profile is non-increasing on (0, 1) (Lemma 15's hypothesis).
    label : str
        Text for figures and tables.
    """

    name: str
    profile: Callable
    moment: Callable
    singular_power: float = 0.0
    nonincreasing: bool = True
    label: str = ""
    _exp_moment: Callable | None = field(default=None, repr=False)

    def scale(self, d: int = 2) -> float:
        """Constant c with ``w = c p`` satisfying (3.3) in dimension ``d`` (1 or 2)."""
        if d == 2:
            return 2.0 / (2.0 * pi * self.moment(2))
        if d == 1:
            return 1.0 / (2.0 * self.moment(1))
        raise ValueError(f"d must be 1 or 2, got {d}")

    def w(self, r, d: int = 2):
        """Normalised kernel ``w(r)`` of (3.3) on ``0 < r <= 1`` (zero outside)."""
        r = np.asarray(r, float)
        with np.errstate(divide="ignore"):
            out = self.scale(d) * self.profile(np.where((r > 0) & (r <= 1), r, 1.0))
        return np.where((r > 0) & (r <= 1), out, 0.0)

    def w_diff(self, a, b, d: int = 1):
        """``w(a) - w(a + b)`` for ``0 < a < 1``, ``b >= 0``, without cancellation for power laws."""
        a, b = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float))
        if self.singular_power > 0:                       # pure power profiles r^{-beta}
            beta = self.singular_power
            inside = self.scale(d) * a ** -beta * -np.expm1(-beta * np.log1p(b / a))
            return np.where(a + b <= 1.0, inside, self.w(a, d))
        return self.w(a, d) - self.w(a + b, d)

    def w_delta(self, r, delta: float, d: int = 1):
        """Scaled kernel ``w_delta(r) = delta^{-(d+1)} w(r/delta)``."""
        return self.w(np.asarray(r, float) / delta, d) / delta ** (d + 1)

    def E(self, t):
        """``E(t) = int_0^1 w(r) r (exp(itr) - 1) dr`` for real ``t`` (2D normalisation)."""
        t = np.asarray(t, float)
        out = np.empty(t.shape, complex)
        small = np.abs(t) <= _T_SERIES
        ts = t[small]
        t2 = ts * ts
        # E = sum_j (it)^j/j! mu_{j+1}: real part even j, imaginary part odd j (Horner in t^2)
        re = np.zeros(ts.shape)
        im = np.zeros(ts.shape)
        for j in range(_N_SERIES, 0, -1):
            re = re * (-t2) + self._series_coef(2 * j)
            im = im * (-t2) + self._series_coef(2 * j - 1)
        out[small] = (re * (-t2)) + 1j * (im * ts)
        tl = t[~small]
        out[~small] = self._exp_moment(tl) - self.moment(1)
        return self.scale(2) * out

    def _series_coef(self, j: int) -> float:
        """``mu_{j+1}/j!`` (Taylor coefficient of E in (it)^j), shifted for the Horner loops."""
        # re part: sum_{m>=1} (-1)^m t^{2m} mu_{2m+1}/(2m)!  = (-t^2) sum_{m>=1} (-t^2)^{m-1} c_{2m}
        # im part: sum_{m>=0} (-1)^m t^{2m+1} mu_{2m+2}/(2m+1)! = t sum_{m>=0} (-t^2)^m c_{2m+1}
        return self.moment(j + 1) / factorial(j)

    def radial_rule(self, q: int):
        """Nodes r and weights such that ``sum wts g(r) ~ int_0^1 p(r) r g(r) dr`` (unnormalised)."""
        from scipy.special import roots_legendre

        # r = u^2: int_0^1 r^{1-beta} h(r) dr = int_0^1 2 u^{3 - 2 beta} h(u^2) du, smooth for beta <= 3/2
        x, wx = roots_legendre(q)
        u = 0.5 * (1.0 + x)
        r = u * u
        beta = self.singular_power
        smooth = self.profile(r) * r ** beta                 # p(r) r^beta, bounded
        return r, wx * u ** (3.0 - 2.0 * beta) * smooth


def _poly_exp_moments(coeffs):
    """``int_0^1 (sum_n c_n r^n) r e^{itr} dr`` for |t| > 2 by upward recurrence."""
    def f(t):
        e = np.exp(1j * t)
        it = 1j * t
        i_prev = (e - 1.0) / it                     # I_0
        out = np.zeros(t.shape, complex)
        for n in range(1, len(coeffs) + 1):
            i_prev = e / it - n * i_prev / it       # I_n = e/(it) - n I_{n-1}/(it)
            out += coeffs[n - 1] * i_prev
        return out
    return f


def _exp_moment_frac1(t):
    # int_0^1 e^{itr} dr
    return (np.exp(1j * t) - 1.0) / (1j * t)


def _exp_moment_frac15(t):
    from scipy.special import fresnel

    # int_0^1 r^{-1/2} e^{itr} dr = 2 int_0^1 e^{itu^2} du = 2 sqrt(pi/(2|t|)) (C(z) + i sgn(t) S(z))
    at = np.abs(t)
    s, c = fresnel(np.sqrt(2.0 * at / pi))
    return 2.0 * np.sqrt(pi / (2.0 * at)) * (c + 1j * np.sign(t) * s)


REGISTRY: dict[str, Kernel] = {}


def register(kernel: Kernel) -> Kernel:
    """Add a kernel to the registry (tests loop over it)."""
    REGISTRY[kernel.name] = kernel
    return kernel


register(Kernel("constant", lambda r: np.ones_like(r), lambda p: 1.0 / (p + 1.0),
                label="constant $w=3/\\pi$", _exp_moment=_poly_exp_moments([1.0])))
register(Kernel("linear", lambda r: 1.0 - r, lambda p: 1.0 / (p + 1.0) - 1.0 / (p + 2.0),
                label="linear $w\\propto 1-r$", _exp_moment=_poly_exp_moments([1.0, -1.0])))
register(Kernel("frac1", lambda r: 1.0 / r, lambda p: 1.0 / p, singular_power=1.0,
                label="fractional $r^{-1}$", _exp_moment=_exp_moment_frac1))
register(Kernel("frac1.5", lambda r: r ** -1.5, lambda p: 1.0 / (p - 0.5), singular_power=1.5,
                label="fractional $r^{-3/2}$", _exp_moment=_exp_moment_frac15))


def get(name: str) -> Kernel:
    """Registered kernel by name, with a clear error for unknown names."""
    try:
        return REGISTRY[name]
    except KeyError:
        raise ValueError(f"unknown kernel {name!r}; registered: {sorted(REGISTRY)}") from None


# One-dimensional kernels of Lemmas 15-16 (normalisation 2 int_0^1 w r dr = 1).
# The sign-changing example of section 3.3: w = (pi/2) sin(pi r), since int_0^1 r sin(pi r) dr = 1/pi.
SINE_1D = Kernel("sine", lambda r: np.sin(pi * r), lambda p: 1.0 / pi if p == 1 else np.nan,
                 nonincreasing=False, label="sine $w=\\frac{\\pi}{2}\\sin(\\pi r)$")
