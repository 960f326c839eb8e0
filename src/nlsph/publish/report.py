"""What the HTML report shows of a table or figure: verdict summaries and table pages.

``snakemake --report`` embeds HTML files and images; a table job therefore writes an
HTML copy of its table beside the CSV (with a one-paragraph summary of the fitted
orders on top), and every caption ends with the same summary: the expected order,
the observed least-squares orders and the verdicts, read from the rate table.
"""

from __future__ import annotations

import html
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:                    # imported where used: the Snakefile imports this module
    import pandas as pd


def series_summary(df: pd.DataFrame) -> str:
    """One sentence: expected order(s), observed least-squares orders, verdicts."""
    import pandas as pd

    if df is None or df.empty or "lsq_order" not in df:
        if df is not None and "pass" in df:
            ok = df["pass"].astype(str).str.lower().isin(["true", "pass"])
            return f"{int(ok.sum())} of {len(df)} checks pass."
        return ""
    # a series is the run of rows from one level 0 to the next
    series_id = (df["level"] == 0).cumsum() if "level" in df else pd.Series(0, index=df.index)
    per = df.groupby(series_id).first()
    exp = sorted({float(e) for e in np.round(per["expected_order"].astype(float), 2) if np.isfinite(e)})
    lsq = per["lsq_order"].astype(float)
    word = per["pass"].astype(str).str.lower().map(
        {"true": "pass", "pass": "pass", "false": "outside the window"}).fillna(per["pass"].astype(str))
    counts = word.value_counts()
    if counts.get("pass", 0) == len(per):
        verdict = "all pass"
    else:
        verdict = ", ".join(f"{n} {w}" for w, n in counts.items())
    return (f"{len(per)} fitted series; expected order {', '.join(f'{e:g}' for e in exp) or 'none stated'}; "
            f"observed least-squares orders {lsq.min():.2f} to {lsq.max():.2f}; against the table's "
            f"expected order: {verdict} (what this means for each thesis claim: results/claims.md).")


def claims_summary(csv_paths) -> str:
    """The ledger claims tested by these tables, with their outcomes: one sentence read
    from ``claims.csv`` beside the ``tables/`` folder of the first path ('' when absent)."""
    import pandas as pd

    paths = [Path(p) for p in csv_paths]
    if not paths:
        return ""
    try:
        df = pd.read_csv(paths[0].parents[1] / "claims.csv", keep_default_na=False)
    except (OSError, ValueError):
        return ""
    names = {p.stem for p in paths}
    hit = df[df["tested_by"].map(lambda t: bool(names & set(str(t).split())))]
    if hit.empty:
        return ""
    return "Claims tested here: " + "; ".join(f"{r.id}: {r.outcome}" for r in hit.itertuples()) + "."


def table_summary(csv_path) -> str:
    """``series_summary`` of a table file, or '' when it does not exist (yet)."""
    import pandas as pd

    try:
        return series_summary(pd.read_csv(csv_path))
    except (OSError, ValueError, KeyError, TypeError):
        return ""


def write_html(df: pd.DataFrame, path, title: str = "") -> None:
    """The table as an HTML page for the report: title, summary, then the rows."""
    body = df.to_html(index=False, float_format=lambda v: f"{v:.4g}", na_rep="", border=0,
                      classes="nlsph-table")
    page = (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
            "<style>body{font-family:sans-serif;font-size:13px;margin:1em}"
            "table{border-collapse:collapse}td,th{padding:2px 8px;border-bottom:1px solid #ddd;"
            "text-align:right;white-space:nowrap}th{background:#f4f4f4}</style></head><body>"
            f"<h3>{html.escape(title)}</h3><p>{html.escape(series_summary(df))}</p>{body}</body></html>\n")
    Path(path).write_text(page)


def rst_text(text: str) -> str:
    """Plain text made safe for a reStructuredText caption."""
    for ch in ("\\", "*", "`", "|", "_"):
        text = text.replace(ch, "\\" + ch)
    return text
