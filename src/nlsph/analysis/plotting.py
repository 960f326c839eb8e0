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


PNG_DPI = 150
#: rcParams under which ``set_layout_engine(None)`` means no engine at all (not the style's)
_NO_LAYOUT = {"figure.autolayout": False, "figure.constrained_layout.use": False}


def _freeze_ticks(fig) -> None:
    """Fix each axis' ticks as the laid-out figure has them, for the passes that follow.

    Every pass over a figure (the tight box, the PNG, the PDF) asks each axis for its
    ticks several times (``Axis._update_ticks``: once for its own extent and draw, once
    per spine, once per sibling's label alignment), and each time its locator and
    formatter run again.  Once the layout is done, what they depend on (limits, scale,
    the axes' size in points; not the resolution) no longer changes, so the answer is
    computed once here and returned from then on.  Over the 31 figures the saves took
    18.5 s before and 16.7 s after (quick config; 21.3 against 19.6 s for the paper's),
    and all 124 PDF and PNG files of both configs are byte-identical
    (tests/test_figures_tables.py compares with a plain tight ``savefig``).  Axes that
    are not in ``fig.axes`` (insets) keep computing theirs.
    """
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            update = getattr(axis, "_update_ticks", None)
            if update is None:                  # another matplotlib: nothing to freeze
                continue
            ticks = update()
            axis._update_ticks = lambda ticks=ticks: ticks


def save(fig, pdf_path, png_path=None) -> None:
    """Save a figure as PNG (if asked) and PDF, then close it.

    The figure is laid out and measured once, as the PNG save would do it: the layout
    engine (constrained or tight layout) runs at the PNG's resolution, then the tight
    bounding box is taken, padded by ``savefig.pad_inches``.  Both files are then
    written with that box and without a layout engine, so each save is one draw: two
    draws in all, where two ``bbox_inches="tight"`` saves took four draws, two
    tight-box passes and (for the PDF) the layout solved again with the PDF's text
    metrics.  (Running the engine directly, not through a draw without rendering,
    gives the same files and saved 2.7 s over the 31 figures: the draw only repeated
    the tick and text work that the engine and the tight box already do.)  The PNG is
    byte-identical to a plain ``savefig(bbox_inches="tight")``; the PDF's page is the
    PNG's box, which differs from a box fitted to the PDF's own text metrics by at
    most 3 pt over all figures and keeps at least half the pad around the drawing
    (tests/test_figures_tables.py).  Without a PNG the PDF is fitted to its own drawing.

    No creation date or other run-dependent metadata is written, so a rerun that
    changes no number leaves the files byte-identical.  Each file is written to a
    temporary name and renamed, so a killed job leaves no truncated figure.
    """
    from nlsph.pipeline.io import atomic_write

    tidy_log_axes(fig)
    pdf_kw = {"metadata": {"CreationDate": None, "ModDate": None}}
    if png_path is None:
        with atomic_write(Path(pdf_path)) as tmp:
            fig.savefig(tmp, format="pdf", **pdf_kw)
        plt.close(fig)
        return
    dpi0 = fig.dpi
    fig.dpi = PNG_DPI
    try:
        engine = fig.get_layout_engine()
        if engine is not None:
            engine.execute(fig)                            # the layout, with the PNG's metrics
        _freeze_ticks(fig)
        box = fig.get_tightbbox().padded(plt.rcParams["savefig.pad_inches"])
    finally:
        fig.dpi = dpi0
    # savefig restores the engine it found on exit: under _NO_LAYOUT that stays "none at all"
    with matplotlib.rc_context(_NO_LAYOUT):
        fig.set_layout_engine(None)
        with atomic_write(Path(png_path)) as tmp:
            fig.savefig(tmp, format="png", dpi=PNG_DPI, bbox_inches=box, metadata={"Software": None})
        with atomic_write(Path(pdf_path)) as tmp:
            fig.savefig(tmp, format="pdf", bbox_inches=box, **pdf_kw)
    plt.close(fig)


def work_precision(ds):
    """Error against median wall time (with the spread as horizontal bars), one line per method;
    the baseline implementation of the same levels dashed in the same colour."""
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    # past the colour cycle (chapter 2 has 16 methods), the next round of colours gets
    # other markers and line styles, so that no two methods look the same
    markers, styles = ("o", "s", "^", "v"), ("-", ":", "-.", (0, (1, 3)))
    for k, m in enumerate(ds.method.values):
        s = ds.isel(method=k)
        ok = np.isfinite(s.error.values) & np.isfinite(s.time_s.values)
        if not ok.any():
            continue
        c, r = colors[k % len(colors)], (k // len(colors)) % len(markers)
        ax.errorbar(s.time_s.values[ok], s.error.values[ok], xerr=0.5 * s.time_spread_s.values[ok],
                    marker=markers[r], ls=styles[r], ms=3, color=c, label=str(m))
        b = ok & np.isfinite(s.baseline_time_s.values)
        if b.any():
            ax.loglog(s.baseline_time_s.values[b], s.error.values[b], ls="--", marker="x", ms=3, color=c,
                      lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time of the computation [s] (median; bars: spread)")
    ax.set_ylabel("error")
    ax.legend(fontsize=6, ncol=2)
    title = ds.attrs.get("family", "")
    ax.set_title(f"Work-precision: {title}" if title else "Work-precision")
    nb = np.isfinite(ds.baseline_time_s.values).sum(axis=-1)
    where = ("on the same levels" if nb.min() == ds.sizes["level"] else
             f"on {int(nb.max())} of {ds.sizes['level']} levels" if nb.max() else "not run")
    caption(fig, f"x, dashed: baseline ({ds.attrs.get('baseline', 'none')}) {where}, same error; "
                 f"{ds.attrs.get('repeats', '?')} timed repetitions per point")
    return fig
