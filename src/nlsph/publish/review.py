"""Compare two results directories: the one tool that compares two runs.

``python -m nlsph.publish.review A B --exact [--rtol X] [--json F]`` (``make
test-slurm``): two runs of the same code and configuration; every variable and attribute
of every netCDF file must be equal (:func:`compare_runs`).

``python -m nlsph.publish.review A B [--experiments name ...] [--rtol-error X]
[--atol-error Z] [--atol-order Y]`` (``make review``): errors and fitted orders, with
stated tolerances, of two ``results/`` folders that may have different configurations
(a fresh quick run and the archive, or the archives of two commits), each holding
``<chapter>/<name>.nc`` and ``tables/<name>.csv``:

* per experiment and per **error series** -- every data variable whose name starts
  with ``error`` or ends with ``_error`` (``error_level``, ``p_error``,
  ``discretization_error``, ...) -- the largest scaled difference
  ``|a - b| / max(|a|, |b|, ZERO_FRACTION * S)`` over the coordinate values both files
  have (an inner join: the quick config has fewer levels than the paper config, and a
  profile is compared only at the deltas both runs computed), where ``S`` is the
  largest ``|value|`` of the series on those coordinates; the row names where the
  largest difference is (``where``: the coordinates, the level among them);
* per **rate-table series** -- the rows of ``tables/<name>.csv`` with an
  ``lsq_order``, grouped by the series columns (:func:`series_columns`) -- the
  difference of the fitted least-squares orders, where both sides have the same
  levels (otherwise the fit is over different data and is not compared).

It prints one table (experiment, series, quantity, max difference, tolerance,
verdict; rows that were not compared are counted per experiment unless ``--all``
is given), lists the files present on one side only, and exits with 1 when anything
disagrees, 0 otherwise. When the two runs' configurations differ in a key that is
not a level coordinate of the result (``N``, ``delta``/``deltas`` are; ``h_ratio``,
``seeds`` are not), they are different computations: such a series is reported as
"not comparable" and names the keys, unless the experiment was named with
``--experiments`` (a full-size review must reproduce it, so it then counts as a
disagreement).

Default tolerances
------------------
Each entry is compared relative to its own size, and entries near zero relative to the
series' scale: an entry smaller than ``ZERO_FRACTION = 1e-3`` of the series' largest
value ``S`` is held to ``rtol * 1e-3 * S`` absolutely.  Such entries are rounding
residues of exact zeros or of values far below the series' scale: the error profile of
dirichlet_1d at x = 0 was 2.6e-12 in one run and 7.0e-12 in another, and, for the
ill-conditioned Morris method, 9.2e-11 against 7.7e-11 (a quick run against the archive),
where the profile's largest value is 0.12; their relative difference is noise (up to
0.67 there), and a change of the numerics shows in the rest of the series.  That quick
run against the archive needs ``ZERO_FRACTION >= 1.3e-4``; 1e-3 leaves a factor 8.  An
entry five percent off is still caught down to ``2e-8 S``.

``rtol_error = 1e-6`` (with ``atol_error = 1e-13``): the same code and config must
reproduce an error to the accuracy of its solver, not necessarily to the last bit.
The direct computations (chapter 2 time stepping, chapter 3 per-mode solves, the 1D
banded solves) reproduce to rounding, in practice bit for bit: a quick run against
the archive differs by 0 on every common level of chapters 2 and 3. Summation order
(threads, BLAS, FFT plans, another machine) changes them by ~1e-15 relative; the 2D
GMRES solves stop at a relative residual of 1e-10, so their iterates can move by
about that times the conditioning, which is far below 1e-6 of errors that are
O(delta^2) modelling errors. So 1e-6 leaves many orders of magnitude for a second
run of the same code, and is still below what a change of the numerics does: a
different grid (m in dirichlet_1d, h_ratio in dirichlet_2d) moves their errors by
5e-4 to 2e-2 relative (measured, quick config against the archive; only
error_inhomogeneous, all modelling error, moves by as little as 3e-7). The absolute
floor 1e-13 covers errors at rounding level (spectral accuracy reaches 4e-16, some
identity checks 1e-16), whose relative difference is noise.

``atol_order = 1e-4``: the tables store orders with 6 significant digits (5e-6 of
rounding), and a relative error change of rtol moves a least-squares order over a
factor 8 in x by about rtol / log(8); 1e-4 sits above both and far below any
meaningful change (the pass windows are 0.3-0.6 wide).

Runs that blew up
-----------------
Where a result records ``unstable_step`` (chapter-2 runs stop at the first step whose
iterate leaves the blow-up bound), an error series is compared only on the runs that
did not blow up in either result (``unstable_step == -1``); there ``unstable_step``
itself must agree exactly (one row, quantity ``unstable_step``).  The error of the
last iterate of a run that blew up is rounding amplified by the instability: a change
of summation order alone (Model II's sums, 0324dc8) moved it by 19 % at t = 8.4 in
``stress_long_time`` while the blow-up step, the stop time and every measure stayed
the same, so the step is what two runs of that case can agree on.

A review that compared nothing (no common error series, no fit on equal levels)
fails too. Verdicts: ``ok``; ``DIFFERS`` (outside the tolerance, a NaN on one side
only, or an error variable present in one file only) -- these set the exit code; ``not
compared`` (no common coordinate values, or the rate series' levels differ) and
``only in A``/``only in B`` for a rate series -- these depend on the configs and
are listed only. Files on one side only are listed; they are an error only for
experiments named with ``--experiments``.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

__all__ = ["RTOL_ERROR", "ATOL_ERROR", "ATOL_ORDER", "ZERO_FRACTION", "Row", "Review", "series_columns",
           "series_label", "is_error_name", "scaled_differences", "max_relative_difference",
           "compare_errors",
           "compare_rate_tables", "compare_results", "format_review", "main"]

RTOL_ERROR = 1e-6
ATOL_ERROR = 1e-13
ATOL_ORDER = 1e-4
#: entries below this fraction of their series' largest |value| are compared absolutely
ZERO_FRACTION = 1e-3

#: Columns of a rate table that are per level or per fit, never part of a series key.
RATE_COLUMNS = ("level", "x_name", "x", "error", "observed_order", "lsq_order",
                "expected_order", "window_low", "window_high", "pass")


@dataclass
class Row:
    """One line of a review: what was compared, by how much it differs, the verdict."""
    experiment: str
    series: str
    quantity: str
    max_difference: float
    tolerance: str
    verdict: str
    where: str = ""

    @property
    def failed(self) -> bool:
        return self.verdict.startswith("DIFFERS")


@dataclass
class Review:
    """The rows of a comparison and the files present on one side only."""
    a: Path
    b: Path
    rows: list[Row] = field(default_factory=list)
    only_a: list[str] = field(default_factory=list)
    only_b: list[str] = field(default_factory=list)
    missing_requested: list[str] = field(default_factory=list)

    @property
    def compared(self) -> int:
        """Number of rows that compared numbers (verdict ok or DIFFERS)."""
        return sum(r.failed or r.verdict == "ok" for r in self.rows)

    @property
    def ok(self) -> bool:
        """Something was compared, nothing disagrees, every requested experiment is there."""
        return (self.compared > 0 and not self.missing_requested
                and not any(r.failed for r in self.rows))


def series_columns(df: pd.DataFrame) -> list[str]:
    """The columns that name a series of a rate table.

    :func:`nlsph.analysis.rates.series_rows` writes the series keys first, then ``level``;
    per-level extras (``N``, ``discretization_error``, ...) follow the fit columns.
    So the series columns are those before ``level`` (or, in a table without
    ``level``, before ``x_name``/``x``), excluding the standard rate columns.
    """
    cols = list(df.columns)
    for stop in ("level", "x_name", "x"):
        if stop in cols:
            return [c for c in cols[:cols.index(stop)] if c not in RATE_COLUMNS]
    return [c for c in cols if c not in RATE_COLUMNS and not pd.api.types.is_float_dtype(df[c])]


def series_label(key: dict) -> str:
    """``key=value`` pairs joined by commas (``"-"`` for a single-series table)."""
    return ", ".join(f"{k}={_fmt_key(v)}" for k, v in key.items()) or "-"


def _fmt_key(v) -> str:
    if isinstance(v, float) and v.is_integer():
        return str(int(v))
    return str(v)


def scaled_differences(a, b, *, atol: float = 0.0, zero_fraction: float = 0.0) -> np.ndarray:
    """``|a - b| / max(|a|, |b|, zero_fraction * S)`` per entry, ``S`` the largest
    ``|value|`` of both arrays; 0 where ``|a - b| <= atol`` or both are NaN, ``inf``
    where a NaN stands against a number.

    Examples
    --------
    >>> scaled_differences([1.0, 2.0], [1.0, 2.2])
    array([0.        , 0.09090909])
    >>> scaled_differences([1e-12, 0.1], [3e-12, 0.1], zero_fraction=1e-4)   # 2e-12 / 1e-5
    array([2.e-07, 0.e+00])
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    nan_a, nan_b = np.isnan(a), np.isnan(b)
    with np.errstate(invalid="ignore"):
        both = np.abs(np.where(nan_a | nan_b, 0.0, np.maximum(np.abs(a), np.abs(b))))
        S = float(both.max()) if both.size else 0.0
        scale = np.maximum(both, zero_fraction * S)
        diff = np.abs(np.where(nan_a | nan_b, 0.0, a - b))
        rel = np.where(diff <= atol, 0.0, diff / np.where(scale > 0, scale, 1.0))
    return np.where(nan_a != nan_b, np.inf, rel)


