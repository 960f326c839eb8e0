"""Experiments of §4.2.1: the truncation-error table and the 2D solves around the hole.

``dirichlet_2d_table``  the bracket of §4.2.1 for eps = delta/3 (notes item 25), by the
                        lens identity and by independent chord quadrature.
``dirichlet_2d``        ||u_delta - u||_inf for the methods ``proposed`` (4.10),
                        ``morris`` (4.6) and ``constant`` (4.5) on Ω = [-2,2]^2 \\ U,
                        with the discretization error estimated by halving h at fixed delta.
"""

from __future__ import annotations

import resource
import time

import numpy as np
import xarray as xr

from . import geometry as geo
from . import manufactured as mf
from .solver import METHODS, Discretization

PAPER_TABLE = {0.1: 2.9749e-04, 0.05: 3.7654e-05, 0.025: 4.7393e-06, 0.0125: 5.9457e-07}
EXPECTED_ORDER = {"proposed": 2.0, "morris": 1.0, "constant": 1.0}  # thesis Prop. 12 and §4.2.1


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
    """Continuum truncation error of Morris (4.6)-(4.7) at x* = (1 + eps, 0) for the manufactured u.

    T = w int_{B∩Ω} (u(x*) - u(y)) dy + w u(x*) int_{B\Ω} (1 + (1 - y1)/eps) dy - f(x*),
    by the ball and lens rules (no grid).  Also returns the leading term the thesis
    writes, w d1u(x*) times the bracket, which grows like 1/delta.
    """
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
    ds.attrs["thesis_reproduces"] = "§4.2.1 truncation-error bracket (table in text), notes item 25"
    return ds


# ----------------------------------------------------------------------------- solves
def _solve_one(method, delta, N):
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


