"""Work against precision: error against the wall time of the computation, per method.

Every ``work_precision_<block>`` experiment returns a Dataset with dimensions
``(method, level)`` and the variables

``error``              the error the chapter measures (as in its rate tables)
``time_s``             median wall time of the computation over ``repeats`` calls
``time_spread_s``      max - min of those times
``size``               the refinement variable of the level (N, delta, ...)
``baseline_time_s``    the same computation by the baseline a user would write
                       (NaN where it was not run), with ``baseline_spread_s``
``baseline_error``     its error (equal to ``error`` up to rounding/solver tolerance)

Times are taken inside the job around the computation only (no start-up, no JIT:
callers warm up first).  This module turns those Datasets into the tables
``work_precision`` and ``time_to_error``; figures are in
:func:`nlsph.analysis.plotting.work_precision`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:                    # imported where used: the parse imports this module (experiments)
    import pandas as pd
    import xarray as xr

TARGETS = (1e-2, 1e-3, 1e-4)
VARIABLES = {
    "error": ("error of the level, as in the experiment's rate table", "1"),
    "time_s": ("median wall time of the computation", "s"),
    "time_spread_s": ("max - min wall time over the repetitions", "s"),
    "size": ("refinement variable of the level", "1"),
    "baseline_time_s": ("median wall time of the baseline implementation", "s"),
    "baseline_spread_s": ("max - min wall time of the baseline over the repetitions", "s"),
    "baseline_error": ("error of the baseline implementation", "1"),
}


def dataset(rows: list[dict], size_name: str, family: str, baseline: str, repeats: int) -> xr.Dataset:
    """Dataset (method, level) from one row per (method, level) with the keys of VARIABLES."""
    import xarray as xr

    methods = list(dict.fromkeys(r["method"] for r in rows))
    n_level = max(sum(r["method"] == m for r in rows) for m in methods)
    out = {k: np.full((len(methods), n_level), np.nan) for k in VARIABLES}
    seen = dict.fromkeys(methods, 0)
    for r in rows:
        i, j = methods.index(r["method"]), seen[r["method"]]
        seen[r["method"]] += 1
        for k in VARIABLES:
            out[k][i, j] = r.get(k, np.nan)
    ds = xr.Dataset({k: (("method", "level"), v, {"long_name": VARIABLES[k][0], "units": VARIABLES[k][1]})
                     for k, v in out.items()},
                    coords={"method": methods, "level": np.arange(n_level)})
    ds["speedup_over_baseline"] = (("method", "level"), out["baseline_time_s"] / out["time_s"],
                                   {"long_name": "baseline time / time", "units": "1"})
    ds.attrs.update(size_name=size_name, family=family, baseline=baseline, repeats=int(repeats))
    return ds


def time_to_error(error, time, target: float) -> tuple[float, str]:
    """Time needed to reach ``error <= target``, interpolated linearly in log-log between the
    first level that reaches it and the one before; ("nan", "not reached") otherwise."""
    e, t = np.asarray(error, float), np.asarray(time, float)
    ok = np.isfinite(e) & np.isfinite(t) & (e > 0) & (t > 0)
    e, t = e[ok], t[ok]
    hit = np.nonzero(e <= target)[0]
    if not hit.size:
        return np.nan, "not reached"
    k = hit[0]
    if k == 0:
        return float(t[0]), "reached at the coarsest level"
    le, lt = np.log(e[k - 1 : k + 1]), np.log(t[k - 1 : k + 1])
    w = (np.log(target) - le[0]) / (le[1] - le[0])
    return float(np.exp(lt[0] + w * (lt[1] - lt[0]))), "interpolated"


def work_precision_table(*datasets) -> pd.DataFrame:
    """One row per (experiment, method, level): error, time, spread, baseline and ratio."""
    import pandas as pd

    rows = []
    for ds in datasets:
        exp = ds.attrs.get("experiment", "")
        for i, m in enumerate(ds.method.values):
            s = ds.isel(method=i)
            for lv in range(ds.sizes["level"]):
                r = s.isel(level=lv)
                if not np.isfinite(float(r.error)):
                    continue
                rows.append({"experiment": exp, "family": ds.attrs.get("family", ""), "method": str(m),
                             "level": int(lv), "size_name": ds.attrs.get("size_name", ""),
                             "size": float(r["size"]), "error": float(r.error), "time_s": float(r.time_s),
                             "time_spread_s": float(r.time_spread_s),
                             "baseline": ds.attrs.get("baseline", ""),
                             "baseline_time_s": float(r.baseline_time_s),
                             "baseline_spread_s": float(r.baseline_spread_s),
                             "speedup_over_baseline": float(r.speedup_over_baseline)})
    return pd.DataFrame(rows)


def time_to_error_table(*datasets, targets=TARGETS) -> pd.DataFrame:
    """For each (experiment, method) and target error: the time to reach it, and which method
    of the same family is cheapest at that target."""
    import pandas as pd

    rows = []
    for ds in datasets:
        for i, m in enumerate(ds.method.values):
            s = ds.isel(method=i)
            for target in targets:
                t, how = time_to_error(s.error.values, s.time_s.values, target)
                rows.append({"experiment": ds.attrs.get("experiment", ""), "family": ds.attrs.get("family", ""),
                             "method": str(m), "target_error": target, "time_s": t, "how": how})
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    best = (df.dropna(subset=["time_s"]).sort_values("time_s")
            .groupby(["experiment", "target_error"]).first()["method"])
    df["cheapest_in_experiment"] = [best.get((e, tg)) == m for e, tg, m in
                                    zip(df.experiment, df.target_error, df.method)]
    return df
