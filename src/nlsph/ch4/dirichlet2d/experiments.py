"""Experiments of §4.2.1: the truncation-error table and the 2D solves around the hole.

``dirichlet_2d_table``  the bracket of §4.2.1 for eps = delta/3 (reading 25), by the
                        lens identity and by independent chord quadrature.
``dirichlet_2d``        ||u_delta - u||_inf for the methods ``proposed`` (4.10),
                        ``morris`` (4.6) and ``constant`` (4.5) on Ω = [-2,2]^2 \\ U,
                        with the discretization error estimated by halving h at fixed delta;
                        beside it the L2(Ω) error ``error_l2`` by the cut-cell rule of the
                        grid (``nlsph.ch4.norms.l2_cells_2d``, with an estimate of its
                        quadrature error against the plain cell rule).  The thesis states the 2D orders in the
                        uniform norm only (Proposition 12, and the O(delta) of Morris at x* in
                        the layer); ||e||_2 <= |Ω|^(1/2) ||e||_inf makes them lower bounds of
                        the L2 orders (tables.EXPECTED_ORDER_L2).
"""

from __future__ import annotations

import resource
import time
from typing import TYPE_CHECKING

import numpy as np

from ..norms import l2_cells_2d
from . import METHODS
from . import manufactured as mf

# The parse imports this module for check(), estimate() and levels(): the geometry and the
# solver (numba, scipy) and xarray are imported by the functions that use them.
if TYPE_CHECKING:
    import xarray as xr

PAPER_TABLE = {0.1: 2.9749e-04, 0.05: 3.7654e-05, 0.025: 4.7393e-06, 0.0125: 5.9457e-07}
EXPECTED_ORDER = {"proposed": 2.0, "morris": 1.0, "constant": 1.0,  # thesis Prop. 12 and §4.2.1
                  # §4.2.1's loss of order is claimed for Morris whatever the distance; the cap is
                  # the O(delta) ghost error that makes 1D Morris first order (dirichlet_1d)
                  "morris_capped": 1.0,
                  # beyond the thesis: the distance to the circle instead of the tangent line; the
                  # project predicts the order tangent-line Morris measures here (2), not 1
                  "morris_radial": 2.0}


def check(name: str, cfg: dict) -> None:
    """Constraints the schema cannot express (raises ValueError)."""
    if name == "dirichlet_2d_table":
        if "eps_ratio" in cfg and not 0 < cfg["eps_ratio"] < 1:
            raise ValueError(f"eps_ratio={cfg['eps_ratio']} must lie in (0, 1) (0 < eps < delta)")
        return
    if name != "dirichlet_2d":
        raise ValueError(f"unknown experiment {name!r}")
    for d in cfg["deltas"]:
        if not d < 1.0:
            raise ValueError(f"delta={d} must be smaller than the hole radius 1 and the gap 1 to the square")
        n = 4.0 * cfg["h_ratio"] / d
        if abs(n - round(n)) > 1e-9:
            raise ValueError(f"delta={d} with h_ratio={cfg['h_ratio']} gives N = 4 h_ratio/delta = {n:g}, "
                             "not an integer")
    if cfg.get("map_delta") is not None and cfg["map_delta"] not in cfg["deltas"]:
        raise ValueError(f"map_delta={cfg['map_delta']} is not one of deltas {cfg['deltas']}")


