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


LAYOUT_STYLE = {"uniform": ("o", "-"), "graded": ("s", "--"), "jittered": ("^", ":")}
PATH_COLOR = {"fixed": "C0", "4h": "C1", "sqrt_h": "C2", "h2": "C3"}
PATH_TEXT = {"fixed": "fixed", "4h": "4h", "sqrt_h": "sqrt(h)", "h2": "h^2"}


def fig_stationary(ds):
    """Theorems 1 and 4: time-extrapolated error against h_bar (fixed) or max(h_bar, delta),
    one panel per (model, path), one line per layout; the plain error at dt faint."""
    paths = list(ds.path.values)
    fig, axes = plt.subplots(ds.sizes["model"], len(paths), figsize=(3.3 * len(paths), 3.0 * ds.sizes["model"]),
                             squeeze=False)
    for i, m in enumerate(ds.model.values):
        for k, p in enumerate(paths):
            ax = axes[i, k]
            for lay in ds.layout.values:
                hbar = ds.h_bar.sel(layout=lay).values
                x = hbar if p == "fixed" else np.maximum(hbar, ds.delta.sel(path=p).values)
                mk, ls = LAYOUT_STYLE.get(str(lay), ("x", "-"))
                sel = {"model": m, "layout": lay, "path": p}
                ax.loglog(x, ds.error_space.sel(sel).values, ls=ls, marker=mk, label=str(lay))
                ax.loglog(x, ds.error.sel(sel).values, ls=ls, marker=mk, color="0.6", lw=0.6, ms=2)
            e = ds.error_space.sel(model=m, layout=ds.layout.values[-1], path=p).values
            reference_slope(ax, x, e, 1.0)
            d = r"\delta" if m == "I" else r"\bar\delta"
            ax.set(xlabel="$\\bar h$" if p == "fixed" else f"$\\max(\\bar h, {d})$",
                   title=f"Model {m} {'(2.5)' if m == 'I' else '(2.18)'}, "
                         + (f"${d} = {float(ds.delta.sel(path=p).values[0]):g}$" if p == "fixed"
                            else f"${d} = {PATH_TEXT[str(p)]}$"))
            if k == 0:
                ax.set_ylabel("$\\max_j |U_j - u(x_j, T)|$")
            if i == 0 and k == 0:
                ax.legend(fontsize=7)
    caption(fig, "Theorems 1 (Model I) and 4 (Model II) on stationary particles, c = cos(2x)/3: the "
                 "Richardson-extrapolated (spatial) error, the plain error at dt = 0.8 x the Lemma 2/6 bound "
                 "in grey; fixed horizon against the nonlocal solution, delta -> 0 against the local one; "
                 "expected order 1.")
    return fig


def fig_truncation(ds):
    """Lemmas 1, 3, 5, 7: sup-norm truncation errors, one panel per quantity, colour = path,
    line style = layout; only the claimed paths (``tables.TRUNCATION_CLAIMS``)."""
    from .tables import TRUNCATION_CLAIMS

    qs = [q for q in TRUNCATION_CLAIMS if q in ds.quantity.values]
    ncol = 3
    nrow = -(-len(qs) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.0 * ncol, 3.2 * nrow), squeeze=False)
    for ax, q in zip(axes.ravel(), qs):
        paths, xname, order = TRUNCATION_CLAIMS[q]
        for p in paths:
            if p not in ds.path.values:
                continue
            for lay in ds.layout.values:
                hbar = ds.h_bar.sel(layout=lay).values
                x = hbar if xname == "h_bar" else np.maximum(hbar, ds.delta.sel(path=p).values)
                mk, ls = LAYOUT_STYLE.get(str(lay), ("x", "-"))
                ax.loglog(x, ds.error.sel(quantity=q, layout=lay, path=p).values, ls=ls, marker=mk, ms=3,
                          color=PATH_COLOR.get(p, "k"),
                          label=f"{PATH_TEXT[p]}, {lay}" if q == qs[0] else None)
        reference_slope(ax, x, ds.error.sel(quantity=q, layout=ds.layout.values[-1], path=paths[-1]).values,
                        order)
        ax.set(xlabel="$\\bar h$" if xname == "h_bar" else "$\\max(\\bar h, \\delta)$",
               title=str(ds.description.sel(quantity=q).values), ylabel=q.replace("_", " "))
        ax.title.set_fontsize(7)
    for ax in axes.ravel()[len(qs):]:
        ax.set_visible(False)
    axes.ravel()[0].legend(fontsize=5, ncol=2)
    caption(fig, "Lemmas 1, 3 (Model I) and 5, 7 (Model II): the schemes' operators at u = cos x minus the "
                 "operators they approximate, sup over stationary particles (uniform solid, graded dashed, "
                 "jittered dotted); the lemmas state order 1 (upper bounds).")
    return fig
