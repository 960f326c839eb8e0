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


def caption(fig, text: str) -> None:
    """A one-line caption under the axes saying what the thesis figure shows."""
    fig.text(0.5, -0.02, text, ha="center", va="top", fontsize=7, wrap=True)


def tidy_log_axes(fig) -> None:
    """Minor ticks on log axes: none when the axis spans more than three decades (the
    decade grid is enough there, and the minor ticks and their grid lines were most of
    a figure's drawing time: 5.0 s -> 2.0 s for fig4_particles_2d); unlabelled from
    about one decade to three; below that labelled at mantissas 2 and 5 only
    (compact, no collisions)."""
    from matplotlib.ticker import FuncFormatter, NullFormatter, NullLocator

    def label(v, _pos):
        m = v / 10 ** np.floor(np.log10(v) + 1e-9)
        return f"{v:.0e}".replace("e-0", "e-").replace("e+0", "e") if round(m) in (2, 5) else ""

    for ax in fig.axes:
        for axis, scale, lim in ((ax.xaxis, ax.get_xscale(), ax.get_xlim()),
                                 (ax.yaxis, ax.get_yscale(), ax.get_ylim())):
            if scale != "log":
                continue
            lo, hi = sorted(lim)
            if lo > 0 and np.log10(hi / lo) > 3.0:
                axis.set_minor_locator(NullLocator())
            elif lo > 0 and np.log10(hi / lo) > 1.6:
                axis.set_minor_formatter(NullFormatter())
            else:
                axis.set_minor_formatter(FuncFormatter(label))
                axis.set_tick_params(which="minor", labelsize=7)


def save(fig, pdf_path, png_path=None) -> None:
    """Save a figure as PDF (and PNG), then close it.

    No creation date or other run-dependent metadata is written, so a rerun that
    changes no number leaves the files byte-identical.  Each file is written to a
    temporary name and renamed, so a killed job leaves no truncated figure.
    """
    from .io import atomic_write

    tidy_log_axes(fig)
    pdf_path = Path(pdf_path)
    targets = [(pdf_path, "pdf", {"metadata": {"CreationDate": None, "ModDate": None}})]
    if png_path is not None:
        targets.append((Path(png_path), "png", {"dpi": 150, "metadata": {"Software": None}}))
    for path, fmt, kw in targets:
        with atomic_write(path) as tmp:
            fig.savefig(tmp, format=fmt, **kw)
    plt.close(fig)
