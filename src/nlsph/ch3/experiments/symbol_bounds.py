"""Spectral bounds of the gradient symbols: Theorem 7 and Lemma 10.

For each registered kernel and delta: ``min |lam|`` over the lattice modes
``0 < |xi|_inf <= K`` and over a grid of unit vectors n, and ``max |lam|/|xi|``
(Theorem 7: ``C <= |lam| <= 2 sqrt 2 |xi|``), for the half-disk gradient (3.2), the
symmetric full-disk gradient (3.1) and ``G^{*,k}`` of (3.8).  By the scaling
``lam_delta(xi) = lam_1(delta xi)/delta`` the whole picture is one profile in
``k = delta|xi|``: ``profile`` is ``min_n |lam_1|`` at radius k, and
``lower_envelope = min_{delta <= k <= k_max} profile(k)/delta`` bounds ``|lam_delta(xi)|``
from below for every real ``xi`` with ``1 <= |xi| <= k_max/delta``.  The imaginary
part is checked to be isotropic (Lemma 10) against an independent 2D quadrature,
which also verifies the Jacobi-Anger evaluation.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .. import symbols
from ..kernels import get
from . import check, estimate  # noqa: F401  (shared constraints of chapter 3)

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Theorem 7; Lemma 9; Lemma 10 (3.6)-(3.7); (3.1); (3.8); readings 12-14"
OPS = ("half", "full", "star")


def half_lattice(K: int) -> np.ndarray:
    """Modes with 0 < |xi|_inf <= K, one of each pair +-xi (|lam(-xi)| = |lam(xi)|)."""
    r = np.arange(-K, K + 1)
    x1, x2 = np.meshgrid(r, r, indexing="ij")
    keep = (x2 > 0) | ((x2 == 0) & (x1 > 0))
    return np.stack([x1[keep], x2[keep]], axis=-1).astype(float)


def _abs(lam):
    return np.sqrt(np.sum(np.abs(lam) ** 2, axis=-1))


def lattice_bounds(kernel, delta, xi, thetas, kvec):
    """(min |lam|, max |lam|/|xi|) for the three operators on the lattice ``xi``."""
    mod = np.hypot(xi[:, 0], xi[:, 1])
    out = {}
    lam = symbols.half_disk_symbol(xi[None, :, :], thetas[:, None], kernel, delta)
    a = _abs(lam)
    out["half"] = (a.min(), (a / mod).max())
    a = _abs(symbols.full_disk_symbol(xi, kernel, delta))
    out["full"] = (a.min(), (a / mod).max())
    a = _abs(symbols.star_symbol(xi, kvec, kernel, delta))
    out["star"] = (a.min(), (a / mod).max())
    return out


def profiles(kernel, k, n_alpha, kvec):
    """``min over directions`` of |lam_1| at radius k for the three operators.

    Half disk: minimum over ``n_alpha`` angles between n and xi in [0, pi] (|lam| is
    even in the angle).  Full disk: ``|b(k)|``.  ``G^{*,k}``: ``sqrt(b^2 + (2 pi a_0 |kvec|)^2)``
    (imaginary and real parts are orthogonal), independent of the direction.
    """
    alpha = np.linspace(0.0, np.pi, n_alpha)
    xi = np.stack([k, np.zeros_like(k)], axis=-1)
    half = _abs(symbols.half_disk_symbol(xi[None], alpha[:, None], kernel, 1.0)).min(axis=0)
    a, b = symbols.radial_tables(kernel, k)
    full = np.abs(b)
    star = np.hypot(b, 2 * np.pi * a[:, 0] * np.linalg.norm(kvec))
    return half, full, star


def verification(kernel, rng, n_sample=24, q=(120, 160)):
    """Max rel. difference Jacobi-Anger vs 2D quadrature, and max anisotropy of Im lam (Lemma 10)."""
    xi = rng.integers(-24, 25, size=(n_sample, 2)).astype(float)
    xi[np.all(xi == 0, axis=1)] = (1.0, 0.0)
    th = rng.uniform(0, 2 * np.pi, n_sample)
    d = rng.choice([0.025, 0.1, 0.4, 1.0], n_sample)
    diff = aniso = 0.0
    for i in range(n_sample):
        lq = symbols.half_disk_symbol_quadrature(xi[i], th[i], kernel, d[i], q_r=q[0], q_theta=q[1])
        lj = symbols.half_disk_symbol(xi[i], th[i], kernel, d[i])
        nrm = np.linalg.norm(lq)
        diff = max(diff, np.abs(lq - lj).max() / nrm)
        _, b = symbols.radial_tables(kernel, [d[i] * np.linalg.norm(xi[i])])
        iso = b[0] / d[i] * xi[i] / np.linalg.norm(xi[i])
        aniso = max(aniso, np.abs(lq.imag - iso).max() / nrm)
    return diff, aniso


def run(cfg: dict) -> xr.Dataset:
    """Bounds of |lam| against delta for each kernel and operator (Theorem 7)."""
    import xarray as xr

    kernels = list(cfg["kernels"])
    deltas = np.asarray(cfg["delta"], float)
    K = int(cfg["K"])
    thetas = 2 * np.pi * np.arange(cfg["n_count"]) / cfg["n_count"]
    kvec = np.asarray(cfg["star_k"], float)
    kp = np.geomspace(cfg["k_profile_min"], cfg["k_profile_max"], cfg["k_profile_count"])
    xi = half_lattice(K)
    rng = np.random.default_rng(int(cfg.get("seed", 0)))

    mins = np.zeros((len(OPS), len(kernels), deltas.size))
    ratio = np.zeros_like(mins)
    env = np.zeros_like(mins)
    prof = np.zeros((len(OPS), len(kernels), kp.size))
    qdiff = np.zeros(len(kernels))
    aniso = np.zeros(len(kernels))
    for ik, kern in enumerate(kernels):
        get(kern)
        prof[:, ik] = profiles(kern, kp, int(cfg["n_alpha"]), kvec)
        at_delta = np.stack(profiles(kern, deltas, int(cfg["n_alpha"]), kvec))   # profile at k = delta
        for jd, d in enumerate(deltas):
            b = lattice_bounds(kern, d, xi, thetas, kvec)
            for io, op in enumerate(OPS):
                mins[io, ik, jd], ratio[io, ik, jd] = b[op]
                sel = kp >= d
                env[io, ik, jd] = min((prof[io, ik, sel] / d).min(initial=np.inf),
                                      at_delta[io, jd] / d)
        qdiff[ik], aniso[ik] = verification(kern, rng)

    # map of |lam| over xi for the figure (constant kernel, one delta, n = e1)
    Km = int(cfg["map_K"])
    r = np.arange(-Km, Km + 1).astype(float)
    grid = np.stack(np.meshgrid(r, r, indexing="ij"), axis=-1)
    dm = float(cfg["map_delta"])
    kmap = cfg.get("map_kernel", kernels[0])
    maps = np.stack([_abs(symbols.half_disk_symbol(grid, 0.0, kmap, dm)),
                     _abs(symbols.full_disk_symbol(grid, kmap, dm))])

    ds = xr.Dataset(
        {"min_abs": (("op", "kernel", "delta"), mins,
                     {"long_name": "min over lattice modes and n of |lam|"}),
         "max_ratio": (("op", "kernel", "delta"), ratio,
                       {"long_name": "max over lattice modes and n of |lam|/|xi| (Theorem 7: <= 2 sqrt 2)"}),
         "lower_envelope": (("op", "kernel", "delta"), env,
                            {"long_name": "min over delta <= k <= k_max of profile(k)/delta"}),
         "profile": (("op", "kernel", "k"), prof,
                     {"long_name": "min over directions of |lam_1| at radius k = delta |xi|"}),
         "quadrature_check": (("kernel",), qdiff,
                              {"long_name": "max rel. diff. Jacobi-Anger vs 2D Gauss quadrature"}),
         "im_anisotropy": (("kernel",), aniso,
                           {"long_name": "max |Im lam - b xi/|xi|| / |lam| (Lemma 10, quadrature)"}),
         "abs_map": (("map_op", "xi1", "xi2"), maps,
                     {"long_name": f"|lam| at delta={dm}, kernel {kmap}, n = e1"})},
        coords={"op": list(OPS), "kernel": kernels, "delta": deltas, "k": kp,
                "map_op": ["half", "full"], "xi1": r, "xi2": r})
    ds.attrs.update(thesis_reproduces=THESIS, lattice_K=K, n_count=int(cfg["n_count"]),
                    star_k=str(list(kvec)), map_delta=dm, map_kernel=kmap,
                    full_disk_kernel="omega = w/2 in (3.1) (exact on affine functions)")
    return ds
