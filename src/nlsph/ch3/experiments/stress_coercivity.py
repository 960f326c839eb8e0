"""Stress: Stokes and Navier with the symmetric full-disk gradient (3.1) against the half-disk one (3.2).

Theorem 7: the half-disk symbol is coercive, |lam(xi)| >= c |xi| uniformly in delta;
the full-disk symbol i b(delta|xi|)/delta xi/|xi| is not for a nonsingular kernel
(b(k) -> 0).  As N and 1/delta grow (more modes with delta|xi| large), per (gradient,
kernel, N, delta): the coercivity constant min |lam| over the nonzero modes of the
N x N grid (Theorem 7: >= C, uniformly in delta), the largest per-mode inverse
norm max ||A_delta(xi)^{-1}|| (Stokes 3x3 (3.11), Navier 2x2 (3.21); local: 1 and 1/mu),
the global condition number max |lam|^2 / min |lam|^2, and the relative L2 errors
of the Stokes and Navier solutions for a broadband force (seeded, f_hat ~ 1/(1+|xi|^2)).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from nlsph.analysis import stability
from .. import fields, solvers, symbols
from ..fields import l2sq
from ..kernels import REGISTRY

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Theorem 7 (half-disk coercivity) against the full-disk gradient (3.1); (3.11), (3.21)"
COERCIVE = 0.5          # min |lam| below this: the gradient is called non-coercive at that (N, delta)


def check(name: str, cfg: dict) -> None:
    """Registered kernels, delta below the cell length, lame_lambda + 2 mu > 0."""
    for k in cfg["kernels"]:
        if k not in REGISTRY:
            raise ValueError(f"kernel {k!r} is not registered (known: {sorted(REGISTRY)})")
    if max(cfg["delta"]) >= 2 * np.pi:
        raise ValueError(f"delta={max(cfg['delta'])} must be smaller than the cell length 2*pi")
    if cfg.get("lame_lambda", 1.0) + 2 * cfg.get("mu", 1.0) <= 0:
        raise ValueError(f"lame_lambda={cfg.get('lame_lambda')} violates lame_lambda + 2 mu > 0")


def estimate(cfg: dict) -> dict:
    """A few dozen complex arrays over the N x N modes."""
    return {"mem_mb": 300 + max(cfg["N"]) ** 2 * 2000 / 1e6, "runtime": 2}


def broadband_force(N: int, seed: int = 0) -> np.ndarray:
    """Seeded random force on every nonzero mode, |f_hat| ~ 1/(1 + |xi|^2) (zero mean)."""
    xi = fields.modes(N)
    rng = np.random.default_rng(seed)
    f = (rng.standard_normal(xi.shape) + 1j * rng.standard_normal(xi.shape))
    f /= (1.0 + np.sum(xi ** 2, axis=-1))[..., None]
    f[np.all(xi == 0, axis=-1)] = 0.0
    return f


def _inv_norm(A):
    return 1.0 / np.linalg.svd(A, compute_uv=False)[..., -1]


def run(cfg: dict) -> xr.Dataset:
    """Coercivity, conditioning and errors per (gradient, kernel, N, delta)."""
    import xarray as xr

    kernels, Ns, deltas = list(cfg["kernels"]), [int(n) for n in cfg["N"]], np.asarray(cfg["delta"], float)
    mu, lame = float(cfg.get("mu", 1.0)), float(cfg.get("lame_lambda", 1.0))
    theta = float(cfg.get("n_angle_over_pi", 0.0)) * np.pi
    grads = ["half_disk", "full_disk"]
    shape = (len(grads), len(kernels), len(Ns), len(deltas))
    names = ("coercivity", "stokes_amplification", "navier_amplification", "condition", "stokes_error",
             "navier_error")
    out = {k: np.full(shape, np.nan) for k in names}
    for c, N in enumerate(Ns):
        xi = fields.modes(N)
        f = broadband_force(N, int(cfg.get("seed", 0)))
        act = np.any(xi != 0, axis=-1)
        xa, fa = xi[act], f[act]
        lam0 = symbols.local_symbol(xa)
        u0, _ = solvers.stokes_steady(lam0, fa)
        v0 = solvers.navier_steady(lam0, fa, mu, lame)
        for b, kern in enumerate(kernels):
            for d, delta in enumerate(deltas):
                for a, g in enumerate(grads):
                    lam = (symbols.half_disk_symbol(xa, theta, kern, delta) if g == "half_disk"
                           else symbols.full_disk_symbol(xa, kern, delta))
                    al = np.sqrt(np.sum(np.abs(lam) ** 2, axis=-1))
                    with np.errstate(divide="ignore", invalid="ignore"):
                        out["coercivity"][a, b, c, d] = np.min(al)
                        out["condition"][a, b, c, d] = (al.max() / al.min()) ** 2
                        out["stokes_amplification"][a, b, c, d] = np.max(_inv_norm(solvers.stokes_matrix(lam)))
                        out["navier_amplification"][a, b, c, d] = np.max(
                            _inv_norm(solvers.navier_matrix(lam, mu, lame)))
                    u, _ = solvers.stokes_steady(lam, fa)
                    out["stokes_error"][a, b, c, d] = np.sqrt(l2sq(u - u0) / l2sq(u0))
                    v = solvers.navier_steady(lam, fa, mu, lame)
                    out["navier_error"][a, b, c, d] = np.sqrt(l2sq(v - v0) / l2sq(v0))
    cases = []
    for a, g in enumerate(grads):
        for b, kern in enumerate(kernels):
            for c, N in enumerate(Ns):
                co = out["coercivity"][a, b, c]
                bad = np.flatnonzero(~(co >= COERCIVE))
                amp = np.nanmax(out["navier_amplification"][a, b, c])
                if bad.size:
                    v = (f"unstable at delta = {deltas[bad[0]]:g} (min |lam| = {co[bad[0]]:.3g}, "
                         f"N delta = {N * deltas[bad[0]]:.3g})")
                else:
                    v = f"stable (coercive: min |lam| >= {np.min(co):.3g})"
                cases.append({"case": f"{g}, {kern}, N={N}", "parameter": "delta",
                              "value": float(deltas[bad[0]]) if bad.size else float(deltas[-1]),
                              "verdict": v, "measure": float(amp),
                              "measure_name": "max over delta and modes of ||M_delta(xi)^-1|| "
                                              "(Navier; local: 1/mu)"})
    dims = ("gradient", "kernel", "N", "delta")
    attrs = {
        "coercivity": "min over nonzero modes of |lam(xi)| (Theorem 7: >= C)",
        "stokes_amplification": "max over modes ||A_delta(xi)^-1|| (Stokes 3x3 (3.11))",
        "navier_amplification": "max over modes ||M_delta(xi)^-1|| (Navier (3.21))",
        "condition": "max |lam|^2 / min |lam|^2 over nonzero modes (condition of -L_delta)",
        "stokes_error": "||u_delta - u||_2 / ||u||_2, Stokes, broadband force",
        "navier_error": "||u_delta - u||_2 / ||u||_2, Navier, broadband force",
    }
    ds = xr.Dataset({k: (dims, out[k], {"long_name": attrs[k], "units": "1"}) for k in names},
                    coords={"gradient": grads, "kernel": kernels, "N": Ns, "delta": deltas})
    ds = stability.with_cases(ds, cases)
    ds.attrs.update(thesis_reproduces=THESIS, stress_experiment="stress_coercivity", mu=mu, lame_lambda=lame,
                    n_angle=theta, varied="gradient (half / full disk), kernel, N, delta",
                    measured="coercivity constant, per-mode inverse amplification, condition number, errors")
    return ds
