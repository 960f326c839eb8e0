"""Tables of §4.2.1: the bracket against the printed values, and orders of the 2D solves."""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from nlsph.analysis.rates import series_rows

from .experiments import EXPECTED_ORDER

# L2(Ω): the thesis states no 2D L2 result.  ||e||_2 <= |Ω|^(1/2) ||e||_inf makes the uniform orders
# lower bounds; they are expected as L2 orders where the error is not confined to the layer: proposed
# (Prop. 12, O(delta^2) truncation in the bulk) and the O(1/delta) layer truncations of constant
# extension and the capped ghost, which shift the solution by O(delta) everywhere.  The loss of order
# of Morris in §4.2.1 is an argument at x* in the layer, in the uniform norm: no L2 order (None).
EXPECTED_ORDER_L2 = {"proposed": 2.0, "constant": 1.0, "morris_capped": 1.0,
                     "morris": None, "morris_radial": None}


def table(ds: xr.Dataset):
    """Table of §4.2.1: our value (two methods), the printed value, their difference."""
    return pd.DataFrame({
        "delta": ds.delta.values, "value": ds.value.values, "value_quad": ds.value_quad.values,
        "method_difference": ds.method_difference.values, "paper_value": ds.paper_value.values,
        "relative_difference": ds.relative_difference.values,
        "value_over_delta3": ds.scaled_value.values,
        "relative_difference_over_delta2": ds.relative_difference.values / ds.delta.values**2,
        "morris_truncation": ds.morris_truncation.values,
        "thesis_leading_term": ds.thesis_leading_term.values})


def rate_table(ds: xr.Dataset):
    """Rate table of ||u_delta - u||_inf (``norm`` = "inf", expected: thesis) and of
    ||u_delta - u||_2 (``norm`` = "l2", EXPECTED_ORDER_L2; "as measured" where none) against delta."""
    rows = []
    l2 = "error_l2" in ds
    for m in ds.method.values:
        s = ds.sel({"method": m})
        norms = [("inf", s.error.values, s.discretization_error.values, EXPECTED_ORDER[str(m)])]
        if l2:
            norms.append(("l2", s.error_l2.values, s.discretization_error_l2.values,
                          EXPECTED_ORDER_L2.get(str(m))))
        for norm, err, disc, exp in norms:
            if exp is None:
                r = series_rows({"method": str(m), "norm": norm}, ds.delta.values, err, np.nan,
                                (np.nan, np.nan), "delta")
                for row in r:
                    row.update({"pass": "as measured", "reason": ""})
            else:
                r = series_rows({"method": str(m), "norm": norm}, ds.delta.values, err, exp,
                                (exp - 0.3, exp + 0.3), "delta")
            for k, row in enumerate(r):
                row.update(discretization_error=float(disc[k]),
                           disc_over_error=float(disc[k] / err[k]),
                           r_max=float(s.r_max[k]), theta_max=float(s.theta_max[k]),
                           truncation_layer=float(s.truncation_layer[k]),
                           time_s=float(s.time_s[k]))
                if norm == "l2":
                    row["l2_quadrature"] = float(s.error_l2_quadrature[k])
            rows += r
    return pd.DataFrame(rows)
