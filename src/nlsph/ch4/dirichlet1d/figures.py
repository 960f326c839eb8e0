"""Figures of the chapter-4 1D experiments: functions (Datasets) -> Figure, no numerics."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from nlsph.analysis.plotting import reference_slope

LABELS = {
    "proposed": "proposed (4.3)",
    "constant": "constant extension (4.5)",
    "morris": "Morris (4.7), no cap",
    "morris_capped": r"Morris, $\beta\leq1.5$",
}
COLORS = {"proposed": "C0", "constant": "C1", "morris": "C2", "morris_capped": "C3"}


def fig4_error(ds):
    """||u_delta - u||_inf against delta, all methods, with the discretization errors."""
    fig, ax = plt.subplots()
    d = ds["delta"].values
    for method in ds["method"].values:
        m = str(method)
        ax.loglog(d, ds["error"].sel({"method": method}), "o-", color=COLORS[m], label=LABELS[m])
        ax.loglog(d, ds["discretization_error"].sel({"method": method}), ":", marker=".", color=COLORS[m],
                  lw=0.8, alpha=0.7)
    if "linear" in ds["kernel"].values and "proposed" in ds["method"].values:
        ax.loglog(d, ds["error_by_kernel"].sel({"kernel": "linear", "method": "proposed"}), "s--", color="C0",
                  mfc="none", label="proposed, linear kernel")
    ax.loglog(d, ds["error_inhomogeneous"].sel({"kernel": "constant", "route": "modified_gradient"}), "^--",
              color="C4", mfc="none", label=r"proposed, $u=e^x$ (both routes)")
    reference_slope(ax, d, ds["error"].sel({"method": "constant"}).values, 1, color="0.3")
    reference_slope(ax, d, ds["error"].sel({"method": "proposed"}).values, 2, color="0.3", ls="--")
    ax.set_xlabel(r"$\delta$")
    ax.set_ylabel(r"$\|u_\delta - u\|_\infty$")
    ax.set_title(r"$-u''=f$ on $(0,1)$, $u=x(1-x)e^x$; dotted: discretization error (grid refinement)",
                 fontsize=8)
    ax.legend(ncol=1)
    return fig


def fig4_profile(ds):
    """Solution and error near x = 0 (top) and x = 1 (bottom) at the delta closest to 0.05,
    and the scaled error (u_delta - u)/delta^2 of the proposed method for all delta."""
    fig, axs = plt.subplots(2, 3, figsize=(12, 7))
    delta = ds["delta"].values
    dsel = delta[np.argmin(np.abs(np.log(delta / 0.05)))]
    xi = ds["xi"].values
    cmap = plt.get_cmap("viridis")
    for row, side in enumerate(("left", "right")):
        x = xi * dsel if side == "left" else 1 - xi * dsel
        ax = axs[row]
        sel = {"delta": dsel, "side": side}
        ax[0].plot(x, ds["u_exact_profile"].sel(sel), "k-", lw=3, alpha=0.3, label="u")
        for method in ds["method"].values:
            m = str(method)
            s2 = {"kernel": "constant", "method": method, **sel}
            ax[0].plot(x, ds["u_profile"].sel(s2), color=COLORS[m], label=LABELS[m])
            ax[1].plot(xi, ds["error_profile"].sel(s2), color=COLORS[m], label=LABELS[m])
        end = "0" if side == "left" else "1"
        ax[0].axvline(dsel if side == "left" else 1 - dsel, color="0.5", lw=0.8, ls="--")
        ax[0].set_xlabel("x")
        ax[0].set_title(rf"$u_\delta$ near $x={end}$, $\delta={dsel:g}$", fontsize=9)
        ax[1].axvline(1.0, color="0.5", lw=0.8, ls="--")
        ax[1].set_xlabel(r"$x/\delta$" if side == "left" else r"$(1-x)/\delta$")
        ax[1].set_title(rf"$u_\delta-u$ near $x={end}$, $\delta={dsel:g}$", fontsize=9)
        for k, d in enumerate(delta):
            ax[2].plot(xi, ds["error_profile"].sel({"kernel": "constant", "method": "proposed",
                                                     "delta": d, "side": side}) / d**2,
                       color=cmap(k / max(1, len(delta) - 1)), label=rf"$\delta={d:g}$")
        ax[2].set_xlabel(ax[1].get_xlabel())
        ax[2].set_title(rf"proposed: $(u_\delta-u)/\delta^2$ near $x={end}$", fontsize=9)
    axs[0, 0].legend()
    axs[0, 2].legend()
    return fig


def fig4_truncation(ds):
    """Lemma 20: T_delta(x = xi delta) of the proposed method collapses on an O(1) profile below
    M delta^3 b_delta; max |T| in bulk and layer against delta for all methods."""
    fig, axs = plt.subplots(1, 2, figsize=(11, 4))
    xi = ds["xi"].values
    delta = ds["delta"].values
    cmap = plt.get_cmap("viridis")
    for k, d in enumerate(delta):
        for side, ls in (("right", "-"), ("left", ":")):
            sel = {"kernel": "constant", "method": "proposed", "delta": d, "side": side}
            axs[0].plot(xi, np.abs(ds["truncation"].sel(sel)), ls, color=cmap(k / max(1, len(delta) - 1)),
                        label=rf"$\delta={d:g}$" if side == "right" else None)
    bound = ds["bound_profile"].sel({"kernel": "constant"}).values
    tr = np.abs(ds["truncation"].sel({"kernel": "constant", "method": "proposed"})).values
    M = float(np.nanmax(tr[..., xi < 0.5] / bound[xi < 0.5]))
    axs[0].plot(xi, M * bound, "k--", lw=1, label=rf"$M\delta^3 b_\delta$, $M={M:.2g}$")
    axs[0].set_yscale("log")
    axs[0].set_xlabel(r"distance to the boundary / $\delta$")
    axs[0].set_ylabel(r"$|T_\delta(x)|$")
    axs[0].set_title("proposed, constant kernel: near x = 1 (solid), x = 0 (dotted)", fontsize=9)
    axs[0].legend()
    for method in ds["method"].values:
        m = str(method)
        axs[1].loglog(delta, ds["truncation_layer_max"].sel({"kernel": "constant", "method": method}),
                      "s--" if m == "constant" else "o-", mfc="none" if m == "constant" else None,
                      ms=8 if m == "constant" else 5, color=COLORS[m], label=LABELS[m] + ", layer")
    axs[1].loglog(delta, ds["truncation_bulk_max"].sel({"kernel": "constant", "method": "proposed"}), "k.--",
                  label="bulk (all methods)")
    reference_slope(axs[1], delta, ds["truncation_bulk_max"].sel({"kernel": "constant", "method": "proposed"}).values, 2)
    reference_slope(axs[1], delta, ds["truncation_layer_max"].sel({"kernel": "constant", "method": "constant"}).values, -1)
    axs[1].set_xlabel(r"$\delta$")
    axs[1].set_ylabel(r"$\max|T_\delta|$")
    axs[1].legend()
    return fig


def fig4_stability(ds):
    """Proposition 8: ||N_delta^-1|| (weighted 2-norm) and ||P_delta^-1||_inf against delta."""
    fig, ax = plt.subplots()
    delta = ds["delta"].values
    for kernel, ls in (("constant", "-"), ("linear", "--")):
        if kernel not in ds["kernel"].values:
            continue
        for method in ds["method"].values:
            m = str(method)
            ax.semilogx(delta, ds["norm2_inverse"].sel({"kernel": kernel, "method": method}), ls, marker="o",
                        color=COLORS[m], label=f"{LABELS[m]}, {kernel}")
        ax.semilogx(delta, ds["norm_inf_comparison_inverse"].sel({"kernel": kernel, "method": "proposed"}),
                    ls, marker="x", color="k", lw=0.8, label=rf"$\|\tilde P_\delta^{{-1}}\|_\infty$, {kernel}")
    ax.axhline(1 / np.pi**2, color="0.5", ls=":", label=r"$1/\pi^2$ (local, 2-norm)")
    ax.axhline(1 / 8, color="0.5", ls="-.", label=r"$1/8$ (local, $\infty$-norm)")
    ax.set_xlabel(r"$\delta$")
    ax.set_ylabel("norm of the inverse (solid: constant kernel, dashed: linear)")
    ax.legend(ncol=2, fontsize=6)
    return fig
