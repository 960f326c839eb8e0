"""Nonlocal Helmholtz decomposition, Theorem 8: u = G^n p + J G^{-n} q.

Measured per n and delta: the reconstruction error (rounding), the nonlocal
divergence of the rotational part (zero), the potential bound
(||p||_S + ||q||_S)/||u|| with ||h||_S = ||G^n h|| (uniform in delta), and the
distance of the potentials to the local Helmholtz potentials (order delta).
Two fields: the fixed f = (sin(x1 + 2 x2), cos(3 x1 - x2)) and a random smooth field with coefficients
decaying like exp(-|xi|/2) (seeded).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .. import fields, solvers, symbols
from ..fields import l2sq
from . import check, estimate  # noqa: F401  (shared constraints of chapter 3)

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Theorem 8; reading 18"


def random_field(N, seed, decay=0.5):
    """Real random zero-mean vector field with |u_hat| ~ exp(-decay |xi|), shape (N, N, 2)."""
    rng = np.random.default_rng(seed)
    x = rng.standard_normal((2, N, N))
    c = np.stack([fields.coefficients(v) for v in x], axis=-1)
    xi = fields.modes(N)
    c *= np.exp(-decay * np.linalg.norm(xi, axis=-1))[..., None]
    c[0, 0] = 0.0
    c[N // 2, :] = 0.0
    c[:, N // 2] = 0.0                                          # keep the field real
    return c


def run(cfg: dict) -> xr.Dataset:
    """Decomposition checks against delta for each field and n."""
    import xarray as xr

    deltas = np.asarray(cfg["delta"], float)
    angles = fields.n_angles(cfg)
    N = int(cfg["N"])
    xi = fields.modes(N)
    data = {"fixed": fields.fixed_force(N), "random": random_field(N, int(cfg.get("seed", 1)))}
    lam0 = symbols.local_symbol(xi)
    names = list(data)
    shape = (len(names), angles.size, deltas.size)
    rec, divr, bound, perr, qerr = (np.zeros(shape) for _ in range(5))
    for a, nm in enumerate(names):
        u = data[nm]
        nu = np.sqrt(l2sq(u))
        p0, q0, _, _ = solvers.helmholtz(lam0, u)
        for i, th in enumerate(angles):
            for j, d in enumerate(deltas):
                lam = symbols.half_disk_symbol(xi, th, cfg["kernel"], d)
                p, q, g, r = solvers.helmholtz(lam, u)
                lam_m = -lam.conj()                               # symbol of G^{-n}
                rec[a, i, j] = np.sqrt(l2sq(g + r - u)) / nu
                divr[a, i, j] = np.sqrt(l2sq(solvers.divergence(lam, r))) / nu
                sp = np.sqrt(l2sq(lam * p[..., None]))
                sq = np.sqrt(l2sq(lam_m * q[..., None]))
                bound[a, i, j] = (sp + sq) / nu
                perr[a, i, j] = np.sqrt(l2sq(lam0 * (p - p0)[..., None]) / l2sq(lam0 * p0[..., None]))
                qerr[a, i, j] = np.sqrt(l2sq(lam0 * (q - q0)[..., None]) / l2sq(lam0 * q0[..., None]))
    dims = ("field", "n_angle", "delta")
    ds = xr.Dataset(
        {"reconstruction_error": (dims, rec, {"long_name": "||G p + J G^{-n} q - u|| / ||u||"}),
         "rotational_divergence": (dims, divr, {"long_name": "||D^n (J G^{-n} q)|| / ||u||"}),
         "potential_bound": (dims, bound, {"long_name": "(||G^n p|| + ||G^{-n} q||) / ||u||"}),
         "p_error": (dims, perr, {"long_name": "||grad(p_delta - p_0)|| / ||grad p_0||"}),
         "q_error": (dims, qerr, {"long_name": "||grad(q_delta - q_0)|| / ||grad q_0||"})},
        coords={"field": names, "n_angle": angles, "delta": deltas})
    ds.n_angle.attrs["units"] = "rad"
    ds.attrs.update(thesis_reproduces=THESIS, kernel=cfg["kernel"], N=N)
    return ds
