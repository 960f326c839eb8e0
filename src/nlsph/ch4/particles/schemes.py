"""Particle operators of the chapter-4 Dirichlet methods (sparse matrices, cKDTree search).

Every method is  N u_i = sum_{j in Ω} V_j w_ij (u_i - u_j) + (boundary closure)  with
w_ij = c w_delta(|x_j - x_i|) (c: the lattice normalisation of ``layouts``):

``constant``  (4.5) zero-valued ghost particles:  + u_i sum_g V_g w_ig;
``morris``    (4.6) ghost values u_g = -(d_g/d_i) u_i:  + u_i sum_g V_g w_ig beta_ig,
              beta = 1 + d_g/d_i, d_i = dist(x_i, ∂Ω), d_g the ghost's distance to the
              wall: in 2D to the tangent line at p(x_i), 1 - y_g·n_i, as ``dirichlet_2d``;
``morris_capped``  beta = min(1.5, 1 + d_g/d_i) (reading 21);
``morris_radial``  (2D) d_g = 1 - |y_g|, the distance to the circle;
``proposed``  (4.3)/(4.10) on interior particles only: in the delta-layer,
              + G_i m_i, m_i = sum_j V_j w_ij (x_j - x_i)·n_i, G_i = sum_{j in I_i} V_j u_j /
              sum_{j in I_i} V_j l_ij, with n_i the unit vector of sum_j V_j w_ij (x_j - x_i),
              I_i = {|s| < delta, t < sqrt(delta^2 - s^2)} (t, s the coordinates of x_j - x_i
              along and across n_i, reading 24) and l_ij = sqrt(delta^2 - s^2) - t the
              distance to the far arc: no distance to the boundary is computed;
``proposed_volfrac``  the same with the particles next to the far arc weighted by the
              fraction clip(l_ij/h_j + 1/2, 0, 1) of their cell inside I_i (h_j = V_j^(1/dim)):
              with rho = 1 the integrand u of G does not vanish at the far arc, so the sharp
              cut-off costs O(h/delta) relative in G (see docs/notes/particles.md).

The bulk part is V-weighted symmetric (diag(V) N symmetric); so are the ghost closures,
which only add to the diagonal.  The proposed closure is not.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.spatial import cKDTree

from . import METHODS_1D, METHODS_2D  # noqa: F401  (METHODS_1D: re-exported)
from .layouts import L_BOX, RadialKernel

BETA_MAX = 1.5


def rowdot(a, b):
    """``np.sum(a * b, axis=1)`` for (n, dim) arrays, bit for bit: the products added
    left to right, as NumPy's reduction over so short an axis does, but as whole-column
    operations (3x faster on the 1.5 M pairs of a level; NumPy reduces row by row)."""
    s = a[:, 0] * b[:, 0]
    for k in range(1, a.shape[1]):
        s = s + a[:, k] * b[:, k]
    return s


@dataclass(frozen=True)
class Wall1D:
    """Ω = (0, 1): distances to the nearer wall."""

    dim: int = 1
    box: float | None = None

    def layer(self, X, delta):
        x = X[:, 0]
        return np.minimum(x, 1.0 - x) < delta

    def fluid_distance(self, X):
        return np.minimum(X[:, 0], 1.0 - X[:, 0])

    def ghost_distance(self, X, Y, variant):
        return np.where(X[:, 0] < 0.5, -Y[:, 0], Y[:, 0] - 1.0)


@dataclass(frozen=True)
class Hole2D:
    """Ω = [-2, 2]^2 \\ U, periodic, U the unit disk."""

    dim: int = 2
    box: float | None = L_BOX

    def layer(self, X, delta):
        return np.hypot(X[:, 0], X[:, 1]) < 1.0 + delta

    def fluid_distance(self, X):
        return np.hypot(X[:, 0], X[:, 1]) - 1.0

    def ghost_distance(self, X, Y, variant):
        if variant == "radial":
            return 1.0 - np.hypot(Y[:, 0], Y[:, 1])
        n = X / np.hypot(X[:, 0], X[:, 1])[:, None]
        return 1.0 - rowdot(Y, n)                   # |(p - y)·n|, p = n


def neighbour_pairs(X, Y, radius, box=None, self_pairs=False):
    """Pairs (i, j, z_ij = Y_j - X_i) with |z| < radius (periodic in a box [-box/2, box/2)^d).

    ``self_pairs`` keeps the pairs with z = 0 (X and Y the same set).
    """
    if box is None:
        tx, ty = cKDTree(X), cKDTree(Y)
    else:
        tx = cKDTree((X + box / 2) % box, boxsize=box)
        ty = cKDTree((Y + box / 2) % box, boxsize=box)
    a = tx.sparse_distance_matrix(ty, radius, output_type="ndarray")
    keep = a["v"] < radius * (1.0 - 1e-10)            # lattice points on the sphere: outside
    if not self_pairs:
        keep &= a["v"] > 0
    i, j = a["i"][keep], a["j"][keep]
    z = Y[j] - X[i]
    if box is not None:
        z = (z + box / 2) % box - box / 2
    return i, j, z


@dataclass
class ParticleOperator:
    """Sparse matrix of one method on one particle set, with timings (s) of its parts."""

    A: sp.csr_matrix
    time_bulk: float
    time_boundary: float
    time_distances: float
    n_ghost_pairs: int
    max_ratio: float


def bulk_matrix(X, V, delta, kernel: RadialKernel, c, geom):
    """sum_j V_j w_ij (u_i - u_j) over the interior particles, and the pairs it used."""
    i, j, z = neighbour_pairs(X, X, delta, geom.box)
    wv = c * kernel(np.sqrt(rowdot(z, z)), delta) * V[j]
    n = len(X)
    W = sp.csr_matrix((wv, (i, j)), shape=(n, n))
    return (sp.diags(np.asarray(W.sum(axis=1)).ravel()) - W).tocsr(), (i, j, z, wv)


class GhostPairs(NamedTuple):
    """Interior-ghost pairs (gi, gj, gz = Y_gj - X_gi) within delta, their weights
    wg = c w(|gz|) V_gj, and the time their search took (s)."""

    gi: np.ndarray
    gj: np.ndarray
    gz: np.ndarray
    wg: np.ndarray
    time: float


def ghost_pairs(X, Y, VY, delta, kernel: RadialKernel, c, geom) -> GhostPairs:
    """Interior-ghost pairs within delta and their weights (:class:`GhostPairs`)."""
    ta = time.perf_counter()
    gi, gj, gz = neighbour_pairs(X, Y, delta, geom.box)
    wg = c * kernel(np.sqrt(rowdot(gz, gz)), delta) * VY[gj]
    return GhostPairs(gi, gj, gz, wg, time.perf_counter() - ta)


@dataclass
class ProposedGeometry:
    """What (4.3)/(4.10) needs on one particle set, shared by ``proposed`` and
    ``proposed_volfrac`` (they differ only in the weights phi of the pairs):
    the layer particles, m_i, and for the pairs (i, j) within 2.3 delta of a layer
    particle the squared cross distance s^2 and the distance l_ij to the far arc."""

    lay: np.ndarray
    m: np.ndarray
    si: np.ndarray
    sj: np.ndarray
    s2: np.ndarray
    ell: np.ndarray
    time: float


def proposed_geometry(X, delta, geom, bulk) -> ProposedGeometry:
    """The normals n_i, m_i and far-arc lengths of the proposed closure (module docstring)."""
    ta = time.perf_counter()
    _, (i, j, z, wv) = bulk
    n = len(X)
    lay = np.flatnonzero(geom.layer(X, delta))
    pos = -np.ones(n, dtype=np.int64)
    pos[lay] = np.arange(lay.size)
    sel = pos[i] >= 0
    li, lz, lw = pos[i[sel]], z[sel], wv[sel]
    terms = lw[:, None] * lz          # bincount adds them in order, as np.add.at did, 5x faster
    mom = np.stack([np.bincount(li, weights=terms[:, k], minlength=lay.size) for k in range(X.shape[1])],
                   axis=1)
    m = np.linalg.norm(mom, axis=1)                  # sum_j V_j w_ij (x_j - x_i)·n_i
    nrm = mom / np.where(m > 0, m, 1.0)[:, None]     # m = 0: symmetric discrete ball, no closure
    si, sj, sz = neighbour_pairs(X[lay], X, 2.3 * delta, geom.box, self_pairs=True)
    t = rowdot(sz, nrm[si])
    s2 = rowdot(sz, sz) - t * t
    far = np.sqrt(np.clip(delta**2 - s2, 0.0, None))
    return ProposedGeometry(lay, m, si, sj, s2, far - t, time.perf_counter() - ta)


def assemble(method, X, V, Y, VY, delta, kernel: RadialKernel, c, geom, bulk=None, ghosts=None,
             proposed=None):
    """Particle operator of ``method`` (see the module docstring).

    Parameters
    ----------
    X, V : ndarray (n, dim), (n,)
        Interior particles and volumes.
    Y, VY : ndarray (k, dim), (k,)
        Ghost particles and volumes (used by ``constant`` and the Morris variants).
    delta : float
    kernel, c
        Kernel and its lattice normalisation.
    geom : Wall1D or Hole2D
    bulk, ghosts, proposed : optional
        ``bulk_matrix(...)``, ``ghost_pairs(...)`` and ``proposed_geometry(...)``,
        computed once per particle set. Their times count as if computed here:
        ``time_boundary`` includes the ghost search or ``proposed_geometry``, and
        ``time_distances`` of the proposed methods is the time of ``proposed_geometry``.
    """
    t0 = time.perf_counter()
    if bulk is None:
        bulk = bulk_matrix(X, V, delta, kernel, c, geom)
    B = bulk[0]
    t1 = time.perf_counter()
    n = len(X)
    t_dist, npairs, max_ratio = 0.0, 0, np.nan
    shared = 0.0                # time of the pieces computed once per particle set and passed in
    if method in ("proposed", "proposed_volfrac"):
        g = proposed if proposed is not None else proposed_geometry(X, delta, geom, bulk)
        shared = g.time if proposed is not None else 0.0
        if method == "proposed":
            phi = ((g.s2 < delta**2) & (g.ell > 0)).astype(float)
        else:
            phi = np.clip(g.ell / V[g.sj] ** (1.0 / X.shape[1]) + 0.5, 0.0, 1.0) * (g.s2 < delta**2)
        inI = (phi > 0) & (g.m[g.si] > 0)
        si, sj, ell, phi = g.si[inI], g.sj[inI], g.ell[inI], phi[inI]
        D = np.bincount(si, weights=phi * V[sj] * ell, minlength=g.lay.size)
        t_dist = g.time
        G = sp.csr_matrix(((g.m[si] / D[si]) * phi * V[sj], (g.lay[si], sj)), shape=(n, n))
        A = (B + G).tocsr()
        npairs = int(si.size)
    elif method in ("constant", "morris", "morris_capped", "morris_radial"):
        if ghosts is None:
            ghosts = ghost_pairs(X, Y, VY, delta, kernel, c, geom)
        else:
            shared = ghosts.time
        gi, gj, gz, wg, _ = ghosts
        beta = np.ones_like(wg)
        if method != "constant":
            ta = time.perf_counter()
            ratio = geom.ghost_distance(X[gi], Y[gj], "radial" if method == "morris_radial" else "tangent") \
                / geom.fluid_distance(X[gi])
            t_dist = time.perf_counter() - ta
            beta = 1.0 + ratio
            if method == "morris_capped":
                beta = np.minimum(beta, BETA_MAX)
            max_ratio = float(ratio.max()) if ratio.size else 0.0
        A = (B + sp.diags(np.bincount(gi, weights=wg * beta, minlength=n))).tocsr()
        npairs = int(gi.size)
    else:
        raise ValueError(f"method must be one of {METHODS_2D}, got {method!r}")
    return ParticleOperator(A, t1 - t0, time.perf_counter() - t1 + shared, t_dist, npairs, max_ratio)


def _scaled(A, V):
    """diag(V) A for a CSR matrix A, as A's entries scaled: the same products V_i a_ij as
    the sparse product ``sp.diags(V) @ A``, in A's order, in a fraction of its time."""
    return sp.csr_matrix((np.repeat(V, np.diff(A.indptr)) * A.data, A.indices, A.indptr), shape=A.shape)