def max_relative_difference(a, b, *, atol: float = 0.0, zero_fraction: float = 0.0) -> float:
    """max over entries of :func:`scaled_differences` (``|a - b| / max(|a|, |b|)`` by
    default), ignoring entries within ``atol``.

    Parameters
    ----------
    a, b : array_like, same shape
    atol : float, optional
        Entries with ``|a - b| <= atol`` count as equal (rounding-level values).
    zero_fraction : float, optional
        Entries below this fraction of the arrays' largest ``|value|`` are compared
        relative to that fraction of it (:data:`ZERO_FRACTION` in a review).

    Returns
    -------
    float
        0 for identical arrays (NaN in the same places included), ``inf`` when a
        NaN stands against a number, NaN for empty arrays.

    Examples
    --------
    >>> max_relative_difference([1.0, 2.0], [1.0, 2.2])
    0.0909...
    """
    rel = scaled_differences(np.ravel(a), np.ravel(b), atol=atol, zero_fraction=zero_fraction)
    return float(rel.max()) if rel.size else float("nan")


def _where(da, flat_index: int) -> str:
    """``dim=value`` of entry ``flat_index`` of DataArray ``da`` (its level among them)."""
    idx = np.unravel_index(flat_index, da.shape)
    parts = []
    for dim, i in zip(da.dims, idx, strict=True):
        value = da[dim].values[i] if dim in da.coords else i
        parts.append(f"{dim}={_fmt_key(value.item() if hasattr(value, 'item') else value)}")
    return ", ".join(parts)


