"""Chapter-2 tables: observed orders (Figures 2.1-2.5) and Figure 2.5's accuracy verdict."""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from nlsph.analysis.rates import series_rows

ORDER_WINDOW = (0.8, 1.2)   # least-squares order accepted as "first order"


def rate_table(ds: xr.Dataset) -> pd.DataFrame:
    """Observed and least-squares orders against h (fixed) or max(h, delta) (AC paths)."""
    rows = []
    models = ds.model.values if "model" in ds.dims else [None]
    paths = ds.path.values if "path" in ds.dims else [None]
    for m in models:
        for p in paths:
            for s in ds.scheme.values:
                sel = {k: v for k, v in (("model", m), ("path", p), ("scheme", s)) if v is not None}
                e = ds.error.sel(sel).values
                status = ds.status.sel(sel).values if "status" in ds else None
                if p is None:
                    x, xname = ds.h.values, "h"
                else:
                    d = ds.delta.sel(path=p).values
                    x, xname = np.maximum(ds.h.values, d), "max(h, delta)"
                series = {"model": m, "path": p, "scheme": int(s)}
                series = {k: v for k, v in series.items() if v is not None}
                for r in series_rows(series, x, e, 1.0, ORDER_WINDOW, xname, status):
                    r["N"] = int(ds.N.values[r["level"]])
                    rows.append(r)
    return pd.DataFrame(rows)


def accuracy_table(ds: xr.Dataset) -> pd.DataFrame:
    """Figure 2.5's claim, computed: per path, scheme and N, error of Model I and II and
    whether Model II is the more accurate one."""
    e = ds.error
    df = xr.Dataset({"error_model_I": e.sel(model="I", drop=True),
                     "error_model_II": e.sel(model="II", drop=True)}).to_dataframe().reset_index()
    df["ratio_I_over_II"] = df.error_model_I / df.error_model_II
    df["model_II_more_accurate"] = df.error_model_II < df.error_model_I
    return df
