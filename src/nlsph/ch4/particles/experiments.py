"""The particle experiments (beyond the thesis): ``dirichlet_particles_1d`` and ``dirichlet_particles_2d``.

Sweeps (``ratio`` coordinate): delta/h fixed at each of ``ratios`` over ``deltas``, and
the path h = delta^2 (``ratio = "h=delta^2"``) over ``path_deltas``.  Layouts: ``uniform``
and ``perturbed_<a>`` (amplitude a h, one run per seed; reported values are the maximum
over the seeds, per-seed errors in ``error_seed``).  The error is max_i |u_i - u(x_i)|
against the local solution.  1D: the problem of ``dirichlet_1d`` (u = x(1 - x)e^x), the
discretization error is max_i |u_i - u_delta(x_i)| against the continuum nonlocal solution
of the same method (the grid collocation of ``dirichlet_1d``, exact on quadratics, at
m = ``continuum_m``).  2D: the manufactured solution of ``dirichlet_2d``.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

import numpy as np

from . import METHODS_1D, METHODS_2D
from . import layouts as lo

# The parse imports this module for check(), estimate_dim() and levels_dim(): the particle
# operators (scipy) and xarray are imported by the functions that use them.
if TYPE_CHECKING:
    import xarray as xr

PATH = "h=delta^2"
# The continuum order of each method, as measured by dirichlet_1d and dirichlet_2d, that a
# consistent particle scheme would keep (the prediction the claims ledger compares with).
# 1D: Props 9-11 (proposed 2, constant 1, Morris 2) and capped Morris 1.  2D: Prop. 12 for
# the proposed method; Morris and its radial-distance variant are second order in the
# continuum (dirichlet_2d: 2.03 and 2.01), not first order as §4.2.1 claims (the bracket
# there omits u(x*) int w); constant extension and capped Morris are first order.
EXPECTED_ORDER_1D = {"proposed": 2.0, "proposed_volfrac": 2.0, "constant": 1.0, "morris": 2.0,
                     "morris_capped": 1.0}
EXPECTED_ORDER_2D = {"proposed": 2.0, "proposed_volfrac": 2.0, "constant": 1.0, "morris": 2.0, "morris_capped": 1.0,
                     "morris_radial": 2.0}


def _ratio_labels(cfg):
    return [f"{f['ratio']:g}" for f in cfg["fixed"]] + ([PATH] if cfg.get("path_deltas") else [])


def sweep(cfg: dict, dim: int) -> list[tuple[str, float, float]]:
    """(ratio label, delta, N) of every level; N = L/h with L = 1 (1D) or 4 (2D)."""
    L = 1.0 if dim == 1 else lo.L_BOX
    out = [(f"{f['ratio']:g}", float(d), L * f["ratio"] / d) for f in cfg["fixed"] for d in f["deltas"]]
    return out + [(PATH, float(d), L / d**2) for d in cfg.get("path_deltas", [])]


def check(name: str, cfg: dict) -> None:
    """Grid sizes L/h must be integers; delta below 1/2 (1D) or 1 (2D); methods per dimension."""
    dim = 1 if name.endswith("1d") else 2
    methods = METHODS_1D if dim == 1 else METHODS_2D
    for m in cfg["methods"]:
        if m not in methods:
            raise ValueError(f"method {m!r} is not defined in {dim}D; choose from {methods}")
    for lay in cfg["layouts"]:
        a = lo.layout_amplitude(lay)
        if not 0 <= a < 0.5:
            raise ValueError(f"layout {lay!r}: amplitude a/h = {a} must lie in [0, 1/2)")
    dmax = 0.5 if dim == 1 else 1.0
    for lab, d, n in sweep(cfg, dim):
        if not 0 < d < dmax:
            raise ValueError(f"delta={d} must lie in (0, {dmax})")
        if abs(n - round(n)) > 1e-9 * n:
            what = "h = delta^2" if lab == PATH else f"delta/h = {lab}"
            raise ValueError(f"delta={d} with {what} gives L/h = {n:.6g}, not an integer")
    lo.get_kernel(dim, cfg.get("kernel", "linear"))


def _seeds(layout, seeds):
    return [seeds[0]] if layout == "uniform" else list(seeds)


VARS = {
    "error": ("max_i |u_i - u(x_i)| against the local solution (max over seeds)", "1"),
    "condition": ("condition number estimate of N (1D: ||N||_1 ||N^-1||_1 by onenormest; "
                  "2D: ||N||_inf ||N^-1 1||_inf), max over seeds", "1"),
    "inverse_norm": ("1D: ||N^-1||_1 (onenormest); 2D: ||N^-1 1||_inf (= ||N^-1||_inf for monotone N)", "1"),
    "asymmetry": ("||VN - (VN)^T||_F / ||VN||_F, V = diag(volumes)", "1"),
    "truncation_layer": ("max |N u - f| over particles within delta of the boundary (max over seeds)", "1"),
    "truncation_bulk": ("max |N u - f| over the other particles (max over seeds)", "1"),
    "max_ratio": ("largest Morris ghost ratio d_ghost/d_fluid (max over seeds)", "1"),
    "time_distances": ("time for the boundary distances (Morris) or the normal and far-arc lengths "
                       "(proposed), mean over seeds", "s"),
    "time_boundary": ("time of the boundary closure beyond the bulk sum (ghost search, distances, "
                      "normals), mean over seeds", "s"),
    "time_solve": ("time of the linear solve(s) and norm estimates, mean over seeds", "s"),
}
VARS_1D = {"discretization_error": ("max_i |u_i - u_delta(x_i)| against the continuum nonlocal solution "
                                    "(max over seeds)", "1"),
           "discretization_share": ("discretization_error / error", "1")}
VARS_2D = {"iterations": ("GMRES iterations of the solve, max over seeds; preconditioner: an AMG V-cycle "
                          "of the constant-extension matrix (proposed*) or of the method's own matrix, "
                          "Jacobi where delta/h >= 8 (schemes.JACOBI_MIN_RATIO)", "1")}


COORDS = {"method": ("boundary closure (schemes.METHODS_1D / METHODS_2D)", "1"),
           "layout": ("particle layout: uniform, or perturbed by a*h (perturbed_<a>)", "1"),
           "ratio": ("sweep: delta/h fixed at this value, or the path h = delta^2", "1"),
           "delta": ("horizon delta", "1"),
           "seed": ("random seed of the perturbation", "1")}


def _describe(ds, spec):
    """long_name and units on every variable and coordinate (nlsph.pipeline.io requires them)."""
    for k, (name, units) in {**COORDS, **spec}.items():
        if k in ds.variables:
            ds[k].attrs.update(long_name=name, units=units)
    return ds


def _one_set(dim, cfg, d, N, layout, seed, methods, kernel, problem, continuum):
    """All methods on one particle set: dict method -> dict of scalars."""
    from . import schemes as sc

    a = lo.layout_amplitude(layout)
    rng = np.random.default_rng(seed)
    if dim == 1:
        x, V = lo.particles_1d(N, a, rng)
        X = x[:, None]
        xg, VY = lo.ghosts_1d(N, d)
        Y = xg[:, None]
        geom, h = sc.Wall1D(), 1.0 / N
        u_ex, f = problem.u(x), problem.f(x)
    else:
        from ..dirichlet2d import manufactured as mf
        X, V = lo.particles_2d(N, a, rng)
        Y, VY = lo.ghosts_2d(N, d)
        geom, h = sc.Hole2D(), lo.L_BOX / N
        u_ex, f = mf.exact(X[:, 0], X[:, 1]), mf.source(X[:, 0], X[:, 1])
    c = lo.lattice_normalization(kernel, d, h)
    bulk = sc.bulk_matrix(X, V, d, kernel, c, geom)
    ghosts = sc.ghost_pairs(X, Y, VY, d, kernel, c, geom)       # shared by constant and the Morris variants
    bulk_skew = sc.skew_norm(bulk[0], V)     # theirs: they add a diagonal to the bulk matrix
    proposed = sc.proposed_geometry(X, d, geom, bulk) if any(m.startswith("proposed") for m in methods) else None
    layer = geom.layer(X, d)
    out = {}
    M0 = None
    jacobi = dim == 2 and d / h >= sc.JACOBI_MIN_RATIO - 1e-9
    if dim == 2 and not jacobi:
        # the proposed matrices are nonsymmetric: precondition them with the constant extension
        M0 = sc.amg_preconditioner(sc.assemble("constant", X, V, Y, VY, d, kernel, c, geom, bulk, ghosts).A)
    for m in methods:
        op = sc.assemble(m, X, V, Y, VY, d, kernel, c, geom, bulk, ghosts, proposed)
        t0 = time.perf_counter()
        r = {}
        if dim == 1:
            u, inv, cond = sc.solve_direct(op.A, f)
        else:
            if jacobi:
                M = sc.jacobi_preconditioner(op.A)
            else:
                M = M0 if m.startswith("proposed") or m == "constant" else sc.amg_preconditioner(op.A)
            u, it = sc.solve_gmres(op.A, f, M, rtol=cfg.get("rtol", 1e-8))
            w1, _ = sc.solve_gmres(op.A, np.ones_like(f), M, rtol=1e-3)
            inv = float(np.abs(w1).max())
            cond = float(abs(op.A).sum(axis=1).max()) * inv
            r["iterations"] = it
        r["time_solve"] = time.perf_counter() - t0
        tau = op.A @ u_ex - f
        r.update(error=float(np.abs(u - u_ex).max()), condition=cond, inverse_norm=inv,
                 asymmetry=sc.asymmetry(op.A, V, None if m.startswith("proposed") else bulk_skew),
                 truncation_layer=float(np.abs(tau[layer]).max()),
                 truncation_bulk=float(np.abs(tau[~layer]).max()) if (~layer).any() else np.nan,
                 max_ratio=op.max_ratio, time_distances=op.time_distances,
                 time_boundary=op.time_boundary)
        if continuum is not None:
            r["discretization_error"] = float(np.abs(u - continuum[m](x)).max())
        out[m] = r
    return out, c, len(X)


def _continuum_1d(cfg, d, methods):
    """Callables u_delta(x) (cubic spline through the grid solution of dirichlet_1d) per method."""
    from scipy.interpolate import CubicSpline

    from ..dirichlet1d.kernels import get_kernel
    from ..dirichlet1d.problems import HOMOGENEOUS
    from ..dirichlet1d.solve import solve

    k = get_kernel(cfg.get("kernel", "linear"))
    out = {}
    for m in methods:
        xg, ug = solve(m.replace("_volfrac", ""), k, d, cfg.get("continuum_m", 32), HOMOGENEOUS)
        out[m] = CubicSpline(xg, ug)
    return out


def run_level_dim(dim: int, lv: dict) -> xr.Dataset:
    """One (ratio, delta): every method on every layout and seed."""
    import xarray as xr

    d, N = float(lv["delta"]), int(round(lv["N"]))
    kernel = lo.get_kernel(dim, lv.get("kernel", "linear"))
    methods, layouts, seeds = lv["methods"], lv["layouts"], lv["seeds"]
    problem = continuum = None
    if dim == 1:
        from ..dirichlet1d.problems import HOMOGENEOUS as problem
        continuum = _continuum_1d(lv, d, methods)
    names = list(VARS) + list(VARS_1D if dim == 1 else VARS_2D)
    agg = {k: np.full((len(methods), len(layouts)), np.nan) for k in names}
    err_seed = np.full((len(methods), len(layouts), len(seeds)), np.nan)
    c = npart = np.nan
    for b, lay in enumerate(layouts):
        rows = []
        for s_i, seed in enumerate(_seeds(lay, seeds)):
            res, c, npart = _one_set(dim, lv, d, N, lay, seed, methods, kernel, problem, continuum)
            rows.append(res)
            for a, m in enumerate(methods):
                err_seed[a, b, s_i] = res[m]["error"]
        for a, m in enumerate(methods):
            for k in names:
                if k == "discretization_share":
                    continue
                vals = [r[m][k] for r in rows]
                agg[k][a, b] = np.mean(vals) if k.startswith("time") else (
                    np.nan if np.all(np.isnan(vals)) else np.nanmax(vals))
    if dim == 1:
        agg["discretization_share"] = agg["discretization_error"] / agg["error"]
    dims = ("method", "layout")
    ds = xr.Dataset({k: (dims, v) for k, v in agg.items()},
                    coords={"method": list(methods), "layout": list(layouts)})
    ds["error_seed"] = (dims + ("seed",), err_seed)
    ds = ds.assign_coords(seed=list(seeds))
    ds["kernel_normalization"] = ((), c)
    ds["n_particles"] = ((), float(npart))
    ds.attrs.update(ratio=lv["ratio"], delta=d, N=N)
    return _describe(ds, {**VARS, **(VARS_1D if dim == 1 else VARS_2D),
                          "error_seed": ("max_i |u_i - u(x_i)| per seed", "1"),
                          "kernel_normalization": ("lattice normalisation c of the kernel", "1"),
                          "n_particles": ("interior particles", "1")})


def merge_dim(dim: int, cfg: dict, parts: list[xr.Dataset]) -> xr.Dataset:
    """error(method, layout, ratio, delta) etc. from the levels (NaN where a level was not run)."""
    import xarray as xr

    from .schemes import BETA_MAX

    ratios = _ratio_labels(cfg)
    deltas = sorted({round(float(p.attrs["delta"]), 12) for p in parts}, reverse=True)
    methods, layouts, seeds = list(cfg["methods"]), list(cfg["layouts"]), list(cfg["seeds"])
    spec = {**VARS, **(VARS_1D if dim == 1 else VARS_2D)}
    shape = (len(methods), len(layouts), len(ratios), len(deltas))
    arrs = {k: np.full(shape, np.nan) for k in spec}
    es = np.full(shape + (len(seeds),), np.nan)
    norm = np.full((len(ratios), len(deltas)), np.nan)
    npart = np.full((len(ratios), len(deltas)), np.nan)
    for p in parts:
        ri, di = ratios.index(p.attrs["ratio"]), deltas.index(round(float(p.attrs["delta"]), 12))
        for k in spec:
            arrs[k][:, :, ri, di] = p[k].values
        es[:, :, ri, di, :] = p.error_seed.values
        norm[ri, di] = float(p.kernel_normalization)
        npart[ri, di] = float(p.n_particles)
    dims = ("method", "layout", "ratio", "delta")
    ds = xr.Dataset({k: (dims, v, {"long_name": spec[k][0], "units": spec[k][1]}) for k, v in arrs.items()},
                    coords={"method": methods, "layout": layouts, "ratio": ratios, "delta": deltas,
                            "seed": seeds})
    ds["error_seed"] = (dims + ("seed",), es, {"long_name": "max_i |u_i - u(x_i)| per seed "
                                               "(uniform: first seed only)", "units": "1"})
    ds["kernel_normalization"] = (("ratio", "delta"), norm,
                                  {"long_name": "lattice normalisation c of the kernel (1/c - 1: raw "
                                   "second-moment error of the particle-volume quadrature)", "units": "1"})
    ds["n_particles"] = (("ratio", "delta"), npart, {"long_name": "interior particles", "units": "1"})
    # the levels' wall times are in results/benchmarks/<experiment>/<level>.json, not here:
    # a result holds only what the code and config determine (nlsph.pipeline.io)
    exp = EXPECTED_ORDER_1D if dim == 1 else EXPECTED_ORDER_2D
    ds["expected_order"] = ("method", [exp[m] for m in methods],
                            {"long_name": "continuum order (thesis; dirichlet_1d/dirichlet_2d)", "units": "1"})
    ds.attrs["kernel"] = cfg.get("kernel", "linear")
    ds.attrs["beta_max"] = BETA_MAX
    _describe(ds, {})
    ds.attrs["thesis_reproduces"] = (
        "beyond the thesis: the chapter-4 Dirichlet closures (4.3)/(4.10), (4.5), "
        "(4.6)-(4.7) as SPH-like particle schemes, " + ("1D, Props 9-11" if dim == 1 else "2D, §4.2.1"))
    return ds


def levels_dim(dim: int, cfg: dict) -> dict[str, dict]:
    """One level per (ratio, delta); a level's config holds only what its solves read."""
    keep = ("kernel", "methods", "layouts", "seeds") + (("continuum_m",) if dim == 1 else ())
    out = {}
    for lab, d, n in sweep(cfg, dim):
        lv = {k: cfg[k] for k in keep if k in cfg}
        lv.update(ratio=lab, delta=d, N=int(round(n)))
        out[f"{'path' if lab == PATH else 'r' + lab}-{d:g}"] = lv
    return out


def estimate_dim(dim: int, cfg: dict) -> dict:
    """Memory (MB) and minutes: ~200 B per pair, ~1 us per pair and solve (pessimistic)."""
    lv = [cfg] if "N" in cfg else list(levels_dim(dim, cfg).values())
    pairs = []
    for v in lv:
        h = (1.0 if dim == 1 else lo.L_BOX) / v["N"]
        r = v["delta"] / h
        pairs.append((v["N"] ** dim) * (2 * r if dim == 1 else np.pi * r * r))
    nsets = sum(1 if lay == "uniform" else len(cfg["seeds"]) for lay in cfg["layouts"])
    return {"mem_mb": 300 + 2e-4 * max(pairs) * 3, "runtime": 1 + 1e-6 * sum(pairs) * nsets * len(cfg["methods"]) / 60}
