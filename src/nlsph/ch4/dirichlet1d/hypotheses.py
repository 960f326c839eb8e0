"""Experiment ``dirichlet_1d_hypotheses``: the hypotheses of sections 4.1-4.2 on the discrete operators.

For each (kernel, method, delta), on the grid h = delta/m:

* (A2) as row diagonal dominance: min_i (N_ii - sum_{j != i} |N_ij|) / N_ii >= 0;
* (A3) as column diagonal dominance with the trapezoid weights omega (the discrete
  form of int |K(y, x)| dy <= a(x)): min_j (omega_j N_jj - sum_i omega_i |N_ij|)/(omega_j N_jj);
* Lemma 19: min over the layer 0 < d < delta of the row excess / (delta b_delta);
* (A2s) for ``proposed``: |{K >= 0}| - |{K <= 0}| on B_delta(x) cap Omega, exact (continuum)
  and from the signs of the matrix rows (discrete), relative to |B_delta(x) cap Omega|;
* comparison principle: the comparison matrix P = M(N) (|N_ii| on the diagonal,
  -|N_ij| off it, the discrete P~_delta of (4.4)) is a Z-matrix; P v = 1 with v > 0
  proves it is a nonsingular M-matrix, i.e. P^-1 >= 0 entrywise (also checked on the
  dense inverse, with |N^-1| <= P^-1 of Theorem 11, for ``proposed`` on grids up to
  ``dense_max`` nodes; the other operators are Z-matrices, N = M(N));
* Proposition 8: ||N^-1|| in the omega-weighted 2-norm (power iteration with the sparse
  LU) and ||P^-1||_inf = max v >= ||N^-1||_inf, against delta;
* Proposition 7: ||P^-1|| of the comparison operator (4.4) in the omega-weighted 2-norm,
  finite at each delta (and, as the proof of Proposition 8 needs, bounded in delta);
* Lemma 18 for ``proposed``, in the continuum: the radial kernel rho of its proof
  (case 1, constant w: rho(z) = (3/2) z/(z + 1); case 2: rho = max(w - 2 int_0^1 z w, 0)/2)
  lies below the symmetrised kernel w~^s(x, y) = (w~(x, y) + w~(y, x))/2 of (4.4):
  ``lemma18_margin`` = min delta^3 (w~^s - rho_delta) over pairs x, y of a grid of
  (0, 3 delta)^2 with |x - y| < delta (the left layer and its neighbourhood; the right
  one is its mirror, the bulk has w~^s = w_delta >= rho_delta), and
  ``lemma18_rho_moment`` = int_R rho(|z|) z^2 dz, which must be positive and finite.  The
  infimum of the margin over all pairs is 0 (approached at x = y -> 0 for the constant w,
  where w = b_delta for the linear one), so the sampled minimum is a small positive number
  that depends on the sample grid; the check is its sign.

For ``morris`` the end nodes carry u = 0 and are removed before the checks.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .kernels import get_kernel
from .operators import BETA_MAX, assemble, b_delta, band_to_sparse

if TYPE_CHECKING:  # scipy and xarray are imported where used: the parse imports this module
    import xarray as xr

THESIS = ("(A2), (A3), (A2s), Proposition 7, Lemma 17 (comparison principle), Lemma 18, Lemma 19, "
          "Theorem 11, Proposition 8")


def lemma18_rho(kernel):
    """Profile rho(z) of the proof of Lemma 18 (case 1 for a constant w, case 2 otherwise)."""
    c = kernel.c
    if c.size == 1:
        return lambda z: np.where(np.abs(z) < 1, 1.5 * np.abs(z) / (np.abs(z) + 1), 0.0)
    m1 = float(sum(cp / (p + 2) for p, cp in enumerate(c)))           # int_0^1 z w(z) dz
    return lambda z: 0.5 * np.maximum(kernel.profile(z) - 2 * m1, 0.0)


def lemma18_margin(delta, kernel, n: int = 200, n_gl: int = 40):
    """(min delta^3 (w~^s - rho_delta) over the sampled pairs, int_R rho(|z|) z^2 dz); see the
    module docstring."""
    s = 3 * delta * (np.arange(n) + 0.5) / n
    X, Y = np.meshgrid(s, s, indexing="ij")
    z = np.abs(X - Y) / delta
    inside = z < 1
    w = kernel.profile(z)
    bx = b_delta(X, delta, kernel) * delta**3
    by = b_delta(Y, delta, kernel) * delta**3
    ws = 0.5 * (np.abs(w - bx) + np.abs(w - by))                      # delta^3 w~^s on |x - y| < delta
    rho = lemma18_rho(kernel)
    margin = float((ws - rho(z))[inside].min())
    # second moment: Gauss-Legendre on the support [0, sigma] of rho, where it is smooth (case 2:
    # w - 2 int z w is a polynomial there, sigma its root by bisection, w nonincreasing by (A1))
    sigma = 1.0
    if kernel.c.size > 1:
        lo, hi = 0.0, 1.0
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if rho(mid) > 0 else (lo, mid)
        sigma = lo
    t, wt = np.polynomial.legendre.leggauss(n_gl)
    zq = 0.5 * sigma * (t + 1)
    return margin, float(2 * (0.5 * sigma * wt) @ (rho(zq) * zq**2))


def a2s_continuum(x, delta, kernel, n_bisect: int = 60):
    """(|{K > 0}| - |{K < 0}|) / |B_delta(x) cap Omega| for K = w_delta - b_delta chi (exact)."""
    x = np.asarray(x, float)
    d = np.minimum(np.minimum(x, 1 - x), delta)
    beta = b_delta(x, delta, kernel) * delta**3
    P = kernel.profile
    # z* = sup{z : w(z) >= beta}; w nonincreasing (A1)
    lo, hi = np.zeros_like(x), np.ones_like(x)
    for _ in range(n_bisect):
        mid = 0.5 * (lo + hi)
        up = P(mid) >= beta
        lo, hi = np.where(up, mid, lo), np.where(up, hi, mid)
    zs = np.where(P(np.zeros_like(x)) < beta, 0.0, np.where(P(np.full_like(x, 1 - 1e-15)) >= beta, 1.0, lo))
    s = zs * delta
    pos = np.minimum(d, s) + s
    neg = (d - np.minimum(d, s)) + (delta - s)
    zero = (kernel.c.size == 1) & np.isclose(kernel.c[0], beta)     # K = 0 on the whole ball
    pos, neg = np.where(zero, 0.0, pos), np.where(zero, 0.0, neg)
    return (pos - neg) / (d + delta)


def _power_norm(S, w, iters: int, seed: int = 0):
    """||S^-1|| in the omega-weighted 2-norm: largest singular value of W^1/2 S^-1 W^-1/2."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    lu = spla.splu(sp.csc_matrix(S))
    sw = np.sqrt(w)
    v = np.random.default_rng(seed).standard_normal(S.shape[0])
    sig = 0.0
    for _ in range(iters):
        v /= np.linalg.norm(v)
        y = sw * lu.solve(v / sw)
        sig = np.linalg.norm(y)
        v = lu.solve(sw * y, trans="T") / sw
    return sig


