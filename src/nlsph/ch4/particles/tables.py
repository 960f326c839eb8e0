"""Rate tables of the particle experiments (Datasets in, DataFrames out; no numerics)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from nlsph.analysis.rates import series_rows

EXTRA = ("discretization_share", "condition", "truncation_layer", "truncation_bulk", "asymmetry",
         "iterations", "time_distances", "time_solve")


def rate_table(ds) -> pd.DataFrame:
    """Observed order of max |u_i - u(x_i)| against delta per (method, layout, ratio).

    expected_order is the continuum order of the method (thesis; ``dirichlet_1d`` /
    ``dirichlet_2d``), the window +-0.3 around it: "pass" says the particle scheme keeps it.
    """
    rows = []
    for m in ds.method.values:
        exp = float(ds.expected_order.sel({"method": m}))
        for lay in ds.layout.values:
            for r in ds.ratio.values:
                s = ds.sel({"method": m, "layout": lay, "ratio": r})
                ok = np.isfinite(s.error.values)
                if ok.sum() < 2:
                    continue
                d = s.delta.values[ok]
                rr = series_rows({"method": str(m), "layout": str(lay), "ratio": str(r)}, d,
                                 s.error.values[ok], exp, (exp - 0.3, exp + 0.3), "delta")
                for k, row in enumerate(rr):
                    for v in EXTRA:
                        if v in ds:
                            row[v] = float(s[v].values[ok][k])
                rows += rr
    return pd.DataFrame(rows)
