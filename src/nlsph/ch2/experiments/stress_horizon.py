"""Stress: horizons far below and far above h, delta = h^2/10 and delta = 1, both models.

What does the scheme converge to?  delta = h^2/10 < h: one neighbour per side, the
weights reduce to classical upwinding (Model I, Remark 1) or to central differences
with viscosity mu h (Model II): error against the local solution (local source).
delta = 1: with the nonlocal source, error against the nonlocal solution (expected
order 1 in h, Theorems 1 and 4); with the local source, error against the local
solution, which the scheme does not approach (order 0: the O(delta) model error).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from nlsph.analysis import stability
from nlsph.analysis.rates import lsq_order, verdict as rate_verdict
from .. import stress
from ..runs import warm_up  # noqa: F401

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Theorems 1 and 4 (fixed horizon), Theorems 2-3 and 5-6 (AC limit) at extreme horizons"
CASES = {                           # (horizon, local source?) -> expected order in h, window
    ("h2_10", True): (1.0, (0.8, 1.2)),
    ("one", False): (1.0, (0.8, 1.2)),
    ("one", True): (0.0, (-0.2, 0.2)),
}


def check(name: str, cfg: dict) -> None:
    pass


def estimate(cfg: dict) -> dict:
    return {"mem_mb": 400, "runtime": 3}


def run(cfg: dict) -> xr.Dataset:
    """error(model, case, N) for the three (horizon, source) cases of ``CASES``."""
    import xarray as xr

    models, Ns = list(cfg["models"]), np.asarray(cfg["N"], int)
    scheme = int(cfg.get("scheme", 1))
    h = 2 * np.pi / Ns
    keys = list(CASES)
    labels = [f"{hz}, {'local' if loc else 'nonlocal'} source" for hz, loc in keys]
    err = np.full((len(models), len(keys), len(Ns)), np.nan)
    unstable = np.full(err.shape, -1)
    cases = []
    for a, m in enumerate(models):
        for k, (hz, loc) in enumerate(keys):
            for n, N in enumerate(Ns):
                r = stress.stress_run(m, scheme, int(N), stress.horizon(hz, h[n]), cfg["c_dt"][m], 1.0, loc)
                err[a, k, n], unstable[a, k, n] = r["error"], r["unstable_step"]
            expected, window = CASES[(hz, loc)]
            st = ["ok" if u < 0 else f"unstable at step {u}" for u in unstable[a, k]]
            ok, why = rate_verdict(h, err[a, k], expected, window, st)
            p = lsq_order(h, err[a, k]) if np.all(np.isfinite(err[a, k])) else np.nan
            target = ("the local solution" if loc else "the nonlocal solution (delta = 1)")
            v = ("unstable" if np.any(unstable[a, k] >= 0) else "stable") + \
                (f"; order {expected:g} in h against {target} as expected" if ok else f"; {why}")
            cases.append({"case": f"Model {m}, {labels[k]}", "parameter": "delta",
                          "value": stress.horizon(hz, h[-1]), "verdict": v, "measure": p,
                          "measure_name": f"least-squares order in h against {target} (expected {expected:g})"})
    ds = xr.Dataset(
        {"error": (("model", "case_kind", "N"), err,
                   {"long_name": "max error against the solution named by case_kind", "units": "1"}),
         "unstable_step": (("model", "case_kind", "N"), unstable,
                           {"long_name": "first step with max|U| > 10 (-1: none)", "units": "1"}),
         "h": ("N", h, {"long_name": "2 pi / N", "units": "1"}),
         "expected_order": ("case_kind", [CASES[k][0] for k in keys], {"long_name": "expected order in h",
                                                                         "units": "1"})},
        coords={"model": models, "case_kind": labels, "N": Ns})
    ds = stability.with_cases(ds, cases)
    ds.attrs.update(thesis_reproduces=THESIS, stress_experiment="stress_horizon", scheme=scheme,
                    varied="horizon delta = h^2/10 or 1, source (local / nonlocal), model, N",
                    measured="error against h and its least-squares order")
    return ds
