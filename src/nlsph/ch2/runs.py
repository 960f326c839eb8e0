"""Chapter-2 particle runs (thesis section 2.3): one ``run(cfg)`` behind all five experiments.

Config block (see ``workflow/schemas/ch2.schema.yaml``)::

    model: "I" | "II"; kernel: singular | bspline_onesided | bspline
    schemes: [1, 2]; N: [...]; c_dt: 0.25; T: 1.0
    delta: 0.2              # fixed horizon, error against the nonlocal solution
    paths: [4h, sqrt_h, h2] # AC refinement paths, error against the local solution

``delta`` is the support radius: delta for the singular kernel, delta_bar = 2 delta
for the B-spline kernels (reading 4).
"""

from __future__ import annotations

import logging
import math
import time
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from nlsph.pipeline.io import open_result
from . import sources
from .kernels import get_kernel
from .labels import EQUATIONS, PATHS

# The parse imports this module for check() and estimate(): the compiled schemes (numba)
# and xarray are imported by the functions that run them.
if TYPE_CHECKING:
    import xarray as xr

LOG = logging.getLogger(__name__)
MODEL_KERNELS = {"I": ("singular", "bspline_onesided"), "II": ("bspline",)}


def cfl_limit(model: str, T: float = 1.0, mu: float = sources.MU) -> float:
    """Largest c_dt = dt/h allowed by Lemma 2 (Model I) or Lemma 6 (Model II).

    The smallest spacing on [0, T] is at least h e^{-T} (dx(T)/dx0 >= e^{-T},
    attained at x0 = pi), so dt mu / (h e^{-T}) <= 1, resp. 2 dt mu / (h e^{-T}) <= 1."""
    return math.exp(-T) / (mu if model == "I" else 2.0 * mu)


def n_steps(h: float, c_dt: float, T: float) -> int:
    """n_steps = ceil(T / (c_dt h)) so that the run ends exactly at T (reading 11)."""
    return int(math.ceil(T / (c_dt * h) - 1e-12))


def check(name: str, cfg: dict) -> None:
    """Constraints the schema cannot express; raises ValueError naming the key."""
    model, kernel = cfg["model"], cfg["kernel"]
    if kernel not in MODEL_KERNELS[model]:
        raise ValueError(f"kernel={kernel!r} is not a Model {model} kernel "
                         f"(use one of {MODEL_KERNELS[model]})")
    T = cfg.get("T", 1.0)
    limit = cfl_limit(model, T)
    if cfg["c_dt"] > limit and not cfg.get("allow_unstable", False):
        lemma = "Lemma 2" if model == "I" else "Lemma 6"
        raise ValueError(f"c_dt={cfg['c_dt']} exceeds the CFL bound {limit:.4f} of {lemma} "
                         f"(mu = 4/3, min spacing h e^-T); set allow_unstable: true to run anyway")
    if "delta" in cfg and cfg["delta"] >= math.pi:
        raise ValueError(f"delta={cfg['delta']} must be smaller than pi (half the period)")
    if name == "model_comparison" and model != "I":
        raise ValueError("model_comparison computes Model I and reuses model2_ac for Model II")


def estimate(cfg: dict) -> dict:
    """Memory (MB) and run time (minutes) of one chapter-2 job, for the parse-time guard.

    Per run: about 40 arrays of N values plus the periodic copies (~ neighbours),
    steps = T/(c_dt h), neighbours ~ 2 delta/h + 2, and about 20 ns per
    particle-neighbour interaction and step (pessimistic)."""
    T, c_dt = cfg.get("T", 1.0), cfg["c_dt"]
    mem, seconds = 0.0, 0.0
    for N in cfg["N"]:
        h = 2 * math.pi / N
        deltas = [cfg["delta"]] if "delta" in cfg else [PATHS[p](h) for p in cfg["paths"]]
        for d in deltas:
            nb = 2 * d / h + 2
            mem = max(mem, 8.0 * (40 * N + 4 * nb))
            seconds += len(cfg["schemes"]) * n_steps(h, c_dt, T) * N * nb * 20e-9
    return {"mem_mb": 300 + mem / 1e6, "runtime": 1 + seconds / 60}