def is_error_name(name: str) -> bool:
    """Whether a data variable is an error series (``error*`` or ``*_error``)."""
    return name.startswith("error") or name.endswith("_error")


def compare_errors(experiment: str, ds_a, ds_b, *, rtol: float = RTOL_ERROR,
                   atol: float = ATOL_ERROR) -> list[Row]:
    """Rows for every error series (:func:`is_error_name`) of two results of one experiment.

    Parameters
    ----------
    experiment : str
        Name shown in the rows.
    ds_a, ds_b : xarray.Dataset
        The two results; each variable is compared on the coordinate values both
        have (``xarray.align(join="inner")``).
    rtol, atol : float
        An entry agrees when ``|a - b| <= atol + rtol max(|a|, |b|)``.

    Returns
    -------
    list of Row
    """
    import xarray as xr

    names = sorted({str(v) for ds in (ds_a, ds_b) for v in ds.data_vars
                    if is_error_name(str(v))})
    tol = f"rtol {rtol:g}"
    rows = []
    stable = None                      # runs that blew up in neither result (module docstring)
    if "unstable_step" in ds_a.data_vars and "unstable_step" in ds_b.data_vars:
        sa, sb = xr.align(ds_a.unstable_step, ds_b.unstable_step, join="inner")
        if sa.size and set(sa.dims) == set(sb.dims):
            sb = sb.transpose(*sa.dims)
            steps = float(np.abs(sa.values - sb.values).max())
            rows.append(Row(experiment, "unstable_step", "unstable_step", steps, "exact",
                            "ok" if steps == 0 else "DIFFERS"))
            stable = (sa == -1) & (sb == -1)
    for name in names:
        if name not in ds_a.data_vars or name not in ds_b.data_vars:
            side = "A" if name in ds_a.data_vars else "B"
            rows.append(Row(experiment, name, "error", float("nan"), tol,
                            f"DIFFERS (only in {side})"))
            continue
        va, vb = ds_a[name], ds_b[name]
        if not (np.issubdtype(va.dtype, np.number) and np.issubdtype(vb.dtype, np.number)):
            continue
        if set(va.dims) != set(vb.dims):
            rows.append(Row(experiment, name, "error", float("nan"), tol,
                            "DIFFERS (dimensions differ)"))
            continue
        va, vb = xr.align(va, vb.transpose(*va.dims), join="inner")
        if stable is not None and set(stable.dims) <= set(va.dims):
            keep = xr.broadcast(xr.align(stable, va, join="right", fill_value=False)[0], va)[0]
            va, vb = va.where(keep), vb.where(keep)
        if va.size == 0:
            rows.append(Row(experiment, name, "error", float("nan"), tol, "not compared"))
            continue
        rels = scaled_differences(va.values, vb.values, atol=atol, zero_fraction=ZERO_FRACTION)
        worst = int(np.argmax(rels)) if rels.size else 0
        rel = float(rels.ravel()[worst]) if rels.size else 0.0
        rows.append(Row(experiment, name, "error", rel, tol,
                        "ok" if rel <= rtol else "DIFFERS",
                        where=_where(va, worst) if rel > 0 else ""))
    return rows


