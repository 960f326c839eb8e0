"""Moment-fitted quadrature weights on a Cartesian grid (the discretization of §4.2.1).

Base weights are the areas of the grid cells (h x h, centred at the nodes) that
lie in the region, from q x q sub-cell midpoints.  They are then corrected,
w_j = w0_j (1 + sum_a lambda_a p_a(z_j)), so that the rule integrates every
monomial p_a of degree <= ``degree`` exactly (moments from ``geometry``).  Nodes
in the closed disk U never receive weight.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .geometry import monomial_exponents

from nlsph.pipeline.runner import numbacache

numbacache.register()   # before the cache=True kernels: a cache that does not depend on the checkout's path

REGION_BALL = 0   # B_delta(x) (no hole): the bulk stencil
REGION_BALL_OMEGA = 1   # B_delta(x) ∩ Ω
REGION_STRIP = 2  # I_delta(x) ∩ Ω (reading 24)


@nb.njit(cache=True)
def _inside(region, y1, y2, x1, x2, n1, n2, delta):
    z1, z2 = y1 - x1, y2 - x2
    if region == REGION_BALL:
        return z1 * z1 + z2 * z2 < delta * delta
    if y1 * y1 + y2 * y2 <= 1.0:
        return False
    if region == REGION_BALL_OMEGA:
        return z1 * z1 + z2 * z2 < delta * delta
    t = z1 * n1 + z2 * n2
    s = -z1 * n2 + z2 * n1
    if abs(s) >= delta:
        return False
    return t < np.sqrt(delta * delta - s * s)


#: relative margin by which the extreme midpoints of a cell must lie inside a region
#: for the whole cell to be counted without testing each midpoint (see _cell_inside)
_MARGIN = 1e-9


@nb.njit(cache=True)
def _cell_inside(region, lo1, hi1, lo2, hi2, x1, x2, n1, n2, delta):
    """True only if every midpoint in [lo1, hi1] x [lo2, hi2] (the cell's extreme
    midpoints) is inside ``region``, by a relative margin far above rounding.

    The ball and the strip part of each region are convex, so their midpoints are
    inside when the four extreme ones are; the inside depth is a concave function, so
    no midpoint is shallower than the shallowest of the four, and with the margin
    ``_inside`` says True for each of them (the count is then exactly q*q).  The hole
    (the closed unit disk) is excluded when the box's point nearest the origin lies
    outside it, by the same margin.
    """
    if region != REGION_BALL:
        c1 = min(max(0.0, lo1), hi1)
        c2 = min(max(0.0, lo2), hi2)
        if c1 * c1 + c2 * c2 <= 1.0 + _MARGIN:
            return False
    lim = delta * delta * (1.0 - _MARGIN)
    for y1 in (lo1, hi1):
        for y2 in (lo2, hi2):
            z1, z2 = y1 - x1, y2 - x2
            if region != REGION_STRIP:
                if z1 * z1 + z2 * z2 >= lim:
                    return False
            else:
                t = z1 * n1 + z2 * n2
                s = -z1 * n2 + z2 * n1
                if s * s >= lim or t >= np.sqrt(delta * delta - s * s) - _MARGIN * delta:
                    return False
    return True


@nb.njit(cache=True)
def _cell_outside(region, lo1, hi1, lo2, hi2, x1, x2, n1, n2, delta):
    """True only if no midpoint in [lo1, hi1] x [lo2, hi2] is inside ``region``, by the
    same margin: the box is in the hole, or beyond the ball (its nearest point to x at
    distance >= delta), or beyond one of the strip's straight sides or its top t = delta."""
    if region != REGION_BALL:
        f1, f2 = max(abs(lo1), abs(hi1)), max(abs(lo2), abs(hi2))
        if f1 * f1 + f2 * f2 < 1.0 - _MARGIN:
            return True
    if region != REGION_STRIP:
        c1 = min(max(x1, lo1), hi1) - x1
        c2 = min(max(x2, lo2), hi2) - x2
        return c1 * c1 + c2 * c2 >= delta * delta * (1.0 + _MARGIN)
    lim = delta * (1.0 + _MARGIN)
    above = below = beyond = True
    for y1 in (lo1, hi1):
        for y2 in (lo2, hi2):
            z1, z2 = y1 - x1, y2 - x2
            s = -z1 * n2 + z2 * n1
            above &= s >= lim
            below &= s <= -lim
            beyond &= z1 * n1 + z2 * n2 >= lim
    return above or below or beyond


