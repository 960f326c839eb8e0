"""A generic guard for every experiment's Dataset: no NaN or inf may pass unrecorded.

:func:`check_finite` counts the non-finite entries of each numeric data variable
and records them in the Dataset (per-variable attribute ``nonfinite_count`` and the
global attributes ``health_status`` / ``health_nonfinite``), so that a result file
always says whether it holds a blow-up.  It never raises: a blow-up is a result.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr


def nonfinite_counts(ds: xr.Dataset) -> dict[str, int]:
    """Number of NaN or +-inf entries of each numeric (float or complex) data variable."""
    out = {}
    for name, var in ds.data_vars.items():
        if np.issubdtype(var.dtype, np.floating) or np.issubdtype(var.dtype, np.complexfloating):
            out[str(name)] = int(np.count_nonzero(~np.isfinite(var.values)))
    return out


def check_finite(ds: xr.Dataset, allowed: tuple[str, ...] = ()) -> xr.Dataset:
    """Record per-variable non-finite counts and a status attribute; return ``ds``.

    Parameters
    ----------
    ds : xarray.Dataset
        An experiment's result (modified in place and returned).
    allowed : tuple of str
        Variables where NaN is a documented placeholder (e.g. an observed order at
        the first level); they are counted but do not make the status "nonfinite".

    Returns
    -------
    xarray.Dataset
        ``ds`` with ``attrs["health_status"]`` = ``"ok"`` or ``"nonfinite: a (3), b (1)"``,
        ``attrs["health_nonfinite"]`` = JSON {variable: count} of the nonzero counts,
        and ``nonfinite_count`` on each numeric variable.

    Example
    -------
    >>> ds = check_finite(xr.Dataset({"e": ("n", [1.0, np.nan])}))
    >>> ds.attrs["health_status"]
    'nonfinite: e (1)'
    """
    counts = nonfinite_counts(ds)
    for name, c in counts.items():
        ds[name].attrs["nonfinite_count"] = c
    bad = {k: c for k, c in counts.items() if c and k not in allowed}
    ds.attrs["health_nonfinite"] = json.dumps({k: c for k, c in counts.items() if c})
    ds.attrs["health_status"] = ("ok" if not bad else
                                 "nonfinite: " + ", ".join(f"{k} ({c})" for k, c in bad.items()))
    return ds
