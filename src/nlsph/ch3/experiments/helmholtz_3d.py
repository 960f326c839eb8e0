"""Nonlocal Helmholtz decomposition in 3D, Theorem 9: u = G^n p + C^{-n} v, D^{-n} v = 0.

On (-pi, pi)^3 with the half-ball gradient (``nlsph.ch3.symbols3d``), per direction n
and horizon delta, for two fields (the fixed trigonometric field of
``fields3d.fixed_field`` and a seeded random smooth field, both band-limited, so every
number below is the continuum value mode by mode; the grid N is only their container):

* checks that hold to rounding: the reconstruction ``||G p + C^{-n} v - u||/||u||``,
  the gauge ``||D^{-n} v||``, ``C^n G^n p = 0`` and ``D^n C^{-n} v = 0`` (Theorem 9);
* the potential bound ``(||G^n p|| + ||G^n v||)/||u||`` (the estimate "as in Theorem 8",
  uniform in delta and n; ``||h||_S = ||G^n h||``, reading 28);
* the localization errors against the local Helmholtz decomposition (``lam -> i xi``):
  the curl-free part ``||G p_delta - grad p_0||/||grad p_0||``, the divergence-free part
  ``||C^{-n} v_delta - curl v_0||/||curl v_0||`` and the potentials in the gradient norm.
  The thesis states convergence by reference to Theorem 8; the order is that of the
  estimate (dagger) in the proof of Proposition 1, delta.  Measured (paper configuration):
  order 1.000-1.0005 over the three finest delta, 1.003-1.028 over all seven, for both
  fields and both n; the potential bound stays in [1.39, 1.42].  For a mode parallel to n the real part of lam is parallel
  to xi, so the nonlocal parts of that mode equal the local ones exactly (only its
  potential converges, at order 1).
* ``symbol_check``: the series evaluation of lam against direct half-ball quadrature at
  the fixed field's modes (largest and smallest delta), so the symbol error (about 1e-14)
  is far below the errors fitted.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .. import fields3d, solvers3d, symbols3d
from ..fields import l2sq
from . import check as _check_ch3

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Theorem 9; readings 19, 28-29"


def check(name: str, cfg: dict) -> None:
    """Chapter-3 constraints plus: every n nonzero, N even and at least 8."""
    _check_ch3(name, cfg)
    n = np.asarray(cfg["n"], float).reshape(-1, 3)
    if np.any(np.linalg.norm(n, axis=-1) == 0):
        raise ValueError("n must list nonzero 3-vectors (directions of the half ball)")
    if int(cfg["N"]) < 8 or int(cfg["N"]) % 2:
        raise ValueError(f"N={cfg['N']} must be even and at least 8 (the fixed field has wave number 3)")


def estimate(cfg: dict) -> dict:
    """Memory (MB) and run time (minutes): a few dozen complex 3-vectors per mode of the N^3 grid."""
    n = int(cfg.get("N", 16)) ** 3
    return {"mem_mb": 300 + n * 2e-3, "runtime": 1 + n * 1e-6 * len(cfg.get("delta", [1]))}


def field_set(N: int, seed: int) -> dict:
    """The two band-limited fields, coefficients (N, N, N, 3)."""
    return {"fixed": fields3d.fixed_field(N), "random": fields3d.random_field(N, seed)}


def active_modes(u) -> np.ndarray:
    """Mask of the nonzero modes of u (symbols are evaluated only there)."""
    return np.abs(u).sum(axis=-1) > 0


def symbol_on(xi, mask, n, kernel, delta):
    """lam on the masked modes, zero elsewhere."""
    lam = np.zeros(xi.shape, complex)
    lam[mask] = symbols3d.half_ball_symbol(xi[mask], n, kernel, delta)
    return lam


def symbol_check(xi, mask, n, kernel, deltas) -> float:
    """Max relative difference series/quadrature at the masked modes (one of each +-xi pair).

    The quadrature (24 x 24 x 40 nodes) is exact to rounding for ``delta |xi| <= 5`` (tests
    compare it with finer rules); the fixed field has ``|xi| <= sqrt(10)``.
    """
    pts = xi[mask]
    pts = pts[[tuple(p) > tuple(-p) for p in pts]]
    worst = 0.0
    for d in deltas:
        a = symbols3d.half_ball_symbol(pts, n, kernel, d)
        b = symbols3d.half_ball_symbol_quadrature(pts, n, kernel, d, q_r=24, q_t=24, q_phi=40)
        worst = max(worst, float(np.max(np.abs(a - b)) / np.max(np.abs(b))))
    return worst


def _rel(x, ref) -> float:
    return float(np.sqrt(l2sq(x) / l2sq(ref)))


def run(cfg: dict) -> xr.Dataset:
    """Decomposition checks and localization errors against delta per field and n."""
    import xarray as xr

    deltas = np.asarray(cfg["delta"], float)
    ns = fields3d.normalised_directions(cfg)
    N = int(cfg["N"])
    xi = fields3d.modes(N)
    lam0 = symbols3d.local_symbol(xi)
    data = field_set(N, int(cfg.get("seed", 1)))
    names = list(data)
    shape = (len(names), len(ns), deltas.size)
    out = {k: np.zeros(shape) for k in (
        "reconstruction_error", "gauge_residual", "curl_of_gradient", "div_of_curl", "potential_bound",
        "gradient_part_error", "curl_part_error", "p_error", "v_error")}
    schk = np.zeros(len(ns))
    for a, nm in enumerate(names):
        u = data[nm]
        mask = active_modes(u)
        p0, v0, g0, c0 = solvers3d.helmholtz(lam0, u)
        grad_p0 = lam0 * p0[..., None]
        nu = np.sqrt(l2sq(u))
        for i, n in enumerate(ns):
            if nm == "fixed":
                schk[i] = symbol_check(xi, mask, n, cfg["kernel"], (deltas.max(), deltas.min()))
            for j, d in enumerate(deltas):
                lam = symbol_on(xi, mask, n, cfg["kernel"], d)
                p, v, g, c = solvers3d.helmholtz(lam, u)
                vnorm = np.sqrt(np.sum(solvers3d.gradient_norm2(lam, v)))
                out["reconstruction_error"][a, i, j] = np.sqrt(l2sq(g + c - u)) / nu
                out["gauge_residual"][a, i, j] = np.sqrt(l2sq(solvers3d.gauge(lam, v))) / vnorm
                out["curl_of_gradient"][a, i, j] = np.sqrt(l2sq(solvers3d.curl(lam, g))) / nu
                out["div_of_curl"][a, i, j] = np.sqrt(l2sq(solvers3d.divergence(lam, c))) / nu
                out["potential_bound"][a, i, j] = (np.sqrt(l2sq(g)) + vnorm) / nu
                out["gradient_part_error"][a, i, j] = _rel(g - g0, g0)
                out["curl_part_error"][a, i, j] = _rel(c - c0, c0)
                out["p_error"][a, i, j] = _rel(lam0 * (p - p0)[..., None], grad_p0)
                out["v_error"][a, i, j] = np.sqrt(np.sum(solvers3d.gradient_norm2(lam0, v - v0))
                                                  / np.sum(solvers3d.gradient_norm2(lam0, v0)))
    dims = ("field", "n_dir", "delta")
    long = {
        "reconstruction_error": "||G^n p + C^{-n} v - u|| / ||u||",
        "gauge_residual": "||D^{-n} v|| / ||G^n v|| (gauge condition)",
        "curl_of_gradient": "||C^n G^n p|| / ||u||",
        "div_of_curl": "||D^n C^{-n} v|| / ||u||",
        "potential_bound": "(||G^n p|| + ||G^n v||) / ||u||",
        "gradient_part_error": "||G^n p_delta - grad p_0|| / ||grad p_0|| (curl-free part)",
        "curl_part_error": "||C^{-n} v_delta - curl v_0|| / ||curl v_0|| (divergence-free part)",
        "p_error": "||grad(p_delta - p_0)|| / ||grad p_0||",
        "v_error": "||grad(v_delta - v_0)|| / ||grad v_0||",
    }
    ds = xr.Dataset({k: (dims, out[k], {"long_name": long[k], "units": "1"}) for k in out},
                    coords={"field": names, "n_dir": np.arange(len(ns)), "delta": deltas,
                            "component": ["x1", "x2", "x3"]})
    ds["n_vector"] = (("n_dir", "component"), ns, {"long_name": "unit vector n of the half ball",
                                                    "units": "1"})
    ds.n_dir.attrs.update(long_name="index of the half-ball direction n (see n_vector)", units="1")
    ds.component.attrs.update(long_name="Cartesian component", units="1")
    ds["symbol_check"] = ("n_dir", schk, {
        "long_name": "max rel. difference of lam (series) against half-ball quadrature, fixed field's modes",
        "units": "1"})
    ds.attrs.update(thesis_reproduces=THESIS, kernel=cfg["kernel"], N=N,
                    fixed_field="u = (sin(x1+2x2)+cos(x2-x3), cos(3x1-x3)+sin(2x2+x3), sin(x1-x2+2x3)+cos(x3))")
    return ds
