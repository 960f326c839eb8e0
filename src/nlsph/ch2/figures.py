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


# --- stress tests (beyond the thesis): one figure per stress experiment
STRESS_LS = {"I": "-", "II": "--"}
STRESS_MARK = ["o", "s", "^", "v", "D", "x"]


def stress_cfl(ds):
    """Left: critical dt/dt_bound against N (step matrix, positivity, blow-up within T).
    Right: max|U^n| against steps at the doubling ratios (finest N, delta = h^2 and fixed)."""
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    ax = axes[0]
    for m in ds.model.values:
        for k, hz in enumerate(ds.horizon.values):
            ax.loglog(ds.N, ds.ratio_linear.sel(model=m, horizon=hz), STRESS_LS[m], marker=STRESS_MARK[k],
                      label=f"Model {m}, {hz}")
            ax.loglog(ds.N, ds.ratio_positivity.sel(model=m, horizon=hz), STRESS_LS[m], marker=STRESS_MARK[k],
                      alpha=0.35, lw=0.8)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set(xlabel="N", ylabel=r"critical $\Delta t / \Delta t_{\rm bound}$",
           title="step matrix (solid marks); positivity of diagonal (faint)")
    ax.legend(fontsize=6, ncol=2)
    for ax, hz in zip(axes[1:], [ds.horizon.values[-1], ds.horizon.values[0]]):
        for m in ds.model.values:
            for j, r in enumerate(ds.ratio.values):
                y = ds.max_norm.sel(model=m, horizon=hz, ratio=r).values
                ok = np.isfinite(y)
                if ok.sum() < 2 or j % 2:
                    continue
                ax.semilogy(np.flatnonzero(ok), y[ok], STRESS_LS[m], lw=1,
                            color=plt.cm.viridis(j / max(1, ds.sizes["ratio"] - 1)),
                            label=f"{m}: {r:g}" if m == ds.model.values[0] or j == 0 else None)
        ax.axhline(10.0, color="r", lw=0.6, ls=":")
        ax.set(xlabel="step n", ylabel=r"$\max_j |U_j^n|$",
               title=f"{hz}, N = {int(ds.N[-1])}: ratios (I solid, II dashed)")
        ax.legend(fontsize=6, ncol=2)
    return fig


def stress_long_time(ds):
    """Error at T against T for each (model, horizon), with the Lemma 2/6 bound (1 + dt||c'||)^n e(1)."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for m in ds.model.values:
        for k, hz in enumerate(ds.horizon.values):
            e = ds.error.sel(model=m, horizon=hz)
            ok = ds.unstable_step.sel(model=m, horizon=hz).values < 0
            axes[0].semilogy(ds["T"][ok], e[ok], STRESS_LS[m], marker=STRESS_MARK[k], label=f"Model {m}, {hz}")
            b = ds.growth_bound.sel(model=m, horizon=hz)
            axes[0].semilogy(ds["T"], e[0] * b / b[0], STRESS_LS[m], color="0.6", lw=0.6)
            y = ds.max_norm.sel(model=m, horizon=hz).values
            f = np.isfinite(y)
            axes[1].semilogy(np.flatnonzero(f), y[f], STRESS_LS[m], label=f"Model {m}, {hz}")
    axes[0].set(xlabel="T", ylabel="max error at T (runs without blow-up)",
                title=r"grey: $e(1)\,(1+\Delta t\|c'\|)^n$ (Lemmas 2, 6)")
    axes[1].axhline(10.0, color="r", lw=0.6, ls=":")
    axes[1].set(xlabel="step n", ylabel=r"$\max_j |U_j^n|$", title=f"T = {float(ds['T'][-1]):g} run")
    axes[0].legend(fontsize=6)
    axes[1].legend(fontsize=6)
    return fig


def stress_disorder(ds):
    """Error against h per perturbation amplitude (mean over seeds), one panel per (model, horizon)."""
    pairs = [(m, hz) for m in ds.model.values for hz in ds.horizon.values]
    fig, axes = plt.subplots(1, len(pairs), figsize=(3.6 * len(pairs), 3.6), squeeze=False)
    for ax, (m, hz) in zip(axes[0], pairs):
        for k, a in enumerate(ds.amplitude.values):
            e = ds.error.sel(model=m, horizon=hz, amplitude=a)
            ax.loglog(ds.h, e.mean("seed"), marker=STRESS_MARK[k], label=f"a = {a:g}h")
        reference_slope(ax, ds.h.values, ds.error.sel(model=m, horizon=hz).isel(amplitude=0, seed=0).values, 1.0)
        ax.set(xlabel="h", ylabel="max error", title=f"Model {m}, {hz}")
        ax.legend(fontsize=6)
    return fig


def stress_horizon(ds):
    """Error against h for delta = h^2/10 and delta = 1 (local and nonlocal sources)."""
    fig, axes = plt.subplots(1, ds.sizes["model"], figsize=(5 * ds.sizes["model"], 4), squeeze=False)
    for ax, m in zip(axes[0], ds.model.values):
        for k, c in enumerate(ds.case_kind.values):
            ax.loglog(ds.h, ds.error.sel(model=m, case_kind=c), marker=STRESS_MARK[k], label=str(c))
        reference_slope(ax, ds.h.values, ds.error.sel(model=m).isel(case_kind=0).values, 1.0)
        ax.set(xlabel="h", ylabel="max error", title=f"Model {m}")
        ax.legend(fontsize=6)
    return fig


def stress_viscosity(ds):
    """Left: error against h per mu; right: constant-c overshoot against mu/|c|."""
    fig, axes = plt.subplots(1, ds.sizes["horizon"] + 1, figsize=(4.2 * (ds.sizes["horizon"] + 1), 3.8))
    for ax, hz in zip(axes, ds.horizon.values):
        for k, mu in enumerate(ds.mu.values):
            ax.loglog(ds.h, ds.error.sel(horizon=hz, mu=mu), marker=STRESS_MARK[k % len(STRESS_MARK)],
                      label=rf"$\mu = {float(ds.mu_factor[k]):g}\,\|c-b\|$")
        ax.set(xlabel="h", ylabel="max error", title=f"Model II (2.21), {hz}")
        ax.legend(fontsize=6)
    ax = axes[-1]
    for s in ds.scheme.values:
        ax.plot(ds.mu_factor, ds.overshoot.sel(scheme=s), marker=STRESS_MARK[int(s) - 1], label=f"scheme {int(s)}")
    ax.set(xlabel=r"$\mu / |c|$", ylabel="overshoot past [min u0, max u0]",
           title="constant c = 0.7: maximum principle")
    ax.legend(fontsize=6)
    return fig
