"""Tables of §4.2.1: the bracket against the printed values, and orders of the 2D solves."""

from __future__ import annotations

import pandas as pd
import xarray as xr

from nlsph.analysis.rates import series_rows

from .experiments import EXPECTED_ORDER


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
    """Rate table of ||u_delta - u||_inf against delta per method (expected: thesis)."""
    rows = []
    for m in ds.method.values:
        s = ds.sel({"method": m})
        exp = EXPECTED_ORDER[str(m)]
        r = series_rows({"method": str(m)}, ds.delta.values, s.error.values, exp,
                        (exp - 0.3, exp + 0.3), "delta")
        for k, row in enumerate(r):
            row.update(discretization_error=float(s.discretization_error[k]),
                       disc_over_error=float(s.discretization_error[k] / s.error[k]),
                       r_max=float(s.r_max[k]), theta_max=float(s.theta_max[k]),
                       truncation_layer=float(s.truncation_layer[k]),
                       time_s=float(s.time_s[k]))
        rows += r
    return pd.DataFrame(rows)
