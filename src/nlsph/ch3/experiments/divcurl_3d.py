"""Nonlocal div-curl system in 3D, Theorem 10 and its estimate (3.18).

``D^n u = f``, ``C^n u = g`` on (-pi, pi)^3 with ``D^{-n} g = 0``; per mode
``u = -(f lam + conj(lam) x g)/|lam|^2`` (``nlsph.ch3.solvers3d.div_curl``).

Data.  For each band-limited field u_0 of ``helmholtz_3d`` (fixed and random):
``f = div u_0`` and ``g = curl u_0`` (local), and the nonlocal data ``f`` and
``g_delta = g - conj(lam)(lam^T g)/|lam|^2``, the projection onto ``D^{-n} g = 0`` (as
the thesis builds nonlocally divergence-free initial data in Proposition 3).

Measured per field, n and delta:

* ``residual``: ``(||D u - f|| + ||C u - g_delta||)/(||f|| + ||g_delta||)`` and
  ``compatibility``: ``||D^{-n} g_delta||/||g||`` (rounding);
* ``error``: ``||u_delta - u_0||/||u_0||`` against the local div-curl solution, and
  ``data_projection_error`` ``||g_delta - g||/||g||``.  The thesis states no rate for
  Theorem 10; by (dagger) of Proposition 1 the expectation is order delta, and order 1.00
  is measured (least squares over the three finest delta; 1.01-1.02 over all seven);
* the ratio of (3.18), ``||u||_S/(||f|| + ||g_delta||)``, with the energy norm read as
  ``||u||_S^2 = ||u||^2 + ||G^n u||^2`` (reading 28; ``estimate_ratio``) and with the
  seminorm ``||G^n u||`` alone (``estimate_ratio_seminorm``).

The constant of (3.18).  The complex Lagrange identity ``|lam^H u|^2 + |lam x u|^2 =
|lam|^2 |u|^2`` gives, mode by mode, ``||G^n u||^2 = ||f||^2 + ||g||^2``: with the seminorm
(3.18) holds with C = 1 for every delta and n (``lagrange_check``, rounding), and with the
full norm the best constant over data on the lattice ``0 < |xi|_inf <= K`` is
``C(delta, n) = sqrt(1 + 1/min |lam|^2)`` (attained by the single mode where |lam| is
smallest with ``u_hat`` parallel to lam, pure divergence data).  ``estimate_constant`` is
that value and ``estimate_attained`` the ratio of the solution for that worst datum
(computed by the solver, equal to it to rounding); ``min_abs_lambda`` is Theorem 7's
lower bound in 3D.  The local value is ``sqrt(2)`` (|xi| = 1).  Measured (paper
configuration, constant kernel, delta = 0.4 ... 0.00625, both n): C(delta) from 1.4205 down
to 1.41421, within 0.45 % of sqrt(2), the minimum of |lam| always at a mode with |xi| = 1
(0.991 <= min |lam| < 1): uniform in delta and n, as (3.18) states.  The data's own ratios
are 0.75-0.79 (full norm) and 0.716 (seminorm).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .. import fields3d, solvers3d, symbols3d
from ..fields import l2sq
from .helmholtz_3d import active_modes, check as _check_3d, field_set, symbol_check, symbol_on

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Theorem 10 (3.17)-(3.18); Theorem 7; readings 28-29"


def check(name: str, cfg: dict) -> None:
    """The constraints of ``helmholtz_3d`` plus ``K >= 1``."""
    _check_3d(name, cfg)
    if int(cfg["K"]) < 1:
        raise ValueError(f"K={cfg['K']} must be at least 1 (lattice 0 < |xi|_inf <= K)")


def estimate(cfg: dict) -> dict:
    """Memory (MB) and run time (minutes) over the N^3 grid and the (2K+1)^3 lattice."""
    n = max(int(cfg.get("N", 16)), 2 * int(cfg.get("K", 8)) + 1) ** 3
    return {"mem_mb": 300 + n * 2e-3, "runtime": 1 + n * 1e-6 * len(cfg.get("delta", [1]))}


def lattice(K: int) -> np.ndarray:
    """Modes with integer components in [-K, K] except 0, shape ((2K+1)^3 - 1, 3)."""
    r = np.arange(-K, K + 1, dtype=float)
    xi = np.stack(np.meshgrid(r, r, r, indexing="ij"), axis=-1).reshape(-1, 3)
    return xi[np.abs(xi).sum(axis=-1) > 0]


def full_norm(lam, u) -> float:
    """``(||u||^2 + ||G^n u||^2)^(1/2)/(2 pi)^(3/2)``."""
    return float(np.sqrt(l2sq(u) + np.sum(solvers3d.gradient_norm2(lam, u))))


def worst_case(lam_lat, xi_lat):
    """(3.18) constant on the lattice, min |lam|, and the solver's ratio for the worst datum.

    The worst datum is the real field with modes +-xi* (|lam(xi*)| smallest) and
    ``u_hat(xi*) = lam(xi*)``: then f = D u carries all of it and g = 0.
    """
    a = np.sqrt(solvers3d.abs2(lam_lat))
    i = int(np.argmin(a))
    const = float(np.sqrt(1.0 + 1.0 / a[i] ** 2))
    # the worst datum as a two-mode field (xi*, -xi*): lam(-xi) = conj(lam(xi)), u_hat(-xi) = conj
    lam2 = np.stack([lam_lat[i], lam_lat[i].conj()])
    u2 = np.stack([lam_lat[i], lam_lat[i].conj()])
    f = solvers3d.divergence(lam2, u2)
    g = solvers3d.curl(lam2, u2)
    u = solvers3d.div_curl(lam2, f, g)
    attained = full_norm(lam2, u) / (np.sqrt(l2sq(f)) + np.sqrt(l2sq(g)))
    return const, float(a[i]), float(attained), xi_lat[i]


def run(cfg: dict) -> xr.Dataset:
    """Div-curl solutions, their localization error and the (3.18) ratios against delta."""
    import xarray as xr

    deltas = np.asarray(cfg["delta"], float)
    ns = fields3d.normalised_directions(cfg)
    N = int(cfg["N"])
    xi = fields3d.modes(N)
    lam0 = symbols3d.local_symbol(xi)
    data = field_set(N, int(cfg.get("seed", 1)))
    names = list(data)
    shape = (len(names), len(ns), deltas.size)
    keys = ("residual", "compatibility", "error", "data_projection_error", "estimate_ratio",
            "estimate_ratio_seminorm")
    out = {k: np.zeros(shape) for k in keys}
    lag = 0.0
    schk = np.zeros(len(ns))
    for a, nm in enumerate(names):
        u0 = data[nm]
        mask = active_modes(u0)
        f = solvers3d.divergence(lam0, u0)                                        # div u0 = i xi . u0
        g = solvers3d.curl(lam0, u0)                                              # curl u0 = i xi x u0
        nf, ng = np.sqrt(l2sq(f)), np.sqrt(l2sq(g))
        for i, n in enumerate(ns):
            if nm == "fixed":
                schk[i] = symbol_check(xi, mask, n, cfg["kernel"], (deltas.max(),))
            for j, d in enumerate(deltas):
                lam = symbol_on(xi, mask, n, cfg["kernel"], d)
                gd = solvers3d.compatible(lam, g)
                u = solvers3d.div_curl(lam, f, gd)
                ngd = np.sqrt(l2sq(gd))
                res = (np.sqrt(l2sq(solvers3d.divergence(lam, u) - f))
                       + np.sqrt(l2sq(solvers3d.curl(lam, u) - gd)))
                out["residual"][a, i, j] = res / (nf + ngd)
                out["compatibility"][a, i, j] = np.sqrt(l2sq(solvers3d.gauge(lam, gd))) / ng
                out["error"][a, i, j] = np.sqrt(l2sq(u - u0) / l2sq(u0))
                out["data_projection_error"][a, i, j] = np.sqrt(l2sq(gd - g)) / ng
                out["estimate_ratio"][a, i, j] = full_norm(lam, u) / (nf + ngd)
                out["estimate_ratio_seminorm"][a, i, j] = (np.sqrt(np.sum(solvers3d.gradient_norm2(lam, u)))
                                                           / (nf + ngd))
                # Lagrange identity per mode on this field: |lam^H u|^2 + |lam x u|^2 = |lam|^2 |u|^2
                lhs = np.abs(solvers3d.divergence(lam, u0)) ** 2 + np.sum(np.abs(solvers3d.curl(lam, u0)) ** 2, -1)
                rhs = solvers3d.gradient_norm2(lam, u0)
                lag = max(lag, float(np.max(np.abs(lhs - rhs)) / np.max(rhs)))
    K = int(cfg["K"])
    xi_lat = lattice(K)
    cshape = (len(ns), deltas.size)
    const, amin, att = np.zeros(cshape), np.zeros(cshape), np.zeros(cshape)
    argmin = np.zeros(cshape + (3,))
    for i, n in enumerate(ns):
        for j, d in enumerate(deltas):
            lam_lat = symbols3d.half_ball_symbol(xi_lat, n, cfg["kernel"], d)
            const[i, j], amin[i, j], att[i, j], argmin[i, j] = worst_case(lam_lat, xi_lat)
    dims = ("field", "n_dir", "delta")
    long = {
        "residual": "(||D^n u - f|| + ||C^n u - g_delta||) / (||f|| + ||g_delta||)",
        "compatibility": "||D^{-n} g_delta|| / ||g||",
        "error": "||u_delta - u_0|| / ||u_0|| (local div-curl solution u_0)",
        "data_projection_error": "||g_delta - g|| / ||g||",
        "estimate_ratio": "||u||_S / (||f|| + ||g_delta||), ||u||_S^2 = ||u||^2 + ||G^n u||^2 (3.18)",
        "estimate_ratio_seminorm": "||G^n u|| / (||f|| + ||g_delta||)",
    }
    ds = xr.Dataset({k: (dims, out[k], {"long_name": long[k], "units": "1"}) for k in out},
                    coords={"field": names, "n_dir": np.arange(len(ns)), "delta": deltas,
                            "component": ["x1", "x2", "x3"]})
    ds.n_dir.attrs.update(long_name="index of the half-ball direction n (see n_vector)", units="1")
    ds.component.attrs.update(long_name="Cartesian component", units="1")
    ds["n_vector"] = (("n_dir", "component"), ns, {"long_name": "unit vector n of the half ball", "units": "1"})
    c2 = ("n_dir", "delta")
    ds["estimate_constant"] = (c2, const, {
        "long_name": f"best constant of (3.18), full norm, over data on 0 < |xi|_inf <= {K}: sqrt(1 + 1/min|lam|^2)",
        "units": "1"})
    ds["estimate_attained"] = (c2, att, {"long_name": "(3.18) ratio of the solver's solution for the worst datum",
                                         "units": "1"})
    ds["min_abs_lambda"] = (c2, amin, {"long_name": f"min |lam| over 0 < |xi|_inf <= {K} (Theorem 7 in 3D)",
                                       "units": "1"})
    ds["argmin_xi"] = (c2 + ("component",), argmin, {"long_name": "mode where |lam| is smallest", "units": "1"})
    ds["symbol_check"] = ("n_dir", schk, {
        "long_name": "max rel. difference of lam (series) against half-ball quadrature, fixed field's modes, "
                     "largest delta",
        "units": "1"})
    ds.attrs.update(thesis_reproduces=THESIS, kernel=cfg["kernel"], N=N, K=K, lagrange_check=lag,
                    local_estimate_constant=float(np.sqrt(2.0)))
    return ds