def compare_rate_tables(experiment: str, df_a: pd.DataFrame, df_b: pd.DataFrame, *,
                        atol: float = ATOL_ORDER) -> list[Row]:
    """Rows comparing the least-squares orders of every fitted series of two rate tables.

    Parameters
    ----------
    experiment : str
        Table name shown in the rows.
    df_a, df_b : pandas.DataFrame
        Rate tables (``tables/<name>.csv``); rows without ``lsq_order`` are ignored.
    atol : float
        Orders agree when they differ by at most ``atol``.

    Returns
    -------
    list of Row
        One per series: ``ok``/``DIFFERS`` when both sides fit the same levels (the
        same x values), ``not compared`` otherwise, ``only in A``/``only in B``
        when a series exists on one side.
    """
    tol = f"atol {atol:g}"
    fits = []
    for df in (df_a, df_b):
        if "lsq_order" not in df.columns:
            fits.append({})
            continue
        df = df[df["lsq_order"].notna()]
        keys = series_columns(df)
        groups = {}
        for key, g in (df.groupby(keys, sort=False, dropna=False) if keys else [((), df)]):
            key = key if isinstance(key, tuple) else (key,)
            label = series_label(dict(zip(keys, key, strict=True)))
            groups[label] = (np.sort(g["x"].to_numpy(float)), float(g["lsq_order"].iloc[0]))
        fits.append(groups)
    fa, fb = fits
    rows = []
    for label in list(fa) + [k for k in fb if k not in fa]:
        if label not in fb or label not in fa:
            side = "A" if label in fa else "B"
            rows.append(Row(experiment, label, "lsq_order", float("nan"), tol, f"only in {side}"))
            continue
        (xa, oa), (xb, ob) = fa[label], fb[label]
        if xa.shape != xb.shape or not np.allclose(xa, xb, rtol=1e-9, atol=0):
            rows.append(Row(experiment, label, "lsq_order", float("nan"), tol,
                            "not compared (levels differ)"))
            continue
        d = abs(oa - ob) if not (np.isnan(oa) and np.isnan(ob)) else 0.0
        rows.append(Row(experiment, label, "lsq_order", d, tol,
                        "ok" if d <= atol else "DIFFERS"))
    return rows


