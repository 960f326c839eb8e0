"""Shared figure helpers: one style file, reference slopes, saving PDF and PNG."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STYLE = Path(__file__).with_name("nlsph.mplstyle")


def use_style() -> None:
    """Apply the project's matplotlib style."""
    plt.style.use(STYLE)


def reference_slope(ax, x, err, order: float, label: str | None = None, **kw):
    """Dotted line C·x^order through the geometric middle of a series."""
    x, err = np.asarray(x, float), np.asarray(err, float)
    i = len(x) // 2
    c = err[i] / x[i] ** order * 0.6
    kw = {"color": "0.4", "ls": ":", "lw": 1.0} | kw
    return ax.loglog(x, c * x**order, label=label or f"slope {order:g}", **kw)


def tidy_log_axes(fig) -> None:
    """Drop minor tick labels on log axes (they collide on short decades)."""
    from matplotlib.ticker import NullFormatter

    for ax in fig.axes:
        if ax.get_xscale() == "log":
            ax.xaxis.set_minor_formatter(NullFormatter())
        if ax.get_yscale() == "log":
            ax.yaxis.set_minor_formatter(NullFormatter())


def save(fig, pdf_path, png_path=None) -> None:
    """Save a figure as PDF (and PNG), then close it."""
    tidy_log_axes(fig)
    pdf_path = Path(pdf_path)
    pdf_path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(pdf_path)
    if png_path is not None:
        fig.savefig(png_path, dpi=150)
    plt.close(fig)
