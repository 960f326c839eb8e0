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
* 2D, Omega = [-2, 2]^2 minus the unit disk, periodic grid x = -2 + i h: the
  cut-cell rule of :func:`l2_cells_2d`, the periodic trapezoid rule h^2 sum e_i^2 with
  the cells C_i of the nodes near the circle weighted by their exact area in Omega
  (:func:`square_disk_area`).  Its error is estimated by the difference to the plain
  cell rule h^2 sum over the nodes of Omega of e_i^2, whose cells miss Omega by up to
  h/sqrt(2) along the circle.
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


def _quadrant_area(x, y):
    """Signed area of [0, x] x [0, y] inside the unit disk (odd in x and in y)."""
    sx, sy = np.sign(x), np.sign(y)
    x, y = np.minimum(np.abs(x), 1.0), np.minimum(np.abs(y), 1.0)
    inside = x * x + y * y <= 1.0
    us = np.sqrt(np.clip(1.0 - y * y, 0.0, None))                  # where sqrt(1 - u^2) = y
    us = np.minimum(us, x)

    def prim(u):                                                    # int_0^u sqrt(1 - t^2) dt
        return 0.5 * (u * np.sqrt(np.clip(1.0 - u * u, 0.0, None)) + np.arcsin(u))
    cut = y * us + prim(x) - prim(us)
    return sx * sy * np.where(inside, x * y, cut)


def square_disk_area(lo1, hi1, lo2, hi2):
    """Exact area of [lo1, hi1] x [lo2, hi2] inside the unit disk (vectorised)."""
    g = _quadrant_area
    return g(hi1, hi2) - g(lo1, hi2) - g(hi1, lo2) + g(lo1, lo2)


def l2_cells_2d(e, idx, N: int, h: float, origin: float = -2.0) -> tuple[float, float]:
    """||e||_{L2(Omega)}, Omega = periodic square minus the unit disk, from nodal values.

    Parameters
    ----------
    e : array_like, shape (n,)
        Values at the grid nodes of Omega.
    idx : array_like of int, shape (n,)
        Their flat indices in the N x N grid x = origin + i h (indexing 'ij', the
        ``Discretization.idx`` of ``nlsph.ch4.dirichlet2d.solver``).
    N : int
        Nodes per direction.
    h : float
        Grid spacing.

    Returns
    -------
    norm : float
        Cut-cell rule: sum over the nodes of Omega of e_i^2 |C_i minus U|, plus, for each
        node inside the hole whose cell C_j reaches into Omega, |C_j minus U| times the
        e^2 of its nearest node in Omega (the areas are exact, so they sum to |Omega|).
    rel_quadrature : float
        |cell rule - cut-cell rule| / cut-cell rule for the norm, the cell rule being
        h^2 sum over the nodes of Omega of e_i^2 (the periodic trapezoid rule restricted to
        Omega): the difference of two rules estimates the error of the cruder one, so it
        bounds that of the cut-cell rule.
    """
    e = np.asarray(e, float)
    idx = np.asarray(idx)
    full = np.full(N * N, np.nan)
    full[idx] = e * e
    full = full.reshape(N, N)
    xs = origin + h * np.arange(N)
    X1, X2 = np.meshgrid(xs, xs, indexing="ij")
    R = np.hypot(X1, X2)
    cut = np.abs(R - 1.0) < h / np.sqrt(2.0) + 1e-12                # cells the circle may cut
    i1, i2 = np.nonzero(cut)
    c1, c2 = X1[cut], X2[cut]
    frac_u = square_disk_area(c1 - h / 2, c1 + h / 2, c2 - h / 2, c2 + h / 2)   # |C ∩ U|
    ok = np.isfinite(full[i1, i2])                                  # nodes of Omega
    q_cell = h * h * float(np.nansum(full))
    q_cut = q_cell - float(np.sum(full[i1[ok], i2[ok]] * frac_u[ok]))
    # hole nodes: the Omega part of their cell takes e^2 of the nearest Omega node among the 8
    j1, j2 = i1[~ok], i2[~ok]
    part = h * h - frac_u[~ok]
    best, val = np.full(j1.size, np.inf), np.zeros(j1.size)
    for o1, o2 in ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)):
        v = full[j1 + o1, j2 + o2]
        dist = np.where(np.isfinite(v), np.hypot(o1, o2), np.inf)
        better = dist < best
        best, val = np.where(better, dist, best), np.where(better, v, val)
    if np.any(~np.isfinite(best) & (part > 1e-15 * h * h)):
        raise ValueError("a cell of a hole node reaches into Omega but has no neighbour in Omega")
    q_cut += float(np.sum(part * np.where(np.isfinite(best), val, 0.0)))
    norm = float(np.sqrt(q_cut))
    return norm, (abs(np.sqrt(q_cell) - norm) / norm if norm > 0 else np.nan)