@lru_cache(maxsize=None)
def source_coefficients(model: str, kernel_name: str, scheme: int, R: float,
                        local: bool, mu: float = sources.MU) -> np.ndarray:
    """Packed source of one (model, kernel, scheme, R[, mu]): shared by every N at that R."""
    if local:
        return sources.coefficients([sources.local_source()])
    kernel = get_kernel(kernel_name)
    if model == "I":
        return sources.coefficients([sources.model1_source(kernel, R, scheme, +1),
                                     sources.model1_source(kernel, R, scheme, -1)])
    return sources.coefficients([sources.model2_source(kernel, R, scheme, mu)])


BLOWUP = 1e6     # max|U^n| past BLOWUP * max(1, max|u0|) ends a run as unstable (|u| <= 1 exactly)


def status_text(unstable_step: int) -> str:
    """"ok" or "unstable at step k" (k = first step whose iterate is non-finite or past the bound)."""
    return "ok" if unstable_step < 0 else f"unstable at step {int(unstable_step)}"


def simulate_run(model: str, kernel_name: str, scheme: int, N: int, R: float, c_dt: float,
                 T: float, local: bool) -> dict:
    """One particle run; returns error, dt, n_steps, interactions, run time and status.

    A run whose iterate leaves [-BLOWUP, BLOWUP] (or turns non-finite) stops there:
    ``unstable_step`` is that step (-1 when the run reached T) and ``error`` is the
    finite error of the last kept iterate, against the exact solution at its time."""
    from .schemes import simulate

    _warmup(model)
    kernel = get_kernel(kernel_name)
    coef = source_coefficients(model, kernel_name, scheme, float(R), local)
    h = 2.0 * math.pi / N
    steps = n_steps(h, c_dt, T)
    dt = T / steps
    x0 = h * np.arange(N)
    t0 = time.perf_counter()
    x, u, count, unstable, done = simulate(x0, np.cos(x0), steps, dt, 1 if model == "I" else 2, scheme,
                                           R, kernel.code, sources.MU, coef, sources.FIELDS, BLOWUP,
                                           np.empty(0))
    wall = time.perf_counter() - t0
    err = float(np.max(np.abs(u - np.cos(x - done * dt))))
    return {"error": err, "dt": dt, "n_steps": steps, "interactions": count, "run_time": wall,
            "unstable_step": unstable}


@lru_cache(maxsize=None)
def _warmup(model: str) -> None:
    """Compile (or load from numba's cache) the entry point of one model, once per
    process, before a run of it is timed: only that model's, so that a job with an
    empty cache compiles only the kernels it runs (under the model's compile lock, see
    ``schemes.simulate``)."""
    from .schemes import simulate

    m = 1 if model == "I" else 2
    simulate(np.linspace(0, 6, 8), np.zeros(8), 1, 0.01, m, 1, 0.5, 0 if m == 1 else 2, 1.0,
             np.zeros((2, 3, 3), complex), sources.FIELDS, BLOWUP, np.zeros(2))


def warm_up(cfg: dict) -> None:
    """Load (or compile) the entry point of each model the experiment runs:
    ``cfg["models"]``, else ``cfg["model"]``.  The job calls this before ``run`` and
    books it as JIT time, apart from the computation (:mod:`nlsph.pipeline.jobs`)."""
    for model in cfg["models"] if "models" in cfg else [cfg["model"]]:
        _warmup(model)


