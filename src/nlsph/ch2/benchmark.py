"""Chapter-2 speed summary from the result files (no recomputation)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from nlsph.pipeline.io import open_result, wall_time


def benchmark_table(paths, out_csv) -> pd.DataFrame:
    """One row per run: experiment, model, path, scheme, N, steps, interactions,
    run time and ns per interaction; plus the experiment's total wall time and
    whether the row was reused from another experiment's file (not recomputed)."""
    rows = []
    for p in paths:
        ds = open_result(p)
        if "interactions" not in ds:          # stress results carry no timing per run
            continue
        name = ds.attrs["experiment"]
        df = ds[["run_time", "interactions", "ns_per_interaction"]].to_dataframe().reset_index()
        df["n_steps"] = df["N"].map(dict(zip(ds.N.values, ds.n_steps.values))) \
            if "n_steps" in ds else None
        df.insert(0, "experiment", name)
        if "model" not in df:                  # one-model experiments (model1_*, model2_*): from the config
            df["model"] = json.loads(ds.attrs.get("config_json", "{}")).get("model")
        # Model II of the comparison is read from model2_ac, not recomputed
        df["reused"] = (df["model"] == "II") & ds.attrs.get("model_II_from", "").startswith(
            "reused") if "model" in df else False
        df["experiment_wall_time_s"] = wall_time(p)        # results/benchmarks/<experiment>.json
        rows.append(df)
    out = pd.concat(rows, ignore_index=True)
    Path(out_csv).parent.mkdir(parents=True, exist_ok=True)
    out.to_csv(out_csv, index=False, float_format="%.6g")
    return out
