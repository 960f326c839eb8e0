"""Work-precision of the 1D Dirichlet methods: ||u_delta,h - u||_inf against the solve time.

Proposed (4.10), constant extension (4.5), Morris (4.6)/(4.7) and capped Morris, on
the grids h = delta/m over the levels delta; the timed computation is assembly and
the banded direct solve (``dirichlet1d.solve``).  Baseline: the same matrix in
scipy.sparse and a sparse direct solve (``dirichlet1d.baseline``).
"""

from __future__ import annotations

import numpy as np

from nlsph.analysis.timing import median_time
from nlsph.analysis.workprecision import dataset

from ..dirichlet1d.baseline import solve_sparse
from ..dirichlet1d.checks import check as _check
from ..dirichlet1d.kernels import get_kernel
from ..dirichlet1d.problems import HOMOGENEOUS
from ..dirichlet1d.solve import solve


def check(name: str, cfg: dict) -> None:
    _check("dirichlet_1d_truncation", {k: cfg[k] for k in ("deltas", "methods", "kernels", "m")})


def estimate(cfg: dict) -> dict:
    n = sum(cfg["m"] / d for d in cfg["deltas"])
    return {"mem_mb": 300 + 1e-3 * max(cfg["m"] / d * cfg["m"] for d in cfg["deltas"]),
            "runtime": 1 + n * 1e-5 * cfg.get("repeats", 3)}


def run(cfg: dict):
    reps, m = int(cfg.get("repeats", 3)), int(cfg["m"])
    rows = []
    for kname in cfg["kernels"]:
        kernel = get_kernel(kname)
        for method in cfg["methods"]:
            for d in cfg["deltas"]:
                solve(method, kernel, float(d), m, HOMOGENEOUS)                 # warm-up, untimed
                solve_sparse(method, kernel, float(d), m, HOMOGENEOUS)
                t, spread, (x, u) = median_time(lambda: solve(method, kernel, float(d), m, HOMOGENEOUS), reps)
                tb, sb, (_, ub) = median_time(lambda: solve_sparse(method, kernel, float(d), m, HOMOGENEOUS),
                                              reps)
                exact = HOMOGENEOUS.u(x)
                rows.append({"method": f"{method} ({kname} kernel)", "size": float(d),
                             "error": float(np.abs(u - exact).max()), "time_s": t, "time_spread_s": spread,
                             "baseline_time_s": tb, "baseline_spread_s": sb,
                             "baseline_error": float(np.abs(ub - exact).max())})
    ds = dataset(rows, "delta", "chapter 4, 1D Dirichlet methods", "scipy.sparse + spsolve", reps)
    ds.attrs["thesis_reproduces"] = "cost of (4.10), (4.5), (4.6)/(4.7) in 1D (Props 9-11)"
    ds.attrs["grid"] = f"h = delta/{m}"
    return ds
