"""Stress: dt / dt_bound from 0.5 upward for Models I and II (Lemmas 2 and 6 are sufficient, not sharp).

Per (model, horizon, N), with dt_bound = e^{-T} h / mu (Model I) or e^{-T} h / (2 mu)
(Model II), the bounds of Lemmas 2 and 6 against the smallest spacing on [0, T]:

- time stepping of the section-2.3 problem to T at ratios 0.5, 1, 2, 4, ... (doubling
  up to ``r_max``), then bisection between the last stable and the first unstable
  ratio: the first ratio at which max|U^n| passes 10 within [0, T] (``ratio_blowup``);
- the one-step matrix I - dt L with positions frozen at t in ``times``: the largest dt
  with spectral radius <= 1 + dt g (``ratio_linear``, T-independent, see
  ``stress.critical_dt``) and the largest dt with I - dt L >= 0 entrywise
  (``ratio_positivity``, what the proofs use, evaluated with the actual weights).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from nlsph.analysis import stability
from .. import stress
from ..runs import cfl_limit, warm_up  # noqa: F401

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Lemma 2 (Model I) and Lemma 6 (Model II) CFL bounds; section 2.3 problem"


def check(name: str, cfg: dict) -> None:
    """Constraints the schema cannot express."""
    if cfg.get("delta", 0.2) >= math.pi:
        raise ValueError(f"delta={cfg['delta']} must be smaller than pi (half the period)")
    if sorted(cfg["ratios"]) != list(cfg["ratios"]):
        raise ValueError(f"ratios={cfg['ratios']} must be increasing")


def estimate(cfg: dict) -> dict:
    """Small: a few hundred short runs and N x N eigenproblems."""
    n = max(cfg["N"])
    return {"mem_mb": 300 + 3 * 8 * n * n / 1e6, "runtime": 2}


def run(cfg: dict) -> xr.Dataset:
    """First unstable dt / dt_bound per (model, horizon, N), by time stepping and by the step matrix."""
    import xarray as xr

    models, horizons, Ns = list(cfg["models"]), list(cfg["horizons"]), [int(n) for n in cfg["N"]]
    T, scheme, delta = cfg.get("T", 1.0), int(cfg.get("scheme", 1)), cfg.get("delta", 0.2)
    ratios = [float(r) for r in cfg["ratios"]]
    times = [float(t) for t in cfg.get("times", [0.0, T])]
    shape = (len(models), len(horizons), len(Ns))
    names = ("ratio_stable", "ratio_blowup", "ratio_linear", "ratio_positivity", "semidiscrete_growth",
             "error_at_bound")
    out = {k: np.full(shape, np.nan) for k in names}
    # max-norm history at the doubling ratios, finest N
    seq = list(ratios)
    while seq[-1] < cfg.get("r_max", 256):
        seq.append(seq[-1] * 2)
    h_f = 2 * math.pi / Ns[-1]
    max_steps = max(stress.n_steps(h_f, seq[0] * cfl_limit(m, T), T) for m in models) + 1
    hist = np.full((len(models), len(horizons), len(seq), max_steps), np.nan)
    cases = []
    for a, m in enumerate(models):
        for b, hz in enumerate(horizons):
            for c, N in enumerate(Ns):
                h = 2 * math.pi / N
                R = stress.horizon(hz, h, delta)
                local = hz != "fixed"
                lo, hi, tried = stress.first_unstable_ratio(
                    m, scheme, N, lambda hh: stress.horizon(hz, hh, delta), T, local, tuple(ratios),
                    cfg.get("r_max", 256), int(cfg.get("n_bisect", 6)))
                out["ratio_stable"][a, b, c], out["ratio_blowup"][a, b, c] = lo, hi
                at1 = dict(tried).get(1.0) or dict(tried).get(1)
                out["error_at_bound"][a, b, c] = at1["error"] if at1 else np.nan
                if c == len(Ns) - 1:
                    for k, (r, rr) in enumerate(tried):
                        hist[a, b, k, :rr["history"].size] = rr["history"]
                dt_bound = cfl_limit(m, T) * h
                lin, pos, grow = math.inf, math.inf, 0.0
                for t in times:
                    L = stress.step_operator(m, scheme, N, R, t)
                    lam = np.linalg.eigvals(L)
                    lin = min(lin, stress.critical_dt(lam))
                    pos = min(pos, stress.positivity_dt(L))
                    grow = max(grow, stress.semidiscrete_growth(lam))
                out["ratio_linear"][a, b, c] = lin / dt_bound
                out["ratio_positivity"][a, b, c] = pos / dt_bound
                out["semidiscrete_growth"][a, b, c] = grow
                ok_at_bound = lo >= 1.0
                blow = f"blow-up within T at {hi:.3g}" if math.isfinite(hi) else f"no blow-up within T up to {lo:.3g}"
                cases.append({
                    "case": f"Model {m}, {hz}, N={N}", "parameter": "dt/dt_bound",
                    "value": lin / dt_bound,
                    "verdict": (("stable" if ok_at_bound else "unstable") + f" at dt/dt_bound <= 1; "
                                f"unstable at {lin / dt_bound:.3g} (step matrix); {blow}"),
                    "measure": hi, "measure_name": "first dt/dt_bound with max|U| > 10 within [0, T]"})
    dims = ("model", "horizon", "N")
    ds = xr.Dataset(
        {
            "ratio_stable": (dims, out["ratio_stable"], {"long_name": "largest dt/dt_bound tried without "
                                                          "blow-up within [0, T]", "units": "1"}),
            "ratio_blowup": (dims, out["ratio_blowup"], {"long_name": "first dt/dt_bound with max|U^n| > 10 "
                                                          "within [0, T] (inf: none up to r_max)", "units": "1"}),
            "ratio_linear": (dims, out["ratio_linear"], {"long_name": "largest dt/dt_bound with spectral radius "
                                                          "of I - dt L <= 1 + dt g (positions frozen)", "units": "1"}),
            "ratio_positivity": (dims, out["ratio_positivity"], {"long_name": "largest dt/dt_bound with "
                                                                  "I - dt L >= 0 entrywise", "units": "1"}),
            "semidiscrete_growth": (dims, out["semidiscrete_growth"],
                                    {"long_name": "max(0, -min Re eig L): growth rate of u' = -L u", "units": "1"}),
            "error_at_bound": (dims, out["error_at_bound"], {"long_name": "max error at T for dt = dt_bound",
                                                              "units": "1"}),
            "max_norm": (("model", "horizon", "ratio", "step"), hist,
                         {"long_name": f"max_j |U_j^n| at the finest N = {Ns[-1]} (NaN after the run stops)",
                          "units": "1"}),
            "dt_bound_over_h": ("model", [cfl_limit(m, T) for m in models],
                                {"long_name": "Lemma 2 / Lemma 6 bound dt_bound / h", "units": "1"}),
        },
        coords={"model": models, "horizon": horizons, "N": Ns, "ratio": seq[:hist.shape[2]],
                "step": np.arange(max_steps)})
    ds = stability.with_cases(ds, cases)
    ds.attrs.update(thesis_reproduces=THESIS, stress_experiment="stress_cfl",
                    varied="dt/dt_bound (doubling from 0.5, then bisection), model, horizon, N",
                    measured="blow-up within [0, T] (max|U^n| > 10), spectral radius and positivity of the step matrix",
                    scheme=scheme, T=T, growth_bound=stress.GROWTH)
    return ds
