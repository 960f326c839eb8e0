"""Theorems 1 and 4: schemes (2.5) and (2.18) on stationary non-uniform particles.

The thesis proves both theorems for a general stationary, non-uniform set of
particles (sections 2.1.3, 2.2.3) and builds the moving-particle results on them
(section 2.1.4); its experiments (section 2.3) run moving particles from a uniform
start only.  Here, per model (I: singular kernel, II: cubic B-spline, mu = ||c||),
layout (uniform, graded, jittered: ``nlsph.ch2.stationary.layout``) and path
(fixed horizon delta = 0.2, error against the nonlocal solution; delta = 4h,
sqrt(h), h^2, error against the local solution), the error at T = 1 against
h_bar = max spacing (fixed) or max(h_bar, delta) (paths).  The theorems state
O(h_bar) + O(dt) (Theorem 1.1), O(h_bar) + O(h_bar^2/delta) + O(h_bar^3/delta^2) + O(dt)
(Theorem 4.1) and O(max(h_bar, delta)) + O(dt) (Theorems 1.2, 4.2): order 1 on
every path, with dt proportional to the smallest spacing.

Time stepping.  dt = cfl x the bound of Lemma 2 (h_low / ||c||) or Lemma 6
(h_low / (2 mu)), then dt = T / ceil(T / dt).  Forward Euler's error is O(dt) = O(h)
too, with a constant that is not the spatial one: measured (paper config), the
time-stepping part max_j |U(dt) - U_ext| is about as large as the plain error on the
fixed horizon, and on some paths it cancels most of the spatial error (Model II,
uniform, delta_bar = 4h: plain error 4.9e-4, spatial 4.4e-3 at N = 1280).  Every
level is therefore run with dt and dt/2, and the rate is fitted to the
Richardson-extrapolated error max_j |2 U(dt/2) - U(dt) - u| (``error_space``), whose
time-stepping part is O(dt^2); the plain errors at dt and dt/2 and the estimated
time-stepping part (``time_error``) are stored beside it.  Check of the
extrapolation (one-off, N = 320 and 1280, five cases of both models): the
three-level value (8 U(dt/4) - 6 U(dt/2) + U(dt))/3 gives the same error within
0.1-2 %, so ``error_space`` is the semi-discrete (spatial) error to that accuracy.

Findings (paper config): every series has least-squares order 0.90-1.08 (order 1
in the theorems); the lowest is Model I on the graded layout with delta = 0.2
(0.90, observed 0.97, 0.85, 0.90), where the truncation error of Lemma 1 itself
approaches order 1 from below (see ``truncation``).  With b = 0 schemes 1 and 2 of
each model coincide, so the series are per model, not per scheme.
"""

from __future__ import annotations

import logging
import math
import time
from typing import TYPE_CHECKING

import numpy as np

from .. import stationary as st
from ..runs import warm_up as _warm_up

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

LOG = logging.getLogger(__name__)
THESIS = ("Theorems 1 and 4: schemes (2.5) and (2.18) on general non-uniform stationary particles, "
          "fixed horizon and delta -> 0")
EQUATION = {"I": "(2.5)", "II": "(2.18)"}


def warm_up(cfg: dict) -> None:
    """The compiled entry points of the models run (booked as JIT time)."""
    _warm_up({"models": list(cfg["models"])})


def check(name: str, cfg: dict) -> None:
    """Constraints the schema cannot express; ValueError naming the key."""
    if cfg.get("delta", 0.2) >= math.pi:
        raise ValueError(f"delta={cfg['delta']} must be smaller than pi (half the period)")
    if not 0 < cfg["cfl"] <= 1:
        raise ValueError(f"cfl={cfg['cfl']} must be in (0, 1]: dt = cfl x the Lemma 2 / Lemma 6 bound")
    if sorted(cfg["N"]) != list(cfg["N"]) or len(set(cfg["N"])) != len(cfg["N"]):
        raise ValueError(f"N={cfg['N']} must be strictly increasing")


def estimate(cfg: dict) -> dict:
    """Three runs (dt, dt/2) per case; about 2 ns per particle-neighbour interaction and step."""
    T, cfl = cfg.get("T", 1.0), cfg["cfl"]
    seconds = 0.0
    for N in cfg["N"]:
        h = 2 * math.pi / N
        for p in cfg["paths"]:
            R = st.support(p, h, cfg.get("delta", 0.2))
            nb = 2 * R / h + 2
            steps = 3 * T / (cfl * 0.5 * h * 0.25 / st.C_NORM)      # smallest spacing >= h / 2
            seconds += len(cfg["models"]) * len(cfg["layouts"]) * steps * N * nb * 2e-9
    return {"mem_mb": 300, "runtime": 1 + seconds / 60}