def _skew(M):
    """||M - M^T||_F by scipy's CSR subtraction."""
    return float(np.linalg.norm((M - M.T.tocsr()).data))


def skew_norm(A, V):
    """||diag(V) A - (diag(V) A)^T||_F.  Adding a diagonal to A leaves it unchanged up to
    the order of the norm's sum (the diagonal cancels exactly and the off-diagonal
    entries are A's).

    Bit for bit ``spla.norm(sp.diags(V) @ A - (sp.diags(V) @ A).T)`` (:func:`_scaled`), in
    half the time.
    """
    return _skew(_scaled(sp.csr_matrix(A), V))


def asymmetry(A, V, skew=None):
    """||diag(V) A - (diag(V) A)^T||_F / ||diag(V) A||_F (0 for a V-weighted symmetric operator).

    ``skew``: the numerator when known, e.g. ``skew_norm(B, V)`` for A = B + a diagonal.
    diag(V) A is formed once for both norms."""
    A = A.tocsr()
    A.sum_duplicates()          # canonical: the entries of diag(V) A are V_i a_ij, in A's order
    M = _scaled(A, V)
    num = _skew(M) if skew is None else skew
    return float(num / np.linalg.norm(M.data))


def solve_direct(A, f):
    """Sparse LU solve and the 1-norm condition estimate ||A||_1 ||A^-1||_1: ||A||_1
    exactly (the largest column sum), ||A^-1||_1 by ``onenormest`` on the LU solves
    (a lower estimate; its random start comes from the job's seeded global generator)."""
    lu = spla.splu(A.tocsc())
    u = lu.solve(f)
    n = A.shape[0]
    inv = spla.LinearOperator((n, n), matvec=lu.solve, rmatvec=lambda v: lu.solve(v, trans="T"),
                              dtype=float)
    inv_norm = float(spla.onenormest(inv))
    return u, inv_norm, float(abs(A).sum(axis=0).max()) * inv_norm


