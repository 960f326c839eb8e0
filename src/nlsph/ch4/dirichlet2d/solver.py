"""Discrete nonlocal Dirichlet problems on Ω = [-2, 2]^2 \\ U (periodic square, unit hole).

Three ways to close the nonlocal operator at the hole (§4.2, §4.2.1):

``proposed``  eq. (4.10): a(x) u(x) - int_Ω u(y) (w - b(x) chi_I(x)(y)) dy, with
              a = w |B∩Ω|, b = (int_{B∩Ω} (y-x)·n w dy) / (int_I |q_n(y) - y| dy),
              n = n_delta(x) radial and I = I_delta(x) of notes item 24, for x in the
              delta-layer; L_delta elsewhere.
``morris``    eq. (4.6)/(4.7) in 2D: ghost values u(y) = -u(x) |(p-y)·n| / |x-p| for
              y in U (p the nearest boundary point, no cap: notes item 21).
``constant``  eq. (4.5): u = 0 in U.
``morris_capped``  Morris with the SPH cap beta = min(1.5, 1 + d_ghost/d_fluid) (notes item 21),
              d_ghost = |(p-y)·n| as in ``morris``.
``morris_radial``  Morris with the ghost distance to the circle, d_ghost = 1 - |y|.

Bulk nodes (whose whole stencil lies in Ω) use one moment-fitted stencil applied by
FFT on the periodic grid; the remaining nodes within delta + h of the hole get
per-node moment-fitted rows (a sparse matrix).  Unknowns are the nodes of Ω (|x| > 1).
The linear systems are solved by GMRES preconditioned with algebraic multigrid on
the 5-point Laplacian (the local limit of the nonlocal operator).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import geometry as geo
from .weights import (REGION_BALL, REGION_BALL_OMEGA, REGION_STRIP, base_weights, fit_weights,
                      offsets)

METHODS = ("proposed", "morris", "constant", "morris_capped", "morris_radial")
BETA_MAX = 1.5  # Morris, Fox & Zhu (1997), notes item 21
L_BOX = 4.0


def grid(N):
    """Nodes x_i = -2 + i h, h = 4/N, of the periodic square (arrays (N, N), indexing 'ij')."""
    h = L_BOX / N
    x = -2.0 + h * np.arange(N)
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
    """Assembled discrete operator of one method on one grid (see module docstring)."""

    method: str
    delta: float
    N: int
    q: int = 6
    degree: int = 3
    info: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}, got {self.method!r}")
        t0 = time.perf_counter()
        d, N = self.delta, self.N
        X1, X2, h = grid(N)
        self.h = h
        self.w = geo.kernel_value(d)
        R2 = X1**2 + X2**2
        self.omega = R2 > 1.0 + 1e-12
        self.idx = np.flatnonzero(self.omega.ravel())
        self.pos = -np.ones(N * N, dtype=np.int64)
        self.pos[self.idx] = np.arange(self.idx.size)
        self.x = np.stack([X1.ravel()[self.idx], X2.ravel()[self.idx]], axis=1)
        # bulk stencil, applied by FFT
        I, Wb, res_b = bulk_stencil(d, h, q=8)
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
        d, h, w, N = self.delta, self.h, self.w, self.N
        x = self.x[near]
        r = self.r[near]
        I, Z = offsets(d + h, h)
        W0 = base_weights(REGION_BALL_OMEGA, x, Z, h, d, self.q)
        M = geo.region_moments(x, d, self.degree)
        W, res = fit_weights(W0, Z, M, d, self.degree)
        self.info["near_moment_residual"] = float(res.max())
        self.info["near_min_weight_ratio"] = float((W.min(axis=1) / W.max(axis=1)).min())
        W *= w
        diag = np.zeros(len(near))
        rows, cols, vals = [], [], []
        cut = r < 1.0 + d
        if self.method == "constant":
            diag[:] = w * np.pi * d * d
        elif self.method == "morris":
            diag[:] = w * np.pi * d * d
            lz1, lz2, lw = geo.lens_rule(x[cut], d)
            ml = geo.moments(lz1, lz2, lw, d, 1)
            n = x[cut] / r[cut, None]
            m1n = d * (ml[:, 1] * n[:, 0] + ml[:, 2] * n[:, 1])
            # (w/|x-p|) int_{B\Ω} |(p - y)·n| dy, |(p-y)·n| = -(r-1) - z·n on the lens
            diag[cut] += w * (-(r[cut] - 1.0) * ml[:, 0] - m1n) / (r[cut] - 1.0)
        elif self.method in ("morris_capped", "morris_radial"):
            diag[:] = w * np.pi * d * d
            lz1, lz2, lw = geo.lens_rule(x[cut], d)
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
            bhat = m1 / Zn
            Is, Zs = offsets(1.6 * d + h, h)
            V0 = base_weights(REGION_STRIP, x[cut], Zs, h, d, self.q)
            Ms = geo.moments(sz1, sz2, sw, d, self.degree)
            V, res_s = fit_weights(V0, Zs, Ms, d, self.degree)
            self.info["strip_moment_residual"] = float(res_s.max())
            self.bhat, self.Zn, self.m1 = bhat, Zn, m1
            ci = np.flatnonzero(cut)
            self._append(rows, cols, vals, ci, near, Is, bhat[:, None] * V)
        self._append(rows, cols, vals, np.arange(len(near)), near, I, -W)
        rows.append(np.arange(len(near)))
        cols.append(near)
        vals.append(diag)
        rows, cols, vals = map(np.concatenate, (rows, cols, vals))
        S = sp.csr_matrix((vals, (rows, cols)), shape=(len(near), self.idx.size))
        S.sum_duplicates()
        self.diag_near = S.diagonal(k=0) if False else None
        return S

    def _append(self, rows, cols, vals, local, near, I, Wmat):
        N = self.N
        g = self.idx[near[local]]
        gi, gj = np.divmod(g, N)
        ci = (gi[:, None] + I[None, :, 0]) % N
        cj = (gj[:, None] + I[None, :, 1]) % N
        col = self.pos[ci * N + cj]
        keep = Wmat != 0
        if np.any(col[keep] < 0):
            raise RuntimeError("a quadrature weight fell on a node of U")
        rows.append(np.broadcast_to(local[:, None], Wmat.shape)[keep])
        cols.append(col[keep])
        vals.append(Wmat[keep])

    # ------------------------------------------------------------------ operator
    def matvec(self, v):
        """Apply the discrete operator to nodal values v on Ω (length n_unknowns)."""
        N = self.N
        full = np.zeros(N * N)
        full[self.idx] = v
        c = np.fft.irfft2(np.fft.rfft2(full.reshape(N, N)) * self.K_hat, s=(N, N)).ravel()
        out = self.d_bulk * v - c[self.idx]
        out[self.near] = self.S @ v
        return out

    def operator(self):
        n = self.idx.size
        return spla.LinearOperator((n, n), matvec=self.matvec, dtype=float)

    def preconditioner(self):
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

    def solve(self, f, rtol=1e-10, restart=60, maxiter=2000):
        """GMRES for A u = f (f at the nodes of Ω); returns u and solver statistics."""
        t0 = time.perf_counter()
        M = self.preconditioner()
        t1 = time.perf_counter()
        it = [0]

        def cb(_):
            it[0] += 1

        u, flag = spla.gmres(self.operator(), f, M=M, rtol=rtol, atol=0.0, restart=restart,
                             maxiter=maxiter, callback=cb, callback_type="pr_norm")
        t2 = time.perf_counter()
        res = np.linalg.norm(self.matvec(u) - f) / np.linalg.norm(f)
        if flag != 0 or res > 100 * rtol:
            raise RuntimeError(f"GMRES did not converge (flag {flag}, relative residual {res:.2e})")
        self.info.update(iterations=it[0], residual=float(res), precond_s=t1 - t0, solve_s=t2 - t1)
        return u