def _results(root: Path) -> dict[str, Path]:
    """experiment name -> ``<chapter>/<name>.nc`` under ``root``."""
    from nlsph.pipeline.io import result_files

    return {p.relative_to(root).as_posix(): p for p in result_files(root)}


def _tables(root: Path) -> dict[str, Path]:
    return {f"tables/{p.name}": p for p in sorted((root / "tables").glob("*.csv"))}


def _config_note(ds_a, ds_b) -> str | None:
    """Names of the config keys that differ, when the two runs had different configs."""
    try:
        ca, cb = (json.loads(d.attrs.get("config_json", "{}")) for d in (ds_a, ds_b))
    except (TypeError, ValueError):
        return None
    if ca == cb:
        return None
    keys = sorted(k for k in set(ca) | set(cb) if ca.get(k) != cb.get(k))
    return ", ".join(keys)


def compare_results(a, b, experiments=None, *, rtol_error: float = RTOL_ERROR,
                    atol_error: float = ATOL_ERROR, atol_order: float = ATOL_ORDER) -> Review:
    """Compare two results directories (see the module docstring for what and how).

    Parameters
    ----------
    a, b : path
        ``results/`` folders with ``<chapter>/<name>.nc`` and ``tables/<name>.csv``.
    experiments : iterable of str, optional
        Restrict to these experiment (and table) names; all by default.
    rtol_error, atol_error, atol_order : float
        Tolerances (defaults :data:`RTOL_ERROR`, :data:`ATOL_ERROR`, :data:`ATOL_ORDER`).

    Returns
    -------
    Review
        ``review.ok`` is False when anything disagrees.

    Examples
    --------
    >>> review = compare_results("build/quick/results", "results")  # doctest: +SKIP
    >>> print(format_review(review))  # doctest: +SKIP
    """
    from nlsph.pipeline.io import open_result

    a, b = Path(a), Path(b)
    for root in (a, b):
        if not root.is_dir():
            raise ValueError(f"results directory {root} does not exist")
    wanted = None if experiments is None else set(experiments)
    review = Review(a, b)
    for find, compare in ((_results, "nc"), (_tables, "csv")):
        fa, fb = find(a), find(b)
        if wanted is not None:
            fa = {k: v for k, v in fa.items() if Path(k).stem in wanted}
            fb = {k: v for k, v in fb.items() if Path(k).stem in wanted}
        review.only_a += [k for k in fa if k not in fb]
        review.only_b += [k for k in fb if k not in fa]
        for key in sorted(set(fa) & set(fb)):
            name = Path(key).stem
            if compare == "nc":
                ds_a, ds_b = open_result(fa[key]), open_result(fb[key])
                rows = compare_errors(name, ds_a, ds_b, rtol=rtol_error, atol=atol_error)
                note = _config_note(ds_a, ds_b)
                # keys that are not level coordinates of the result (N, delta[s]) make the runs
                # different computations: not comparable, unless the experiment was named
                other = [k for k in (note or "").split(", ") if k
                         and k not in ds_a.coords and k.removesuffix("s") not in ds_a.coords]
                for r in rows:
                    if r.failed and other and wanted is None:
                        r.verdict = f"not comparable (config differs: {', '.join(other)})"
                    elif r.failed and note:
                        r.verdict += f"; config differs: {note}"
                review.rows += rows
            else:
                df_a, df_b = pd.read_csv(fa[key]), pd.read_csv(fb[key])
                review.rows += compare_rate_tables(name, df_a, df_b, atol=atol_order)
    if wanted is not None:
        have = {Path(k).stem for k in _results(a)} & {Path(k).stem for k in _results(b)}
        have |= {Path(k).stem for k in _tables(a)} & {Path(k).stem for k in _tables(b)}
        review.missing_requested = sorted(wanted - have)
    return review




# ---------------------------------------------------------------- exact comparison of two runs
# `--exact`: two runs of the same code and config (SLURM against local, make test-slurm)
# must have computed every number the same; the review above compares errors and orders
# of runs whose configurations may differ.

