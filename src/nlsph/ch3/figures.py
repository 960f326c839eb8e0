"""Chapter-3 figures from the result files only (no numerics recomputed)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from nlsph.analysis.plotting import reference_slope

OP_STYLE = {"half": ("-", "o"), "full": ("--", "s"), "star": (":", "^")}
OP_LABEL = {"half": "half disk $G^n_\\delta$", "full": "full disk (3.1)", "star": "$G^{\\star,k}_\\delta$ (3.8)"}


def fig3_symbol_bounds(ds):
    """Theorem 7: lower envelope of |lam| and max |lam|/|xi| against delta, and the k-profiles."""
    fig, axs = plt.subplots(1, 3, figsize=(12, 3.6))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ic, kern in enumerate(ds.kernel.values):
        for op in ("half", "full"):
            ls, mk = OP_STYLE[op]
            s = ds.sel(kernel=kern, op=op)
            axs[0].loglog(ds.delta, s.lower_envelope, ls=ls, marker=mk, color=colors[ic],
                          label=f"{kern}, {op}")
            axs[1].semilogx(ds.delta, s.max_ratio, ls=ls, marker=mk, color=colors[ic])
            axs[2].loglog(ds.k, ds.profile.sel(kernel=kern, op=op), ls=ls, color=colors[ic],
                          label=f"{kern}, {op}")
    axs[1].axhline(2 * np.sqrt(2), color="0.4", lw=0.8, ls=":")
    axs[0].set(xlabel="$\\delta$", ylabel="$\\min |\\lambda_\\delta|$ over $1\\leq|\\xi|\\leq k_{max}/\\delta$",
               title="lower bound (Theorem 7)")
    axs[1].set(xlabel="$\\delta$", ylabel="$\\max |\\lambda|/|\\xi|$ (lattice)", title="upper bound $2\\sqrt{2}$")
    axs[2].set(xlabel="$k=\\delta|\\xi|$", ylabel="$\\min_n |\\lambda_1|$", title="profile in $k$")
    axs[0].legend(fontsize=6, ncol=2)
    return fig


def fig3_symbol_map(ds):
    """|lam| over the modes for the half-disk and the full-disk gradient."""
    fig, axs = plt.subplots(1, 2, figsize=(9, 4))
    vmax = float(ds.abs_map.max())
    for ax, op in zip(axs, ds.map_op.values):
        m = ds.abs_map.sel(map_op=op).values
        im = ax.pcolormesh(ds.xi1, ds.xi2, m.T, shading="nearest", vmin=0, vmax=vmax, cmap="viridis",
                           rasterized=True)   # an image in the PDF: small and fast
        ax.set(aspect="equal", xlabel="$\\xi_1$", ylabel="$\\xi_2$",
               title=f"{OP_LABEL[str(op)]}, $\\delta$={ds.attrs['map_delta']}")
    fig.colorbar(im, ax=axs, label="$|\\lambda_\\delta(\\xi)|$")
    return fig


def fig3_stokes(ds, dsu):
    """Proposition 1 (u, p, div) and Proposition 3 errors against delta with slope 1."""
    fig, axs = plt.subplots(1, 2, figsize=(9, 3.6))
    for q in ds.quantity.values:
        for th, ls in zip(ds.n_angle.values, ("-", "--")):
            axs[0].loglog(ds.delta, ds.error.sel(quantity=q, n_angle=th), ls=ls, marker="o",
                          label=f"{q}, n at {th / np.pi:.2g}$\\pi$")
    reference_slope(axs[0], ds.delta, ds.error.sel(quantity="u").isel(n_angle=0), 1.0)
    if "error_xi_parallel_n" in ds:
        axs[0].loglog(ds.delta, ds.error_xi_parallel_n.sel(quantity="u"), color="0.3", ls="-.",
                      marker="x", label="u, f with $\\xi \\parallel n$ (order 2)")
    for th, ls in zip(dsu.n_angle.values, ("-", "--")):
        axs[1].loglog(dsu.delta, dsu.error.sel(n_angle=th), ls=ls, marker="o",
                      label=f"n at {th / np.pi:.2g}$\\pi$")
    reference_slope(axs[1], dsu.delta, dsu.error.isel(n_angle=0), 1.0)
    axs[0].set(xlabel="$\\delta$", ylabel="relative error", title="steady Stokes (Prop. 1)")
    axs[1].set(xlabel="$\\delta$", ylabel="$L^2(0,T;L^2)$ error", title="unsteady Stokes (Prop. 3)")
    for ax in axs:
        ax.legend(fontsize=7)
    return fig


def fig3_navier(ds, dsd):
    """Proposition 4 (L2 and energy) and Proposition 6 errors against delta with slope 1."""
    fig, axs = plt.subplots(1, 3, figsize=(13, 3.6))
    for ll in ds.lame_lambda.values:
        for th, ls in zip(ds.n_angle.values, ("-", "--")):
            lab = f"$\\lambda$={ll:g}, n at {th / np.pi:.2g}$\\pi$"
            axs[0].loglog(ds.delta, ds.error.sel(lame_lambda=ll, n_angle=th), ls=ls, marker="o", label=lab)
            axs[1].loglog(ds.delta, ds.energy_error.sel(lame_lambda=ll, n_angle=th), ls=ls, marker="o")
            axs[2].loglog(dsd.delta, dsd.error.sel(lame_lambda=ll, n_angle=th), ls=ls, marker="o")
    for ax, v, d in ((axs[0], ds.error, ds), (axs[1], ds.energy_error, ds), (axs[2], dsd.error, dsd)):
        reference_slope(ax, d.delta, v.sel(lame_lambda=1.0, method="nearest").isel(n_angle=0), 1.0)
        if (np.abs(d.lame_lambda + float(d.attrs["mu"])) < 1e-12).any():
            reference_slope(ax, d.delta, v.sel(lame_lambda=-float(d.attrs["mu"])).isel(n_angle=0), 2.0,
                            ls="-.")
    axs[0].set(xlabel="$\\delta$", ylabel="relative $L^2$ error", title="steady Navier (Prop. 4)")
    axs[1].set(xlabel="$\\delta$", ylabel="relative energy error", title="steady Navier, $V_\\delta$ norm")
    axs[2].set(xlabel="$\\delta$", ylabel="$L^2(0,T;L^2)$ error", title="dynamic Navier (Prop. 6)")
    axs[0].legend(fontsize=6)
    return fig


def fig3_rho(ds):
    """The kernels rho_1 of Lemma 15 (nonnegative for nonincreasing w; the sine example changes sign)."""
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for kern in ds.kernel.values:
        s = ds.sel(kernel=kern)
        ax.plot(ds.a, s.rho, label=f"{kern} (mass {float(s.mass):.6f})")
    ax.axhline(0, color="0.5", lw=0.6)
    ax.set(xlabel="$a$ ($\\delta=1$)", ylabel="$\\rho_1(a)$", title="Lemma 15: $\\rho_\\delta$ of (3.25)")
    ax.legend(fontsize=7)
    return fig


def fig3_spectral(ds):
    """Fourier discretisation: error against N at fixed delta; joint path delta -> 0, N -> oo."""
    fig, axs = plt.subplots(1, 2, figsize=(9, 3.6))
    axs[0].semilogy(ds.N, ds.error_N, marker="o")
    axs[0].set(xlabel="$N$ (grid $N\\times N$)", ylabel="$\\|u_N-u_{ref}\\|/\\|u_{ref}\\|$",
               title=f"fixed $\\delta$={ds.attrs['delta']}")
    axs[1].loglog(ds.path_delta, ds.path_error, marker="o", label="vs local solution")
    axs[1].loglog(ds.path_delta, ds.path_discretisation_error, marker="s", ls="--",
                  label="Fourier error alone")
    reference_slope(axs[1], ds.path_delta, ds.path_error, 1.0)
    axs[1].set(xlabel="$\\delta_j$ ($N_j = N_0 2^j$)", ylabel="relative error", title="joint path")
    axs[1].legend(fontsize=7)
    return fig


def fig3_3d(dsh, dsd):
    """Theorems 9-10 in 3D: Helmholtz parts and div-curl solution against delta (slope 1),
    and the constant of (3.18) with the data's ratios (one colour per field and n)."""
    fig, axs = plt.subplots(1, 3, figsize=(13, 3.6))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    markers = ("o", "s", "^", "v")

    def nlab(ds, i):
        return "n=(" + ",".join(f"{v:.2g}" for v in ds.n_vector.values[i]) + ")"

    ic = 0
    for fld, ls in zip(dsh.field.values, ("-", "--")):
        for i, mk in zip(dsh.n_dir.values, markers):
            c = colors[ic % len(colors)]
            ic += 1
            s = dsh.sel(field=fld, n_dir=i)
            axs[0].loglog(dsh.delta, s.gradient_part_error, ls=ls, marker=mk, color=c,
                          label=f"{fld}, {nlab(dsh, int(i))}")
            axs[0].loglog(dsh.delta, s.curl_part_error, ls=ls, marker=mk, mfc="none", color=c)
            axs[1].loglog(dsd.delta, dsd.error.sel(field=fld, n_dir=i), ls=ls, marker=mk, color=c)
            axs[2].semilogx(dsd.delta, dsd.estimate_ratio.sel(field=fld, n_dir=i), ls=ls, marker=mk,
                            mfc="none", color=c)
    reference_slope(axs[0], dsh.delta, dsh.gradient_part_error.isel(field=0, n_dir=0), 1.0)
    reference_slope(axs[1], dsd.delta, dsd.error.isel(field=0, n_dir=0), 1.0)
    for i, mk in zip(dsd.n_dir.values, markers):
        axs[2].semilogx(dsd.delta, dsd.estimate_constant.sel(n_dir=i), marker=mk, color="k",
                        label=f"best C($\\delta$), {nlab(dsd, int(i))}")
    axs[2].axhline(np.sqrt(2.0), color="0.4", lw=0.8, ls=":", label="local value $\\sqrt{2}$")
    axs[2].axhline(1.0, color="0.6", lw=0.8, ls="-.", label="seminorm: C = 1")
    axs[0].set(xlabel="$\\delta$", ylabel="relative error",
               title="Helmholtz 3D (Thm 9): curl-free (filled), div-free (open)")
    axs[1].set(xlabel="$\\delta$", ylabel="$\\|u_\\delta-u_0\\|/\\|u_0\\|$", title="div-curl system (Thm 10)")
    axs[2].set(xlabel="$\\delta$", ylabel="$\\|u\\|_S/(\\|f\\|+\\|g_\\delta\\|)$",
               title="(3.18): best constant (black), data's ratios")
    axs[0].legend(fontsize=6)
    axs[2].legend(fontsize=6)
    return fig


