"""Work-precision of the chapter-2 schemes: error against the time of the particle updates.

Model I (2.10)/(2.12) with the singular kernel and Model II (2.21)/(2.23) with the
B-spline kernel, on the fixed horizon (error against the nonlocal solution) and on
each AC path (error against the local solution), over the levels N.  Each run is
timed ``repeats`` times (median and spread of the stepping time, as ``run_time`` of
the experiments); the baseline is a straightforward vectorized NumPy implementation
of the same updates (:mod:`nlsph.ch2.baseline`), timed on the levels N <= baseline_N_max.
"""

from __future__ import annotations

import math

import numpy as np

from nlsph.analysis.timing import median_time
from nlsph.analysis.workprecision import dataset

from .. import sources
from ..kernels import get_kernel
from ..labels import EQUATIONS, PATHS
from ..runs import n_steps, simulate_run, source_coefficients, warm_up  # noqa: F401
from ..runs import check as _check_run

KERNEL = {"I": "singular", "II": "bspline"}


def check(name: str, cfg: dict) -> None:
    """The CFL bounds of the experiments, per model; at least two levels."""
    for model in cfg["models"]:
        _check_run(name, {"model": model, "kernel": KERNEL[model], "c_dt": cfg["c_dt"][model],
                          "T": cfg.get("T", 1.0), "delta": cfg["delta"]})
    if len(cfg["N"]) < 2:
        raise ValueError("N needs at least two levels")


def estimate(cfg: dict) -> dict:
    steps = sum(n * n for n in cfg["N"]) * len(cfg["models"]) * len(cfg["schemes"])
    runs = (1 + len(cfg["paths"])) * cfg.get("repeats", 3)
    return {"mem_mb": 400, "runtime": 1 + steps * runs * 2e-8}


def _baseline(simulate_numpy, model, kernel_name, scheme, N, R, c_dt, T, local):
    kernel = get_kernel(kernel_name)
    coef = source_coefficients(model, kernel_name, scheme, float(R), local)
    h = 2.0 * math.pi / N
    steps = n_steps(h, c_dt, T)
    x0 = h * np.arange(N)
    x, u, _ = simulate_numpy(x0, np.cos(x0), steps, T / steps, 1 if model == "I" else 2, scheme, R,
                             kernel.code, sources.MU, coef, sources.FIELDS)
    return float(np.max(np.abs(u - np.cos(x - T))))


def run(cfg: dict):
    """Error, median time and spread per (model, scheme, horizon, N), and the NumPy baseline."""
    # imported here, before any timing, not at the parse: it uses the compiled cutoff (numba)
    from ..baseline import simulate_numpy

    T, reps = cfg.get("T", 1.0), int(cfg.get("repeats", 3))
    rows = []
    for model in cfg["models"]:
        kernel = KERNEL[model]
        c_dt = cfg["c_dt"][model]
        for scheme in cfg["schemes"]:
            for horizon in ["fixed", *cfg["paths"]]:
                method = f"Model {model} {EQUATIONS[(model, scheme)]} {horizon}"
                for N in cfg["N"]:
                    h = 2 * math.pi / N
                    R = cfg["delta"] if horizon == "fixed" else PATHS[horizon](h)
                    local = horizon != "fixed"
                    runs = [simulate_run(model, kernel, scheme, N, R, c_dt, T, local) for _ in range(reps)]
                    times = sorted(r["run_time"] for r in runs)
                    row = {"method": method, "size": N, "error": runs[-1]["error"],
                           "time_s": times[len(times) // 2], "time_spread_s": times[-1] - times[0]}
                    if N <= cfg.get("baseline_N_max", 0):
                        tb, sb, eb = median_time(lambda: _baseline(simulate_numpy, model, kernel, scheme, N, R,
                                                                   c_dt, T, local), reps)
                        row.update(baseline_time_s=tb, baseline_spread_s=sb, baseline_error=eb)
                    rows.append(row)
    ds = dataset(rows, "N", "chapter 2: Model I/II particle schemes", "vectorized NumPy updates", reps)
    ds.attrs["thesis_reproduces"] = "cost of schemes (2.10), (2.12), (2.21), (2.23) (section 2.3)"
    ds.attrs["timed"] = "time stepping only (as run_time of the chapter-2 experiments), after warm-up"
    return ds