# Attributes that describe the run, not the result.
PROVENANCE_ATTRS = {
    "created", "date_created", "date_modified", "date_issued", "history",
    "wall_time_s", "host_cpus", "host_cpu", "hostname", "git_commit", "git_dirty",
    "package_versions", "code_hash", "command",
    "source",            # "nlsph 0.1.0 (python 3.11.7), git <commit>"
}
# Timing and memory of the run, by the project's conventions: names ending in ``_s``
# (seconds: time_s, assemble_s, baseline_spread_s, ...) or starting with ``peak_rss``;
# variables whose units are a unit of time (the models' time is nondimensional, units
# "1", so "s"/"ns" is always wall time: run_time, ns_per_interaction, time_solve,
# level_time, ...); and ratios of wall times.
TIMING_NAME = re.compile(r"(_s$|^peak_rss)")
TIME_UNITS = {"s", "ms", "us", "ns", "seconds"}
FROM_WALL_TIMES = {"speedup_over_baseline"}   # baseline_time_s / time_s


# No estimate needs a tolerance of its own: scipy's onenormest and pyamg's spectral-radius
# estimate once drew from NumPy's unseeded global generator (1D particle condition numbers
# moved by up to 25 % between runs, 2D particle errors by 9e-11); every job now seeds it
# (nlsph.pipeline.jobs._seed_global_rngs) and the 1D ||A||_1 is exact, so reruns are bit-identical.


def is_timing(name: str, var) -> bool:
    """Whether ``var`` measures the run (wall time, memory) rather than the result."""
    return (bool(TIMING_NAME.search(name)) or name in FROM_WALL_TIMES
            or str(var.attrs.get("units", "")).strip() in TIME_UNITS)


def _same_attr(a, b) -> bool:
    try:
        return bool(np.array_equal(np.asarray(a), np.asarray(b)))
    except Exception:  # noqa: BLE001 - attributes of mixed types
        return str(a) == str(b)


def _attr_diffs(where: str, a: dict, b: dict) -> list[str]:
    out = []
    for key in sorted((set(a) | set(b)) - PROVENANCE_ATTRS):
        if key not in a or key not in b:
            out.append(f"{where}: attribute {key!r} only in {'first' if key in a else 'second'} run")
        elif not _same_attr(a[key], b[key]):
            out.append(f"{where}: attribute {key!r}: {str(a[key])[:60]!r} != {str(b[key])[:60]!r}")
    return out


def _value_diff(name: str, a: xr.DataArray, b: xr.DataArray, rtol: float) -> str | None:
    if a.dims != b.dims or a.shape != b.shape:
        return f"{name}: dims/shape {a.dims}{a.shape} != {b.dims}{b.shape}"
    x, y = a.values, b.values
    if x.dtype.kind in "fc" or y.dtype.kind in "fc":
        equal = np.isclose(x, y, rtol=rtol, atol=0.0, equal_nan=True) if rtol else (
            (x == y) | (np.isnan(x) & np.isnan(y)))
        if not np.all(equal):
            with np.errstate(divide="ignore", invalid="ignore"):
                rel = np.abs(x - y) / np.maximum(np.abs(x), np.abs(y))
            n_bad = int(np.size(equal) - np.count_nonzero(equal))
            return (f"{name}: {n_bad} of {np.size(equal)} values differ, "
                    f"max relative difference {np.nanmax(np.where(equal, 0.0, rel)):.3e}")
        return None
    if not np.array_equal(x, y):
        return f"{name}: values differ"
    return None


def _shape_diff(name: str, a, b) -> str | None:
    """Timing variables: same dimensions, shape and NaN pattern; values not compared."""
    if a.dims != b.dims or a.shape != b.shape:
        return f"{name}: dims/shape {a.dims}{a.shape} != {b.dims}{b.shape}"
    x, y = np.asarray(a.values), np.asarray(b.values)
    if x.dtype.kind in "fc" and not np.array_equal(np.isnan(x), np.isnan(y)):
        return f"{name}: NaN in different places"
    return None