# --- stress tests (beyond the thesis): one figure per stress experiment
STRESS_MARK = ["o", "s", "^", "v", "D", "x"]


def stress_coercivity(ds):
    """min |lam| and the Navier error against N delta, half disk against full disk."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for kn, kern in enumerate(ds.kernel.values):
        for g, ls in (("half_disk", "-"), ("full_disk", "--")):
            for N in ds.N.values:
                s = ds.sel(gradient=g, kernel=kern, N=N)
                x = N * ds.delta.values
                axes[0].loglog(x, s.coercivity, ls, marker=STRESS_MARK[kn], color=plt.cm.viridis(kn / max(1, ds.sizes["kernel"])),
                               label=f"{g}, {kern}" if N == ds.N.values[0] else None, lw=0.8)
                axes[1].loglog(x, s.navier_error, ls, marker=STRESS_MARK[kn],
                               color=plt.cm.viridis(kn / max(1, ds.sizes["kernel"])), lw=0.8,
                               label=f"{g}, {kern}" if N == ds.N.values[0] else None)
    axes[0].set(xlabel=r"$N\delta$", ylabel=r"$\min_{\xi \ne 0} |\lambda(\xi)|$",
                title="Theorem 7: half disk (solid) vs full disk (dashed)")
    axes[1].set(xlabel=r"$N\delta$", ylabel="Navier relative L2 error (broadband f)")
    axes[0].legend(fontsize=6)
    axes[1].legend(fontsize=6)
    return fig
