"""Stress: the section-2.3 problem to T = 20, error growth against the bound (1 + dt ||c'||)^n of Lemmas 2 and 6.

dt = T / ceil(T / (c_dt h)) with the c_dt of the T = 1 runs.  On [0, 20] the
particles (dx/dt = sin x) gather at x = pi, the smallest spacing falls to h e^{-t},
so the CFL bound of the lemmas (against the smallest spacing on [0, T]) is violated
from t = ln(1 / (c_dt mu)) on: the experiment shows when that matters.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from nlsph.analysis import stability
from .. import stress
from ..runs import n_steps, warm_up  # noqa: F401

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Lemma 2 and Lemma 6 stability estimate ||U^n|| <= (1 + dt ||c'||)^n (...) beyond T = 1"


def check(name: str, cfg: dict) -> None:
    """Times must be increasing and positive."""
    t = list(cfg["times"])
    if sorted(t) != t or t[0] <= 0:
        raise ValueError(f"times={t} must be positive and increasing")


def estimate(cfg: dict) -> dict:
    return {"mem_mb": 400, "runtime": 2}


def run(cfg: dict) -> xr.Dataset:
    """Error at each time in ``times`` (one run per time) and max|U^n| of the longest run."""
    import xarray as xr

    models, horizons, N = list(cfg["models"]), list(cfg["horizons"]), int(cfg["N"])
    times = np.asarray(cfg["times"], float)
    scheme, delta = int(cfg.get("scheme", 1)), cfg.get("delta", 0.2)
    h = 2 * math.pi / N
    shape = (len(models), len(horizons), len(times))
    err, bound, status_step, stop_time = (np.full(shape, np.nan) for _ in range(4))
    steps_T = max(n_steps(h, cfg["c_dt"][m], times[-1]) for m in models) + 1
    hist = np.full((len(models), len(horizons), steps_T), np.nan)
    cases = []
    for a, m in enumerate(models):
        c_dt = cfg["c_dt"][m]
        for b, hz in enumerate(horizons):
            R = stress.horizon(hz, h, delta)
            first_bad = None
            for k, T in enumerate(times):
                r = stress.stress_run(m, scheme, N, R, c_dt, T, hz != "fixed", history=(k == len(times) - 1))
                err[a, b, k] = r["error"]
                bound[a, b, k] = stress.growth_bound(r["dt"], r["steps"])
                status_step[a, b, k] = r["unstable_step"]
                stop_time[a, b, k] = r["steps_done"] * r["dt"]
                if r["unstable_step"] >= 0 and first_bad is None:
                    first_bad = (T, r["unstable_step"] * r["dt"])
                if k == len(times) - 1:
                    hist[a, b, :r["history"].size] = r["history"]
            ok = np.flatnonzero(status_step[a, b] < 0)
            last = ok[-1] if ok.size else 0             # last time reached without blow-up
            growth = err[a, b, last] / err[a, b, 0]
            allowed = bound[a, b, last] / bound[a, b, 0]
            verdict = ("stable" if first_bad is None else
                       f"unstable at t = {first_bad[1]:.3g} (run to T = {first_bad[0]:g})")
            cases.append({"case": f"Model {m}, {hz}, N={N}, c_dt={c_dt}", "parameter": "T",
                          "value": times[-1] if first_bad is None else first_bad[1], "verdict": verdict,
                          "measure": growth / allowed,
                          "measure_name": f"[e(T)/e(T={times[0]:g})] / [(1+dt||c'||)^n ratio], T = "
                                          f"{times[last]:g} (last time without blow-up; <= 1: within the bound)"})
    dims = ("model", "horizon", "T")
    ds = xr.Dataset(
        {"error": (dims, err, {"long_name": "max_j |U_j - u(x_j, t)| at T (or where the run stopped)",
                               "units": "1"}),
         "growth_bound": (dims, bound, {"long_name": "(1 + dt ||c'||_inf)^n, n = steps to T", "units": "1"}),
         "unstable_step": (dims, status_step.astype(int),
                           {"long_name": "first step with max|U| > 10 or non-finite (-1: none)", "units": "1"}),
         "stop_time": (dims, stop_time, {"long_name": "time the run stopped at", "units": "1"}),
         "max_norm": (("model", "horizon", "step"), hist,
                      {"long_name": f"max_j |U_j^n| of the T = {times[-1]:g} run", "units": "1"}),
         "min_spacing_over_h": ("T", np.exp(-times), {"long_name": "smallest spacing / h at T: e^{-T}",
                                                      "units": "1"})},
        coords={"model": models, "horizon": horizons, "T": times, "step": np.arange(steps_T)})
    ds = stability.with_cases(ds, cases)
    ds.attrs.update(thesis_reproduces=THESIS, stress_experiment="stress_long_time", N=N, scheme=scheme,
                    c_dt_json=str(cfg["c_dt"]), varied="final time T (1 ... 20), model, horizon",
                    measured="error at T against the Lemma 2/6 amplification bound; blow-up time")
    return ds