def compare_file(fa: Path, fb: Path, rtol: float = 0.0) -> tuple[list[str], list[str], int]:
    """(differences, timing variables (values not compared), number of variables compared)."""
    diffs, skipped = [], []
    with xr.open_dataset(fa, decode_times=False) as a, xr.open_dataset(fb, decode_times=False) as b:
        a, b = a.load(), b.load()
        diffs += _attr_diffs("global", a.attrs, b.attrs)
        if dict(a.sizes) != dict(b.sizes):
            diffs.append(f"dimensions {dict(a.sizes)} != {dict(b.sizes)}")
        names_a, names_b = set(a.variables), set(b.variables)
        for name in sorted(names_a ^ names_b):
            diffs.append(f"{name}: only in {'first' if name in names_a else 'second'} run")
        compared = 0
        for name in sorted(names_a & names_b):
            if is_timing(name, a[name]) or is_timing(name, b[name]):
                skipped.append(name)
                msg = _shape_diff(name, a[name].variable, b[name].variable)
                if msg:
                    diffs.append(msg)
                continue
            msg = _value_diff(name, a[name].variable, b[name].variable, rtol)
            if msg:
                diffs.append(msg)
            diffs += _attr_diffs(name, a[name].attrs, b[name].attrs)
            compared += 1
    return diffs, skipped, compared


def compare_runs(first, second, rtol: float = 0.0) -> tuple[int, dict]:
    """Every netCDF file of two results directories, variable by variable (``--exact``).

    Prints one line per file and the differences; returns the exit status (1 when
    anything disagrees) and the counts (``--json``).  Each file must exist on both sides
    with the same variables, coordinates, dimensions, values (exact unless ``rtol``;
    NaN equals NaN) and attributes, except the provenance in :data:`PROVENANCE_ATTRS`
    and the values of timing variables (:func:`is_timing`: only their shape and NaN
    pattern).
    """
    first, second = Path(first), Path(second)
    files_a = {f.relative_to(first) for f in first.rglob("*.nc")}
    files_b = {f.relative_to(second) for f in second.rglob("*.nc")}
    problems: dict[str, list[str]] = {}
    if not files_a and not files_b:
        print(f"compare: no netCDF files under {first} or {second}")
        return 1, {"equal": False, "files": 0}
    for f in sorted(files_a ^ files_b):
        problems[str(f)] = [f"only in {first if f in files_a else second}"]
    n_vars = n_timing = 0
    for f in sorted(files_a & files_b):
        diffs, skipped, compared = compare_file(first / f, second / f, rtol)
        n_vars += compared
        n_timing += len(skipped)
        note = f" (timing, values not compared: {', '.join(skipped)})" if skipped else ""
        print(f"  {'DIFFERS' if diffs else 'equal  '}  {f}  {compared} variables{note}")
        if diffs:
            problems[str(f)] = diffs
    if problems:
        print(f"\ncompare: {first} and {second} DISAGREE in {len(problems)} file(s):")
        for f, diffs in problems.items():
            print(f"  {f}")
            for d in diffs:
                print(f"      {d}")
    counts = {"equal": not problems, "rtol": rtol, "files": len(files_a | files_b),
              "variables": n_vars, "timing_variables": n_timing, "differing_files": sorted(problems)}
    if problems:
        return 1, counts
    tol = "exactly" if not rtol else f"to rtol={rtol:g}"
    print(f"compare: {len(files_a)} netCDF files, {n_vars} variables and coordinates "
          f"equal {tol}; {n_timing} timing/memory variables: same shape and NaN pattern, "
          f"values not compared ({first} vs {second})")
    return 0, counts




def _shown_rows(rows: list[Row], all_rows: bool) -> list[Row]:
    """Compared rows as they are; the others counted per (experiment, quantity, verdict)."""
    if all_rows:
        return rows
    shown, groups = [], {}
    for r in rows:
        if r.failed or r.verdict == "ok":
            shown.append(r)
            continue
        key = (r.experiment, r.quantity, r.verdict, r.tolerance)
        if key not in groups:
            groups[key] = [Row(r.experiment, "", r.quantity, float("nan"), r.tolerance,
                               r.verdict), 0]
            shown.append(groups[key][0])
        groups[key][1] += 1
    for row, n in groups.values():
        row.series = f"({n} series)" if n > 1 else "(1 series)"
    return shown


