"""Chapter-3 tables: one function per experiment, named as the experiment, reading its Dataset.

Kept apart from the experiments so that editing a table reruns no solve.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from nlsph.analysis.rates import series_rows

ORDER_WINDOW = (0.8, 1.25)     # least-squares order in delta accepted as "order 1"


def order_rows(series: dict, x, err, expected: float, window=ORDER_WINDOW, x_name: str = "delta"):
    """Rate-table rows fitted over all levels (``fit='all'``) and, with four or more
    levels, again over the three finest (``fit='finest3'``, the asymptotic range)."""
    x, err = np.asarray(x, float), np.asarray(err, float)
    rows = series_rows({**series, "fit": "all"}, x, err, expected, window, x_name)
    if x.size >= 4:
        rows += series_rows({**series, "fit": "finest3"}, x[-3:], err[-3:], expected, window, x_name)
    return rows


def symbol_bounds(ds):
    """Bounds per operator, kernel and delta (no order: Theorem 7 is a uniform bound)."""
    rows = []
    for op in ds.op.values:
        for kern in ds.kernel.values:
            for d in ds.delta.values:
                s = ds.sel(op=op, kernel=kern, delta=d)
                rows.append({"op": str(op), "kernel": str(kern), "delta": float(d),
                             "min_abs": float(s.min_abs), "lower_envelope": float(s.lower_envelope),
                             "max_ratio": float(s.max_ratio),
                             "upper_bound_ok": bool(s.max_ratio <= 2 * np.sqrt(2)),
                             "quadrature_check": float(ds.quadrature_check.sel(kernel=kern)),
                             "im_anisotropy": float(ds.im_anisotropy.sel(kernel=kern))})
    return pd.DataFrame(rows)


def stokes_steady(ds):
    """Fitted orders in delta per quantity and n (expected 1)."""
    rows = []
    for q in ds.quantity.values:
        for th in ds.n_angle.values:
            e = ds.error.sel(quantity=q, n_angle=th).values
            rows += order_rows({"quantity": str(q), "n_angle_over_pi": round(th / np.pi, 6),
                                 "forcing": "fixed"}, ds.delta.values, e, 1.0, ORDER_WINDOW)
    # contrast case xi || n: u converges at order 2 (P_delta = P_0), p at order 1, div u = 0
    for q, expected, window in (("u", 2.0, (1.8, 2.25)), ("p", 1.0, ORDER_WINDOW)):
        rows += order_rows({"quantity": q, "n_angle_over_pi": 0.0, "forcing": "xi_parallel_n"},
                           ds.delta.values, ds.error_xi_parallel_n.sel(quantity=q).values, expected, window)
    return pd.DataFrame(rows)


def stokes_unsteady(ds):
    """Fitted orders in delta (the thesis omits the rate; order 1 as in the steady case)."""
    rows = []
    for var in ("error", "initial_projection_error"):
        for th in ds.n_angle.values:
            rows += order_rows({"quantity": var, "n_angle_over_pi": round(th / np.pi, 6)},
                               ds.delta.values, ds[var].sel(n_angle=th).values, 1.0, ORDER_WINDOW)
    return pd.DataFrame(rows)


def helmholtz(ds):
    """Checks per level; potentials' distance to the local ones with fitted order (expected 1)."""
    rows = []
    for fld in ds.field.values:
        for th in ds.n_angle.values:
            s = ds.sel(field=fld, n_angle=th)
            for var in ("p_error", "q_error"):
                rr = series_rows({"field": str(fld), "n_angle_over_pi": round(th / np.pi, 6),
                                  "quantity": var}, ds.delta.values, s[var].values, 1.0,
                                 ORDER_WINDOW, "delta")
                for row, rc, dv, pb in zip(rr, s.reconstruction_error.values,
                                           s.rotational_divergence.values, s.potential_bound.values):
                    row.update(reconstruction_error=rc, rotational_divergence=dv, potential_bound=pb)
                rows += rr
    return pd.DataFrame(rows)


def navier_steady(ds):
    """Fitted orders in delta for both norms, per Lame lambda and n (expected 1; 2 if lambda = -mu)."""
    rows = []
    mu = float(ds.attrs["mu"])
    for var, norm in (("error", "L2"), ("energy_error", "energy")):
        for ll in ds.lame_lambda.values:
            expected, window = expected_order(ll, mu)
            for th in ds.n_angle.values:
                e = ds[var].sel(lame_lambda=ll, n_angle=th).values
                rows += order_rows({"norm": norm, "lame_lambda": float(ll),
                                    "n_angle_over_pi": round(th / np.pi, 6)}, ds.delta.values, e,
                                   expected, window)
    return pd.DataFrame(rows)