def _model_dataset(cfg: dict, model: str, kernel: str) -> xr.Dataset:
    import xarray as xr

    Ns = np.asarray(cfg["N"], int)
    schemes = np.asarray(cfg["schemes"], int)
    T, c_dt = cfg.get("T", 1.0), cfg["c_dt"]
    h = 2 * np.pi / Ns
    fixed = "delta" in cfg
    paths = ["fixed"] if fixed else list(cfg["paths"])
    shape = (len(paths), len(schemes), len(Ns))
    out = {k: np.zeros(shape) for k in ("error", "run_time", "interactions", "unstable_step")}
    delta = np.zeros((len(paths), len(Ns)))
    for p, path in enumerate(paths):
        for n, N in enumerate(Ns):
            delta[p, n] = cfg["delta"] if fixed else PATHS[path](h[n])
            for s, scheme in enumerate(schemes):
                r = simulate_run(model, kernel, int(scheme), int(N), delta[p, n], c_dt, T,
                                 local=not fixed)
                for k in out:
                    out[k][p, s, n] = r[k]
                LOG.info("model %s %s scheme %d N=%d: error %.3e in %.2f s", model, path, scheme, N,
                         r["error"], r["run_time"])
    steps = np.array([n_steps(hh, c_dt, T) for hh in h])
    dims = ("path", "scheme", "N")
    ds = xr.Dataset(
        {
            "error": (dims, out["error"], {"long_name": "max_j |U_j^N - u(x_j(T), T)|"}),
            "run_time": (dims, out["run_time"], {"units": "s", "long_name": "time stepping wall time"}),
            "interactions": (dims, out["interactions"],
                             {"long_name": "particle-neighbour interactions summed over steps"}),
            "unstable_step": (dims, out["unstable_step"].astype(int),
                              {"long_name": "first step whose iterate is non-finite or past "
                                            f"{BLOWUP:g} (-1: reached T)", "units": "1"}),
            "status": (dims, np.vectorize(status_text, otypes=[object])(out["unstable_step"]).astype(str),
                       {"long_name": "run status: ok, or unstable at step k (run stopped there)",
                        "units": "1"}),
            "delta": (("path", "N"), delta,
                      {"long_name": "support radius: delta (Model I singular) or delta_bar"}),
            "h": ("N", h, {"long_name": "initial spacing 2 pi / N"}),
            "dt": ("N", T / steps),
            "n_steps": ("N", steps),
        },
        coords={"path": paths, "scheme": schemes, "N": Ns},
    )
    ds["ns_per_interaction"] = 1e9 * ds.run_time / ds.interactions
    ds.ns_per_interaction.attrs["units"] = "ns"
    return ds.squeeze("path", drop=True) if fixed else ds


def run(cfg: dict, inputs=()) -> xr.Dataset:
    """Run every (path, scheme, N) of one chapter-2 experiment.

    Returns a Dataset with ``error(scheme, N)`` (fixed horizon) or
    ``error(path, scheme, N)`` (AC paths), and for the comparison run
    ``error(model, path, scheme, N)``, with h, delta, dt and run times."""
    import xarray as xr

    ds = _model_dataset(cfg, cfg["model"], cfg["kernel"])
    eqs = [EQUATIONS[(cfg["model"], int(s))] for s in cfg["schemes"]]
    reference = "nonlocal solution (nonlocal source)" if "delta" in cfg else \
        "local solution (local source)"
    ds.attrs["error_against"] = reference
    if inputs:                                # model_comparison: Model II from model2_ac
        other = open_result(inputs[0])
        ds2, how = _reuse_or_rerun(cfg, other)
        per_run = ["error", "run_time", "interactions", "ns_per_interaction", "unstable_step", "status"]
        both = xr.concat([ds[per_run], ds2[per_run]], dim=xr.DataArray(["I", "II"], dims="model"),
                         join="exact")
        ds = xr.merge([both, ds.drop_vars(per_run)], join="exact", compat="override")
        ds.attrs["model_II_from"] = how
        eqs += ["(2.21)", "(2.23)"]
    ds.attrs["thesis_reproduces"] = (f"schemes {', '.join(eqs)}; kernel {cfg['kernel']}; "
                                     f"section 2.3")
    return ds


def _reuse_or_rerun(cfg: dict, other: xr.Dataset):
    import json

    o = json.loads(other.attrs["config_json"])
    same = ("unstable_step" in other and o.get("N") == cfg["N"] and o.get("paths") == cfg.get("paths")
            and o.get("schemes") == cfg["schemes"] and o.get("c_dt") == cfg["c_dt"]
            and o.get("T", 1.0) == cfg.get("T", 1.0))
    if same:
        return other, "reused results/ch2/model2_ac.nc (same N, paths, schemes, c_dt, T)"
    ds2 = _model_dataset({**cfg, "model": "II", "kernel": "bspline"}, "II", "bspline")
    return ds2, "recomputed: model2_ac config differs from model_comparison"
