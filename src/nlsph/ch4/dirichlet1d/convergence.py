"""Experiment ``dirichlet_1d``: modeling error ||u_delta - u||_inf of the four boundary treatments.

For each (kernel, method, delta) the problem is solved on the grids h = delta/m for
the levels m in ``cfg["m"]`` (refinement at fixed delta).  The reported error is the
one of the finest level; the discretization error is estimated by the difference of
the two finest levels on the coarser nodes (an upper estimate of the finest level's
error when the grid convergence is monotone of order p > 1: it estimates the error of
the second finest level).  Thesis: Propositions 9, 10, 11 (section 4.2) and the two
inhomogeneous routes of section 4.1.

Beside the uniform norm the L2(0, 1) norm of Theorem 12 is reported (``error_l2*``):
the composite trapezoid rule of the nodal error on each grid, its quadrature error
estimated by Richardson's rule against the same rule on every second node
(``nlsph.ch4.norms.l2_trapezoid``), and the discretization error in L2 as the
trapezoid norm of u_h - u_{h/2} on the coarser nodes.  Theorem 12 claims
||u_delta - u_0||_2 -> 0 without a rate (its proof bounds the error by
C ||T_delta u_0||_2 = O(delta^(1/2)), measured by ``dirichlet_1d_truncation``); on
Omega = (0, 1), ||.||_2 <= ||.||_inf, so Propositions 9-11 give the L2 orders 2, 1, 2.
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING

import numpy as np

from ..norms import l2_trapezoid
from .kernels import get_kernel
from .operators import BETA_MAX
from .problems import HOMOGENEOUS, INHOMOGENEOUS
from .solve import ROUTES, solve

if TYPE_CHECKING:  # imported in run(): the parse imports this module (nlsph.ch4.experiments.dirichlet_1d)
    import xarray as xr

LOG = logging.getLogger(__name__)
THESIS = ("Propositions 9, 10, 11 (eqs. 4.2/4.3, 4.5, 4.6/4.7); inhomogeneous data by lifting and "
          "by the modified nonlocal gradient (end of section 4.1)")


def _levels(method, kernel, delta, ms, problem, route, beta_max):
    sols = [solve(method, kernel, delta, m, problem, route, beta_max) for m in ms]
    res = [u - problem.u(x) for x, u in sols]
    err = np.array([np.abs(e).max() for e in res])
    l2 = np.array([l2_trapezoid(e) for e in res])            # (level, [norm, rel. quadrature error])
    dd = [sols[k][1] - sols[k + 1][1][::ms[k + 1] // ms[k]] for k in range(len(ms) - 1)]
    diff = np.array([np.abs(d).max() for d in dd])
    diff_l2 = np.array([l2_trapezoid(d)[0] for d in dd])
    n_unknowns = sum(x.size for x, _ in sols)
    return sols, err, diff, n_unknowns, l2, diff_l2


def run(cfg: dict) -> xr.Dataset:
    """Run the experiment; see the module docstring.  ``cfg`` is the config block."""
    import xarray as xr

    deltas = np.asarray(cfg["deltas"], float)
    methods = list(cfg["methods"])
    kernels = list(cfg["kernels"])
    ms = [int(m) for m in cfg["m"]]
    beta_max = float(cfg.get("beta_max", BETA_MAX))
    xi_max = float(cfg.get("profile_xi_max", 4.0))
    nk, nm, nd, nl = len(kernels), len(methods), len(deltas), len(ms)

    err_lv = np.full((nk, nm, nd, nl), np.nan)
    l2_lv = np.full((nk, nm, nd, nl), np.nan)
    l2_quad = np.full((nk, nm, nd), np.nan)
    disc_l2 = np.full((nk, nm, nd), np.nan)
    disc = np.full((nk, nm, nd), np.nan)
    disc_order = np.full((nk, nm, nd), np.nan)
    xi = np.arange(int(round(xi_max * ms[-1])) + 1) / ms[-1]
    prof_u = np.full((nk, nm, nd, 2, xi.size), np.nan)
    prof_e = np.full((nk, nm, nd, 2, xi.size), np.nan)
    prof_exact = np.full((nd, 2, xi.size), np.nan)
    n_solves, n_unknowns = 0, 0
    for a, kname in enumerate(kernels):
        kernel = get_kernel(kname)
        for b, method in enumerate(methods):
            for c, delta in enumerate(deltas):
                sols, err, diff, nu, l2, diff_l2 = _levels(method, kernel, delta, ms, HOMOGENEOUS, None,
                                                           beta_max)
                n_solves += nl
                n_unknowns += nu
                err_lv[a, b, c] = err
                l2_lv[a, b, c] = l2[:, 0]
                l2_quad[a, b, c] = 0.5 * l2[-1, 1]                   # relative error of the norm
                disc_l2[a, b, c] = diff_l2[-1] if diff_l2.size else np.nan
                LOG.info("kernel %s method %s delta %g: error %.3e", kname, method, delta, err[-1])
                disc[a, b, c] = diff[-1] if diff.size else np.nan
                if diff.size >= 2:
                    disc_order[a, b, c] = np.log2(diff[-2] / diff[-1]) / np.log2(ms[-1] / ms[-2])
                x, u = sols[-1]
                n = min(xi.size, x.size)
                for side, (xs, us) in enumerate(((x, u), (x[::-1], u[::-1]))):   # x = xi delta, 1 - xi delta
                    prof_u[a, b, c, side, :n] = us[:n]
                    prof_e[a, b, c, side, :n] = us[:n] - HOMOGENEOUS.u(xs[:n])
                    prof_exact[c, side, :n] = HOMOGENEOUS.u(xs[:n])

    nr = len(ROUTES)
    inh_lv = np.full((nk, nr, nd, nl), np.nan)
    inh_l2 = np.full((nk, nr, nd), np.nan)
    inh_disc_l2 = np.full((nk, nr, nd), np.nan)
    inh_disc = np.full((nk, nr, nd), np.nan)
    route_diff = np.full((nk, nd), np.nan)
    for a, kname in enumerate(kernels):
        kernel = get_kernel(kname)
        for c, delta in enumerate(deltas):
            finest = []
            for r, route in enumerate(ROUTES):
                sols, err, diff, nu, l2, diff_l2 = _levels("proposed", kernel, delta, ms, INHOMOGENEOUS,
                                                           route, beta_max)
                n_solves += nl
                n_unknowns += nu
                inh_lv[a, r, c] = err
                inh_l2[a, r, c] = l2[-1, 0]
                inh_disc_l2[a, r, c] = diff_l2[-1] if diff_l2.size else np.nan
                inh_disc[a, r, c] = diff[-1] if diff.size else np.nan
                finest.append(sols[-1][1])
            route_diff[a, c] = np.abs(finest[0] - finest[1]).max()

    ic = kernels.index("constant")
    coords = {"kernel": kernels, "method": methods, "delta": deltas, "level": np.arange(nl),
              "route": list(ROUTES), "side": ["left", "right"], "xi": xi}
    ds = xr.Dataset(
        {
            "error": (("method", "delta"), err_lv[ic, :, :, -1],
                      {"long_name": "||u_delta - u||_inf, homogeneous case, constant kernel (finest grid)"}),
            "discretization_error": (("method", "delta"), disc[ic],
                                     {"long_name": "max |u_h - u_{h/2}| of the two finest grids at fixed delta"}),
            "error_by_kernel": (("kernel", "method", "delta"), err_lv[..., -1]),
            "discretization_error_by_kernel": (("kernel", "method", "delta"), disc),
            "discretization_order": (("kernel", "method", "delta"), disc_order,
                                     {"long_name": "observed order in h of the grid differences"}),
            "error_level": (("kernel", "method", "delta", "level"), err_lv),
            "grid_m": (("level",), np.asarray(ms), {"long_name": "delta/h"}),
            "error_inhomogeneous": (("kernel", "route", "delta"), inh_lv[..., -1],
                                    {"long_name": "||u_delta - u||_inf, u = e^x, method proposed"}),
            "discretization_error_inhomogeneous": (("kernel", "route", "delta"), inh_disc),
            "error_level_inhomogeneous": (("kernel", "route", "delta", "level"), inh_lv),
            "route_difference": (("kernel", "delta"), route_diff,
                                 {"long_name": "max |u_lifting - u_modified_gradient| (finest grid)"}),
            "error_l2": (("method", "delta"), l2_lv[ic, :, :, -1],
                         {"long_name": "||u_delta - u||_2 on (0, 1), homogeneous case, constant kernel "
                                       "(finest grid, trapezoid rule)", "units": "1"}),
            "error_l2_by_kernel": (("kernel", "method", "delta"), l2_lv[..., -1],
                                   {"long_name": "||u_delta - u||_2 on (0, 1), homogeneous case "
                                                 "(finest grid, trapezoid rule)", "units": "1"}),
            "error_l2_level": (("kernel", "method", "delta", "level"), l2_lv,
                               {"long_name": "||u_delta - u||_2 on each grid level (trapezoid rule)",
                                "units": "1"}),
            "error_l2_quadrature": (("kernel", "method", "delta"), l2_quad,
                                    {"long_name": "Richardson estimate of the relative quadrature error "
                                                  "of error_l2_by_kernel (trapezoid on h against 2h)",
                                     "units": "1"}),
            "discretization_error_l2_by_kernel": (
                ("kernel", "method", "delta"), disc_l2,
                {"long_name": "||u_h - u_{h/2}||_2 of the two finest grids (trapezoid rule, coarser "
                              "nodes)", "units": "1"}),
            "error_l2_inhomogeneous": (("kernel", "route", "delta"), inh_l2,
                                       {"long_name": "||u_delta - u||_2 on (0, 1), u = e^x, method "
                                                     "proposed (finest grid, trapezoid rule)", "units": "1"}),
            "discretization_error_l2_inhomogeneous": (
                ("kernel", "route", "delta"), inh_disc_l2,
                {"long_name": "||u_h - u_{h/2}||_2 of the two finest grids, u = e^x", "units": "1"}),
            "u_profile": (("kernel", "method", "delta", "side", "xi"), prof_u,
                          {"long_name": "u_delta at x = xi delta (left) or 1 - xi delta (right), finest grid"}),
            "error_profile": (("kernel", "method", "delta", "side", "xi"), prof_e,
                              {"long_name": "u_delta - u at x = xi delta (left) or 1 - xi delta (right)"}),
            "u_exact_profile": (("delta", "side", "xi"), prof_exact),
        },
        coords=coords,
    )
    ds.attrs["thesis_reproduces"] = THESIS
    ds.attrs["problem_homogeneous"] = "u = x(1-x)e^x, f = e^x(x^2+3x)"
    ds.attrs["problem_inhomogeneous"] = "u = e^x, f = -e^x, u(0) = 1, u(1) = e"
    ds.attrs["beta_max"] = beta_max
    ds.attrs["n_solves"] = n_solves
    ds.attrs["n_unknowns"] = n_unknowns
    ds.attrs["l2_quadrature"] = ("composite trapezoid rule of the squared nodal error on the grid "
                                 "(nodes at x = delta, 1 - delta); quadrature error estimated by "
                                 "Richardson against every second node (error_l2_quadrature)")
    ds.attrs["discretization"] = ("collocation at nodes, exact-on-quadratics quadrature of the "
                                  "difference quotient (operators.py), h = delta/m")
    return ds
