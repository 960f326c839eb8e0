"""Steady nonlocal Stokes (3.9) against local Stokes (3.10): Proposition 1 (order delta).

Fixed case: f = (sin(x1 + 2x2), cos(3x1 - x2)), errors of u and p relative to the
local solution's norms, local divergence of u_delta relative to ||f||.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .. import fields, solvers, symbols
from ..fields import l2sq
from . import check, estimate  # noqa: F401  (shared constraints of chapter 3)

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Proposition 1 (3.14); Lemma 11 (3.11)-(3.12); readings 15 and 19"


def parallel_force(N):
    """f = (sin x1, cos x1): its modes +-(1, 0) are parallel to n = e1 (Lemma 10: Re lam || xi)."""
    x1, _ = fields.grid(N)
    return fields.clean(fields.vector_coefficients([np.sin(x1), np.cos(x1)]))


def solve_errors(kernel, deltas, angles, N, f=None):
    """error[quantity, angle, delta] plus the nonlocal-divergence and 3x3-solve checks."""
    xi = fields.modes(N)
    f = fields.fixed_force(N) if f is None else f
    lam0 = symbols.local_symbol(xi)
    u0, p0 = solvers.stokes_steady(lam0, f)
    nu0, np0, nf = l2sq(u0), l2sq(p0), l2sq(f)
    err = np.zeros((3, len(angles), len(deltas)))
    ndiv = np.zeros((len(angles), len(deltas)))
    res = np.zeros((len(angles), len(deltas)))
    active = (np.abs(f).sum(axis=-1) > 0) & (np.abs(xi).sum(axis=-1) > 0)   # modes carrying data
    for i, th in enumerate(angles):
        for j, d in enumerate(deltas):
            lam = np.zeros_like(lam0)
            lam[active] = symbols.half_disk_symbol(xi[active], th, kernel, d)
            u, p = solvers.stokes_steady(lam, f)
            div_local = np.sum(lam0 * u, axis=-1)            # i xi . u
            err[0, i, j] = np.sqrt(l2sq(u - u0) / nu0)
            err[1, i, j] = np.sqrt(l2sq(p - p0) / np0)
            err[2, i, j] = np.sqrt(l2sq(div_local) / nf)
            ndiv[i, j] = np.sqrt(l2sq(solvers.divergence(lam, u)) / nf)
            A = solvers.stokes_matrix(lam[active])
            rhs = np.concatenate([f[active], np.zeros((active.sum(), 1))], axis=-1)
            x = np.linalg.solve(A, rhs[..., None])[..., 0]
            res[i, j] = np.max(np.abs(x[:, :2] - u[active])) / np.max(np.abs(u[active]))
    return err, ndiv, res


def run(cfg: dict) -> xr.Dataset:
    """Errors of the nonlocal Stokes solution against delta for each n (Proposition 1)."""
    import xarray as xr

    deltas = np.asarray(cfg["delta"], float)
    angles = fields.n_angles(cfg)
    err, ndiv, res = solve_errors(cfg["kernel"], deltas, angles, int(cfg["N"]))
    # contrast: every mode of f parallel to n -> Re lam || xi, P_delta = P_0, |lam|^2 = |xi|^2 + O(delta^2)
    errp, _, _ = solve_errors(cfg["kernel"], deltas, np.array([0.0]), int(cfg["N"]),
                              parallel_force(int(cfg["N"])))
    coords = {"quantity": ["u", "p", "div"], "n_angle": angles, "delta": deltas}
    ds = xr.Dataset(
        {"error": (("quantity", "n_angle", "delta"), err,
                   {"long_name": "relative L2 error (u, p: to local norms; div: local divergence / ||f||)"}),
         "nonlocal_divergence": (("n_angle", "delta"), ndiv,
                                 {"long_name": "||D_delta u_delta|| / ||f|| (zero up to rounding)"}),
         "error_xi_parallel_n": (("quantity", "delta"), errp[:, 0],
                                 {"long_name": "as error, for f = (sin x1, cos x1) and n = e1 (xi || n)"}),
         "solve_check": (("n_angle", "delta"), res,
                         {"long_name": "max rel. difference closed form vs 3x3 solve of (3.11)"})},
        coords=coords)
    ds.n_angle.attrs["units"] = "rad"
    ds.attrs.update(thesis_reproduces=THESIS, kernel=cfg["kernel"],
                    forcing="f = (sin(x1 + 2 x2), cos(3 x1 - x2))")
    return ds