# Serial kernels (no parallel=True): every rule runs its jobs on one thread,
# and the parallel variants took 14 s instead of 6 s to compile in a fresh clone.
@nb.njit(cache=True)
def base_weights(region, X, Z, h, delta, q):
    """Area of cell(x + z) ∩ region(x) for nodes X (m, 2) and offsets Z (k, 2), by q x q midpoints.

    A cell whose extreme midpoints lie well inside the region (``_cell_inside``) counts
    all q*q midpoints without testing them, one well outside (``_cell_outside``) none:
    the same counts, with the midpoints tested only in the cells the boundary crosses.
    """
    m, k = X.shape[0], Z.shape[0]
    out = np.zeros((m, k))
    a = h / q
    full = q * q * a * a
    for i in range(m):
        x1, x2 = X[i, 0], X[i, 1]
        r = np.sqrt(x1 * x1 + x2 * x2)
        n1, n2 = (x1 / r, x2 / r) if r > 0 else (1.0, 0.0)
        for j in range(k):
            c1, c2 = x1 + Z[j, 0], x2 + Z[j, 1]
            if region != REGION_BALL and c1 * c1 + c2 * c2 <= 1.0 + 1e-12:
                continue
            lo1, hi1 = c1 - 0.5 * h + 0.5 * a, c1 - 0.5 * h + (q - 0.5) * a
            lo2, hi2 = c2 - 0.5 * h + 0.5 * a, c2 - 0.5 * h + (q - 0.5) * a
            if _cell_inside(region, lo1, hi1, lo2, hi2, x1, x2, n1, n2, delta):
                out[i, j] = full
                continue
            if _cell_outside(region, lo1, hi1, lo2, hi2, x1, x2, n1, n2, delta):
                continue
            cnt = 0
            for p in range(q):
                y1 = c1 - 0.5 * h + (p + 0.5) * a
                for l in range(q):
                    y2 = c2 - 0.5 * h + (l + 0.5) * a
                    if _inside(region, y1, y2, x1, x2, n1, n2, delta):
                        cnt += 1
            out[i, j] = cnt * a * a
    return out


@nb.njit(cache=True)
def _solve_small(G, rhs):
    """G lam = rhs by Gaussian elimination with partial pivoting, as LAPACK's gesv does
    (G and rhs are overwritten, lam is returned in rhs).

    Here instead of np.linalg.solve: numba's binding of that and its error formatting
    were, with the row assignment ``geometry._moments`` no longer makes, half of the 2D
    kernels' cold compile (7.4-8.5 s, now 3.5-4.1 s).  The weights agree with gesv's
    to rounding (1e-15 relative; docs/notes/speed.md, section 15).  Like gesv, it
    refuses a non-finite or exactly singular matrix."""
    n = rhs.shape[0]
    for a in range(n):
        for b in range(n):
            if not np.isfinite(G[a, b]):
                raise ValueError("_fit: the moment matrix has a non-finite entry")
    for c in range(n):
        p = c
        for r in range(c + 1, n):
            if abs(G[r, c]) > abs(G[p, c]):
                p = r
        if p != c:
            for b in range(n):
                G[c, b], G[p, b] = G[p, b], G[c, b]
            rhs[c], rhs[p] = rhs[p], rhs[c]
        if G[c, c] == 0.0:
            raise ValueError("_fit: the moment matrix is singular")
        for r in range(c + 1, n):
            l = G[r, c] / G[c, c]
            for b in range(c + 1, n):
                G[r, b] -= l * G[c, b]
            rhs[r] -= l * rhs[c]
    for c in range(n - 1, -1, -1):
        acc = rhs[c]
        for b in range(c + 1, n):
            acc -= G[c, b] * rhs[b]
        rhs[c] = acc / G[c, c]
    return rhs


@nb.njit(cache=True)
def _fit(W0, Z, M, ea, eb, delta):
    m, k = W0.shape
    nm = ea.shape[0]
    W = np.zeros_like(W0)
    resid = np.zeros(m)
    V = np.zeros((k, nm))       # the same monomials at the same offsets for every node
    for a in range(nm):
        for j in range(k):
            V[j, a] = (Z[j, 0] / delta) ** ea[a] * (Z[j, 1] / delta) ** eb[a]
    for i in range(m):
        w0 = W0[i]
        G = np.zeros((nm, nm))
        rhs = M[i].copy()
        vw = np.empty(nm)
        # offsets outer, the nm^2 sums inner: each sum still adds its terms in the order
        # of j (bit-identical to one sum after the other), but the sums no longer wait
        # on each other.  Skipping zero terms leaves the sums bit-identical too.
        for j in range(k):
            if w0[j] == 0.0:
                continue
            for a in range(nm):
                vw[a] = V[j, a] * w0[j]
                rhs[a] -= vw[a]
            for a in range(nm):
                for b in range(nm):
                    G[a, b] += vw[a] * V[j, b]
        lam = _solve_small(G, rhs)
        for j in range(k):
            if w0[j] == 0.0:
                continue
            c = 0.0
            for a in range(nm):
                c += lam[a] * V[j, a]
            W[i, j] = w0[j] * (1.0 + c)
        err = 0.0
        for a in range(nm):
            acc = 0.0
            for j in range(k):
                acc += V[j, a] * W[i, j]
            err = max(err, abs(acc - M[i, a]) / max(abs(M[i, 0]), 1e-300))
        resid[i] = err
    return W, resid


def fit_weights(W0, Z, M, delta, degree):
    """Correct base weights W0 (m, k) so that scaled moments up to ``degree`` equal M (m, n).

    Returns the weights and, per node, the largest relative moment residual.
    """
    exps = np.array(monomial_exponents(degree), dtype=np.int64)
    return _fit(np.ascontiguousarray(W0), np.ascontiguousarray(Z, float),
                np.ascontiguousarray(M), exps[:, 0], exps[:, 1], float(delta))


def offsets(radius, h):
    """Integer grid offsets (k, 2) with |z| < radius, and the offsets in length units."""
    n = int(np.ceil(radius / h))
    i, j = np.meshgrid(np.arange(-n, n + 1), np.arange(-n, n + 1), indexing="ij")
    keep = (i * i + j * j) * h * h < radius * radius
    I = np.stack([i[keep], j[keep]], axis=1)
    return I, I * h
