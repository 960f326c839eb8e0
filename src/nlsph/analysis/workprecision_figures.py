"""Work-precision figures: error against wall time per method, with the baseline dashed."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from nlsph.analysis.plotting import caption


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
