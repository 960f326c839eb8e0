"""Observed convergence orders and the rate tables of the pipeline.

A rate table has one row per (series, level): the refinement variable, the error,
the observed order between this level and the previous one, and per series the
least-squares order over all levels, the order the thesis predicts and pass/fail
against a stated window.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import pandas as pd


def observed_orders(x, err) -> np.ndarray:
    """Orders log(e_i/e_{i+1}) / log(x_i/x_{i+1}) between successive levels (length n-1)."""
    x, err = np.asarray(x, float), np.asarray(err, float)
    return np.log(err[:-1] / err[1:]) / np.log(x[:-1] / x[1:])


def lsq_order(x, err) -> float:
    """Least-squares slope of log(err) against log(x) over all levels."""
    x, err = np.asarray(x, float), np.asarray(err, float)
    return float(np.polyfit(np.log(x), np.log(err), 1)[0])


def scatter(orders) -> float:
    """Back-and-forth of successive observed orders: sum |p_{i+1} - p_i| - |p_last - p_first|.

    Zero for any monotone sequence (a pre-asymptotic approach to the order is a
    trend, not scatter); twice the total size of the reversals otherwise, e.g.
    1.0, 1.6, 0.9 -> 1.2."""
    p = np.asarray(orders, float)
    if p.size < 3:
        return 0.0
    return float(np.sum(np.abs(np.diff(p))) - abs(p[-1] - p[0]))


def verdict(x, err, expected: float, window: tuple[float, float], status=None) -> tuple[bool, str]:
    """Pass/fail of one series and the reason of a failure ("" on pass).

    A series passes only when every level is a valid run (``status`` "ok" or absent),
    every error is finite and positive, the least-squares order lies in ``window``,
    the error decreases from each level to the next when the claim says it must
    (``expected > 0``), the last observed order is at least half the expected order
    (the stall check: observed orders 1.80, 0.44, 0.06 fail even where the fit lands in
    the window), and the successive observed orders do not scatter beyond the
    window's width (:func:`scatter`).  A pre-asymptotic series that approaches its
    order monotonically (1.75, 1.41, 1.15, 1.04, 1.01) passes; errors 0.23, 0.82, 0.06
    (orders -1.8, 3.7) fail however the least-squares fit lands."""
    x, err = np.asarray(x, float), np.asarray(err, float)
    lo, hi = window
    if status is not None:
        bad = [i for i, s in enumerate(status) if str(s) != "ok"]
        if bad:
            return False, f"level {bad[0]}: {status[bad[0]]}"
    if not np.all(np.isfinite(err)):
        i = int(np.flatnonzero(~np.isfinite(err))[0])
        return False, f"non-finite error at level {i}"
    if np.any(err <= 0):
        return False, f"non-positive error at level {int(np.flatnonzero(err <= 0)[0])}"
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return False, "no window stated"
    fit = lsq_order(x, err)
    if expected > 0 and err.size > 1:
        up = np.flatnonzero(err[1:] >= err[:-1])
        if up.size:
            return False, f"error not decreasing from level {int(up[0])} to {int(up[0]) + 1}"
    orders = observed_orders(x, err)
    if expected > 0 and orders.size and orders[-1] < expected / 2:
        return False, (f"errors stall: last observed order {orders[-1]:.3g} < {expected / 2:g} "
                       "(half the expected order)")
    z = scatter(orders)
    if z > hi - lo:
        return False, f"observed orders scatter by {z:.3g} > window width {hi - lo:.3g}"
    if not lo <= fit <= hi:
        return False, f"least-squares order {fit:.4g} outside [{lo:g}, {hi:g}]"
    return True, ""


def series_rows(series: dict, x, err, expected: float, window: tuple[float, float],
                x_name: str, status=None) -> list[dict]:
    """Rows of one series of a rate table; ``pass`` and ``reason`` from :func:`verdict`.

    ``window`` bounds the least-squares order; ``status`` (optional, one per level)
    marks runs that stopped early ("unstable at step k"), which fail the series."""
    x, err = np.asarray(x, float), np.asarray(err, float)
    with np.errstate(all="ignore"):
        order = np.concatenate([[np.nan], observed_orders(x, err)])
        fit = lsq_order(x, err) if np.all(np.isfinite(err) & (err > 0)) else np.nan
    ok, reason = verdict(x, err, expected, window, status)
    return [{**series, "level": i, "x_name": x_name, "x": x[i], "error": err[i],
             "observed_order": order[i], "lsq_order": fit, "expected_order": expected,
             "window_low": window[0], "window_high": window[1], "pass": ok, "reason": reason}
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
        return str(v).replace("|", r"\|")       # a cell's |c - b| must not split the row

    cols = list(df.columns)
    lines = [f"# {title}", ""] if title else []
    lines += ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(fmt(v, c) for v, c in zip(row, cols)) + " |"
              for row in df.itertuples(index=False)]
    return "\n".join(lines) + "\n"
