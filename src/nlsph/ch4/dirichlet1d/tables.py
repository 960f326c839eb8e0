"""Rate and check tables of the chapter-4 1D experiments (read results only)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from nlsph.analysis.rates import series_rows

# Expected orders in delta and the window the least-squares order must fall into.
# morris_capped has no prediction in the thesis: "as measured" (window None).
EXPECTED = {
    "proposed": (2.0, (1.85, 2.15)),       # Proposition 9
    "constant": (1.0, (0.9, 1.2)),         # Proposition 10
    "morris": (2.0, (1.85, 2.15)),         # Proposition 11
    "morris_capped": (np.nan, None),
}
# L2(0, 1) (Theorem 12: convergence, no rate stated).  On Omega = (0, 1) ||e||_2 <= ||e||_inf, so the
# uniform orders of Propositions 9-11 are lower bounds of the L2 orders; they are also the L2 orders
# because the errors are not confined to the layers (the bulk truncation error is O(delta^2), and the
# O(1/delta) layer truncation of constant extension shifts the solution by O(delta) everywhere).
EXPECTED_L2 = EXPECTED
DISC_FRACTION = 0.05                       # discretization error must be below 5% of the error
TRUNC_EXPECTED = {                          # order of max |T| in the layer (Lemma 20 and section 4.2)
    "proposed": (0.0, (-0.15, 0.15)),
    "constant": (-1.0, (-1.15, -0.75)),
    "morris": (0.0, (-0.15, 0.15)),
    "morris_capped": (np.nan, None),
}
TRUNC_L2_EXPECTED = {                       # order of ||T||_2 (proof of Theorem 12: O(delta^(1/2)))
    "proposed": (0.5, (0.35, 0.65)),
    "constant": (-0.5, (-0.65, -0.35)),    # O(1/delta) on the layers
    "morris": (0.5, (0.35, 0.65)),
    "morris_capped": (np.nan, None),
}


def _rows(series, x, err, expected, window, x_name):
    if window is None:
        rows = series_rows(series, x, err, np.nan, (np.nan, np.nan), x_name)
        for r in rows:
            r["pass"] = "as measured"
        return rows
    return series_rows(series, x, err, expected, window, x_name)


def rate_table(ds) -> pd.DataFrame:
    """Error against delta per (kernel, method) and per inhomogeneous route, in the uniform norm
    (``norm`` = "inf", Propositions 9-11) and in L2(0, 1) (``norm`` = "l2", Theorem 12), with the
    discretization error in the same norm, its ratio to the error and (uniform norm) its observed
    order in h."""
    rows = []
    delta = ds["delta"].values
    l2 = "error_l2_by_kernel" in ds

    def add(series, e, de, do, exp, win):
        r = _rows(series, delta, e, exp, win, "delta")
        for k, row in enumerate(r):
            row.update(discretization_error=de[k], disc_ratio=de[k] / e[k],
                       disc_order_h=do[k], disc_ok=bool(de[k] < DISC_FRACTION * e[k]))
        return r

    nan = np.full(delta.size, np.nan)
    for kernel in ds["kernel"].values:
        for method in ds["method"].values:
            sel = {"kernel": kernel, "method": method}
            key = {"case": "homogeneous", "kernel": str(kernel), "method": str(method)}
            rows += add({**key, "norm": "inf"}, ds["error_by_kernel"].sel(sel).values,
                        ds["discretization_error_by_kernel"].sel(sel).values,
                        ds["discretization_order"].sel(sel).values, *EXPECTED[str(method)])
            if l2:
                rows += add({**key, "norm": "l2"}, ds["error_l2_by_kernel"].sel(sel).values,
                            ds["discretization_error_l2_by_kernel"].sel(sel).values, nan,
                            *EXPECTED_L2[str(method)])
        for route in ds["route"].values:
            sel = {"kernel": kernel, "route": route}
            key = {"case": f"inhomogeneous_{route}", "kernel": str(kernel), "method": "proposed"}
            rows += add({**key, "norm": "inf"}, ds["error_inhomogeneous"].sel(sel).values,
                        ds["discretization_error_inhomogeneous"].sel(sel).values, nan,
                        *EXPECTED["proposed"])
            if l2:
                rows += add({**key, "norm": "l2"}, ds["error_l2_inhomogeneous"].sel(sel).values,
                            ds["discretization_error_l2_inhomogeneous"].sel(sel).values, nan,
                            *EXPECTED_L2["proposed"])
    return pd.DataFrame(rows)


def _optional(flag, defined):
    """Boolean column with NaN where the check does not apply."""
    return pd.Series([bool(f) if d else np.nan for f, d in zip(flag, defined)], dtype=object,
                     index=flag.index)


def hypotheses_table(ds) -> pd.DataFrame:
    """One row per (kernel, method, delta): margins, comparison principle, norms, pass flags."""
    df = ds.to_dataframe().reset_index()
    tol = 1e-12
    df["a2_ok"] = df["a2_row_margin"] >= -tol
    df["a3_ok"] = df["a3_column_margin"] >= -tol
    a2s = (df["a2s_margin_continuum"] >= -tol) & (df["a2s_margin_discrete"] >= -tol)
    df["a2s_ok"] = _optional(a2s, df["method"] == "proposed")
    cmp_ok = df["comparison_min_solution"] > 0
    dense = df["comparison_inverse_min_rel"].notna()
    cmp_ok &= ~dense | (df["comparison_inverse_min_rel"] >= -tol)
    df["comparison_ok"] = cmp_ok
    df["theorem11_ok"] = _optional(df["theorem11_excess_rel"] <= tol, dense)
    df["norm2_inverse_max_over_delta"] = df.groupby(["kernel", "method"])["norm2_inverse"].transform("max")
    if "lemma18_margin" in df:
        ok18 = (df["lemma18_margin"] >= -tol) & (df["lemma18_rho_moment"] > 0)
        df["lemma18_ok"] = _optional(ok18, df["method"] == "proposed")
        df["norm2_comparison_inverse_max_over_delta"] = df.groupby(["kernel", "method"])[
            "norm2_comparison_inverse"].transform("max")
    df["n_nodes"] = df["n_nodes"].astype(int)
    return df


def truncation_table(ds) -> pd.DataFrame:
    """max |T| in the bulk (expected O(delta^2)) and in the layer (Lemma 20: O(1) for proposed),
    with the Lemma 20 ratio max |T| / (delta^3 b_delta + delta^2), and ||T||_2 on (0, 1)
    (region "l2", the O(delta^(1/2)) of the proof of Theorem 12)."""
    rows = []
    delta = ds["delta"].values
    for kernel in ds["kernel"].values:
        for method in ds["method"].values:
            sel = dict(kernel=kernel, method=method)
            ratio = ds["lemma20_ratio"].sel(sel).values
            regions = [("bulk", "truncation_bulk_max", (2.0, (1.85, 2.15))),
                       ("layer", "truncation_layer_max", TRUNC_EXPECTED[str(method)])]
            if "truncation_l2" in ds:
                regions.append(("l2", "truncation_l2", TRUNC_L2_EXPECTED[str(method)]))
            for region, var, (exp, win) in regions:
                r = _rows({"kernel": str(kernel), "method": str(method), "region": region},
                          delta, ds[var].sel(sel).values, exp, win, "delta")
                for k, row in enumerate(r):
                    row["lemma20_ratio"] = ratio[k]
                rows += r
    return pd.DataFrame(rows)
