"""Experiment ``dirichlet_1d_truncation``: the truncation error of Lemma 20 in the continuum.

T_delta(x) = N_delta u(x) - f(x) for the exact solution u of the homogeneous problem
(the thesis writes (-Delta + N~_delta)u; with -u'' = f this is N~_delta u - (-u'')),
evaluated with Gauss-Legendre quadrature per half-ball (machine precision: the
integrands are polynomial kernels times a smooth u).  Lemma 20: O(delta^2) in the
bulk, O(1) in the layer, |T| <= M delta^3 b_delta(x) + O(delta^2); the last bound is
checked as the ratio sup |T| / (delta^3 b_delta + delta^2), which must stay bounded
as delta -> 0.

The proof of Theorem 12 uses "a very crude estimate from Lemma 20",
||T_delta u||_{L2(0, 1)} <= C delta^(1/2): an O(1) truncation error on the two layers
of width delta.  ``truncation_l2`` measures that norm by composite Gauss-Legendre
quadrature on panels that break at x = delta and 1 - delta (T is smooth on each
piece), its quadrature error estimated against twice the panels
(``truncation_l2_quadrature``).  For constant extension the layer error is O(1/delta),
so its L2 norm grows like delta^(-1/2).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .kernels import get_kernel
from .operators import BETA_MAX, b_delta, continuum_apply, gauss_legendre
from .problems import HOMOGENEOUS

if TYPE_CHECKING:  # imported in run(): the parse imports this module (nlsph.ch4.experiments.dirichlet_1d_truncation)
    import xarray as xr

THESIS = "Lemma 20 (truncation error profile); truncation of (4.5) and (4.7) (Propositions 10, 11)"


def truncation_error(method, kernel, delta, x, beta_max=BETA_MAX, problem=HOMOGENEOUS):
    """T_delta(x) = N_delta u(x) - f(x) of the continuum operator of ``method``."""
    return continuum_apply(method, kernel, delta, problem.u, x, beta_max) - problem.f(np.asarray(x))


def truncation_l2(method, kernel, delta, beta_max=BETA_MAX, panels: int = 2, n_gl: int = 8):
    """||T_delta||_{L2(0, 1)} by Gauss-Legendre (``n_gl`` points) on ``panels`` panels per layer
    and ``5 panels`` per unit length of the bulk, breaking at delta and 1 - delta; returns
    (norm, relative difference to the rule with twice the panels).  Both rules take their
    values of T from one evaluation."""
    t, wt = gauss_legendre(n_gl)
    rules = []
    for p in (panels, 2 * panels):
        nb = max(p, int(np.ceil(5 * p * (1 - 2 * delta))))
        edges = np.concatenate([np.linspace(0.0, delta, p + 1), np.linspace(delta, 1 - delta, nb + 1)[1:],
                                np.linspace(1 - delta, 1.0, p + 1)[1:]])
        lo, hi = edges[:-1, None], edges[1:, None]
        rules.append(((lo + 0.5 * (hi - lo) * (t + 1)).ravel(), (0.5 * (hi - lo) * wt).ravel()))
    T = truncation_error(method, kernel, delta, np.concatenate([x for x, _ in rules]), beta_max)
    n1 = float(np.sqrt(rules[0][1] @ T[:rules[0][0].size] ** 2))
    n2 = float(np.sqrt(rules[1][1] @ T[rules[0][0].size:] ** 2))
    return n2, abs(n2 - n1) / n2


def run(cfg: dict) -> xr.Dataset:
    """Profiles T(x = xi delta) and T(x = 1 - xi delta), bulk and layer maxima, Lemma 20 ratio."""
    import xarray as xr

    deltas = np.asarray(cfg["deltas"], float)
    kernels, methods = list(cfg["kernels"]), list(cfg["methods"])
    n_xi = int(cfg.get("n_xi", 300))
    n_bulk = int(cfg.get("n_bulk", 2001))
    beta_max = float(cfg.get("beta_max", BETA_MAX))
    xi = 3.0 * np.arange(1, n_xi + 1) / n_xi
    shape = (len(kernels), len(methods), len(deltas))
    prof = np.full(shape + (2, n_xi), np.nan)
    bulk, layer, ratio, tl2, tl2q = (np.full(shape, np.nan) for _ in range(5))
    bound = np.full((len(kernels), n_xi), np.nan)
    for a, kname in enumerate(kernels):
        kernel = get_kernel(kname)
        bound[a] = b_delta(xi * 0.1, 0.1, kernel) * 0.1**3          # delta^3 b_delta(xi delta): delta-free
        for b, method in enumerate(methods):
            for c, delta in enumerate(deltas):
                xl, xr_ = xi * delta, 1 - xi * delta
                prof[a, b, c, 0] = truncation_error(method, kernel, delta, xl, beta_max)
                prof[a, b, c, 1] = truncation_error(method, kernel, delta, xr_, beta_max)
                xb = np.linspace(delta, 1 - delta, n_bulk)
                tb = truncation_error(method, kernel, delta, xb, beta_max)
                bulk[a, b, c] = np.abs(tb).max()
                inl = xi < 1
                layer[a, b, c] = np.abs(prof[a, b, c][:, inl]).max()
                xs = np.concatenate([xl, xr_, xb])
                ts = np.concatenate([prof[a, b, c, 0], prof[a, b, c, 1], tb])
                ratio[a, b, c] = (np.abs(ts) / (delta**3 * b_delta(xs, delta, kernel) + delta**2)).max()
                tl2[a, b, c], tl2q[a, b, c] = truncation_l2(method, kernel, delta, beta_max)
    dims = ("kernel", "method", "delta")
    ds = xr.Dataset(
        {
            "truncation": (dims + ("side", "xi"), prof,
                           {"long_name": "T_delta at x = xi delta (left) or 1 - xi delta (right)"}),
            "truncation_bulk_max": (dims, bulk, {"long_name": "max |T| on [delta, 1 - delta]"}),
            "truncation_layer_max": (dims, layer, {"long_name": "max |T| on the layers d < delta"}),
            "lemma20_ratio": (dims, ratio,
                              {"long_name": "max |T| / (delta^3 b_delta + delta^2) over Omega"}),
            "truncation_l2": (dims, tl2, {"long_name": "||T_delta||_2 on (0, 1) (Theorem 12 proof: "
                                                       "O(delta^(1/2)))", "units": "1"}),
            "truncation_l2_quadrature": (dims, tl2q, {"long_name": "relative change of truncation_l2 "
                                                                   "when its panels are halved",
                                                      "units": "1"}),
            "bound_profile": (("kernel", "xi"), bound, {"long_name": "delta^3 b_delta(xi delta)"}),
        },
        coords={"kernel": kernels, "method": methods, "delta": deltas, "side": ["left", "right"],
                "xi": xi},
    )
    ds.attrs["thesis_reproduces"] = THESIS
    return ds