def run(cfg: dict) -> xr.Dataset:
    """error_space, error, error_half, time_error (model, layout, path, N) and the spacings."""
    import xarray as xr

    models, layouts, paths = list(cfg["models"]), list(cfg["layouts"]), list(cfg["paths"])
    Ns = np.asarray(cfg["N"], int)
    T, cfl, delta, seed = cfg.get("T", 1.0), float(cfg["cfl"]), cfg.get("delta", 0.2), int(cfg.get("seed", 0))
    h = 2 * np.pi / Ns
    shape = (len(models), len(layouts), len(paths), len(Ns))
    out = {k: np.full(shape, np.nan) for k in ("error_space", "error", "error_half", "time_error", "run_time")}
    steps = np.zeros((len(models), len(layouts), len(Ns)), int)
    hbar = np.zeros((len(layouts), len(Ns)))
    hlow = np.zeros_like(hbar)
    R = np.array([[st.support(p, hh, delta) for hh in h] for p in paths])
    for b, lay in enumerate(layouts):
        for n, N in enumerate(Ns):
            x0 = st.layout(lay, int(N), seed)
            hbar[b, n], hlow[b, n] = st.spacings(x0)
            for a, m in enumerate(models):
                dt = cfl * st.dt_bound(m, hlow[b, n])
                for p, path in enumerate(paths):
                    t0 = time.perf_counter()
                    local = path != "fixed"
                    x, u1, k = st.run(m, x0, R[p, n], dt, T, local)
                    _, u2, _ = st.run(m, x0, R[p, n], T / (2 * k), T, local)
                    exact = np.cos(x - T)
                    ext = 2.0 * u2 - u1
                    idx = (a, b, p, n)
                    out["error"][idx] = np.max(np.abs(u1 - exact))
                    out["error_half"][idx] = np.max(np.abs(u2 - exact))
                    out["error_space"][idx] = np.max(np.abs(ext - exact))
                    out["time_error"][idx] = np.max(np.abs(u1 - ext))
                    out["run_time"][idx] = time.perf_counter() - t0
                    steps[a, b, n] = k
                    LOG.info("Model %s %s %s N=%d: spatial error %.3e (dt error %.3e)", m, lay, path, N,
                             out["error_space"][idx], out["time_error"][idx])
    dims = ("model", "layout", "path", "N")
    ds = xr.Dataset(
        {
            "error_space": (dims, out["error_space"], {
                "long_name": "max_j |2 U_j(dt/2) - U_j(dt) - u(x_j, T)| (time-extrapolated: spatial error)",
                "units": "1"}),
            "error": (dims, out["error"], {"long_name": "max_j |U_j^n - u(x_j, T)| at dt", "units": "1"}),
            "error_half": (dims, out["error_half"], {"long_name": "max_j |U_j - u(x_j, T)| at dt/2",
                                                     "units": "1"}),
            "time_error": (dims, out["time_error"], {
                "long_name": "max_j |U_j(dt) - (2 U_j(dt/2) - U_j(dt))|: time-stepping part of the error at dt",
                "units": "1"}),
            "run_time": (dims, out["run_time"], {"long_name": "wall time of the two runs (dt, dt/2)",
                                                 "units": "s"}),
            "n_steps": (("model", "layout", "N"), steps, {"long_name": "steps of the dt run (dt/2: twice)",
                                                          "units": "1"}),
            "h_bar": (("layout", "N"), hbar, {"long_name": "largest spacing h_bar = max (x_{j+1} - x_j)",
                                              "units": "1"}),
            "h_low": (("layout", "N"), hlow, {"long_name": "smallest spacing min (x_{j+1} - x_j)",
                                              "units": "1"}),
            "delta": (("path", "N"), R, {"long_name": "support radius: delta (Model I) or delta_bar "
                                                      "(Model II), fixed or delta(h) on the path",
                                         "units": "1"}),
            "h": ("N", h, {"long_name": "mean spacing 2 pi / N", "units": "1"}),
        },
        coords={"model": models, "layout": layouts, "path": paths, "N": Ns})
    ds.layout.attrs.update(long_name="particle layout (uniform offset by h/2, graded, jittered)", units="1")
    ds.path.attrs.update(long_name="horizon: fixed delta, or the path delta(h)", units="1")
    ds.attrs.update(thesis_reproduces=THESIS, T=T, cfl=cfl, seed=seed, mu=st.MU,
                    velocity="c(x) = cos(2x)/3, b = 0 (stationary)",
                    schemes="Model I (2.5), singular kernel; Model II (2.18), cubic B-spline",
                    dt="cfl x (h_low / ||c||) for Model I, cfl x (h_low / (2 mu)) for Model II",
                    error_against="nonlocal solution on the fixed horizon, local solution on the paths",
                    grading=st.GRADING, jitter=st.JITTER)
    return ds