def expected_order(lame_lambda, mu):
    """Order 1 (Proposition 4); order 2 when lame_lambda = -mu.

    The O(delta) part of ``M_delta - M_0`` is ``(lame_lambda + mu)`` times the
    antisymmetric imaginary part ``i b (xi_hat a^T - a xi_hat^T)`` of ``lam lam^H``, while
    ``|lam|^2 = |xi|^2 + O(delta^2)``; for ``lame_lambda = -mu``, ``M_delta = mu |lam|^2 I``.
    """
    if np.isclose(lame_lambda, -mu):
        return 2.0, (1.8, 2.25)
    return 1.0, ORDER_WINDOW


def navier_dynamic(ds):
    """Fitted orders in delta (the thesis states convergence only; order 1 measured)."""
    rows = []
    mu = float(ds.attrs["mu"])
    for var in ("error", "velocity_error", "energy_error"):
        for ll in ds.lame_lambda.values:
            expected, window = expected_order(ll, mu)
            for th in ds.n_angle.values:
                rows += order_rows({"quantity": var, "lame_lambda": float(ll),
                                    "n_angle_over_pi": round(th / np.pi, 6)}, ds.delta.values,
                                   ds[var].sel(lame_lambda=ll, n_angle=th).values, expected, window)
    return pd.DataFrame(rows)


def lemma15_kernel(ds):
    """Mass, sign and energy identity per kernel and delta."""
    rows = []
    for nm in ds.kernel.values:
        s = ds.sel(kernel=nm)
        for d in ds.delta.values:
            t = s.sel(delta=d)
            rows.append({"kernel": str(nm), "nonincreasing": bool(s.nonincreasing), "delta": float(d),
                         "mass": float(s.mass), "rho_min": float(s.rho_min),
                         "closed_form_error": float(s.closed_form_error),
                         "E_plus": float(t.E_plus), "E_minus": float(t.E_minus), "E_bond": float(t.E_bond),
                         "rel_diff_bond": float(abs(t.E_bond / t.E_plus - 1)),
                         "rel_diff_pm": float(abs(t.E_minus / t.E_plus - 1))})
    return pd.DataFrame(rows)


def spectral_modes(ds):
    """Errors against N (with the rate per doubling) and the path order in delta (expected 1)."""
    rows = []
    e = ds.error_N.values
    for i, N in enumerate(ds.N.values):
        rows.append({"series": "fixed_delta", "level": i, "x_name": "N", "x": int(N), "error": e[i],
                     "log10_error_drop": np.nan if i == 0 else np.log10(e[i - 1] / e[i])})
    rows += series_rows({"series": "path"}, ds.path_delta.values, ds.path_error.values, 1.0,
                        ORDER_WINDOW, "delta")
    return pd.DataFrame(rows)


def _n_label(ds, i) -> str:
    """The direction n of ``n_dir = i`` as text, e.g. ``(0.333, 0.667, 0.667)``."""
    return "(" + ", ".join(f"{v:.3g}" for v in ds.n_vector.values[i]) + ")"


def _with_levels(rows, ds_levels, names):
    """Append per-level columns (values indexed by delta) to rate rows."""
    for row in rows:
        j = int(np.argmin(np.abs(ds_levels.delta.values - row["x"])))
        row.update({nm: float(ds_levels[nm].values[j]) for nm in names})
    return rows


def helmholtz_3d(ds):
    """Theorem 9: localization errors of the 3D decomposition with fitted order (expected 1),
    and per level the checks that hold to rounding and the potential bound."""
    rows = []
    checks = ("reconstruction_error", "gauge_residual", "curl_of_gradient", "div_of_curl", "potential_bound")
    for fld in ds.field.values:
        for i in ds.n_dir.values:
            s = ds.sel(field=fld, n_dir=i)
            for var in ("gradient_part_error", "curl_part_error", "p_error", "v_error"):
                rr = order_rows({"field": str(fld), "n": _n_label(ds, int(i)), "quantity": var},
                                ds.delta.values, s[var].values, 1.0, ORDER_WINDOW)
                rows += _with_levels(rr, s, checks)
                for row in rr:
                    row["symbol_check"] = float(s.symbol_check)
    return pd.DataFrame(rows)


def divcurl_3d(ds):
    """Theorem 10: error of the div-curl solution against the local one (expected order 1, the
    thesis states no rate), and per level the (3.18) ratios, the best constant of (3.18) on the
    lattice with the solver's value for the worst datum, min |lam|, residual and compatibility."""
    rows = []
    per_field = ("residual", "compatibility", "estimate_ratio", "estimate_ratio_seminorm")
    per_n = ("estimate_constant", "estimate_attained", "min_abs_lambda")
    for fld in ds.field.values:
        for i in ds.n_dir.values:
            s = ds.sel(field=fld, n_dir=i)
            for var in ("error", "data_projection_error"):
                rr = order_rows({"field": str(fld), "n": _n_label(ds, int(i)), "quantity": var},
                                ds.delta.values, s[var].values, 1.0, ORDER_WINDOW)
                rows += _with_levels(_with_levels(rr, s, per_field), ds.sel(n_dir=i), per_n)
    return pd.DataFrame(rows)
