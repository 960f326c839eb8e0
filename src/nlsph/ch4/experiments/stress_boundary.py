"""Stress (1D): nodes at distance eps h from the boundary, eps = 1e-6 ... 1e-1 (and 1/2).

Morris' ghost treatment (4.6) normalises by the node's distance to the wall
(A ~ 1/d), the capped version bounds beta, the proposed method (4.2)/(4.3) and the
constant extension (4.5) need no distances.  Per (method, delta, eps): 2-norm
condition number of the collocation matrix, ||M^{-1}||_inf, ||M||_inf and the max
error against the local solution of -u'' = f (u = x(1 - x)e^x), on the nodes of
``dirichlet1d.shifted`` (first and last node at eps h, h = delta/m).
The 2D version is not done (see workflow/notes/stress.md).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ... import stability
from ..dirichlet1d import shifted
from ..dirichlet1d.kernels import get_kernel
from ..dirichlet1d.operators import METHODS, check_delta
from ..dirichlet1d.problems import HOMOGENEOUS

THESIS = "Section 4.1: (4.2)-(4.3) proposed, (4.5) constant, (4.6)-(4.7) Morris (capped: notes item 21)"
COND_LIMIT = 1e6       # condition number above this: "unstable" (ill-conditioned)


def check(name: str, cfg: dict) -> None:
    for d in cfg["deltas"]:
        check_delta(d)
    bad = [m for m in cfg["methods"] if m not in METHODS]
    if bad:
        raise ValueError(f"methods={bad} unknown (use {METHODS})")


def estimate(cfg: dict) -> dict:
    n = max(int(round(cfg["m"] / d)) for d in cfg["deltas"]) + 1
    return {"mem_mb": 300 + 5 * 8 * n * n / 1e6, "runtime": 2}


def run(cfg: dict) -> xr.Dataset:
    """cond, ||M^-1||, ||M|| and error per (method, delta, eps)."""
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
    ds = stability.with_cases(ds, cases)
    ds.attrs.update(thesis_reproduces=THESIS, stress_experiment="stress_boundary", kernel=kernel.name, m=m,
                    varied="distance eps h of the end nodes from the boundary, method, delta",
                    measured="condition number, ||M^-1||_inf, ||M||_inf, error", dimension="1D only")
    return ds
