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


def stationary_table(ds: xr.Dataset) -> pd.DataFrame:
    """Theorems 1 and 4 on stationary particles: orders of the time-extrapolated error
    ``error_space`` against h_bar (fixed horizon) or max(h_bar, delta) (paths); order 1
    expected on every path (see ``experiments/stationary.py``), window ORDER_WINDOW.
    Per level also the plain error at dt and the time-stepping share of it."""
    rows = []
    for m in ds.model.values:
        for lay in ds.layout.values:
            hbar = ds.h_bar.sel(layout=lay).values
            for p in ds.path.values:
                sel = {"model": m, "layout": lay, "path": p}
                e = ds.error_space.sel(sel).values
                if p == "fixed":
                    x, xname = hbar, "h_bar"
                else:
                    x, xname = np.maximum(hbar, ds.delta.sel(path=p).values), "max(h_bar, delta)"
                series = {"model": str(m), "layout": str(lay), "path": str(p)}
                for r in series_rows(series, x, e, 1.0, ORDER_WINDOW, xname):
                    k = r["level"]
                    r.update(N=int(ds.N.values[k]), error_dt=float(ds.error.sel(sel).values[k]),
                             time_share=float(ds.time_error.sel(sel).values[k] / ds.error.sel(sel).values[k]))
                    rows.append(r)
    return pd.DataFrame(rows)


# quantity -> (paths with a rate claim, refinement variable, stated order) of Lemmas 1, 3, 5, 7.
# Lemma 1 is uniform in delta (every path, against h_bar); Lemmas 3 and 7 are claims as
# delta -> 0 (on the fixed horizon the error tends to the O(delta) gap between the nonlocal
# and the local operator); Lemma 5's bound O(h_bar) + O(h_bar^2/delta) (A) and
# O(h_bar) + O(h_bar^3/delta^2) (D) is O(h_bar) on the fixed horizon, delta = 4h and sqrt(h),
# and does not vanish on delta = h^2.
TRUNCATION_CLAIMS = {
    "lemma1": (("fixed", "4h", "sqrt_h", "h2"), "h_bar", 1.0),
    "lemma3": (("4h", "sqrt_h", "h2"), "max(h_bar, delta)", 1.0),
    "lemma5_A": (("fixed", "4h", "sqrt_h"), "h_bar", 1.0),
    "lemma5_D": (("fixed", "4h", "sqrt_h"), "h_bar", 1.0),
    "lemma7_A": (("4h", "sqrt_h", "h2"), "max(h_bar, delta)", 1.0),
    "lemma7_V": (("4h", "sqrt_h", "h2"), "max(h_bar, delta)", 1.0),
}
BOUND_TOLERANCE = 0.2      # a bound O(x^p) holds when the fitted order is at least p - 0.2


def bound_rows(series: dict, x, err, order: float, x_name: str) -> list[dict]:
    """Rate rows of a claim that is an upper bound O(x^order) (a lemma's consistency estimate).

    Passes when every error is finite and positive, the errors decrease from level to
    level, the least-squares order is at least ``order - BOUND_TOLERANCE`` and so is
    the observed order between the two finest levels (no late slow-down).  A faster
    order passes (the bound is not sharp there: e.g. Model II on the uniform layout,
    where the symmetric sums cancel the O(h) term) and says so in ``reason``; the
    window is [order - 0.2, inf)."""
    lo = order - BOUND_TOLERANCE
    rows = series_rows(series, x, err, order, (lo, np.inf), x_name)
    x, err = np.asarray(x, float), np.asarray(err, float)
    fit = rows[0]["lsq_order"]
    last = rows[-1]["observed_order"]
    if not (np.all(np.isfinite(err)) and np.all(err > 0)):
        ok, reason = False, "non-finite or zero error"
    elif np.any(err[1:] >= err[:-1]):
        ok, reason = False, f"error not decreasing from level {int(np.flatnonzero(err[1:] >= err[:-1])[0])}"
    elif fit < lo:
        ok, reason = False, f"least-squares order {fit:.4g} below {lo:g}"
    elif last < lo:
        ok, reason = False, f"finest observed order {last:.4g} below {lo:g}"
    else:
        ok = True
        reason = f"faster than the stated bound (order {fit:.3g} > {order:g})" if fit > order + BOUND_TOLERANCE else ""
    for r in rows:
        r["pass"], r["reason"] = ok, reason
    return rows


def truncation_table(ds: xr.Dataset) -> pd.DataFrame:
    """Lemmas 1, 3, 5, 7: orders of the truncation errors on the claimed paths (TRUNCATION_CLAIMS)."""
    rows = []
    for q, (paths, xname, order) in TRUNCATION_CLAIMS.items():
        for lay in ds.layout.values:
            hbar = ds.h_bar.sel(layout=lay).values
            for p in paths:
                if p not in ds.path.values:
                    continue
                x = hbar if xname == "h_bar" else np.maximum(hbar, ds.delta.sel(path=p).values)
                e = ds.error.sel(quantity=q, layout=lay, path=p).values
                for r in bound_rows({"quantity": q, "layout": str(lay), "path": p}, x, e, order, xname):
                    r["N"] = int(ds.N.values[r["level"]])
                    rows.append(r)
    return pd.DataFrame(rows)
