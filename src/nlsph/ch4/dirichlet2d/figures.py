"""Figures of §4.2.1 (datasets in, matplotlib figures out; no numerics)."""

from __future__ import annotations

import matplotlib.pyplot as plt
from matplotlib.ticker import NullFormatter
import numpy as np

from nlsph.analysis.plotting import caption, reference_slope

LABELS = {"proposed": "proposed (4.10)", "morris": "Morris (4.6)", "constant": "constant (4.5)",
          "morris_capped": "Morris, capped", "morris_radial": "Morris, radial distance"}
MARKERS = {"proposed": "o", "morris": "s", "constant": "^", "morris_capped": "v", "morris_radial": "D"}


def fig4_2d_table(ds):
    """The §4.2.1 bracket against delta (slope 3) and the relative gap to the printed values."""
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(11.5, 3.4))
    d = ds.delta.values
    a.loglog(d, ds.value, "o-", label="ours: eps |B ∩ U|")
    a.loglog(d, ds.paper_value, "x", ms=8, label="printed (§4.2.1)")
    reference_slope(a, d, ds.value.values, 3)
    a.set_xlabel(r"$\delta$")
    a.set_ylabel("bracket")
    a.legend()
    rel = np.abs(ds.relative_difference.values)
    b.loglog(d, rel, "o-", label="|printed - ours| / ours")
    b.loglog(d, np.maximum(ds.method_difference.values, 1e-17), "s--", label="|quad - closed| / closed")
    reference_slope(b, d, rel, 2)
    b.set_xlabel(r"$\delta$")
    b.legend()
    c.loglog(d, np.abs(ds.thesis_leading_term), "x-", label=r"thesis: $w\,\partial_1 u\,\times$ bracket")
    c.loglog(d, np.abs(ds.morris_truncation), "o-", label="Morris truncation at x* (exact)")
    reference_slope(c, d, np.abs(ds.thesis_leading_term.values), -1)
    c.set_xlabel(r"$\delta$")
    c.legend(fontsize=8)
    for ax in (a, b, c):
        ax.xaxis.set_minor_formatter(NullFormatter())
    caption(fig, "§4.2.1 bracket at x* = (1 + δ/3, 0): ours = ε|B_δ(x*) ∩ U| scales as δ³; "
                 "the printed values exceed it by ≈ 0.35 δ² (relative); right: the Morris truncation "
                 "error at x* stays O(1), not O(1/δ)")
    return fig


def fig4_2d_error(ds):
    """max |u_delta - u| against delta per method, with the discretization-error estimate."""
    fig, ax = plt.subplots(figsize=(5, 4))
    d = ds.delta.values
    for m in ds.method.values:
        s = ds.sel({"method": m})
        line, = ax.loglog(d, s.error, MARKERS.get(str(m), "o") + "-", label=LABELS.get(str(m), str(m)))
        ax.loglog(d, s.discretization_error, MARKERS.get(str(m), "o") + ":", color=line.get_color(),
                  mfc="none", alpha=0.7)
    e = ds.error.values
    reference_slope(ax, d, e.max(axis=0), 1, label="slope 1")
    reference_slope(ax, d, e.min(axis=0), 2, label="slope 2", ls="--")
    ax.set_xlabel(r"$\delta$")
    ax.set_ylabel(r"$\|u_\delta - u\|_\infty$ (dotted: $|u_h - u_{h/2}|$)")
    ax.legend(fontsize=8)
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xticks(d, [f"{v:g}" for v in d])
    caption(fig, "§4.2.1 solves, h = δ/(2 h_ratio): proposed (4.10) and Morris order 2 (radial "
                 "distance too), capped Morris and constant order 1 (thesis: 2, 1, 1)")
    return fig


def fig4_2d_maps(ds):
    """Error fields u_delta - u near the hole for each method (one delta)."""
    meths = list(ds.method.values)
    fig, axs = plt.subplots(1, len(meths), figsize=(3.6 * len(meths), 3.4), squeeze=False)
    x = ds.map_x1.values
    th = np.linspace(0, 2 * np.pi, 400)
    for ax, m in zip(axs[0], meths):
        e = ds.error_map.sel({"method": m}).values.T
        v = np.nanmax(np.abs(e))
        im = ax.pcolormesh(x, ds.map_x2.values, e, cmap="RdBu_r", vmin=-v, vmax=v, shading="nearest",
                           rasterized=True)   # 5.7 MB and 11 s of vector quads otherwise
        ax.plot(np.cos(th), np.sin(th), "k", lw=0.6)
        s = ds.sel({"method": m, "delta": ds.attrs["map_delta"]})
        ax.plot(float(s.x1_max), float(s.x2_max), "k+", ms=9)
        ax.set_aspect("equal")
        ax.set_title(f"{LABELS.get(str(m), m)}, δ={ds.attrs['map_delta']:g}", fontsize=9)
        fig.colorbar(im, ax=ax, shrink=0.8)
    caption(fig, "u_δ,h − u near the hole (h = δ/h_ratio); + marks the maximum of |u_δ − u| "
                 "on the reported grid")
    return fig
