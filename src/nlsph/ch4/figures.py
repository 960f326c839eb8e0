"""Chapter-4 figures across the 1D and 2D experiments (no numerics here)."""

from __future__ import annotations

import matplotlib.pyplot as plt


# --- stress tests (beyond the thesis): one figure per stress experiment
STRESS_MARK = ["o", "s", "^", "v", "D", "x"]


def stress_boundary(ds):
    """Condition number and error against the distance eps h of the nodes nearest the wall, per method.

    Top row 1D (end nodes); bottom row, if the result has the ``*_2d`` arrays, 2D (a ring of
    nodes near the hole): condition estimate, GMRES iterations (with and without the Jacobi
    sweeps of the preconditioner) and error."""
    two_d = "condition_2d" in ds
    names = [str(m) for m in ds.method.values]
    names += [str(m) for m in (ds.method_2d.values if two_d else []) if str(m) not in names]
    style = {m: {"marker": STRESS_MARK[k % len(STRESS_MARK)], "color": f"C{k}"} for k, m in enumerate(names)}   # same in both rows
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