def format_review(review: Review, all_rows: bool = False) -> str:
    """The review as a plain-text table, followed by the one-sided files and a verdict.

    Rows that were not compared (``not compared``, ``only in A/B``) are counted per
    experiment unless ``all_rows``.
    """
    head = ("experiment", "series", "quantity", "max difference", "tolerance", "verdict", "where")
    body = [(r.experiment, r.series, r.quantity,
             "" if np.isnan(r.max_difference) else f"{r.max_difference:.3g}",
             r.tolerance, r.verdict, r.where) for r in _shown_rows(review.rows, all_rows)]
    widths = [max([len(h)] + [len(row[i]) for row in body]) for i, h in enumerate(head)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    lines = [f"A = {review.a}", f"B = {review.b}",
             f"errors: |a - b| / max(|a|, |b|, {ZERO_FRACTION:g} x the series' largest |value|) "
             "at the coordinates both have, within rtol (and atol); orders: |a - b| within atol, "
             "where both fit the same levels; where: the coordinates of the largest difference",
             "", fmt.format(*head), fmt.format(*("-" * w for w in widths))]
    lines += [fmt.format(*row).rstrip() for row in body]
    for side, files in (("A", review.only_a), ("B", review.only_b)):
        if files:
            lines += ["", f"only in {side}: " + ", ".join(files)]
    if review.missing_requested:
        lines += ["", "requested but not on both sides: " + ", ".join(review.missing_requested)]
    n_bad = sum(r.failed for r in review.rows)
    if review.ok:
        verdict = f"AGREE: {review.compared} comparisons"
    elif review.compared == 0:
        verdict = "NOTHING COMPARED: no common error series or equal-level fits"
    else:
        verdict = f"DISAGREE: {n_bad} of {review.compared} comparisons"
    if review.missing_requested:
        verdict += f"; {len(review.missing_requested)} requested experiments missing"
    lines += ["", verdict]
    return "\n".join(lines)


def main(argv=None) -> int:
    """Command line: print the review of two results directories; 1 if they disagree."""
    parser = argparse.ArgumentParser(
        prog="python -m nlsph.publish.review",
        description="Compare the errors and fitted orders of two results directories.")
    parser.add_argument("a", type=Path, help="results directory A (e.g. a fresh run)")
    parser.add_argument("b", type=Path, help="results directory B (e.g. the archive)")
    parser.add_argument("--experiments", nargs="+", metavar="NAME",
                        help="compare only these experiments / tables")
    parser.add_argument("--rtol-error", type=float, default=RTOL_ERROR,
                        help=f"relative tolerance on errors (default {RTOL_ERROR:g})")
    parser.add_argument("--atol-error", type=float, default=ATOL_ERROR,
                        help=f"absolute floor on errors (default {ATOL_ERROR:g})")
    parser.add_argument("--atol-order", type=float, default=ATOL_ORDER,
                        help=f"absolute tolerance on fitted orders (default {ATOL_ORDER:g})")
    parser.add_argument("--all", action="store_true",
                        help="list every series, also those not compared")
    parser.add_argument("--exact", action="store_true",
                        help="two runs of the same code and config: every variable and attribute of "
                             "every netCDF file (timing variables: shape and NaN pattern only)")
    parser.add_argument("--rtol", type=float, default=0.0,
                        help="with --exact: relative tolerance on values (default: exact)")
    parser.add_argument("--json", type=Path, help="with --exact: also write the verdict and counts here")
    args = parser.parse_args(argv)
    if args.exact:
        for root in (args.a, args.b):
            if not root.is_dir():
                parser.error(f"results directory {root} does not exist")
        rc, counts = compare_runs(args.a, args.b, args.rtol)
        if args.json:
            args.json.write_text(json.dumps(counts, indent=1) + "\n")
        return rc
    try:
        review = compare_results(args.a, args.b, args.experiments, rtol_error=args.rtol_error,
                                 atol_error=args.atol_error, atol_order=args.atol_order)
    except ValueError as exc:
        parser.error(str(exc))
    print(format_review(review, all_rows=args.all))
    return 0 if review.ok else 1


if __name__ == "__main__":
    sys.exit(main())