def run(cfg: dict) -> xr.Dataset:
    """Solve every (method, delta) on grids h = delta/h_ratio and delta/(2 h_ratio).

    error is measured on the finer grid; discretization_error = max |u_h - u_{h/2}|
    over the common nodes (it estimates the error of the coarser grid, so it bounds
    the finer grid's discretization error when the discretization converges).
    """
    methods = list(cfg.get("methods", METHODS))
    deltas = np.asarray(cfg["deltas"], float)
    ratio = cfg["h_ratio"]
    refine = cfg.get("refine", True)
    map_delta = cfg.get("map_delta")
    window = cfg.get("map_window", 1.5)
    shp = (len(methods), len(deltas))
    out = {k: np.full(shp, np.nan) for k in (
        "error", "error_coarse", "discretization_error", "x1_max", "x2_max", "r_max", "theta_max",
        "truncation_layer", "truncation_bulk", "iterations", "iterations_coarse", "time_s",
        "time_coarse_s", "assemble_s", "n_unknowns")}
    rss = np.full(len(deltas), np.nan)
    maps = None
    for j, d in enumerate(deltas):
        Nc = int(round(4 * ratio / d))
        for i, meth in enumerate(methods):
            Dc, uc, ec = _solve_one(meth, d, Nc)
            out["error_coarse"][i, j] = np.abs(ec).max()
            out["iterations_coarse"][i, j] = Dc.info["iterations"]
            out["time_coarse_s"][i, j] = Dc.info["total_s"]
            D, u, e = Dc, uc, ec
            if refine:
                D, u, e = _solve_one(meth, d, 2 * Nc)
                fine = np.full(D.N * D.N, np.nan)
                fine[D.idx] = u
                fine = fine.reshape(D.N, D.N)[::2, ::2].ravel()[Dc.idx]
                out["discretization_error"][i, j] = np.abs(fine - uc).max()
            k = np.abs(e).argmax()
            out["error"][i, j] = np.abs(e[k])
            out["x1_max"][i, j], out["x2_max"][i, j] = D.x[k]
            out["r_max"][i, j] = D.r[k]
            out["theta_max"][i, j] = np.arctan2(D.x[k, 1], D.x[k, 0])
            for key in ("truncation_layer", "truncation_bulk", "iterations", "assemble_s", "n_unknowns"):
                out[key][i, j] = D.info[key]
            out["time_s"][i, j] = D.info["total_s"]
            if map_delta is not None and np.isclose(d, map_delta):
                xg = -2.0 + Dc.h * np.arange(Dc.N)
                sel = np.abs(xg) <= window + 1e-12
                if maps is None:
                    maps = np.full((len(methods), sel.sum(), sel.sum()), np.nan, np.float32)
                    map_x = xg[sel]
                full = np.full(Dc.N * Dc.N, np.nan)
                full[Dc.idx] = ec
                maps[i] = full.reshape(Dc.N, Dc.N)[np.ix_(sel, sel)]
        rss[j] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20  # KiB -> GiB
    dims = ("method", "delta")
    attrs = {
        "error": "max over grid nodes of Ω of |u_delta,h - u| on the finer grid (h = delta/(2 h_ratio))",
        "error_coarse": "the same on the coarser grid h = delta/h_ratio",
        "discretization_error": "max |u_h - u_{h/2}| over the nodes of the coarser grid",
        "r_max": "|x| where the error of the finer grid is largest",
        "theta_max": "polar angle where the error of the finer grid is largest",
        "truncation_layer": "max |A_h u - f| over nodes with |x| < 1 + delta (finer grid)",
        "truncation_bulk": "max |A_h u - f| over the other nodes (finer grid)",
        "time_s": "wall time of assembly + AMG set-up + GMRES, finer grid",
    }
    ds = xr.Dataset({k: (dims, v, {"long_name": attrs.get(k, k)}) for k, v in out.items()},
                    coords={"method": methods, "delta": deltas})
    ds["peak_rss_gib"] = ("delta", rss, {"long_name": "process peak resident memory after this delta"})
    ds["expected_order"] = xr.DataArray([EXPECTED_ORDER[m] for m in methods], dims="method",
                                        coords={"method": methods})
    if maps is not None:
        ds["error_map"] = (("method", "map_x1", "map_x2"), maps,
                           {"long_name": f"u_delta,h - u at delta={map_delta}, h = delta/h_ratio"})
        ds = ds.assign_coords(map_x1=map_x, map_x2=map_x)
        ds.attrs["map_delta"] = float(map_delta)
    ds.attrs["h_ratio"] = ratio
    ds.attrs["kernel"] = "w = 8/(pi delta^4) on B_delta (notes item 23)"
    ds.attrs["manufactured_solution"] = mf.__doc__.strip()
    ds.attrs["thesis_reproduces"] = ("§4.2.1: eq. (4.9), (4.10), Proposition 12 (order 2); "
                                     "Morris (4.6)-(4.7) and constant extension (4.5) in 2D (order 1 claimed)")
    return ds


# ----------------------------------------------------------------------------- tables
def table(ds: xr.Dataset):
    """Table of §4.2.1: our value (two methods), the printed value, their difference."""
    import pandas as pd

    return pd.DataFrame({
        "delta": ds.delta.values, "value": ds.value.values, "value_quad": ds.value_quad.values,
        "method_difference": ds.method_difference.values, "paper_value": ds.paper_value.values,
        "relative_difference": ds.relative_difference.values,
        "value_over_delta3": ds.scaled_value.values,
        "relative_difference_over_delta2": ds.relative_difference.values / ds.delta.values**2,
        "morris_truncation": ds.morris_truncation.values,
        "thesis_leading_term": ds.thesis_leading_term.values})


def rate_table(ds: xr.Dataset):
    """Rate table of ||u_delta - u||_inf against delta per method (expected: thesis)."""
    import pandas as pd

    from nlsph.rates import series_rows

    rows = []
    for m in ds.method.values:
        s = ds.sel({"method": m})
        exp = EXPECTED_ORDER[str(m)]
        r = series_rows({"method": str(m)}, ds.delta.values, s.error.values, exp,
                        (exp - 0.3, exp + 0.3), "delta")
        for k, row in enumerate(r):
            row.update(discretization_error=float(s.discretization_error[k]),
                       disc_over_error=float(s.discretization_error[k] / s.error[k]),
                       r_max=float(s.r_max[k]), theta_max=float(s.theta_max[k]),
                       truncation_layer=float(s.truncation_layer[k]),
                       time_s=float(s.time_s[k]))
        rows += r
    return pd.DataFrame(rows)

