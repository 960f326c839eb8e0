"""Dynamic nonlocal Navier u_tt + M_delta u = f (3.23) against the local wave equation (3.24).

Propositions 5-6 (reading 17: second order in time).  Data g = (cos(2x1 + x2),
sin(x1 - x2)), h = (sin(x1 - 2x2), cos(2x1)), f of the fixed case (constant in time).
Per mode the exact cos/sin solution (proof of Proposition 6) via the eigen-decomposition
of the Hermitian M; time norms by Gauss-Legendre in t with ``n_time`` nodes (checked
against twice as many).  Reported: ||u_delta - u||_{L2(0,T;L2)}, ||(u_delta - u)_t||_{L2(0,T;L2)}
(the H1(0,T;L2) part) and ||u_delta - u||_{L2(0,T;V_delta)}, all relative to the local solution.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .. import fields, solvers, symbols
from . import check, estimate  # noqa: F401  (shared constraints of chapter 3)

if TYPE_CHECKING:  # xarray and scipy are imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Propositions 5-6; (3.23)-(3.24); readings 16-17"


def data(N):
    """Coefficients of g, h, f on the N x N grid."""
    x1, x2 = fields.grid(N)
    g = fields.clean(fields.vector_coefficients([np.cos(2 * x1 + x2), np.sin(x1 - x2)]))
    h = fields.clean(fields.vector_coefficients([np.sin(x1 - 2 * x2), np.cos(2 * x1)]))
    return g, h, fields.fixed_force(N)


def _errors(lam, lam0, g, h, f, mu, ll, t, wt):
    Md = solvers.navier_matrix(lam, mu, ll)
    M0 = solvers.navier_matrix(lam0, mu, ll)
    ud, vd = solvers.wave_solution(Md, g, h, f, t)
    u0, v0 = solvers.wave_solution(M0, g, h, f, t)
    e, ev = ud - u0, vd - v0

    def tnorm(x):
        return np.sqrt(np.sum(wt * np.sum(np.abs(x) ** 2, axis=(1, 2))))

    def vnorm(x, M):
        en = np.array([solvers.hermitian_energy(M, xt).sum() for xt in x])
        return np.sqrt(np.sum(wt * (np.sum(np.abs(x) ** 2, axis=(1, 2)) + 0.5 * en)))

    return (tnorm(e) / tnorm(u0), tnorm(ev) / tnorm(v0), vnorm(e, Md) / vnorm(u0, M0))


def run(cfg: dict) -> xr.Dataset:
    """Time-integrated errors against delta per Lame lambda and n."""
    import xarray as xr
    from scipy.special import roots_legendre

    deltas = np.asarray(cfg["delta"], float)
    angles = fields.n_angles(cfg)
    lames = np.asarray(cfg["lame_lambda"], float)
    mu, T, nt = float(cfg["mu"]), float(cfg["T"]), int(cfg["n_time"])
    N = int(cfg["N"])
    xi = fields.modes(N)
    g, h, f = data(N)
    act = ((np.abs(g) + np.abs(h) + np.abs(f)).sum(-1) > 0) & (np.abs(xi).sum(-1) > 0)
    xa, ga, ha, fa = xi[act], g[act], h[act], f[act]
    lam0 = symbols.local_symbol(xa)

    def rule(n):
        x, w = roots_legendre(n)
        return 0.5 * T * (x + 1), 0.5 * T * w

    t, wt = rule(nt)
    t2, wt2 = rule(2 * nt)
    shape = (lames.size, angles.size, deltas.size)
    err, verr, eerr = np.zeros(shape), np.zeros(shape), np.zeros(shape)
    tcheck = 0.0
    for i, th in enumerate(angles):
        for j, d in enumerate(deltas):
            lam = symbols.half_disk_symbol(xa, th, cfg["kernel"], d)
            for l, ll in enumerate(lames):
                err[l, i, j], verr[l, i, j], eerr[l, i, j] = _errors(lam, lam0, ga, ha, fa, mu, ll, t, wt)
                if j == 0:
                    e2 = _errors(lam, lam0, ga, ha, fa, mu, ll, t2, wt2)
                    tcheck = max(tcheck, abs(e2[0] / err[l, i, j] - 1))
    dims = ("lame_lambda", "n_angle", "delta")
    ds = xr.Dataset(
        {"error": (dims, err, {"long_name": "||u_delta - u||_{L2(0,T;L2)} relative"}),
         "velocity_error": (dims, verr, {"long_name": "||(u_delta - u)_t||_{L2(0,T;L2)} relative"}),
         "energy_error": (dims, eerr, {"long_name": "||u_delta - u||_{L2(0,T;V_delta)} relative"})},
        coords={"lame_lambda": lames, "n_angle": angles, "delta": deltas})
    ds.n_angle.attrs["units"] = "rad"
    ds.attrs.update(thesis_reproduces=THESIS, kernel=cfg["kernel"], mu=mu, T=T, n_time=nt,
                    time_quadrature_check=tcheck)
    return ds
