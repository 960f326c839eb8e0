"""Figures of the stress experiments, one function per experiment; no numerics here."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from nlsph.analysis.plotting import reference_slope

LS = {"I": "-", "II": "--"}
MARK = ["o", "s", "^", "v", "D", "x"]


def stress_cfl(ds):
    """Left: critical dt/dt_bound against N (step matrix, positivity, blow-up within T).
    Right: max|U^n| against steps at the doubling ratios (finest N, delta = h^2 and fixed)."""
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    ax = axes[0]
    for m in ds.model.values:
        for k, hz in enumerate(ds.horizon.values):
            ax.loglog(ds.N, ds.ratio_linear.sel(model=m, horizon=hz), LS[m], marker=MARK[k],
                      label=f"Model {m}, {hz}")
            ax.loglog(ds.N, ds.ratio_positivity.sel(model=m, horizon=hz), LS[m], marker=MARK[k],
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
                ax.semilogy(np.flatnonzero(ok), y[ok], LS[m], lw=1,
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
            axes[0].semilogy(ds["T"][ok], e[ok], LS[m], marker=MARK[k], label=f"Model {m}, {hz}")
            b = ds.growth_bound.sel(model=m, horizon=hz)
            axes[0].semilogy(ds["T"], e[0] * b / b[0], LS[m], color="0.6", lw=0.6)
            y = ds.max_norm.sel(model=m, horizon=hz).values
            f = np.isfinite(y)
            axes[1].semilogy(np.flatnonzero(f), y[f], LS[m], label=f"Model {m}, {hz}")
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
            ax.loglog(ds.h, e.mean("seed"), marker=MARK[k], label=f"a = {a:g}h")
        reference_slope(ax, ds.h.values, ds.error.sel(model=m, horizon=hz).isel(amplitude=0, seed=0).values, 1.0)
        ax.set(xlabel="h", ylabel="max error", title=f"Model {m}, {hz}")
        ax.legend(fontsize=6)
    return fig


def stress_horizon(ds):
    """Error against h for delta = h^2/10 and delta = 1 (local and nonlocal sources)."""
    fig, axes = plt.subplots(1, ds.sizes["model"], figsize=(5 * ds.sizes["model"], 4), squeeze=False)
    for ax, m in zip(axes[0], ds.model.values):
        for k, c in enumerate(ds.case_kind.values):
            ax.loglog(ds.h, ds.error.sel(model=m, case_kind=c), marker=MARK[k], label=str(c))
        reference_slope(ax, ds.h.values, ds.error.sel(model=m).isel(case_kind=0).values, 1.0)
        ax.set(xlabel="h", ylabel="max error", title=f"Model {m}")
        ax.legend(fontsize=6)
    return fig


def stress_viscosity(ds):
    """Left: error against h per mu; right: constant-c overshoot against mu/|c|."""
    fig, axes = plt.subplots(1, ds.sizes["horizon"] + 1, figsize=(4.2 * (ds.sizes["horizon"] + 1), 3.8))
    for ax, hz in zip(axes, ds.horizon.values):
        for k, mu in enumerate(ds.mu.values):
            ax.loglog(ds.h, ds.error.sel(horizon=hz, mu=mu), marker=MARK[k % len(MARK)],
                      label=rf"$\mu = {float(ds.mu_factor[k]):g}\,\|c-b\|$")
        ax.set(xlabel="h", ylabel="max error", title=f"Model II (2.21), {hz}")
        ax.legend(fontsize=6)
    ax = axes[-1]
    for s in ds.scheme.values:
        ax.plot(ds.mu_factor, ds.overshoot.sel(scheme=s), marker=MARK[int(s) - 1], label=f"scheme {int(s)}")
    ax.set(xlabel=r"$\mu / |c|$", ylabel="overshoot past [min u0, max u0]",
           title="constant c = 0.7: maximum principle")
    ax.legend(fontsize=6)
    return fig


def stress_boundary(ds):
    """Condition number and error against the distance eps h of the nodes nearest the wall, per method.

    Top row 1D (end nodes); bottom row, if the result has the ``*_2d`` arrays, 2D (a ring of
    nodes near the hole): condition estimate, GMRES iterations (with and without the Jacobi
    sweeps of the preconditioner) and error."""
    two_d = "condition_2d" in ds
    names = [str(m) for m in ds.method.values]
    names += [str(m) for m in (ds.method_2d.values if two_d else []) if str(m) not in names]
    style = {m: {"marker": MARK[k % len(MARK)], "color": f"C{k}"} for k, m in enumerate(names)}   # same in both rows
    fig, axes = plt.subplots(1 + two_d, 3, figsize=(12, 3.8 * (1 + two_d)), squeeze=False, layout="tight")
    d = ds.delta.values[0]
    top = axes[0]
    for m in ds.method.values:
        s = ds.sel({"method": m, "delta": d})
        top[0].loglog(ds.eps, s.condition, label=str(m), **style[str(m)])
        top[1].semilogx(ds.eps, s.inverse_norm, label=str(m), **style[str(m)])   # spans < 1 decade
        top[2].loglog(ds.eps, s.error, label=str(m), **style[str(m)])
    top[0].axhline(float(ds.attrs.get("cond_limit", 1e6)), color="r", lw=0.6, ls=":")
    top[0].set(xlabel=r"distance / h", ylabel="condition number (2-norm)", title=rf"1D, $\delta = {d:g}$")
    top[1].set(xlabel=r"distance / h", ylabel=r"$\|M^{-1}\|_\infty$")
    top[2].set(xlabel=r"distance / h", ylabel="max error against u")
    if two_d:
        bot = axes[1]
        for m in ds.method_2d.values:
            s, st = ds.sel(method_2d=m), style[str(m)]
            bot[0].loglog(ds.eps_2d, s.condition_2d, label=str(m), **st)
            bot[1].semilogx(ds.eps_2d, s.iterations_2d, label=str(m), **st)
            bot[1].semilogx(ds.eps_2d, s.iterations_bare_2d, "--", alpha=0.6, **st)
            bot[2].loglog(ds.eps_2d, s.error_2d, label=str(m), **st)
        bot[0].axhline(float(ds.attrs.get("cond_limit", 1e6)), color="r", lw=0.6, ls=":")
        bot[0].set(xlabel="distance of the ring / h", ylabel=r"$\|A\|_\infty \|A^{-1}\|_\infty$ (estimate)",
                   title=rf"2D hole, $\delta = {ds.attrs.get('delta_2d', float('nan')):g}$, "
                         f"N = {ds.attrs.get('N_2d', '?')}")
        bot[1].set(xlabel="distance of the ring / h", ylabel="GMRES iterations (rtol 1e-10)")
        bot[1].set_title("solid: Discretization.solve; dashed: no Jacobi sweeps", fontsize=9)
        bot[2].set(xlabel="distance of the ring / h", ylabel="max error against u (GMRES)")
    for ax in axes.ravel():
        ax.invert_xaxis()
        ax.legend(fontsize=6)
    return fig


def stress_coercivity(ds):
    """min |lam| and the Navier error against N delta, half disk against full disk."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for kn, kern in enumerate(ds.kernel.values):
        for g, ls in (("half_disk", "-"), ("full_disk", "--")):
            for N in ds.N.values:
                s = ds.sel(gradient=g, kernel=kern, N=N)
                x = N * ds.delta.values
                axes[0].loglog(x, s.coercivity, ls, marker=MARK[kn], color=plt.cm.viridis(kn / max(1, ds.sizes["kernel"])),
                               label=f"{g}, {kern}" if N == ds.N.values[0] else None, lw=0.8)
                axes[1].loglog(x, s.navier_error, ls, marker=MARK[kn],
                               color=plt.cm.viridis(kn / max(1, ds.sizes["kernel"])), lw=0.8,
                               label=f"{g}, {kern}" if N == ds.N.values[0] else None)
    axes[0].set(xlabel=r"$N\delta$", ylabel=r"$\min_{\xi \ne 0} |\lambda(\xi)|$",
                title="Theorem 7: half disk (solid) vs full disk (dashed)")
    axes[1].set(xlabel=r"$N\delta$", ylabel="Navier relative L2 error (broadband f)")
    axes[0].legend(fontsize=6)
    axes[1].legend(fontsize=6)
    return fig
