"""Figures of the particle experiments (Datasets in, Figures out; no numerics)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from nlsph.analysis.plotting import caption, reference_slope

LABELS = {"proposed": "proposed", "proposed_volfrac": "proposed, far-arc fractions",
          "constant": "constant (4.5)", "morris": "Morris", "morris_capped": r"Morris, $\beta\leq1.5$",
          "morris_radial": "Morris, radial distance"}
COLORS = {"proposed": "C0", "proposed_volfrac": "C5", "constant": "C1", "morris": "C2",
          "morris_capped": "C3", "morris_radial": "C4"}
MARKERS = {"proposed": "o", "proposed_volfrac": "P", "constant": "^", "morris": "s",
           "morris_capped": "v", "morris_radial": "D"}


def _grid(ds, title):
    lays, rats = list(ds.layout.values), list(ds.ratio.values)
    fig, axs = plt.subplots(len(lays), len(rats), figsize=(3.0 * len(rats), 2.5 * len(lays)),
                            squeeze=False, sharey=True)
    for a, lay in enumerate(lays):
        for b, r in enumerate(rats):
            ax = axs[a, b]
            for m in ds.method.values:
                s = ds.error.sel({"method": m, "layout": lay, "ratio": r})
                ok = np.isfinite(s.values)
                if ok.sum() == 0:
                    continue
                ax.loglog(s.delta.values[ok], s.values[ok], MARKERS[str(m)] + "-", color=COLORS[str(m)],
                          ms=4, label=LABELS[str(m)])
            s = ds.error.sel({"method": "constant", "layout": lay, "ratio": r})
            ok = np.isfinite(s.values)
            if ok.sum() >= 2:
                d = s.delta.values[ok]
                reference_slope(ax, d, s.values[ok], 1, color="0.4")
                reference_slope(ax, d, 0.2 * s.values[ok], 2, color="0.4", ls="--")
            ax.set_title(("δ/h = " + str(r) if r != "h=delta^2" else "h = δ²") + f", {lay}", fontsize=8)
            if a == len(lays) - 1:
                ax.set_xlabel(r"$\delta$")
            if b == 0:
                ax.set_ylabel(r"$\max_i |u_i - u(x_i)|$")
    axs[0, 0].legend(fontsize=6)
    caption(fig, title)
    return fig


def fig4_particles_1d(ds):
    """Error against delta per method; rows: layouts, columns: delta/h = 2, 4, 8 and h = delta^2."""
    return _grid(ds, "1D particle schemes, max over seeds; reference slopes 1 (dotted) and 2 (dashed). Continuum "
                     "orders: proposed 2, Morris 2, capped Morris 1, constant 1")


def fig4_particles_2d(ds):
    """The same for the §4.2.1 hole."""
    return _grid(ds, "2D particle schemes around the hole (§4.2.1), max over seeds; reference slopes 1 (dotted) and 2 (dashed). "
                     "Continuum orders (dirichlet_2d): proposed 2, Morris 2 (thesis: 1), capped 1, constant 1")
