"""Discrete nonlocal Dirichlet problems on Ω = [-2, 2]^2 \\ U (periodic square, unit hole).

(``box`` > 4 enlarges the square and dilates the grid about the hole; the default is 4.)

Three ways to close the nonlocal operator at the hole (§4.2, §4.2.1):

``proposed``  eq. (4.10): a(x) u(x) - int_Ω u(y) (w - b(x) chi_I(x)(y)) dy, with
              a = w |B∩Ω|, b = (int_{B∩Ω} (y-x)·n w dy) / (int_I |q_n(y) - y| dy),
              n = n_delta(x) radial and I = I_delta(x) of reading 24, for x in the
              delta-layer; L_delta elsewhere.
``morris``    eq. (4.6)/(4.7) in 2D: ghost values u(y) = -u(x) |(p-y)·n| / |x-p| for
              y in U (p the nearest boundary point, no cap: reading 21).
``constant``  eq. (4.5): u = 0 in U.
``morris_capped``  Morris with the SPH cap beta = min(1.5, 1 + d_ghost/d_fluid) (reading 21),
              d_ghost = |(p-y)·n| as in ``morris``.
``morris_radial``  Morris with the ghost distance to the circle, d_ghost = 1 - |y|.

Bulk nodes (whose whole stencil lies in Ω) use one moment-fitted stencil applied by
FFT on the periodic grid; the remaining nodes within delta + h of the hole get
per-node moment-fitted rows (a sparse matrix).  Unknowns are the nodes of Ω (|x| > 1).
The linear systems are solved by right-preconditioned GMRES; the preconditioner
inverts the bulk symbol by FFT on the full periodic grid, the residual extended into
the hole by its odd Kelvin image (so that the periodic inverse nearly vanishes on the
circle), and adds Jacobi sweeps on the near-hole rows.  The zero extension
(``precond="fft"``, the former default) and the former AMG preconditioner on the
5-point Laplacian are kept as options.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numba as nb
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import METHODS
from . import geometry as geo
from .weights import (REGION_BALL, REGION_BALL_OMEGA, REGION_STRIP, base_weights, fit_weights,
                      offsets)

from nlsph.pipeline.runner import numbacache

numbacache.register()   # before the cache=True kernels: a cache that does not depend on the checkout's path

BETA_MAX = 1.5  # Morris, Fox & Zhu (1997), reading 21
L_BOX = 4.0


def warm_up() -> None:
    """Compile (or load from numba's cache) every kernel of the assembly and the operator,
    once per process, under the 2D compile lock (``nlsph.pipeline.runner.compilelock.warm_once``): one
    small proposed operator reaches all of them with the argument types of every method
    and grid (the Morris lens rule is the strip rule's kernel; tests/test_compilelock.py).
    Warm, it costs 4 ms beyond loading the cache."""
    from nlsph.pipeline.runner.compilelock import warm_once

    def small_operator():
        D = Discretization("proposed", 0.4, 20)
        D.matvec(np.ones(D.idx.size))

    warm_once("ch4-2d", small_operator)


def grid(N, box=L_BOX):
    """Nodes x_i = -box/2 + i h, h = box/N, of the periodic square (arrays (N, N), indexing 'ij').

    The default box = 4 gives x_i = -2 + i h, h = 4/N.  A larger box dilates the grid
    about the centre of the hole (used by ``stress_boundary`` to put a ring of nodes
    at a chosen distance from the circle); the manufactured solution vanishes for
    |x| >= 2, so it stays a periodic solution for any box >= 4.
    """
    h = box / N
    x = -0.5 * box + h * np.arange(N)
    X1, X2 = np.meshgrid(x, x, indexing="ij")
    return X1, X2, h


def bulk_stencil(delta, h, q=8, degree=4):
    """Moment-fitted weights (without the kernel constant) of B_delta(0) on the grid.

    Exact for monomials of degree <= ``degree``; returns integer offsets and weights.
    """
    I, Z = offsets(delta + h, h)
    W0 = base_weights(REGION_BALL, np.zeros((1, 2)), Z, h, delta, q)
    keep = W0[0] > 0
    I, Z, W0 = I[keep], Z[keep], W0[:, keep]
    bz1, bz2, bw = geo.ball_rule(delta)
    M = geo.moments(bz1[None], bz2[None], bw[None], delta, degree)
    W, res = fit_weights(W0, Z, M, delta, degree)
    return I, W[0], float(res[0])


@dataclass
class Discretization:
    """Assembled discrete operator of one method on one grid (see module docstring).

    ``chunk``: the near-hole rows are assembled in blocks of at most this many nodes
    (None: all at once), which bounds the temporaries of the quadrature rules; the
    matrix is the same bit for bit whatever the block size."""

    method: str
    delta: float
    N: int
    q: int = 6
    degree: int = 3
    info: dict = field(default_factory=dict)
    box: float = L_BOX
    chunk: int | None = 512

    def __post_init__(self):
        if self.method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}, got {self.method!r}")
        warm_up()
        t0 = time.perf_counter()
        self._stats = {"matvec_s": 0.0, "matvecs": 0, "precond_apply_s": 0.0}
        d, N = self.delta, self.N
        X1, X2, h = grid(N, self.box)
        self.h = h
        self.w = geo.kernel_value(d)
        R2 = X1**2 + X2**2
        self.omega = R2 > 1.0 + 1e-12
        self.mask = self.omega.ravel()
        self.idx = np.flatnonzero(self.mask)
        self.pos = -np.ones(N * N, dtype=np.int64)
        self.pos[self.idx] = np.arange(self.idx.size)
        self.x = np.stack([X1.ravel()[self.idx], X2.ravel()[self.idx]], axis=1)
        # bulk stencil, applied by FFT
        I, Wb, res_b = bulk_stencil(d, h, q=8)
        self.I_bulk, self.W_bulk = I, self.w * Wb
        K = np.zeros((N, N))
        np.add.at(K, (I[:, 0] % N, I[:, 1] % N), self.w * Wb)
        self.K_hat = np.fft.rfft2(K)
        self.d_bulk = self.w * Wb.sum()
        reach = np.abs(I * h).max() * np.sqrt(2.0) + 1e-12
        r = np.hypot(self.x[:, 0], self.x[:, 1])
        self.r = r
        near = np.flatnonzero(r < 1.0 + max(np.hypot(*(I * h).T).max(), d) + 1e-12)
        self.near = near
        self.S = self._near_rows(near)
        self.info.update(n_unknowns=int(self.idx.size), n_near=int(near.size),
                         stencil_size=int(Wb.size), bulk_moment_residual=res_b,
                         nnz_near=int(self.S.nnz), assemble_s=time.perf_counter() - t0,
                         h=h, reach=reach)

    # ------------------------------------------------------------------ near-hole rows
    def _near_rows(self, near):
        """Sparse rows (len(near), n_unknowns) of the near-hole nodes, assembled in blocks
        of at most ``chunk`` nodes (all of them at once for chunk=None).

        Every quantity of a row (base weights, moments, lens and strip rules, the fit)
        depends on that row's node only, and each block's entries reach the CSR
        conversion in the order of the all-at-once assembly, so the matrix is the same
        bit for bit (tests/test_dirichlet2d.py); only the temporaries shrink: the lens
        and strip rules hold 512 points per node, 5-6 arrays of them alive at once
        (870 MB for the 17,560 near nodes at delta = 0.025, h = delta/8)."""
        step = len(near) if not self.chunk else int(self.chunk)
        stats = {"near_moment_residual": [], "near_min_weight_ratio": [],
                 "strip_moment_residual": []}
        blocks, extra = [], {"bhat": [], "Zn": [], "m1": []}
        for a in range(0, len(near), max(step, 1)):
            S, st, ex = self._near_block(near[a:a + step])
            blocks.append(S)
            for k, v in st.items():
                stats[k].append(v)
            for k, v in ex.items():
                extra[k].append(v)
        self.info["near_moment_residual"] = float(max(stats["near_moment_residual"]))
        self.info["near_min_weight_ratio"] = float(min(stats["near_min_weight_ratio"]))
        if stats["strip_moment_residual"]:
            self.info["strip_moment_residual"] = float(max(stats["strip_moment_residual"]))
            self.bhat, self.Zn, self.m1 = (np.concatenate(extra[k]) for k in ("bhat", "Zn", "m1"))
        S = blocks[0] if len(blocks) == 1 else sp.vstack(blocks, format="csr")
        return S

    def _near_block(self, near):
        d, h, w = self.delta, self.h, self.w
        x = self.x[near]
        r = self.r[near]
        stats, extra = {}, {}
        I, Z = offsets(d + h, h)
        W0 = base_weights(REGION_BALL_OMEGA, x, Z, h, d, self.q)
        cut = r < 1.0 + d
        # the Morris closures integrate over the lens too: one rule for both
        lens = geo.lens_rule(x[cut], d) if self.method.startswith("morris") else None
        M = geo.region_moments(x, d, self.degree, lens=lens)
        W, res = fit_weights(W0, Z, M, d, self.degree)
        del W0
        stats["near_moment_residual"] = float(res.max())
        stats["near_min_weight_ratio"] = float((W.min(axis=1) / W.max(axis=1)).min())
        W *= w
        diag = np.zeros(len(near))
        rows, cols, vals = [], [], []
        if self.method == "constant":
            diag[:] = w * np.pi * d * d
        elif self.method == "morris":
            diag[:] = w * np.pi * d * d
            lz1, lz2, lw = lens
            ml = geo.moments(lz1, lz2, lw, d, 1)
            n = x[cut] / r[cut, None]
            m1n = d * (ml[:, 1] * n[:, 0] + ml[:, 2] * n[:, 1])
            # (w/|x-p|) int_{B\Ω} |(p - y)·n| dy, |(p-y)·n| = -(r-1) - z·n on the lens
            diag[cut] += w * (-(r[cut] - 1.0) * ml[:, 0] - m1n) / (r[cut] - 1.0)
        elif self.method in ("morris_capped", "morris_radial"):
            diag[:] = w * np.pi * d * d
            lz1, lz2, lw = lens
            n = x[cut] / r[cut, None]
            dfl = (r[cut] - 1.0)[:, None]
            if self.method == "morris_radial":
                dgh = 1.0 - np.hypot(x[cut, 0, None] + lz1, x[cut, 1, None] + lz2)
            else:
                dgh = -dfl - (lz1 * n[:, :1] + lz2 * n[:, 1:])
                dgh = np.minimum(dgh / dfl, BETA_MAX - 1.0) * dfl
            # ghost value (1 - beta) u(x), beta = 1 + d_ghost/d_fluid (capped): w int_{B\Ω} (beta - 1) dy
            diag[cut] += w * np.sum(lw * dgh, axis=1) / dfl[:, 0]
        else:
            diag[:] = w * M[:, 0]  # a(x) = w |B ∩ Ω|
            n = x[cut] / r[cut, None]
            m1 = w * d * (M[cut, 1] * n[:, 0] + M[cut, 2] * n[:, 1])
            sz1, sz2, sw, dist = geo.strip_rule(x[cut], d)
            Zn = np.sum(sw * dist, axis=1)           # int_I |q_n(y) - y| dy
            del dist
            bhat = m1 / Zn
            Is, Zs = offsets(1.6 * d + h, h)
            V0 = base_weights(REGION_STRIP, x[cut], Zs, h, d, self.q)
            Ms = geo.moments(sz1, sz2, sw, d, self.degree)
            del sz1, sz2, sw
            V, res_s = fit_weights(V0, Zs, Ms, d, self.degree)
            del V0
            stats["strip_moment_residual"] = float(res_s.max()) if res_s.size else 0.0
            extra.update(bhat=bhat, Zn=Zn, m1=m1)
            ci = np.flatnonzero(cut)
            V *= bhat[:, None]
            self._append(rows, cols, vals, ci, near, Is, V)
            del V
        del lens
        self._append(rows, cols, vals, np.arange(len(near)), near, I, -W)
        del W
        rows.append(np.arange(len(near)))
        cols.append(near)
        vals.append(diag)
        rows, cols, vals = map(np.concatenate, (rows, cols, vals))
        S = sp.csr_matrix((vals, (rows, cols)), shape=(len(near), self.idx.size))
        S.sum_duplicates()
        return S, stats, extra

    def _append(self, rows, cols, vals, local, near, I, Wmat):
        r, c, v, bad = _row_entries(local, self.idx[near[local]], np.ascontiguousarray(I),
                                    np.ascontiguousarray(Wmat), self.pos, self.N)
        if bad:
            raise RuntimeError("a quadrature weight fell on a node of U")
        rows.append(r)
        cols.append(c)
        vals.append(v)

    # ------------------------------------------------------------------ operator
    def matvec(self, v):
        """Apply the discrete operator to nodal values v on Ω (length n_unknowns)."""
        t0 = time.perf_counter()
        N = self.N
        full = np.zeros(N * N)
        full[self.mask] = v
        c = np.fft.irfft2(np.fft.rfft2(full.reshape(N, N)) * self.K_hat, s=(N, N)).ravel()
        out = self.d_bulk * v - c[self.mask]
        out[self.near] = self.S @ v
        self._stats["matvec_s"] += time.perf_counter() - t0
        self._stats["matvecs"] += 1
        return out

    def operator(self):
        n = self.idx.size
        return spla.LinearOperator((n, n), matvec=self.matvec, dtype=float)

    def preconditioner(self, kind="image", sweeps=3, r0=0.5):
        """Approximate inverse of the operator, a function r -> z.

        ``"image"`` (default): invert the Fourier symbol d_bulk - K_hat(k) of the
        periodic bulk stencil on the full grid, the residual extended into the hole U
        by its odd Kelvin image, r(x) = -|x|^-4 chi(|x|) r(x/|x|^2) for x in U (bilinear
        interpolation from the nodes of Ω, chi a smooth cut-off from 1 at |x| = 1 to 0 at
        |x| = r0, so that the images x/|x|^2 stay in the square); result restricted to
        Ω, mean mode given the symbol of the lowest nonzero mode; then ``sweeps`` Jacobi
        corrections on the near-hole rows, z_i += (r - A z)_i / A_ii.
        ``"fft"``: the same with the residual extended by zero into U (the former
        default).
        Bulk rows of A equal the periodic stencil, so A M = I except on the near-hole
        rows, whichever extension is used.  With the zero extension the near-hole block
        of A M has real outlying eigenvalues for the angular modes cos(j theta),
        sin(j theta), with lambda_j - 1 falling like 1/j and doubling when delta halves
        (up to 2.5 at delta = 0.1, 4.2 at delta = 0.05), so the iterations grow as delta
        shrinks (13, 17, 22 at delta = 0.1, 0.05, 0.025, h = delta/8); the odd image
        makes the periodic inverse nearly vanish on the circle, as the Dirichlet
        solution does, and the iterations stay at 9-12.  The Jacobi sweeps carry
        Morris' large ghost diagonals (Morris at delta = 0.05, N = 640: 291 iterations
        with the bare FFT inverse, 23 with these sweeps).
        ``"amg"``: the former AMG V-cycle on the 5-point Laplacian (kept for comparison).
        """
        if kind == "amg":
            return self._amg_preconditioner().matvec
        if kind not in ("image", "fft"):
            raise ValueError(f"kind must be 'image', 'fft' or 'amg', got {kind!r}")
        N, mask, near, S = self.N, self.mask, self.near, self.S
        sym = (self.d_bulk - self.K_hat).real           # even stencil: real symbol
        sym[0, 0] = sym[0, 1]                            # mean mode: zero in the bulk symbol
        inv_sym = 1.0 / sym
        inv_dn = 1.0 / S[np.arange(near.size), near].A1
        stats = self._stats
        hole, Q = (self._kelvin_image(r0) if kind == "image"
                   else (np.zeros(0, np.int64), sp.csr_matrix((0, self.idx.size))))

        def apply(r):
            t0 = time.perf_counter()
            full = np.zeros(N * N)
            full[mask] = r
            full[hole] = Q @ r
            z = np.fft.irfft2(np.fft.rfft2(full.reshape(N, N)) * inv_sym, s=(N, N)).ravel()[mask]
            rn = r[near]
            for _ in range(sweeps):
                z[near] += (rn - S @ z) * inv_dn
            stats["precond_apply_s"] += time.perf_counter() - t0
            return z

        return apply

    def _kelvin_image(self, r0=0.5):
        """Grid nodes x of U with |x| > r0 and the sparse map r -> -|x|^-4 chi(|x|) r(x/|x|^2).

        r(x/|x|^2) is bilinear interpolation from the four grid nodes around the image
        point, the weights renormalised over those that lie in Ω (at least one does:
        the cell contains the image point, which lies outside the convex hole), and
        zero for nodes on the circle, whose image is the node itself.
        chi(t) = s^2 (3 - 2 s), s = (t - r0)/(1 - r0).  For r0 >= 0.5 the images stay
        in the disk of radius 2, inside the square (no periodic wrap).
        """
        if not 0.5 <= r0 < 1.0:
            raise ValueError(f"r0={r0} must lie in [0.5, 1)")
        N, h = self.N, self.h
        box = np.arange(int(np.floor(1.0 / h)) + 2)         # grid indices of |x_k| <= 1 + h
        box = np.unique(np.concatenate([N // 2 - box, N // 2 + box]) % N)
        gi, gj = (a.ravel() for a in np.meshgrid(box, box, indexing="ij"))
        X1, X2 = -2.0 + h * gi, -2.0 + h * gj
        R = np.hypot(X1, X2)
        g = gi * N + gj
        sel = ~self.mask[g] & (R > r0)
        hole, X1, X2, rr = g[sel], X1[sel], X2[sel], R[sel]
        order = np.argsort(hole)
        hole, X1, X2, rr = hole[order], X1[order], X2[order], rr[order]
        g1 = (X1 / rr**2 + 2.0) / h
        g2 = (X2 / rr**2 + 2.0) / h
        i1, i2 = np.floor(g1).astype(np.int64), np.floor(g2).astype(np.int64)
        t1, t2 = g1 - i1, g2 - i2
        rows, cols, vals = [], [], []
        for a, wa in ((0, 1.0 - t1), (1, t1)):
            for b, wb in ((0, 1.0 - t2), (1, t2)):
                c = self.pos[((i1 + a) % N) * N + (i2 + b) % N]
                ok = c >= 0
                rows.append(np.flatnonzero(ok))
                cols.append(c[ok])
                vals.append((wa * wb)[ok])
        Q = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                          shape=(hole.size, self.idx.size))
        wsum = np.asarray(Q.sum(axis=1)).ravel()   # 0 only for nodes on the circle (image 0)
        s = np.clip((rr - r0) / (1.0 - r0), 0.0, 1.0)
        scale = -s * s * (3.0 - 2.0 * s) * rr**-4.0 / np.where(wsum > 0.0, wsum, np.inf)
        Q = sp.diags(scale) @ Q
        return hole, Q.tocsr()

    def _amg_preconditioner(self):
        """AMG V-cycle for -Delta_h (5-point, zero at nodes of U) plus the extra diagonal of the rows."""
        import pyamg

        N, h = self.N, self.h
        gi, gj = np.divmod(self.idx, N)
        rows, cols, vals = [np.arange(self.idx.size)], [np.arange(self.idx.size)], [np.full(self.idx.size, 4 / h**2)]
        for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            c = self.pos[((gi + di) % N) * N + (gj + dj) % N]
            ok = c >= 0
            rows.append(np.flatnonzero(ok))
            cols.append(c[ok])
            vals.append(np.full(ok.sum(), -1 / h**2))
        extra = np.zeros(self.idx.size)
        dn = self.S[np.arange(len(self.near)), self.near].A1
        extra[self.near] = np.clip(dn - self.d_bulk, 0.0, None)
        rows.append(np.arange(self.idx.size))
        cols.append(np.arange(self.idx.size))
        vals.append(extra)
        P = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                          shape=(self.idx.size,) * 2)
        ml = pyamg.smoothed_aggregation_solver(P, symmetry="symmetric", max_coarse=500)
        return ml.aspreconditioner(cycle="V")

    def solve(self, f, rtol=1e-10, restart=60, maxiter=2000, precond="image"):
        """Right-preconditioned GMRES for A u = f (f at the nodes of Ω); returns u.

        Stops when the true residual ||f - A u|| <= rtol ||f||.  ``info`` gets
        iterations, the relative residual, precond_setup_s (also as precond_s),
        solve_s (GMRES), operator_apply_s (time in the n_matvec operator applications
        during GMRES) and precond_apply_s (time in preconditioner applications).
        """
        t0 = time.perf_counter()
        M = self.preconditioner(precond)
        t1 = time.perf_counter()
        self._stats.update(matvec_s=0.0, matvecs=0, precond_apply_s=0.0)
        u, its = gmres_right(self.matvec, M, f, rtol=rtol, restart=restart, maxiter=maxiter)
        t2 = time.perf_counter()
        apply_s, n_mv = self._stats["matvec_s"], self._stats["matvecs"]
        res = np.linalg.norm(self.matvec(u) - f) / np.linalg.norm(f)
        if res > 100 * rtol:
            raise RuntimeError(f"GMRES did not converge ({its} iterations, relative residual {res:.2e})")
        self.info.update(iterations=its, residual=float(res), precond=precond,
                         precond_setup_s=t1 - t0, precond_s=t1 - t0, solve_s=t2 - t1,
                         operator_apply_s=apply_s, n_matvec=n_mv,
                         precond_apply_s=self._stats["precond_apply_s"])
        return u


@nb.njit(cache=True)
def _row_entries(local, g, I, Wmat, pos, N):
    # nonzero (row, column, value) of rows local with grid nodes g and stencil offsets I
    m, k = Wmat.shape
    cnt = 0
    for a in range(m):
        for b in range(k):
            if Wmat[a, b] != 0.0:
                cnt += 1
    rows = np.empty(cnt, np.int64)
    cols = np.empty(cnt, np.int64)
    vals = np.empty(cnt)
    bad = False
    t = 0
    for a in range(m):
        gi, gj = g[a] // N, g[a] % N
        for b in range(k):
            if Wmat[a, b] != 0.0:
                c = pos[((gi + I[b, 0]) % N) * N + (gj + I[b, 1]) % N]
                bad |= c < 0
                rows[t], cols[t], vals[t] = local[a], c, Wmat[a, b]
                t += 1
    return rows, cols, vals, bad


def gmres_right(matvec, psolve, b, rtol=1e-10, restart=60, maxiter=2000):
    """GMRES(restart) with right preconditioning, A M y = b, u = M y.

    Parameters
    ----------
    matvec, psolve : callable
        v -> A v and r -> M r on arrays of shape (n,).
    b : ndarray, shape (n,)
        Right-hand side.
    rtol : float
        Stop when the residual ||b - A u|| (the true one: right preconditioning
        minimises it directly) is at most rtol ||b||.
    restart, maxiter : int
        Krylov dimension per cycle and total number of iterations.

    Returns
    -------
    u : ndarray, shape (n,)
    iterations : int

    Notes
    -----
    Classical Gram-Schmidt, two matrix-vector products with the basis instead of
    one dot and one axpy per basis vector (modified Gram-Schmidt), repeated when
    the norm drops below 0.7 of its value (Daniel-Gragg-Kaufman-Stewart), which
    keeps the orthogonality of modified Gram-Schmidt or better.  Givens rotations on
    the Hessenberg matrix give the residual norm at every step.
    """
    n = b.size
    bnorm = np.linalg.norm(b)
    u = np.zeros(n)
    if bnorm == 0.0:
        return u, 0
    V = np.empty((restart + 1, n))
    r = b.copy()
    its = 0
    while True:
        beta = np.linalg.norm(r)
        if beta <= rtol * bnorm or its >= maxiter:
            return u, its
        V[0] = r / beta
        H = np.zeros((restart + 1, restart))
        g = np.zeros(restart + 1)
        g[0] = beta
        cs, sn = np.zeros(restart), np.zeros(restart)
        for k in range(restart):
            w = matvec(psolve(V[k]))
            its += 1
            w0 = np.linalg.norm(w)
            h = V[:k + 1] @ w
            w -= h @ V[:k + 1]
            hn = np.linalg.norm(w)
            if hn < 0.7 * w0:                # cancellation: orthogonalise again (DGKS)
                h2 = V[:k + 1] @ w
                w -= h2 @ V[:k + 1]
                h += h2
                hn = np.linalg.norm(w)
            H[:k + 1, k] = h
            H[k + 1, k] = hn
            if hn > 0.0:
                V[k + 1] = w / hn
            for i in range(k):
                a, c = H[i, k], H[i + 1, k]
                H[i, k], H[i + 1, k] = cs[i] * a + sn[i] * c, -sn[i] * a + cs[i] * c
            den = np.hypot(H[k, k], H[k + 1, k])
            cs[k], sn[k] = H[k, k] / den, H[k + 1, k] / den
            H[k, k], H[k + 1, k] = den, 0.0
            g[k + 1], g[k] = -sn[k] * g[k], cs[k] * g[k]
            if abs(g[k + 1]) <= rtol * bnorm or its >= maxiter or hn == 0.0:
                break
        y = np.linalg.solve(np.triu(H[:k + 1, :k + 1]), g[:k + 1])
        u += psolve(y @ V[:k + 1])
        r = b - matvec(u)