# ----------------------------------------------------------------------------- table
def morris_truncation_at_xstar(delta: float, eps: float) -> tuple[float, float]:
    r"""Continuum truncation error of Morris (4.6)-(4.7) at x* = (1 + eps, 0) for the manufactured u.

    T = w int_{B∩Ω} (u(x*) - u(y)) dy + w u(x*) int_{B\Ω} (1 + (1 - y1)/eps) dy - f(x*),
    by the ball and lens rules (no grid).  Also returns the leading term the thesis
    writes, w d1u(x*) times the bracket, which grows like 1/delta.
    """
    from . import geometry as geo

    x = np.array([[1.0 + eps, 0.0]])
    w = geo.kernel_value(delta)
    bz1, bz2, bw = geo.ball_rule(delta, n_r=24, n_theta=128)
    lz1, lz2, lw = geo.lens_rule(x, delta, n_theta=96, n_t=16)
    ux = mf.exact(x[0, 0], x[0, 1])
    inner = (np.sum(bw * (ux - mf.exact(x[0, 0] + bz1, x[0, 1] + bz2)))
             - np.sum(lw * (ux - mf.exact(x[0, 0] + lz1, x[0, 1] + lz2))))
    ghost = np.sum(lw * (1.0 + (1.0 - (x[0, 0] + lz1)) / eps))
    T = w * inner + w * ux * ghost - mf.source(x[0, 0], x[0, 1])
    d1u = mf.d1(x[0, 0], x[0, 1])
    return float(T), float(w * d1u * geo.table_integral_closed(delta, eps))


def run_table(cfg: dict) -> xr.Dataset:
    """The bracket of §4.2.1: value(delta), value_quad(delta), paper_value(delta)."""
    import xarray as xr

    from . import geometry as geo

    deltas = np.asarray(cfg["deltas"], float)
    ratio = cfg.get("eps_ratio", 1.0 / 3.0)
    v = np.array([geo.table_integral_closed(d, ratio * d) for d in deltas])
    vq = np.array([geo.table_integral_quad(d, ratio * d) for d in deltas])
    paper = np.array([PAPER_TABLE.get(round(d, 10), np.nan) for d in deltas])
    tm = np.array([morris_truncation_at_xstar(d, ratio * d) for d in deltas])
    ds = xr.Dataset(
        {"value": ("delta", v, {"long_name": "eps |B_delta(x*) ∩ U| (lens identity, closed form)"}),
         "value_quad": ("delta", vq, {"long_name": "chord-wise exact integration, adaptive quad in y2"}),
         "method_difference": ("delta", np.abs(vq - v) / np.abs(v),
                               {"long_name": "|value_quad - value| / |value|"}),
         "paper_value": ("delta", paper, {"long_name": "printed in §4.2.1"}),
         "relative_difference": ("delta", (paper - v) / v, {"long_name": "(paper_value - value) / value"}),
         "scaled_value": ("delta", v / deltas**3, {"long_name": "value / delta^3"}),
         "morris_truncation": ("delta", tm[:, 0], {"long_name": "continuum Morris truncation error at x*, "
                                                   "manufactured u of dirichlet_2d"}),
         "thesis_leading_term": ("delta", tm[:, 1], {"long_name": "w d1u(x*) * value: the O(1/delta) "
                                                     "leading term of §4.2.1"})},
        coords={"delta": deltas})
    ds.attrs["eps_ratio"] = ratio
    ds.attrs["thesis_reproduces"] = "§4.2.1 truncation-error bracket (table in text), reading 25"
    return ds


# ----------------------------------------------------------------------------- solves
def _solve_one(method, delta, N):
    from .solver import Discretization

    t0 = time.perf_counter()
    D = Discretization(method, delta, N)
    x1, x2 = D.x[:, 0], D.x[:, 1]
    u_ex = mf.exact(x1, x2)
    f = mf.source(x1, x2)
    tau = D.matvec(u_ex) - f
    u = D.solve(f)
    D.info["total_s"] = time.perf_counter() - t0
    layer = D.r < 1.0 + delta
    D.info["truncation_layer"] = float(np.abs(tau[layer]).max())
    D.info["truncation_bulk"] = float(np.abs(tau[~layer]).max())
    return D, u, u - u_ex


SCALARS = ("error", "error_coarse", "discretization_error", "x1_max", "x2_max", "r_max", "theta_max",
           "truncation_layer", "truncation_bulk", "iterations", "iterations_coarse", "time_s",
           "time_coarse_s", "assemble_s", "n_unknowns", "error_l2", "error_l2_coarse",
           "discretization_error_l2", "error_l2_quadrature")
