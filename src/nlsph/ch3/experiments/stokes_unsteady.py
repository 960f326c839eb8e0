"""Unsteady nonlocal Stokes (3.15) against (3.16): Propositions 2-3.

u0 = (d2 psi, -d1 psi) with psi = cos(x1 + 2 x2) + sin(2 x1 - x2) (locally divergence
free), time-independent f of the fixed case, nonlocal initial data P_delta u0 (the
nonlocal Leray projection, end of the proof of Proposition 3).  The error
||u_delta - u||_{L2(0,T; L2)} is integrated in time exactly (sums of exponentials).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .. import fields, solvers, symbols
from ..fields import l2sq
from . import check, estimate  # noqa: F401  (shared constraints of chapter 3)

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Propositions 2-3; (3.15)-(3.16); nonlocal Leray projector P_delta"


def initial_velocity(N):
    """u0 = curl psi, psi = cos(x1 + 2x2) + sin(2x1 - x2)."""
    x1, x2 = fields.grid(N)
    u1 = -2 * np.sin(x1 + 2 * x2) - np.cos(2 * x1 - x2)        # d2 psi
    u2 = np.sin(x1 + 2 * x2) - 2 * np.cos(2 * x1 - x2)         # -d1 psi
    return fields.clean(fields.vector_coefficients([u1, u2]))


def run(cfg: dict) -> xr.Dataset:
    """Relative L2(0,T;L2) velocity error and the initial-data projection error against delta."""
    import xarray as xr

    deltas = np.asarray(cfg["delta"], float)
    angles = fields.n_angles(cfg)
    N, T = int(cfg["N"]), float(cfg["T"])
    xi = fields.modes(N)
    f = fields.fixed_force(N)
    u0 = initial_velocity(N)
    act = ((np.abs(f).sum(-1) + np.abs(u0).sum(-1)) > 0) & (np.abs(xi).sum(-1) > 0)
    xa, fa, ua = xi[act], f[act], u0[act]
    lam0 = symbols.local_symbol(xa)
    err = np.zeros((angles.size, deltas.size))
    ierr = np.zeros_like(err)
    for i, th in enumerate(angles):
        for j, d in enumerate(deltas):
            lam = symbols.half_disk_symbol(xa, th, cfg["kernel"], d)
            e2, r2 = solvers.stokes_unsteady_l2(lam, lam0, ua, fa, T)
            err[i, j] = np.sqrt(e2.sum() / r2.sum())
            pu = np.einsum("mij,mj->mi", solvers.leray(lam), ua)
            ierr[i, j] = np.sqrt(l2sq(pu - ua) / l2sq(ua))
    ds = xr.Dataset(
        {"error": (("n_angle", "delta"), err, {"long_name": "||u_delta - u||_{L2(0,T;L2)} / ||u||_{L2(0,T;L2)}"}),
         "initial_projection_error": (("n_angle", "delta"), ierr,
                                      {"long_name": "||P_delta u0 - u0|| / ||u0||"})},
        coords={"n_angle": angles, "delta": deltas})
    ds.n_angle.attrs["units"] = "rad"
    ds.attrs.update(thesis_reproduces=THESIS, kernel=cfg["kernel"], T=T,
                    initial_data="P_delta u0, u0 = curl(cos(x1+2x2) + sin(2x1-x2))",
                    forcing="f = (sin(x1 + 2 x2), cos(3 x1 - x2)), constant in time")
    return ds
