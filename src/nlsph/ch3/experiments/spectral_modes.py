"""Convergence of the Fourier (pseudo-spectral) discretisation of nonlocal Stokes (3.9).

f = (exp(sin x1 cos x2), sin(x2) exp(cos(x1 + x2))) is analytic but not band-limited.
The discrete solution on an N x N grid samples f, solves per mode (Lemma 11) and is
compared with the solution at ``N_ref`` (whose own error is stored as
``reference_check`` = distance to the N_ref/2 solution).  (a) fixed delta: error against N
(exponential decay); (b) the joint path delta_j = delta_0 2^-j, N_j = N_0 2^j: error
against the local Stokes solution (asymptotic compatibility, order delta).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .. import fields, solvers, symbols
from . import check, estimate  # noqa: F401  (shared constraints of chapter 3)

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Lemma 11 / Proposition 1 with Fourier truncation; discussion section 3.4 (asymptotic compatibility)"


def force(N):
    """Samples of f on the N x N grid as coefficients (N, N, 2)."""
    x1, x2 = fields.grid(N)
    return fields.vector_coefficients([np.exp(np.sin(x1) * np.cos(x2)),
                                       np.sin(x2) * np.exp(np.cos(x1 + x2))])


def solve(N, kernel, delta, angle, local=False):
    """Velocity coefficients of the discrete (nonlocal or local) Stokes solution on N x N."""
    xi = fields.modes(N)
    f = force(N)
    nyq = (np.abs(xi[..., 0]) == N // 2) | (np.abs(xi[..., 1]) == N // 2)
    f[nyq] = 0.0                                          # drop the unpaired Nyquist modes
    lam = symbols.local_symbol(xi) if local else symbols.half_disk_symbol(xi, angle, kernel, delta)
    u, _ = solvers.stokes_steady(lam, f)
    return u


def embed(u, N_ref):
    """Coefficients of an N grid placed on the N_ref grid (zero elsewhere)."""
    N = u.shape[0]
    k = np.fft.fftfreq(N, 1.0 / N).astype(int)
    idx = np.mod(k, N_ref)
    out = np.zeros((N_ref, N_ref, 2), complex)
    out[np.ix_(idx, idx)] = u
    return out


def rel(u, ref):
    return np.sqrt(fields.l2sq(u - ref) / fields.l2sq(ref))


def run(cfg: dict) -> xr.Dataset:
    """Error against N at fixed delta, and along the joint path delta -> 0, N -> oo."""
    import xarray as xr

    kern, d, th = cfg["kernel"], float(cfg["delta"]), np.pi * float(cfg["n_angle_over_pi"])
    Nref = int(cfg["N_ref"])
    Ns = np.asarray(cfg["N"], int)
    ref = solve(Nref, kern, d, th)
    ref_half = embed(solve(Nref // 2, kern, d, th), Nref)
    err_N = np.array([rel(embed(solve(int(N), kern, d, th), Nref), ref) for N in Ns])
    loc = solve(Nref, kern, d, th, local=True)
    lev = np.arange(int(cfg["path_levels"]))
    pd_ = float(cfg["path_delta0"]) / 2.0**lev
    pN = int(cfg["path_N0"]) * 2**lev
    err_path = np.array([rel(embed(solve(int(N), kern, dd, th), Nref), loc) for dd, N in zip(pd_, pN)])
    err_path_nl = np.array([rel(embed(solve(int(N), kern, dd, th), Nref), solve(Nref, kern, dd, th))
                            for dd, N in zip(pd_, pN)])
    ds = xr.Dataset(
        {"error_N": (("N",), err_N, {"long_name": f"||u_N - u_ref|| / ||u_ref|| at delta={d}"}),
         "path_error": (("level",), err_path, {"long_name": "||u_{delta_j, N_j} - u_local|| / ||u_local||"}),
         "path_discretisation_error": (("level",), err_path_nl,
                                       {"long_name": "||u_{delta_j, N_j} - u_{delta_j, N_ref}|| / ||.||"}),
         "path_delta": (("level",), pd_), "path_N": (("level",), pN)},
        coords={"N": Ns, "level": lev})
    ds.attrs.update(thesis_reproduces=THESIS, kernel=kern, delta=d, n_angle=th, N_ref=Nref,
                    reference_check=rel(ref_half, ref),
                    forcing="f = (exp(sin x1 cos x2), sin x2 exp(cos(x1 + x2)))")
    return ds