LONG_NAMES = {
    "error": "max over grid nodes of Ω of |u_delta,h - u| on the finer grid (h = delta/(2 h_ratio))",
    "error_coarse": "the same on the coarser grid h = delta/h_ratio",
    "discretization_error": "max |u_h - u_{h/2}| over the nodes of the coarser grid",
    "r_max": "|x| where the error of the finer grid is largest",
    "theta_max": "polar angle where the error of the finer grid is largest",
    "truncation_layer": "max |A_h u - f| over nodes with |x| < 1 + delta (finer grid)",
    "truncation_bulk": "max |A_h u - f| over the other nodes (finer grid)",
    "time_s": "wall time of assembly + preconditioner set-up + GMRES, finer grid",
    "error_l2": "||u_delta,h - u||_2 on Ω by the cut-cell rule of the grid, finer grid",
    "error_l2_coarse": "the same on the coarser grid h = delta/h_ratio",
    "discretization_error_l2": "cut-cell L2 norm of u_h - u_{h/2} over the nodes of the coarser grid",
    "error_l2_quadrature": "relative difference of error_l2 by the plain cell rule and by the "
                           "cut-cell rule (estimate of the quadrature error)",
}


def estimate(cfg: dict) -> dict:
    """Memory (MB) and run time (minutes) of one level (or of a whole config run in one
    process) for the parse-time guard: about 2 kB per unknown of the finer grid
    (measured 1.7 GiB for 0.92 M unknowns) and, pessimistically, 40 us per unknown."""
    deltas = [cfg["delta"]] if "delta" in cfg else cfg.get("deltas", [0.1])
    fine = [(2 if cfg.get("refine", True) else 1) * 4 * cfg.get("h_ratio", 3) / float(d) for d in deltas]
    n = [f * f for f in fine]
    return {"mem_mb": 300 + 2e-3 * max(n), "runtime": 1 + sum(n) * 4e-5 / 60}


def levels(cfg: dict) -> dict[str, dict]:
    """One level per (method, delta), each a job of its own: id -> the level's config.

    A level's config holds only what its solve reads, so adding a delta or a method
    leaves the other levels' configs (and results) unchanged.
    """
    map_delta = cfg.get("map_delta")
    out = {}
    for d in cfg["deltas"]:
        for m in cfg.get("methods", METHODS):
            lv = {"method": m, "delta": float(d), "h_ratio": cfg["h_ratio"],
                  "refine": cfg.get("refine", True)}
            if map_delta is not None and np.isclose(d, map_delta):
                lv["map_window"] = cfg.get("map_window", 1.5)
            out[f"{m}-{d:g}"] = lv
    return out


def warm_up(cfg: dict) -> None:
    """Load (or compile) the 2D assembly kernels (``solver.warm_up``) before the timed
    solves; the job books this as JIT time, apart from the computation (nlsph.pipeline.jobs)."""
    from .solver import warm_up as warm_up_solver

    warm_up_solver()


