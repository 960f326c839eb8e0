"""L2 norms of nodal errors on the chapter-4 grids, with an estimate of their quadrature error.

Theorem 12 states the convergence of u_delta to u_0 in L2(Omega); the experiments
know u_delta,h - u at the grid nodes only, so the L2 norm is a quadrature of the
squared nodal error:

* 1D, Omega = (0, 1), nodes x_i = i h: the composite trapezoid rule
  ||e||_2^2 ~ h (e_0^2/2 + e_1^2 + ... + e_{N-1}^2 + e_N^2/2), second order in h
  for piecewise-smooth e^2 whose kinks sit at nodes (the layer ends x = delta,
  1 - delta are nodes of every grid, ``operators.grid_size``).  Its error is
  estimated by Richardson's rule from the same rule on every second node,
  |I_h - I_2h| / 3.
* 2D, Omega = [-2, 2]^2 minus the unit disk, periodic grid x = -2 + i h: the cell
  rule ||e||_2^2 ~ h^2 sum over nodes in Omega of e_i^2 (the trapezoid rule of the
  periodic square restricted to Omega).  Away from the circle it is the periodic
  trapezoid rule; the cells of the nodes within h/sqrt(2) of the circle differ from
  Omega by at most the annulus 1 - h/sqrt(2) < |x| < 1 + h/sqrt(2), so the squared
  norm is off by at most the area of that annulus times the largest e^2 of those
  nodes: the bound :func:`l2_cells_2d` returns, relative to the norm.
"""

from __future__ import annotations

import numpy as np


def trapezoid_weights(n: int) -> np.ndarray:
    """Weights of the composite trapezoid rule on n uniform nodes of [0, 1] (h = 1/(n - 1))."""
    if n < 2:
        raise ValueError(f"n must be at least 2 nodes, got {n}")
    w = np.full(n, 1.0 / (n - 1))
    w[[0, -1]] *= 0.5
    return w


def l2_trapezoid(e) -> tuple[float, float]:
    """||e||_{L2(0, 1)} of nodal values on x_i = i/N by the trapezoid rule, and its error estimate.

    Parameters
    ----------
    e : array_like, shape (N + 1,)
        Values at the uniform nodes x_i = i/N of [0, 1].

    Returns
    -------
    norm : float
        sqrt(sum_i omega_i e_i^2), omega the trapezoid weights.
    rel_quadrature : float
        Richardson estimate |I_h - I_2h| / (3 I_h) of the relative error of the squared
        norm I_h (halve it for the norm); NaN when N is odd or I_h = 0.
    """
    e2 = np.asarray(e, float) ** 2
    ih = float(trapezoid_weights(e2.size) @ e2)
    rel = np.nan
    if (e2.size - 1) % 2 == 0 and e2.size >= 3 and ih > 0:
        i2h = float(trapezoid_weights(e2[::2].size) @ e2[::2])
        rel = abs(ih - i2h) / (3.0 * ih)
    return float(np.sqrt(ih)), float(rel)


def l2_cells_2d(e, r, h: float, radius: float = 1.0) -> tuple[float, float]:
    """||e||_{L2(Omega)} by the cell rule h^2 sum e_i^2 over the nodes of Omega, and a bound.

    Parameters
    ----------
    e : array_like, shape (n,)
        Nodal values at the grid nodes of Omega (|x| > radius).
    r : array_like, shape (n,)
        |x| of those nodes.
    h : float
        Grid spacing (square cells of area h^2 centred at the nodes).
    radius : float
        Radius of the hole U.

    Returns
    -------
    norm : float
        sqrt(h^2 sum e_i^2).
    rel_bound : float
        Bound on the relative error of the squared norm from the cells that the circle
        cuts: area of the annulus radius -+ h/sqrt(2) times max e_i^2 over the nodes in
        it, divided by h^2 sum e_i^2 (module docstring).  The interior part of the rule
        (periodic trapezoid on a piecewise-smooth e^2) is not in the bound.
    """
    e2 = np.asarray(e, float) ** 2
    r = np.asarray(r, float)
    total = float(h * h * e2.sum())
    reach = h / np.sqrt(2.0)
    near = r < radius + reach
    annulus = np.pi * ((radius + reach) ** 2 - (radius - reach) ** 2)
    worst = float(e2[near].max()) if near.any() else 0.0
    return float(np.sqrt(total)), (annulus * worst / total if total > 0 else np.nan)