def check_operator(method, kernel, delta, m, dense_max, iters, beta_max=BETA_MAX):
    """All checks of one discrete operator; returns a dict of scalars."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    x, B = assemble(method, kernel, delta, m, beta_max)
    S = band_to_sparse(B).tocsr()
    N = x.size - 1
    w = np.full(x.size, 1.0 / N)
    w[[0, -1]] *= 0.5
    keep = np.arange(x.size)
    if method == "morris":
        keep = keep[1:-1]
        S = S[keep][:, keep]
    x, w = x[keep], w[keep]
    Sa = abs(S)
    diag = S.diagonal()
    row_off = np.asarray(Sa.sum(1)).ravel() - np.abs(diag)
    col_off = np.asarray(Sa.T @ w).ravel() - w * np.abs(diag)
    row_margin = (diag - row_off) / diag
    col_margin = (w * diag - col_off) / (w * diag)
    d = np.minimum(x, 1 - x)
    layer = (d > 0) & (d < delta - 1e-12)
    layer2 = d < 2 * delta - 1e-12
    bd = b_delta(x, delta, kernel)
    out = {
        "a2_row_margin": row_margin.min(),
        "a3_column_margin": col_margin.min(),
        "a3_column_margin_layer": col_margin[layer2].min(),
        "n_nodes": x.size,
    }
    if method == "proposed":
        out["lemma19_constant"] = ((diag - row_off)[layer] / (delta * bd[layer])).min()
        out["a2s_margin_continuum"] = a2s_continuum(x, delta, kernel).min()
        # sign of the kernel contributions: N_ij < 0 <=> K > 0
        off = S - sp.diags(diag)
        tol = 1e-12 * np.abs(diag).max()
        pos = np.asarray(((off < -tol).astype(float)) @ w).ravel()
        neg = np.asarray(((off > tol).astype(float)) @ w).ravel()
        out["a2s_margin_discrete"] = ((pos - neg) / (np.minimum(d, delta) + delta)).min()
    P = (sp.diags(2 * np.abs(diag)) - Sa).tocsc()              # comparison matrix M(N)
    v = spla.spsolve(P, np.ones(x.size))
    out["comparison_min_solution"] = v.min()
    out["norm_inf_comparison_inverse"] = v.max()
    out["norm2_inverse"] = _power_norm(S, w, iters)
    # a Z-matrix with a positive diagonal is its own comparison matrix (P = N): same norm
    z_matrix = (diag > 0).all() and (S - sp.diags(diag)).max() <= 0
    out["norm2_comparison_inverse"] = out["norm2_inverse"] if z_matrix else _power_norm(P, w, iters)
    if method == "proposed":
        out["lemma18_margin"], out["lemma18_rho_moment"] = lemma18_margin(delta, kernel)
    if method == "proposed" and x.size <= dense_max:
        Pinv = np.linalg.inv(P.toarray())
        Ninv = np.linalg.inv(S.toarray())
        out["comparison_inverse_min_rel"] = Pinv.min() / Pinv.max()
        out["theorem11_excess_rel"] = (np.abs(Ninv) - Pinv).max() / Pinv.max()
        out["norm_inf_inverse"] = np.abs(Ninv).sum(1).max()
    return out


KEYS = ("a2_row_margin", "a3_column_margin", "a3_column_margin_layer", "lemma19_constant",
        "a2s_margin_continuum", "a2s_margin_discrete", "comparison_min_solution",
        "comparison_inverse_min_rel", "theorem11_excess_rel", "norm2_inverse", "norm_inf_inverse",
        "norm_inf_comparison_inverse", "norm2_comparison_inverse", "lemma18_margin",
        "lemma18_rho_moment", "n_nodes")


def run(cfg: dict) -> xr.Dataset:
    """Run the checks for all (kernel, method, delta) of ``cfg``."""
    import xarray as xr

    deltas = np.asarray(cfg["deltas"], float)
    kernels, methods = list(cfg["kernels"]), list(cfg["methods"])
    m = int(cfg["m"])
    dense_max = int(cfg.get("dense_max", 1500))
    iters = int(cfg.get("power_iterations", 40))
    beta_max = float(cfg.get("beta_max", BETA_MAX))
    data = {k: np.full((len(kernels), len(methods), len(deltas)), np.nan) for k in KEYS}
    for a, kname in enumerate(kernels):
        for b, method in enumerate(methods):
            for c, delta in enumerate(deltas):
                res = check_operator(method, get_kernel(kname), delta, m, dense_max, iters, beta_max)
                for k, v in res.items():
                    data[k][a, b, c] = v
    dims = ("kernel", "method", "delta")
    ds = xr.Dataset({k: (dims, v) for k, v in data.items()},
                    coords={"kernel": kernels, "method": methods, "delta": deltas})
    ds["n_nodes"] = ds["n_nodes"].astype(int) if np.isfinite(ds["n_nodes"]).all() else ds["n_nodes"]
    ds.attrs["thesis_reproduces"] = THESIS
    ds.attrs["grid_m"] = m
    ds.attrs["reference_norm2"] = 1 / np.pi**2
    ds.attrs["reference_norm_inf"] = 1 / 8
    return ds