def run_level(lv: dict) -> xr.Dataset:
    """Solve one (method, delta) on the grids h = delta/h_ratio and delta/(2 h_ratio).

    error is measured on the finer grid; discretization_error = max |u_h - u_{h/2}|
    over the common nodes (it estimates the error of the coarser grid, so it bounds
    the finer grid's discretization error when the discretization converges).
    """
    import xarray as xr

    meth, d = lv["method"], float(lv["delta"])
    Nc = int(round(4 * lv["h_ratio"] / d))
    out = dict.fromkeys(SCALARS, np.nan)
    Dc, uc, ec = _solve_one(meth, d, Nc)
    out["error_coarse"] = np.abs(ec).max()
    out["error_l2_coarse"] = l2_cells_2d(ec, Dc.idx, Dc.N, Dc.h)[0]
    out["iterations_coarse"] = Dc.info["iterations"]
    out["time_coarse_s"] = Dc.info["total_s"]
    D, u, e = Dc, uc, ec
    if lv.get("refine", True):
        D, u, e = _solve_one(meth, d, 2 * Nc)
        fine = np.full(D.N * D.N, np.nan)
        fine[D.idx] = u
        fine = fine.reshape(D.N, D.N)[::2, ::2].ravel()[Dc.idx]
        out["discretization_error"] = np.abs(fine - uc).max()
        out["discretization_error_l2"] = l2_cells_2d(fine - uc, Dc.idx, Dc.N, Dc.h)[0]
    k = np.abs(e).argmax()
    out["error"] = np.abs(e[k])
    out["error_l2"], out["error_l2_quadrature"] = l2_cells_2d(e, D.idx, D.N, D.h)
    out["x1_max"], out["x2_max"] = D.x[k]
    out["r_max"] = D.r[k]
    out["theta_max"] = np.arctan2(D.x[k, 1], D.x[k, 0])
    for key in ("truncation_layer", "truncation_bulk", "iterations", "assemble_s", "n_unknowns"):
        out[key] = D.info[key]
    out["time_s"] = D.info["total_s"]
    ds = xr.Dataset({k: ((), float(v)) for k, v in out.items()})
    ds["peak_rss_gib"] = ((), resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20)  # KiB -> GiB
    if "map_window" in lv:
        xg = -2.0 + Dc.h * np.arange(Dc.N)
        sel = np.abs(xg) <= lv["map_window"] + 1e-12
        full = np.full(Dc.N * Dc.N, np.nan)
        full[Dc.idx] = ec
        ds["error_map"] = (("map_x1", "map_x2"),
                           full.reshape(Dc.N, Dc.N)[np.ix_(sel, sel)].astype(np.float32))
        ds = ds.assign_coords(map_x1=xg[sel], map_x2=xg[sel])
    ds.attrs.update(method=meth, delta=d)
    return ds


def merge(cfg: dict, parts: list[xr.Dataset]) -> xr.Dataset:
    """The (method, delta) arrays of ``dirichlet_2d.nc`` from the levels, in ``levels(cfg)`` order."""
    import xarray as xr

    methods = list(cfg.get("methods", METHODS))
    deltas = np.asarray(cfg["deltas"], float)
    by = {(p.attrs["method"], float(p.attrs["delta"])): p for p in parts}
    dims = ("method", "delta")
    ds = xr.Dataset(
        {k: (dims, np.array([[float(by[m, d][k]) for d in deltas] for m in methods]),
             {"long_name": LONG_NAMES.get(k, k)}) for k in SCALARS},
        coords={"method": methods, "delta": deltas})
    rss = np.array([max(float(by[m, d].peak_rss_gib) for m in methods) for d in deltas])
    ds["peak_rss_gib"] = ("delta", rss, {"long_name": "peak resident memory of the largest job at this delta",
                                         "units": "GiB"})
    ds["expected_order"] = xr.DataArray([EXPECTED_ORDER[m] for m in methods], dims="method",
                                        coords={"method": methods})
    map_delta = cfg.get("map_delta")
    if map_delta is not None:
        maps = [by[m, float(d)] for m in methods for d in deltas if np.isclose(d, map_delta)]
        ds["error_map"] = (("method", "map_x1", "map_x2"), np.stack([p.error_map.values for p in maps]),
                           {"long_name": f"u_delta,h - u at delta={map_delta}, h = delta/h_ratio"})
        ds = ds.assign_coords(map_x1=maps[0].map_x1.values, map_x2=maps[0].map_x2.values)
        ds.attrs["map_delta"] = float(map_delta)
    ds.attrs["h_ratio"] = cfg["h_ratio"]
    ds.attrs["kernel"] = "w = 8/(pi delta^4) on B_delta (reading 23)"
    ds.attrs["manufactured_solution"] = mf.__doc__.strip()
    ds.attrs["thesis_reproduces"] = ("§4.2.1: eq. (4.9), (4.10), Proposition 12 (order 2); "
                                     "Morris (4.6)-(4.7) and constant extension (4.5) in 2D (order 1 claimed)")
    return ds


def run(cfg: dict) -> xr.Dataset:
    """All levels in one process (tests, small configs): ``merge(cfg, [run_level(l) ...])``."""
    return merge(cfg, [run_level(lv) for lv in levels(cfg).values()])
