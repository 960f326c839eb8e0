"""Stress: Model II with viscosity mu below ||c - b||_inf = 4/3, down to mu = 0.

Lemma 6 needs mu >= ||c - b||_inf (reading 9).  For mu = f * 4/3, f in
``mu_factors``: errors of (2.21) on the fixed horizon and an AC path (the nonlocal
source uses the same mu), blow-up, the step matrix's critical dt against the dt
used (positions frozen at T), and the maximum principle for constant c (stationary
particles, no source, discontinuous data) with mu = f |c| for schemes (2.21), (2.23).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from nlsph.analysis import stability
from nlsph.analysis.rates import lsq_order
from .. import sources, stress
from .. import runs

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Lemma 6 (positivity needs mu >= ||c - b||_inf); maximum principle for constant c"


def warm_up(cfg: dict) -> None:
    """Both models' compiled kernels: the runs are Model II's, and the maximum-principle
    check runs Model I too (the job books this as JIT time, nlsph.pipeline.jobs)."""
    runs.warm_up({"models": ["I", "II"]})


def check(name: str, cfg: dict) -> None:
    if min(cfg["mu_factors"]) < 0:
        raise ValueError(f"mu_factors={cfg['mu_factors']} must be nonnegative")


def estimate(cfg: dict) -> dict:
    return {"mem_mb": 400, "runtime": 2}


def run(cfg: dict) -> xr.Dataset:
    """error(horizon, mu, N), dt over the critical dt, and the constant-c overshoot per scheme and mu."""
    import xarray as xr

    horizons, Ns = list(cfg["horizons"]), np.asarray(cfg["N"], int)
    fac = np.asarray(cfg["mu_factors"], float)
    mus = fac * sources.MU
    c_dt, delta, scheme = cfg["c_dt"], cfg.get("delta", 0.2), int(cfg.get("scheme", 1))
    h = 2 * np.pi / Ns
    err = np.full((len(horizons), len(mus), len(Ns)), np.nan)
    unstable = np.full(err.shape, -1)
    dt_over_crit = np.full((len(horizons), len(mus)), np.nan)
    for b, hz in enumerate(horizons):
        for i, mu in enumerate(mus):
            for n, N in enumerate(Ns):
                R = stress.horizon(hz, h[n], delta)
                r = stress.stress_run("II", scheme, int(N), R, c_dt, 1.0, hz != "fixed", mu=float(mu))
                err[b, i, n], unstable[b, i, n] = r["error"], r["unstable_step"]
            R = stress.horizon(hz, h[-1], delta)
            L = stress.step_operator("II", scheme, int(Ns[-1]), R, 1.0, mu=float(mu))
            crit = stress.critical_dt(np.linalg.eigvals(L))
            dt_over_crit[b, i] = r["dt"] / crit if crit > 0 else math.inf
    schemes = [1, 2]
    over = np.zeros((len(schemes), len(fac)))
    mp_unstable = np.full(over.shape, -1)
    for s, sc in enumerate(schemes):
        for i, f in enumerate(fac):
            over[s, i], mp_unstable[s, i] = stress.maximum_principle(2, sc, f * 0.7, c=0.7)
    over_m1, _ = stress.maximum_principle(1, 1, 0.7, c=0.7)
    cases = []
    for b, hz in enumerate(horizons):
        x = h if hz == "fixed" else np.maximum(h, [stress.horizon(hz, hh, delta) for hh in h])
        for i, f in enumerate(fac):
            blow = np.any(unstable[b, i] >= 0)
            p = lsq_order(x, err[b, i]) if np.all(np.isfinite(err[b, i])) else np.nan
            lin = dt_over_crit[b, i]
            v = (f"unstable at step {int(unstable[b, i][unstable[b, i] >= 0][0])} (N = "
                 f"{int(Ns[unstable[b, i] >= 0][0])})" if blow else
                 ("stable" if lin <= 1 else f"unstable at N={Ns[-1]} in the step matrix (dt/dt_crit = {lin:.3g}); "
                  "no blow-up within T = 1"))
            cases.append({"case": f"Model II (2.2{scheme * 2 - 1}), {hz}, mu = {f:g} ||c-b||", "parameter": "mu",
                          "value": float(mus[i]), "verdict": v, "measure": p,
                          "measure_name": "least-squares order of the error (expected 1)"})
    for s, sc in enumerate(schemes):
        for i, f in enumerate(fac):
            v = "stable" if over[s, i] <= 1e-12 else f"maximum principle violated by {over[s, i]:.3g}"
            if mp_unstable[s, i] >= 0:
                v = f"unstable at step {mp_unstable[s, i]} (constant c)"
            cases.append({"case": f"max principle, constant c, scheme {sc}, mu = {f:g} |c|", "parameter": "mu",
                          "value": float(f * 0.7), "verdict": v, "measure": float(over[s, i]),
                          "measure_name": "overshoot past [min u0, max u0] over 200 steps"})
    cases.append({"case": "max principle, constant c, Model I (2.10) reference", "parameter": "mu",
                  "value": np.nan, "verdict": "stable" if over_m1 <= 1e-12 else f"violated by {over_m1:.3g}",
                  "measure": over_m1, "measure_name": "overshoot past [min u0, max u0] over 200 steps"})
    ds = xr.Dataset(
        {"error": (("horizon", "mu", "N"), err, {"long_name": "max error at T = 1 (nonlocal solution with "
                                                               "the same mu on the fixed horizon)", "units": "1"}),
         "unstable_step": (("horizon", "mu", "N"), unstable, {"long_name": "first step with max|U| > 10 "
                                                                           "(-1: none)", "units": "1"}),
         "dt_over_critical": (("horizon", "mu"), dt_over_crit,
                              {"long_name": f"dt / (largest stable dt of the step matrix), N = {Ns[-1]}, t = 1",
                               "units": "1"}),
         "overshoot": (("scheme", "mu"), over, {"long_name": "constant c = 0.7: max overshoot of U^n past "
                                                               "[min u0, max u0], mu = f |c|", "units": "1"}),
         "mu_factor": ("mu", fac, {"long_name": "mu / ||c - b||_inf (constant-c runs: mu / |c|)", "units": "1"}),
         "h": ("N", h, {"long_name": "2 pi / N", "units": "1"})},
        coords={"horizon": horizons, "mu": mus, "N": Ns, "scheme": schemes})
    ds.mu.attrs.update(long_name="viscosity coefficient mu", units="1")
    ds = stability.with_cases(ds, cases)
    ds.attrs.update(thesis_reproduces=THESIS, stress_experiment="stress_viscosity", c_dt=c_dt,
                    varied="Model II viscosity mu = f ||c - b||_inf", scheme=scheme,
                    measured="errors and rate, blow-up, step-matrix critical dt, constant-c maximum principle")
    return ds
