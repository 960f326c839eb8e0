"""Manufactured sources of chapter 2, exact to rounding.

Every function involved is a trigonometric polynomial in x and t:
u = cos(x - t), c = cos(2x)/3, b = sin x.  A polynomial is a dict
{(kx, kt): coefficient} meaning sum coef * exp(i (kx x + kt t)).  The nonlocal
operators act on exp(i beta x) by multiplication with a kernel transform
(``kernels.upwind_symbol`` etc., Gauss-Legendre per polynomial piece, exact to
rounding), so the nonlocal sources are closed forms as well (reading 10):

- local (AC runs):  f = u_t + (c u)_x
- Model I,  scheme 1 (2.9):  f = u_t + (b u)_x + L_s[c_hat u]
- Model I,  scheme 2 (2.11): f = u_t + b u_x + L_s[b] u + L_s[c_hat u]
- Model II, scheme 1 (2.19): f = u_t + (b u)_x + A[c_hat; u] - R mu D[u]
- Model II, scheme 2 (2.22): f = u_t + b u_x + B[b] u + A[c_hat; u] - R mu D[u]

with L_s the upwind operator on side s (s = +1: left neighbours, where c_hat > 0),
R the support radius (delta, or delta_bar for the B-spline) and mu = ||c - b||_inf.
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np

from .kernels import Kernel, antisym_transform, upwind_symbol, viscosity_symbol

Poly = dict

U = {(1, -1): 0.5, (-1, 1): 0.5}                  # cos(x - t)
C = {(2, 0): 1 / 6, (-2, 0): 1 / 6}               # cos(2x)/3
B = {(1, 0): -0.5j, (-1, 0): 0.5j}                # sin x
FIELDS = np.array([0.0, 1.0 / 3.0, 1.0])          # c = c0 + c2 cos 2x, b = b1 sin x
MU = 4.0 / 3.0                                    # ||c - b||_inf, attained at x = pi/2 (notes 8)


def add(*ps) -> Poly:
    out = defaultdict(complex)
    for p in ps:
        for k, v in p.items():
            out[k] += v
    return dict(out)


def scale(p: Poly, a) -> Poly:
    return {k: a * v for k, v in p.items()}


def mul(p: Poly, q: Poly) -> Poly:
    out = defaultdict(complex)
    for (a, s), v in p.items():
        for (b, t), w in q.items():
            out[(a + b, s + t)] += v * w
    return dict(out)


def dx(p: Poly) -> Poly:
    return {k: 1j * k[0] * v for k, v in p.items()}


def dt(p: Poly) -> Poly:
    return {k: 1j * k[1] * v for k, v in p.items()}


def x_symbol(p: Poly, symbol) -> Poly:
    """Apply the translation-invariant operator exp(i beta x) -> symbol(beta) exp(i beta x)."""
    keys = list(p)
    vals = symbol(np.array([k[0] for k in keys], float))
    return {k: p[k] * v for k, v in zip(keys, vals)}


def evaluate(p: Poly, x, t) -> np.ndarray:
    """Real value of p at positions x and time t."""
    x = np.asarray(x, float)
    out = np.zeros_like(x, dtype=complex)
    for (kx, kt), v in p.items():
        out += v * np.exp(1j * (kx * x + kt * t))
    return out.real


C_HAT = add(C, scale(B, -1.0))


def local_source() -> Poly:
    """f = u_t + (c u)_x (asymptotic-compatibility runs)."""
    return add(dt(U), dx(mul(C, U)))


def model1_source(kernel: Kernel, R: float, scheme: int, side: int) -> Poly:
    """Nonlocal Model I source on upwind side s = +1 (left) or -1 (right); eqs. (2.9), (2.11)."""
    sym = lambda beta: side * upwind_symbol(kernel, R, side * beta)
    flux = x_symbol(mul(C_HAT, U), sym)
    if scheme == 1:
        return add(dt(U), dx(mul(B, U)), flux)
    return add(dt(U), mul(B, dx(U)), mul(x_symbol(B, sym), U), flux)


def model2_A(kernel: Kernel, R: float, chat: Poly, u: Poly) -> Poly:
    """A[c; u](x) = int c((x+y)/2)(u(x)+u(y)) w(y-x) dy on trigonometric polynomials."""
    out = defaultdict(complex)
    for (a, _), ca in chat.items():
        for (b, tb), ub in u.items():
            what = antisym_transform(kernel, R, [a / 2, a / 2 + b])
            out[(a + b, tb)] += ca * ub * (what[0] + what[1])
    return dict(out)


def model2_source(kernel: Kernel, R: float, scheme: int, mu: float = MU) -> Poly:
    """Nonlocal Model II source, eqs. (2.19) and (2.22), viscosity R*mu (reading 9)."""
    visc = scale(x_symbol(U, lambda beta: viscosity_symbol(kernel, R, beta)), -R * mu)
    adv = model2_A(kernel, R, C_HAT, U)
    if scheme == 1:
        return add(dt(U), dx(mul(B, U)), adv, visc)
    bnl = {(a, t): 2 * v * antisym_transform(kernel, R, [a / 2])[0] for (a, t), v in B.items()}
    return add(dt(U), mul(B, dx(U)), mul(bnl, U), adv, visc)


def coefficients(polys) -> np.ndarray:
    """Pack one polynomial per upwind side into the (2, 2K+1, 3) array of ``schemes.simulate``."""
    polys = list(polys) + [polys[-1]] * (2 - len(polys))
    K = max(abs(kx) for p in polys for kx, _ in p)
    coef = np.zeros((2, 2 * K + 1, 3), complex)
    for s, p in enumerate(polys):
        for (kx, kt), v in p.items():
            if abs(kt) > 1:
                raise ValueError(f"time frequency {kt} not supported")
            coef[s, kx + K, kt + 1] += v
    return coef
