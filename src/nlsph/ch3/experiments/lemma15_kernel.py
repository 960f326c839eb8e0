"""Lemmas 15-16: the one-sided 1D Dirichlet energies as bond-based forms.

For the one-sided gradients (3.4) with kernels normalised in 1D
(``2 int_0^1 w r dr = 1``): the kernel

    rho_delta(a) = 2 a^2 int_0^delta w_delta(b) (w_delta(a) - w_delta(a + b)) db   (3.25)

on (0, delta), its mass ``||rho||_{L1(-delta, delta)} = 2 int_0^delta rho`` (= 1), its sign
(nonnegative for nonincreasing w, sign-changing for the sine example of section 3.3),
and the identity ``E+(u) = E-(u) = 2 int int_0^delta rho |u(x+a) - u(x)|^2/a^2 da dx`` on
the test function ``u = sin x + cos(3x)/2 + sin(7x)/4``.  Integrals by adaptive
quadrature (algebraic weight for the fractional kernels); scaling
``rho_delta(a) = rho_1(a/delta)/delta``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from ..kernels import REGISTRY, SINE_1D, Kernel
from . import check, estimate  # noqa: F401  (shared constraints of chapter 3)

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Lemma 15 (3.25); Lemma 16 (3.26)-(3.28); sine example of section 3.3"
TEST_MODES = ((1.0, 1.0), (3.0, 0.5), (7.0, 0.25))     # (xi, amplitude)


def tanh_sinh(n_half: int = 100, t_max: float = 4.0):
    """Double-exponential nodes x, 1 - x and weights on (0, 1) (endpoint singularities allowed)."""
    t = np.linspace(-t_max, t_max, 2 * n_half + 1)
    h = t[1] - t[0]
    s = 0.5 * np.pi * np.sinh(t)
    x = 1.0 / (1.0 + np.exp(-2.0 * s))
    xm = 1.0 / (1.0 + np.exp(2.0 * s))
    w = h * 0.5 * np.pi * np.cosh(t) / np.cosh(s) ** 2 * 0.5
    return x, xm, w


X, XM, WX = tanh_sinh()


def kernel_1d(name) -> Kernel:
    """Registered kernel or the sine example."""
    return SINE_1D if name == "sine" else REGISTRY[name]


def rho(kern: Kernel, a, one_minus_a=None):
    """rho_1(a) of (3.25) for 0 < a < 1 (vectorised in a).

    ``2a^2 [int_0^{1-a} w(b)(w(a) - w(a+b)) db + w(a) int_{1-a}^1 w(b) db]``, each piece
    by tanh-sinh quadrature (the kink of w(a+b) at b = 1 - a is a piece boundary).
    """
    a = np.asarray(a, float)[:, None]
    wa = kern.w(a, d=1)
    L = (1.0 - a) if one_minus_a is None else np.asarray(one_minus_a, float)[:, None]
    b1 = L * X[None, :]
    part = L[:, 0] * np.sum(WX * kern.w(b1, d=1) * kern.w_diff(a, b1, d=1), axis=1)
    b2 = L + a * X[None, :]
    tail = a[:, 0] * np.sum(WX * kern.w(b2, d=1), axis=1) * wa[:, 0]
    return 2.0 * a[:, 0] ** 2 * (part + tail)


def rho_closed_form(name, a):
    """Closed forms: constant 2a^3; frac1 -(a/2) log(a(1-a)); sine (printed formula, section 3.3)."""
    a = np.asarray(a, float)
    if name == "constant":
        return 2 * a**3
    if name == "frac1":
        return -0.5 * a * np.log(a * (1 - a))
    if name == "sine":
        return (np.pi * a**2 * np.sin(np.pi * a)
                + np.pi**2 * a**2 / 4 * ((a - 1) * np.cos(np.pi * a) - np.sin(np.pi * a) / np.pi))
    return np.full(a.shape, np.nan)


def one_sided_symbol_sq(kern: Kernel, xi, sign: int):
    """|lam^{+-}(xi)|^2, lam^{+-} = +-2 int_0^1 w(s)(exp(+-i xi s) - 1) ds (delta = 1)."""
    xi = np.asarray(xi, float)[:, None]
    ws = WX * kern.w(X, d=1)
    lam = 2.0 * np.sum(ws * (np.exp(1j * sign * xi * X) - 1.0), axis=1)
    return np.abs(lam) ** 2


def run(cfg: dict) -> xr.Dataset:
    """rho on a grid, its mass and minimum, and E+, E-, bond form per kernel and delta."""
    import xarray as xr

    names = list(cfg["kernels"])
    a = (np.arange(cfg["n_a"]) + 0.5) / cfg["n_a"]
    deltas = np.asarray(cfg["delta_energy"], float)
    R = np.zeros((len(names), a.size))
    mass, cf = np.zeros(len(names)), np.zeros(len(names))
    Ep, Em, Eb = (np.zeros((len(names), deltas.size)) for _ in range(3))
    rho_nodes = {}
    for i, nm in enumerate(names):
        kern = kernel_1d(nm)
        R[i] = rho(kern, a)
        rn = rho(kern, X, XM)
        rho_nodes[nm] = rn
        mass[i] = 2.0 * np.sum(WX * rn)
        ref = rho_closed_form(nm, a)
        cf[i] = np.max(np.abs(R[i] - ref)) / np.abs(R[i]).max() if np.isfinite(ref).all() else np.nan
        xi = np.array([m[0] for m in TEST_MODES])
        amp = np.array([m[1] for m in TEST_MODES])
        wgt = 2 * np.pi * amp**2 / 2
        for j, d in enumerate(deltas):
            k = xi * d                                   # lam_delta(xi) = lam_1(delta xi)/delta
            Ep[i, j] = np.sum(wgt * one_sided_symbol_sq(kern, k, +1)) / d**2
            Em[i, j] = np.sum(wgt * one_sided_symbol_sq(kern, k, -1)) / d**2
            bond = np.sum(WX * rn * (1 - np.cos(k[:, None] * X)) / X**2, axis=1) / d**2
            Eb[i, j] = np.sum(2 * wgt * 2 * bond)
    ds = xr.Dataset(
        {"rho": (("kernel", "a"), R, {"long_name": "rho_1(a) of (3.25) (delta = 1)"}),
         "mass": (("kernel",), mass, {"long_name": "||rho||_{L1(-1,1)}"}),
         "rho_min": (("kernel",), R.min(axis=1)),
         "closed_form_error": (("kernel",), cf, {"long_name": "max |rho - closed form| / max |rho|"}),
         "E_plus": (("kernel", "delta"), Ep), "E_minus": (("kernel", "delta"), Em),
         "E_bond": (("kernel", "delta"), Eb, {"long_name": "2 int int rho |u(x+a)-u(x)|^2/a^2"})},
        coords={"kernel": names, "a": a, "delta": deltas,
                "nonincreasing": ("kernel", [kernel_1d(n).nonincreasing for n in names])})
    ds.attrs.update(thesis_reproduces=THESIS, test_function="u = sin x + cos(3x)/2 + sin(7x)/4")
    return ds
