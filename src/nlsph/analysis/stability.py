"""Verdicts of the stress experiments: one case table per result, and the combined table.

Every stress experiment stores, besides its own arrays, a ``case`` dimension with
``case_parameter`` (what was varied), ``case_value`` (its value, or the critical
value found), ``verdict`` ("stable" / "unstable at ..."), ``measure`` and
``measure_name`` (what was measured).  :func:`case_variables` builds them (used by
the experiments); :func:`table` and :func:`stability` turn results into rows
(experiment, case, parameter, value, verdict, measure, measure_name).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:                    # imported where used: the parse imports this module (experiments)
    import pandas as pd
    import xarray as xr

# NaN / inf that mean something: padding after a run stopped, "no blow-up up to r_max" (inf)
PLACEHOLDERS = ("max_norm", "ratio_blowup", "dt_over_critical", "measure")   # measure: inf = no blow-up

COORDS = {                   # long names of the stress coordinates (units "1" unless given)
    "case": "stress case", "model": "Model I or II (chapter 2)", "horizon": "horizon: fixed or AC path",
    "N": "number of particles / Fourier modes per direction", "ratio": "dt / dt_bound (Lemmas 2, 6)",
    "step": "time step n", "T": "final time", "amplitude": "perturbation amplitude / h",
    "seed": "random seed", "case_kind": "horizon and source", "mu": "viscosity coefficient mu",
    "scheme": "scheme of the model's subsection", "gradient": "half_disk (3.2) or full_disk (3.1)",
    "kernel": "kernel name", "delta": "horizon delta", "method": "boundary treatment",
    "eps": "distance of the end nodes from the boundary / h",
}
COLUMNS = ["experiment", "case", "parameter", "value", "verdict", "measure", "measure_name"]


def case_variables(cases: list[dict]) -> dict:
    """Data variables on dim ``case`` from dicts with keys case, parameter, value, verdict, measure, measure_name."""
    def col(key, dtype=object):
        return np.array([c[key] for c in cases], dtype=dtype)

    return {
        "case_parameter": ("case", col("parameter").astype(str), {"long_name": "parameter varied", "units": "1"}),
        "case_value": ("case", col("value", float), {"long_name": "its value (or the critical value found)",
                                                     "units": "1"}),
        "verdict": ("case", col("verdict").astype(str), {"long_name": "stable / unstable at ...", "units": "1"}),
        "measure": ("case", col("measure", float), {"long_name": "measured quantity (see measure_name)",
                                                    "units": "1"}),
        "measure_name": ("case", col("measure_name").astype(str), {"long_name": "what measure is", "units": "1"}),
    }


def with_cases(ds: xr.Dataset, cases: list[dict]) -> xr.Dataset:
    """``ds`` with the case variables and a coordinate ``case`` (the case labels)."""
    from nlsph.pipeline.health import check_finite

    out = ds.assign(case_variables(cases))
    out = out.assign_coords(case=("case", np.array([c["case"] for c in cases]).astype(str)))
    for name in out.coords:
        attrs = out[name].attrs
        attrs.setdefault("long_name", COORDS.get(str(name), str(name)))
        attrs.setdefault("units", "1")
    n_unstable = sum(not str(c["verdict"]).startswith("stable") for c in cases)
    out.attrs["verdict_summary"] = f"{len(cases) - n_unstable} of {len(cases)} cases stable"
    return check_finite(out, allowed=PLACEHOLDERS)


def table(ds: xr.Dataset) -> pd.DataFrame:
    """Rows (experiment, case, parameter, value, verdict, measure, measure_name) of one stress result."""
    import pandas as pd

    name = ds.attrs.get("experiment", ds.attrs.get("stress_experiment", ""))
    df = pd.DataFrame({"experiment": name, "case": ds.case.values.astype(str),
                       "parameter": ds.case_parameter.values.astype(str),
                       "value": ds.case_value.values, "verdict": ds.verdict.values.astype(str),
                       "measure": ds.measure.values, "measure_name": ds.measure_name.values.astype(str)})
    return df[COLUMNS]


def stability(*datasets: xr.Dataset) -> pd.DataFrame:
    """All stress verdicts in one table (``results/tables/stability.csv``)."""
    import pandas as pd

    return pd.concat([table(ds) for ds in datasets], ignore_index=True)
