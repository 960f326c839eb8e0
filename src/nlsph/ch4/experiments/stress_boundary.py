"""Stress: nodes at distance eps h from the boundary, eps = 1e-6 ... 1e-1 (and 1/2 in 1D), in 1D and 2D.

Morris' ghost treatment (4.6) normalises by the node's distance to the wall
(A ~ 1/d), the capped version bounds beta, the proposed method (4.2)/(4.3) and the
constant extension (4.5) need no distances.

1D, per (method, delta, eps): 2-norm condition number of the collocation matrix,
||M^{-1}||_inf, ||M||_inf and the max error against the local solution of
-u'' = f (u = x(1 - x)e^x), on the nodes of ``dirichlet1d.shifted`` (first and
last node at eps h, h = delta/m).

2D (keys ``*_2d``; §4.2.1's hole with ``dirichlet2d.Discretization``), per
(method_2d, eps_2d): a ring of grid nodes at distance eps h from the unit circle,
made by dilating the periodic grid about the hole's centre (box slightly larger
than 4, see :func:`ring`); the estimated condition number ||A||_inf ||A^{-1}||_inf
of the assembled sparse matrix (||A^{-1}||_inf by ``onenormest`` on a SuperLU
factorisation), the GMRES iterations of the project's solver (FFT preconditioner
with its Jacobi sweeps, and without them) and the max error of the GMRES solution
against the manufactured solution.  The default grid (box 4) is untouched.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from nlsph.analysis import stability
from ..dirichlet1d import shifted
from ..dirichlet1d.kernels import get_kernel
from ..dirichlet1d.operators import METHODS, check_delta
from ..dirichlet1d.problems import HOMOGENEOUS
from ..dirichlet2d import manufactured as mf

# The parse imports this module for check() and estimate(): the 2D solver (numba), scipy
# and xarray are imported by the functions that use them.
if TYPE_CHECKING:
    import xarray as xr

THESIS = ("Section 4.1: (4.2)-(4.3) proposed, (4.5) constant, (4.6)-(4.7) Morris (capped: reading 21); "
          "2D: §4.2.1 hole, (4.10) proposed, Morris (4.6) in 2D")
COND_LIMIT = 1e6       # condition number above this: "unstable" (ill-conditioned)
KEYS_2D = ("methods_2d", "delta_2d", "h_ratio_2d", "eps_2d")
RING_MARGIN = 0.02     # the lattice ring below the chosen one stays >= this (in h) inside the hole


def check(name: str, cfg: dict) -> None:
    for d in cfg["deltas"]:
        check_delta(d)
    bad = [m for m in cfg["methods"] if m not in METHODS]
    if bad:
        raise ValueError(f"methods={bad} unknown (use {METHODS})")
    given = [k for k in KEYS_2D if k in cfg]
    if given and len(given) < len(KEYS_2D):
        raise ValueError(f"2D keys {given} given without {[k for k in KEYS_2D if k not in cfg]} (all or none)")
    if given:
        N = grid_size(cfg)
        ring(N, max(cfg["eps_2d"]))


def warm_up(cfg: dict) -> None:
    """The 2D assembly kernels, when the 2D part is configured (the job books this as
    JIT time, nlsph.pipeline.jobs)."""
    if "eps_2d" in cfg:
        from ..dirichlet2d.solver import warm_up as warm_up_solver

        warm_up_solver()


def grid_size(cfg: dict) -> int:
    """N = 4 h_ratio_2d / delta_2d grid nodes per side (an even integer: the hole's centre is a node)."""
    n = 4.0 * cfg["h_ratio_2d"] / cfg["delta_2d"]
    if abs(n - round(n)) > 1e-9 or round(n) % 2:
        raise ValueError(f"delta_2d={cfg['delta_2d']} with h_ratio_2d={cfg['h_ratio_2d']} gives "
                         f"N = 4 h_ratio_2d/delta_2d = {n:g}, not an even integer")
    return int(round(n))


def ring(N: int, eps_max: float) -> tuple[int, float]:
    """The lattice ring that is put at distance eps h outside the unit circle, for eps <= eps_max.

    On the grid of ``grid(N, box)`` (N even) the nodes are (a h, b h), a, b integers,
    at radii sqrt(n) h, n = a^2 + b^2.  With h = 1 / (sqrt(n) - eps) (box = N h) the
    ring n lies at distance eps h from the circle.  Returns the largest n <= (N/4)^2
    (so box >= 4, where the manufactured solution is periodic) whose next smaller
    ring is more than eps_max + RING_MARGIN below it (so no node of Ω is closer than
    eps h), and that gap sqrt(n) - sqrt(n_prev) in units of h.
    """
    top = int(math.floor((N / 4.0) ** 2 + 1e-9))
    k = math.isqrt(top)
    ns = sorted({a * a + b * b for a in range(k + 1) for b in range(a, k + 1) if 0 < a * a + b * b <= top})
    for n, prev in zip(ns[::-1], ns[-2::-1]):
        gap = math.sqrt(n) - math.sqrt(prev)
        if gap > eps_max + RING_MARGIN:
            return n, gap
    raise ValueError(f"no lattice ring for N={N} with a gap > eps_max + {RING_MARGIN} = {eps_max + RING_MARGIN}")


def estimate(cfg: dict) -> dict:
    n = max(int(round(cfg["m"] / d)) for d in cfg["deltas"]) + 1
    mem, minutes = 300 + 5 * 8 * n * n / 1e6, 2.0
    if "eps_2d" in cfg:
        N = 4 * cfg["h_ratio_2d"] / cfg["delta_2d"]
        k = 0.8 * N * N / 2900           # unknowns / those of N = 60 (LU fill 1.5 M, 0.15 s of CPU)
        mem += 2e-3 * 0.8 * N * N + 30 * k ** 1.5
        minutes += len(cfg["methods_2d"]) * len(cfg["eps_2d"]) * 0.25 * k ** 2.6 / 60
    return {"mem_mb": mem, "runtime": minutes}


def _run_1d(cfg: dict):
    import xarray as xr

    methods, deltas, eps = list(cfg["methods"]), np.asarray(cfg["deltas"], float), np.asarray(cfg["eps"], float)
    kernel = get_kernel(cfg.get("kernel", "constant"))
    m = int(cfg["m"])
    shape = (len(methods), len(deltas), len(eps))
    cond, inv, norm, err = (np.full(shape, np.nan) for _ in range(4))
    for b, d in enumerate(deltas):
        h = d / m
        n = int(round(1.0 / h)) + 1
        for c, e in enumerate(eps):
            x = shifted.nodes(n, e, h)
            for a, meth in enumerate(methods):
                M = shifted.matrix(meth, kernel, d, x)
                Minv = np.linalg.inv(M)
                cond[a, b, c] = np.linalg.cond(M)
                inv[a, b, c] = np.abs(Minv).sum(1).max()
                norm[a, b, c] = np.abs(M).sum(1).max()
                err[a, b, c] = np.max(np.abs(Minv @ HOMOGENEOUS.f(x) - HOMOGENEOUS.u(x)))
    cases = []
    for a, meth in enumerate(methods):
        for b, d in enumerate(deltas):
            bad = np.flatnonzero(~(cond[a, b] <= COND_LIMIT))
            growth = err[a, b, -1] / err[a, b, 0]
            v = (f"unstable at eps = {eps[bad[0]]:g} (condition number {cond[a, b, bad[0]]:.3g} > {COND_LIMIT:g}; "
                 f"||M^-1|| stays {inv[a, b, bad[0]]:.3g})" if bad.size else
                 f"stable (condition number <= {np.nanmax(cond[a, b]):.3g})")
            cases.append({"case": f"1D {meth}, delta={d:g}, m={m}", "parameter": "eps = distance / h",
                          "value": float(eps[bad[0]]) if bad.size else float(eps.min()), "verdict": v,
                          "measure": float(growth), "measure_name": f"error(eps={eps[-1]:g}) / error(eps={eps[0]:g})"})
    dims = ("method", "delta", "eps")
    ds = xr.Dataset(
        {"condition": (dims, cond, {"long_name": "2-norm condition number of the collocation matrix", "units": "1"}),
         "inverse_norm": (dims, inv, {"long_name": "||M^-1||_inf", "units": "1"}),
         "matrix_norm": (dims, norm, {"long_name": "||M||_inf", "units": "1"}),
         "error": (dims, err, {"long_name": "max_i |u_h(x_i) - u(x_i)| (local solution)", "units": "1"})},
        coords={"method": methods, "delta": deltas, "eps": eps})
    ds.eps.attrs.update(long_name="distance of the first and last node from the boundary / h", units="1")
    return ds, cases, kernel, m


def _inverse_norm_inf(lu, n: int) -> float:
    """||A^-1||_inf = ||A^-T||_1 by Higham-Tisseur (onenormest, t = 2) with a fixed seed (reproducible)."""
    import scipy.sparse.linalg as spla

    op = spla.LinearOperator((n, n), matvec=lambda v: lu.solve(v, "T"), rmatvec=lu.solve, dtype=float)
    state = np.random.get_state()
    np.random.seed(0)
    try:
        return float(spla.onenormest(op, t=2))
    finally:
        np.random.set_state(state)


def case_2d(method: str, delta: float, N: int, n_ring: int, eps: float) -> dict:
    """One 2D case: the ring n_ring at eps h from the circle (see :func:`ring`); scalars of ``run``."""
    import scipy.sparse.linalg as spla

    from ..dirichlet2d.baseline import sparse_matrix
    from ..dirichlet2d.solver import Discretization, gmres_right

    h = 1.0 / (math.sqrt(n_ring) - eps)
    D = Discretization(method, delta, N, box=N * h)
    dist = (D.r - 1.0) / D.h
    d_min = float(dist.min())
    A = sparse_matrix(D).tocsc()
    lu = spla.splu(A, permc_spec="MMD_AT_PLUS_A")
    norm = float(abs(A).sum(axis=1).max())
    inv = _inverse_norm_inf(lu, A.shape[0])
    x1, x2 = D.x[:, 0], D.x[:, 1]
    f, u_ex = mf.source(x1, x2), mf.exact(x1, x2)
    u = D.solve(f)
    _, its_bare = gmres_right(D.matvec, D.preconditioner("fft", sweeps=0), f)
    return {"condition_2d": norm * inv, "inverse_norm_2d": inv, "matrix_norm_2d": norm,
            "iterations_2d": D.info["iterations"], "iterations_bare_2d": its_bare,
            "error_2d": float(np.abs(u - u_ex).max()), "solver_difference_2d": float(np.abs(u - lu.solve(f)).max()),
            "distance_2d": d_min, "next_distance_2d": float(dist[dist > d_min + 1e-9].min()),
            "n_closest_2d": int(np.sum(dist <= d_min + 1e-9)), "box_2d": D.box, "n_unknowns_2d": A.shape[0]}


LONG_2D = {
    "condition_2d": "||A||_inf ||A^-1||_inf of the assembled sparse matrix (||A^-1|| estimated by onenormest)",
    "inverse_norm_2d": "||A^-1||_inf (Higham-Tisseur estimate, a lower bound, on the SuperLU factors)",
    "matrix_norm_2d": "||A||_inf",
    "iterations_2d": "GMRES iterations, Discretization.solve (FFT preconditioner + 3 Jacobi sweeps, rtol 1e-10)",
    "iterations_bare_2d": "GMRES iterations with the bare FFT preconditioner (no Jacobi sweeps)",
    "error_2d": "max over the nodes of Ω of |u_delta,h - u| (GMRES solution, manufactured u)",
    "solver_difference_2d": "max |u_GMRES - u_SuperLU| over the nodes of Ω",
    "distance_2d": "smallest distance of a node of Ω from the circle / h (measured; equals eps_2d)",
    "next_distance_2d": "second-smallest distance of a node of Ω from the circle / h",
    "n_closest_2d": "number of nodes at the smallest distance (the ring)",
    "box_2d": "side of the periodic square (4 for the default grid)",
    "n_unknowns_2d": "number of unknowns (nodes of Ω)",
}
PER_EPS = ("distance_2d", "next_distance_2d", "n_closest_2d", "box_2d", "n_unknowns_2d")


def _run_2d(cfg: dict):
    import xarray as xr

    methods, eps = list(cfg["methods_2d"]), np.asarray(cfg["eps_2d"], float)
    delta, N = float(cfg["delta_2d"]), grid_size(cfg)
    n_ring, gap = ring(N, float(eps.max()))
    out = {k: np.full((len(methods), len(eps)), np.nan) for k in LONG_2D}
    for c, e in enumerate(eps):
        for a, meth in enumerate(methods):
            for k, v in case_2d(meth, delta, N, n_ring, float(e)).items():
                out[k][a, c] = v
    dims = ("method_2d", "eps_2d")
    data = {k: (("eps_2d",), v[0]) if k in PER_EPS else (dims, v) for k, v in out.items()}
    ds = xr.Dataset({k: (d, v, {"long_name": LONG_2D[k], "units": "1"}) for k, (d, v) in data.items()},
                    coords={"method_2d": methods, "eps_2d": eps})
    ds.method_2d.attrs.update(long_name="boundary treatment (2D, dirichlet2d.solver.METHODS)", units="1")
    ds.eps_2d.attrs.update(long_name="distance of the ring of nodes from the circle / h (2D)", units="1")
    cases = []
    for a, meth in enumerate(methods):
        cond, inv, its, err = (ds[k].values[a] for k in ("condition_2d", "inverse_norm_2d", "iterations_2d",
                                                           "error_2d"))
        bad = np.flatnonzero(~(cond <= COND_LIMIT))
        v = (f"unstable at eps = {eps[bad[0]]:g} (condition number {cond[bad[0]]:.3g} > {COND_LIMIT:g}; "
             f"||A^-1|| stays {inv[bad[0]]:.3g}, GMRES {its.min():.0f}-{its.max():.0f} iterations)" if bad.size else
             f"stable (condition number <= {np.nanmax(cond):.3g}, GMRES {its.min():.0f}-{its.max():.0f} iterations)")
        cases.append({"case": f"2D {meth}, delta={delta:g}, N={N}", "parameter": "eps = distance / h",
                      "value": float(eps[bad[0]]) if bad.size else float(eps.min()), "verdict": v,
                      "measure": float(err[-1] / err[0]),
                      "measure_name": f"error(eps={eps[-1]:g}) / error(eps={eps[0]:g})"})
    attrs = {"delta_2d": delta, "N_2d": N, "ring_2d": n_ring, "ring_gap_2d": gap}
    return ds, cases, attrs


def run(cfg: dict) -> xr.Dataset:
    """1D: cond, ||M^-1||, ||M|| and error per (method, delta, eps); 2D (if configured): the ``*_2d`` arrays."""
    import xarray as xr

    ds, cases, kernel, m = _run_1d(cfg)
    attrs = {}
    if "eps_2d" in cfg:
        ds2, cases2, attrs = _run_2d(cfg)
        ds, cases = xr.merge([ds, ds2]), cases + cases2
    ds = stability.with_cases(ds, cases)
    ds.attrs.update(thesis_reproduces=THESIS, stress_experiment="stress_boundary", kernel=kernel.name, m=m,
                    varied="distance eps h of the nodes nearest the boundary, method, delta (1D)",
                    measured="condition number, ||M^-1||_inf, ||M||_inf, error; 2D also GMRES iterations",
                    dimension="1D and 2D" if attrs else "1D only", cond_limit=COND_LIMIT, **attrs)
    return ds
