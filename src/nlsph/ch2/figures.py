"""Figures 2.1-2.5 from the chapter-2 result files (no numerics here)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from nlsph.analysis.plotting import caption, reference_slope
from .labels import EQUATIONS, PATH_LABELS

MARKERS = {1: "o", 2: "s"}


def _fixed(ds, model, title):
    fig, ax = plt.subplots()
    for s in ds.scheme.values:
        e = ds.error.sel(scheme=s).values
        ax.loglog(ds.h, e, marker=MARKERS[int(s)], label=f"Scheme {int(s)} {EQUATIONS[(model, int(s))]}")
    reference_slope(ax, ds.h.values, ds.error.sel(scheme=ds.scheme.values[0]).values, 1.0)
    delta = float(ds.delta) if ds.delta.ndim == 0 else float(ds.delta.values.ravel()[0])
    dname = r"\delta" if model == "I" else r"\bar\delta"
    ax.set(xlabel="$h$", ylabel=r"$\max_j |U_j^N - u(x_j(T),T)|$",
           title=f"{title}: fixed horizon ${dname} = {delta:g}$, error against the nonlocal solution")
    ax.legend()
    return fig


def _ac(ds, title, models, bar):
    """One panel per AC path; a line per (model, scheme); x = max(h, delta)."""
    fig, axes = plt.subplots(1, ds.sizes["path"], figsize=(4.0 * ds.sizes["path"], 3.8), squeeze=False)
    d = r"\bar\delta" if bar else r"\delta"
    for ax, p in zip(axes[0], ds.path.values):
        x = np.maximum(ds.h.values, ds.delta.sel(path=p).values)
        for m in models:
            err = ds.error.sel(model=m) if "model" in ds.dims else ds.error
            for s in ds.scheme.values:
                tag = f"m{1 if m == 'I' else 2} scheme" if len(models) > 1 else "Scheme"
                ax.loglog(x, err.sel(path=p, scheme=s).values, ls="-" if m == "I" else "--",
                          marker=MARKERS[int(s)], label=f"{tag} {int(s)} {EQUATIONS[(m, int(s))]}")
        ref = ds.error.sel(model=models[-1]) if "model" in ds.dims else ds.error
        reference_slope(ax, x, ref.sel(path=p, scheme=ds.scheme.values[0]).values, 1.0)
        ax.set(xlabel=rf"$\max(h, {d})$", title=PATH_LABELS[str(p)].replace(r"\delta", d))
        ax.legend()
    axes[0, 0].set_ylabel("$L^\\infty$ error against the local solution")
    fig.suptitle(title)
    return fig


# figure -> (builder, its arguments, caption saying what the thesis figure shows)
_SPECS = {
    "fig2_1": (_fixed, ("I", "Fig. 2.1 (Model I)"),
               "Thesis Fig. 2.1: Model I schemes (2.10), (2.12) with the singular kernel 1/(delta z), "
               "delta = 0.2 fixed, dt = h/4; expected first order in h (Theorems 2, 3)."),
    "fig2_2": (_ac, ("Fig. 2.2: Model I (singular kernel), asymptotic compatibility", ["I"], False),
               "Thesis Fig. 2.2: error against the local solution along delta = 4h, sqrt(h), h^2; each "
               "panel has its own horizontal scale max(h, delta); expected first order (Theorems 2, 3)."),
    "fig2_3": (_fixed, ("II", "Fig. 2.3 (Model II)"),
               "Thesis Fig. 2.3: Model II schemes (2.21), (2.23), cubic B-spline kernel with support "
               "delta_bar = 0.2, dt = h/8; expected first order in h (Theorems 5, 6)."),
    "fig2_4": (_ac, ("Fig. 2.4: Model II (B-spline kernel), asymptotic compatibility", ["II"], True),
               "Thesis Fig. 2.4: error against the local solution along delta_bar = 4h, sqrt(h), h^2; "
               "expected first order in max(h, delta_bar) (Theorems 5, 6)."),
    "fig2_5": (_ac, ("Fig. 2.5: Model I (m1, one-sided B-spline) vs Model II (m2), $\\Delta t = h/8$",
                     ["I", "II"], True),
               "Thesis Fig. 2.5: the thesis finds Model II more accurate except for delta = sqrt(h) "
               "with the fully nonlocal schemes; see results/tables/model_comparison_accuracy.md."),
}


def _figure(name, ds):
    builder, args, text = _SPECS[name]
    fig = builder(ds, *args)
    caption(fig, text)
    return fig


def fig2_1(ds):
    """Figure 2.1: Model I, singular kernel, delta = 0.2, first order in h."""
    return _figure("fig2_1", ds)


def fig2_2(ds):
    """Figure 2.2: Model I, AC paths delta = 4h, sqrt(h), h^2; order 1 in max(h, delta)."""
    return _figure("fig2_2", ds)


def fig2_3(ds):
    """Figure 2.3: Model II, B-spline kernel, delta_bar = 0.2."""
    return _figure("fig2_3", ds)


def fig2_4(ds):
    """Figure 2.4: Model II, AC paths in delta_bar."""
    return _figure("fig2_4", ds)


def fig2_5(ds):
    """Figure 2.5: Model I (one-sided B-spline) against Model II, per AC path; m1/m2 as in the thesis."""
    return _figure("fig2_5", ds)