#: delta/h from which the 2D particle systems are preconditioned by Jacobi instead of AMG:
#: with about pi (delta/h)^2 = 200 neighbours per row the matrix is so strongly
#: diagonally dominant that diagonal scaling needs 30-60 GMRES iterations, which cost
#: less than the smoothed-aggregation set-up and V-cycles on these dense rows
#: (level r8-0.32: 7.6 s against 11.1 s); at delta/h = 4 Jacobi needs 8 times the time of AMG.
JACOBI_MIN_RATIO = 8.0


def jacobi_preconditioner(A):
    """Diagonal scaling v -> v / diag(A) as a LinearOperator."""
    dinv = 1.0 / A.diagonal()
    n = A.shape[0]
    return spla.LinearOperator((n, n), matvec=lambda v: dinv * np.ravel(v), dtype=dinv.dtype)


#: pyamg options of :func:`amg_preconditioner`: one Gauss-Seidel sweep before (forward) and
#: after (backward) the coarse correction instead of pyamg's default symmetric sweeps (two
#: each), and a sparse LU of the coarsest level instead of its pseudo-inverse by SVD. The
#: cycle stays symmetric. Levels r4-0.1 and r2-0.05: 12-14 and 12-21 GMRES iterations
#: against 9-13 and 9-17, 1.5-2 s less each (a fifth); on h = delta^2 no faster; errors
#: equal those of the default cycle to 6e-8 relative (GMRES rtol 1e-8).
AMG_OPTIONS = {"symmetry": "symmetric", "max_coarse": 500, "coarse_solver": "splu",
               "presmoother": ("gauss_seidel", {"sweep": "forward"}),
               "postsmoother": ("gauss_seidel", {"sweep": "backward"})}


