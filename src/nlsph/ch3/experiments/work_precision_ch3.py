"""Work-precision of the chapter-3 Fourier solves (``spectral_modes``): error against time.

Two refinements of the steady nonlocal Stokes solve with the half-disk symbol: N
at fixed delta (error against the N_ref solution) and the joint path delta_j =
delta0/2^j, N_j = N0 2^j (error against the local solution).  The timed computation
is one solve: symbol on the modes, per-mode 3x3 system, coefficients.  No baseline
(the solve is already the direct per-mode formula).
"""

from __future__ import annotations

import numpy as np

from nlsph.analysis.timing import median_time
from nlsph.analysis.workprecision import dataset

from . import check as _check
from .spectral_modes import embed, rel, solve


def check(name: str, cfg: dict) -> None:
    _check("spectral_modes", {**cfg, "path_levels": cfg["path_levels"]})


def estimate(cfg: dict) -> dict:
    return {"mem_mb": 300 + cfg["N_ref"] ** 2 * 2e-3, "runtime": 1 + cfg["N_ref"] ** 2 * 1e-5}


def run(cfg: dict):
    kern, d, th = cfg["kernel"], float(cfg["delta"]), np.pi * float(cfg["n_angle_over_pi"])
    Nref, reps = int(cfg["N_ref"]), int(cfg.get("repeats", 3))
    ref = solve(Nref, kern, d, th)
    loc = solve(Nref, kern, d, th, local=True)
    rows = []
    solve(int(cfg["N"][0]), kern, d, th)                                   # warm-up, untimed
    for N in cfg["N"]:
        t, spread, u = median_time(lambda: solve(int(N), kern, d, th), reps)
        rows.append({"method": f"half-disk solve, delta={d:g}", "size": N, "error": rel(embed(u, Nref), ref),
                     "time_s": t, "time_spread_s": spread})
    for j in range(int(cfg["path_levels"])):
        dd, N = float(cfg["path_delta0"]) / 2**j, int(cfg["path_N0"]) * 2**j
        t, spread, u = median_time(lambda: solve(N, kern, dd, th), reps)
        rows.append({"method": "half-disk solve, joint path", "size": N, "error": rel(embed(u, Nref), loc),
                     "time_s": t, "time_spread_s": spread})
    ds = dataset(rows, "N", "chapter 3: Fourier solves of nonlocal Stokes", "none", reps)
    ds.attrs["thesis_reproduces"] = "cost of the per-mode solves of (3.11) (spectral_modes)"
    return ds
