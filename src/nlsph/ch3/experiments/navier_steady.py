"""Steady nonlocal Navier (3.22) against local Navier: Proposition 4 (order delta).

Fixed case: f = (sin(x1 + 2x2), cos(3x1 - x2)), mu = 1, several Lame lambda.
``error`` is the relative L2 error; ``energy_error`` is ``||u_delta - u||_{V_delta}``
with ``||v||_{V_delta}^2 = ||v||^2 + E_delta(v)``, ``E_delta(v) = (M_delta v, v)/2``
((3.19)-(3.21)), relative to the same norm of the local solution with ``M_0``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .. import fields, solvers, symbols
from ..fields import l2sq
from . import check, estimate  # noqa: F401  (shared constraints of chapter 3)

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Proposition 4; Lemmas 12-14; (3.19)-(3.22); reading 16"


def run(cfg: dict) -> xr.Dataset:
    """L2 and energy errors of the nonlocal Navier solution against delta."""
    import xarray as xr

    deltas = np.asarray(cfg["delta"], float)
    angles = fields.n_angles(cfg)
    lames = np.asarray(cfg["lame_lambda"], float)
    mu = float(cfg["mu"])
    N = int(cfg["N"])
    xi = fields.modes(N)
    f = fields.fixed_force(N)
    act = (np.abs(f).sum(axis=-1) > 0) & (np.abs(xi).sum(axis=-1) > 0)
    xa, fa = xi[act], f[act]
    lam0 = symbols.local_symbol(xa)
    err = np.zeros((lames.size, angles.size, deltas.size))
    eerr = np.zeros_like(err)
    for i, th in enumerate(angles):
        for j, d in enumerate(deltas):
            lam = symbols.half_disk_symbol(xa, th, cfg["kernel"], d)
            for l, ll in enumerate(lames):
                u0 = solvers.navier_steady(lam0, fa, mu, ll)
                u = solvers.navier_steady(lam, fa, mu, ll)
                e = u - u0
                Md = solvers.navier_matrix(lam, mu, ll)
                M0 = solvers.navier_matrix(lam0, mu, ll)
                err[l, i, j] = np.sqrt(l2sq(e) / l2sq(u0))
                ve = l2sq(e) + 0.5 * solvers.hermitian_energy(Md, e).sum()
                v0 = l2sq(u0) + 0.5 * solvers.hermitian_energy(M0, u0).sum()
                eerr[l, i, j] = np.sqrt(ve / v0)
    dims = ("lame_lambda", "n_angle", "delta")
    ds = xr.Dataset(
        {"error": (dims, err, {"long_name": "||u_delta - u||_2 / ||u||_2"}),
         "energy_error": (dims, eerr, {"long_name": "||u_delta - u||_{V_delta} / ||u||_{V_0}"})},
        coords={"lame_lambda": lames, "n_angle": angles, "delta": deltas})
    ds.n_angle.attrs["units"] = "rad"
    ds.attrs.update(thesis_reproduces=THESIS, kernel=cfg["kernel"], mu=mu,
                    forcing="f = (sin(x1 + 2 x2), cos(3 x1 - x2))")
    return ds