def amg_preconditioner(A_sym):
    """Smoothed-aggregation V-cycle of a symmetric positive definite matrix (pyamg,
    :data:`AMG_OPTIONS`).

    The same hierarchy and the same cycle as ``ml.aspreconditioner(cycle="V")``, applied
    by :func:`v_cycle`, which gives bit-identical results without the two residual
    norms pyamg's ``solve`` computes around each cycle (two fine-level products that
    change nothing).
    """
    import pyamg

    ml = pyamg.smoothed_aggregation_solver(A_sym.tocsr(), **AMG_OPTIONS)
    n = ml.levels[0].A.shape[0]
    return spla.LinearOperator((n, n), matvec=lambda b: v_cycle(ml, b), dtype=ml.levels[0].A.dtype)


def v_cycle(ml, b):
    """One V-cycle of the pyamg hierarchy ``ml`` from a zero initial guess.

    What ``ml.solve(b, maxiter=1, cycle="V")`` returns (pyamg 5.4, ``MultilevelSolver``:
    pre-smoothing, residual, restriction, the coarser levels, prolongation, post-smoothing;
    the coarsest level solved directly), without its initial and final residual norms.
    """
    b = np.ravel(b)
    if len(ml.levels) == 1:
        return ml.coarse_solver(ml.levels[0].A, b)
    x = np.zeros_like(b)
    _v_cycle(ml, 0, x, b)
    return x


def _v_cycle(ml, lvl, x, b):
    level = ml.levels[lvl]
    level.presmoother(level.A, x, b)
    coarse_b = level.R @ (b - level.A @ x)
    coarse_x = np.zeros_like(coarse_b)
    if lvl == len(ml.levels) - 2:
        coarse_x[:] = ml.coarse_solver(ml.levels[-1].A, coarse_b)
    else:
        _v_cycle(ml, lvl + 1, coarse_x, coarse_b)
    x += level.P @ coarse_x
    level.postsmoother(level.A, x, b)


def solve_gmres(A, f, M, rtol=1e-10, restart=60, maxiter=600):
    """GMRES with preconditioner M; returns u and the number of inner iterations."""
    it = [0]

    def cb(_):
        it[0] += 1

    u, flag = spla.gmres(A, f, M=M, rtol=rtol, atol=0.0, restart=restart, maxiter=maxiter,
                         callback=cb, callback_type="pr_norm")
    res = np.linalg.norm(A @ u - f) / np.linalg.norm(f)
    if flag != 0 and res > 1e-6:
        raise RuntimeError(f"GMRES did not converge (flag {flag}, relative residual {res:.2e})")
    return u, it[0]
