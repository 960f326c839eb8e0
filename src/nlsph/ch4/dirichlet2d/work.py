"""Work against precision of the §4.2.1 solves: error, time and the sparse-direct baseline per level."""

from __future__ import annotations

import numpy as np

from nlsph.analysis.timing import median_time

from . import manufactured as mf
from .baseline import solve_direct
from .solver import METHODS, Discretization, warm_up


def work_precision(deltas, h_ratio=4, methods=METHODS, repeats=3, baseline_max_unknowns=25000,
                   baseline_repeats=None):
    """Error and wall time of assembly + solve per (method, delta) on h = delta/(2 h_ratio).

    The compiled kernels are loaded (or compiled) by ``solver.warm_up`` before any
    timed call, once for every method.

    Parameters
    ----------
    deltas : sequence of float
        Horizons; N = 8 h_ratio/delta grid nodes per side (the finer grid of ``dirichlet_2d``).
    h_ratio : int
        delta/h of the coarser grid of ``dirichlet_2d``.
    methods : sequence of str
    repeats : int
        Timed repetitions (median and spread are reported).
    baseline_max_unknowns : int
        The sparse direct baseline runs only up to this size (its fill-in grows fast).
    baseline_repeats : int, optional
        Timed repetitions of the baseline (default ``repeats``); with one, its spread is NaN.

    Returns
    -------
    list of dict
        One row per (method, delta): method, delta, N, n_unknowns, error (max nodal),
        time_s, spread_s, iterations, assemble_s, operator_apply_s, precond_apply_s,
        solve_s, baseline_time_s, baseline_spread_s, baseline_error (max nodal error of the
        direct solve) and baseline_difference (max |u - u_direct|), NaN where the baseline
        was not run.
    """
    warm_up()
    rows = []
    for d in deltas:
        N = int(round(8 * h_ratio / d))
        for meth in methods:
            def fast():
                D = Discretization(meth, d, N)
                return D, D.solve(mf.source(D.x[:, 0], D.x[:, 1]))

            t, spread, (D, u) = median_time(fast, repeats)
            exact = mf.exact(D.x[:, 0], D.x[:, 1])
            row = dict(method=meth, delta=float(d), N=N, n_unknowns=int(D.idx.size),
                       error=float(np.abs(u - exact).max()),
                       time_s=t, spread_s=spread, baseline_time_s=np.nan, baseline_spread_s=np.nan,
                       baseline_error=np.nan, baseline_difference=np.nan)
            row.update({k: D.info[k] for k in ("iterations", "assemble_s", "operator_apply_s",
                                               "precond_apply_s", "solve_s")})
            if D.idx.size <= baseline_max_unknowns:
                nb = repeats if baseline_repeats is None else baseline_repeats
                tb, sb, (ub, _) = median_time(lambda: solve_direct(meth, d, N), nb)
                sb = sb if nb > 1 else np.nan
                row.update(baseline_time_s=tb, baseline_spread_s=sb,
                           baseline_error=float(np.abs(ub - exact).max()),
                           baseline_difference=float(np.abs(u - ub).max()))
            rows.append(row)
    return rows
