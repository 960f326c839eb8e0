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


_SUPERSCRIPT = str.maketrans("-0123456789", "\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076\u2077\u2078\u2079")


def power_of_ten(v, _pos=None) -> str:
    """A log-axis tick label in plain text: 10⁻³, 1, 10, 2×10⁻³ (Unicode superscripts).

    Matplotlib's default labels are mathtext (``$\\mathdefault{10^{-3}}$``), whose
    parsing was 10-20 % of every figure's drawing time; these look the same.
    """
    if not np.isfinite(v) or v <= 0:
        return ""
    e = int(np.floor(np.log10(v) + 1e-9))
    m = v / 10.0**e
    power = {0: "1", 1: "10"}.get(e, "10" + str(e).translate(_SUPERSCRIPT))
    if abs(m - 1.0) < 1e-9:
        return power
    return f"{m:.3g}" if e == 0 else f"{m:.3g}\u00d7{power}"


def tidy_log_axes(fig) -> None:
    """Log-axis ticks: decade labels in plain text (:func:`power_of_ten`), and minor
    ticks none when the axis spans more than three decades (the decade grid is enough
    there, and the minor ticks and their grid lines were most of a figure's drawing
    time: 5.0 s -> 2.0 s for fig4_particles_2d); unlabelled from about one decade to
    three; below that labelled at mantissas 2 and 5 only (compact, no collisions)."""
    from matplotlib.ticker import FuncFormatter, LogFormatterSciNotation, NullFormatter, NullLocator

    def label(v, _pos):
        m = v / 10 ** np.floor(np.log10(v) + 1e-9)
        return f"{v:.0e}".replace("e-0", "e-").replace("e+0", "e") if round(m) in (2, 5) else ""

    for ax in fig.axes:
        for axis, scale, lim in ((ax.xaxis, ax.get_xscale(), ax.get_xlim()),
                                 (ax.yaxis, ax.get_yscale(), ax.get_ylim())):
            if scale != "log":
                continue
            if type(axis.get_major_formatter()) is LogFormatterSciNotation:   # the default, base 10
                axis.set_major_formatter(FuncFormatter(power_of_ten))
            lo, hi = sorted(lim)
            if lo > 0 and np.log10(hi / lo) > 3.0:
                axis.set_minor_locator(NullLocator())
            elif lo > 0 and np.log10(hi / lo) > 1.6:
                axis.set_minor_formatter(NullFormatter())
            else:
                axis.set_minor_formatter(FuncFormatter(label))
                axis.set_tick_params(which="minor", labelsize=7)


def save(fig, pdf_path, png_path=None) -> None:
    """Save a figure as PNG (if asked) and PDF, then close it.

    The layout engine (constrained layout) runs once, on the first save; the second
    save keeps those axes positions (``set_layout_engine("none")``) instead of solving
    the layout again with the other backend's text metrics. The two layouts differed
    by at most 1.9 pt over all figures, and the layout was a quarter of the drawing
    time. The PDF's bounding box is still fitted to its own drawing
    (``savefig.bbox: tight``).

    No creation date or other run-dependent metadata is written, so a rerun that
    changes no number leaves the files byte-identical.  Each file is written to a
    temporary name and renamed, so a killed job leaves no truncated figure.
    """
    from .io import atomic_write

    tidy_log_axes(fig)
    targets = [] if png_path is None else [(Path(png_path), "png", {"dpi": 150, "metadata": {"Software": None}})]
    targets.append((Path(pdf_path), "pdf", {"metadata": {"CreationDate": None, "ModDate": None}}))
    for k, (path, fmt, kw) in enumerate(targets):
        if k and fig.get_layout_engine() is not None:
            fig.set_layout_engine("none")
        with atomic_write(path) as tmp:
            fig.savefig(tmp, format=fmt, **kw)
    plt.close(fig)
