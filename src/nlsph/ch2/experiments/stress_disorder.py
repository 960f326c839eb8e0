"""Stress: random initial particle positions x0_j = (j + a xi_j) h, xi_j uniform in (-1, 1), seeded.

For a = 0, 0.1, 0.2, 0.4 and several seeds, both models on the fixed horizon
(error against the nonlocal solution) and on an AC path (against the local one):
do the first-order rates survive?  dt = c_dt (1 - 2a) h keeps the smallest initial
spacing (>= (1 - 2a) h) inside the CFL bound of Lemmas 2 and 6.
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

THESIS = "Theorems 1-3 (Model I) and 4-6 (Model II) on non-uniform particles (section 2.2)"
WINDOW = (0.8, 1.2)


def check(name: str, cfg: dict) -> None:
    if max(cfg["amplitudes"]) >= 0.5:
        raise ValueError(f"amplitudes={cfg['amplitudes']}: must stay below 0.5 (particles must not cross)")


def estimate(cfg: dict) -> dict:
    return {"mem_mb": 400, "runtime": 3}


def run(cfg: dict) -> xr.Dataset:
    """error(model, horizon, amplitude, seed, N) and the least-squares orders against h."""
    import xarray as xr

    models, horizons = list(cfg["models"]), list(cfg["horizons"])
    amps, seeds, Ns = (np.asarray(cfg[k]) for k in ("amplitudes", "seeds", "N"))
    scheme, delta = int(cfg.get("scheme", 1)), cfg.get("delta", 0.2)
    shape = (len(models), len(horizons), len(amps), len(seeds), len(Ns))
    err = np.full(shape, np.nan)
    unstable = np.full(shape, -1)
    h = 2 * np.pi / Ns
    for a, m in enumerate(models):
        for b, hz in enumerate(horizons):
            for i, amp in enumerate(amps):
                for s, seed in enumerate(seeds):
                    if amp == 0 and s > 0:                 # a = 0: every seed is the uniform grid
                        err[a, b, i, s], unstable[a, b, i, s] = err[a, b, i, 0], unstable[a, b, i, 0]
                        continue
                    for n, N in enumerate(Ns):
                        R = stress.horizon(hz, h[n], delta)
                        jit = stress.jitter(int(N), float(amp), int(seed) * 1000 + int(N))
                        r = stress.stress_run(m, scheme, int(N), R, cfg["c_dt"][m] * (1 - 2 * amp), 1.0,
                                              hz != "fixed", jitter=jit)
                        err[a, b, i, s, n], unstable[a, b, i, s, n] = r["error"], r["unstable_step"]
    x_of = {hz: (h if hz == "fixed" else np.maximum(h, [stress.horizon(hz, hh, delta) for hh in h]))
            for hz in horizons}
    order = np.full(shape[:4], np.nan)
    cases = []
    for a, m in enumerate(models):
        for b, hz in enumerate(horizons):
            base = None
            for i, amp in enumerate(amps):
                fails = []
                for s in range(len(seeds)):
                    e = err[a, b, i, s]
                    st = ["ok" if u < 0 else f"unstable at step {u}" for u in unstable[a, b, i, s]]
                    ok, why = rate_verdict(x_of[hz], e, 1.0, WINDOW, st)
                    order[a, b, i, s] = lsq_order(x_of[hz], e) if np.all(np.isfinite(e)) else np.nan
                    if not ok:
                        fails.append(f"seed {seeds[s]}: {why}")
                base = np.nanmin(order[a, b, i]) if i == 0 else base
                blow = np.any(unstable[a, b, i] >= 0)
                v = ("unstable" if blow else "stable") + ("; rate survives" if not fails else
                                                           "; rate fails (" + "; ".join(fails) + ")")
                cases.append({"case": f"Model {m}, {hz}, a={amp:g}h", "parameter": "perturbation / h",
                              "value": float(amp), "verdict": v, "measure": float(np.nanmin(order[a, b, i])),
                              "measure_name": f"smallest least-squares order over seeds (a=0: {base:.3f})"})
    dims = ("model", "horizon", "amplitude", "seed", "N")
    ds = xr.Dataset(
        {"error": (dims, err, {"long_name": "max_j |U_j - u(x_j(T), T)| (nonlocal solution on the fixed "
                                            "horizon, local on AC paths)", "units": "1"}),
         "unstable_step": (dims, unstable, {"long_name": "first step with max|U| > 10 (-1: none)", "units": "1"}),
         "lsq_order": (dims[:4], order, {"long_name": "least-squares order against h (fixed) or "
                                                      "max(h, delta) (AC)", "units": "1"}),
         "h": ("N", h, {"long_name": "mean spacing 2 pi / N", "units": "1"})},
        coords={"model": models, "horizon": horizons, "amplitude": amps.astype(float),
                "seed": seeds.astype(int), "N": Ns.astype(int)})
    ds.amplitude.attrs.update(long_name="perturbation amplitude / h", units="1")
    ds = stability.with_cases(ds, cases)
    ds.attrs.update(thesis_reproduces=THESIS, stress_experiment="stress_disorder", scheme=scheme,
                    window=str(WINDOW), varied="initial position perturbation a h (seeded), model, horizon",
                    measured="error against h, least-squares order, blow-up")
    return ds
