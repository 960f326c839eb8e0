"""Observed convergence orders and the rate tables of the pipeline.

A rate table has one row per (series, level): the refinement variable, the error,
the observed order between this level and the previous one, and per series the
least-squares order over all levels, the order the thesis predicts and pass/fail
against a stated window.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd


def observed_orders(x, err) -> np.ndarray:
    """Orders log(e_i/e_{i+1}) / log(x_i/x_{i+1}) between successive levels (length n-1)."""
    x, err = np.asarray(x, float), np.asarray(err, float)
    return np.log(err[:-1] / err[1:]) / np.log(x[:-1] / x[1:])


def lsq_order(x, err) -> float:
    """Least-squares slope of log(err) against log(x) over all levels."""
    x, err = np.asarray(x, float), np.asarray(err, float)
    return float(np.polyfit(np.log(x), np.log(err), 1)[0])


def series_rows(series: dict, x, err, expected: float, window: tuple[float, float],
                x_name: str) -> list[dict]:
    """Rows of one series of a rate table. ``window`` bounds the least-squares order."""
    x, err = np.asarray(x, float), np.asarray(err, float)
    order = np.concatenate([[np.nan], observed_orders(x, err)])
    fit = lsq_order(x, err)
    ok = bool(window[0] <= fit <= window[1])
    return [{**series, "level": i, "x_name": x_name, "x": x[i], "error": err[i],
             "observed_order": order[i], "lsq_order": fit, "expected_order": expected,
             "window_low": window[0], "window_high": window[1], "pass": ok}
            for i in range(len(x))]


def write_table(df: pd.DataFrame, csv_path, md_path=None, title: str = "") -> None:
    """Write a rate table as CSV and (optionally) as a Markdown copy."""
    csv_path = Path(csv_path)
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(csv_path, index=False, float_format="%.6g")
    if md_path is not None:
        Path(md_path).write_text(to_markdown(df, title))


def to_markdown(df: pd.DataFrame, title: str = "") -> str:
    """A plain Markdown table (no extra dependency)."""
    def fmt(v, col):
        if isinstance(v, (bool, np.bool_)):
            return ("pass" if v else "FAIL") if col == "pass" else ("yes" if v else "no")
        if isinstance(v, (float, np.floating)):
            return "" if np.isnan(v) else f"{v:.4g}"
        return str(v)

    cols = list(df.columns)
    lines = [f"# {title}", ""] if title else []
    lines += ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(fmt(v, c) for v, c in zip(row, cols)) + " |"
              for row in df.itertuples(index=False)]
    return "\n".join(lines) + "\n"
