"""Check that two runs of the pipeline computed the same numbers.

    python workflow/slurm/compare_results.py build/slurm build/slurm-local

Every netCDF file under <run>/results must exist in both runs with the same data
variables, coordinates, dimensions and values (NaN equals NaN; exact by default,
``--rtol`` to allow round-off). Provenance that legitimately differs between two runs
is ignored: the attributes in PROVENANCE_ATTRS, and the values of the timing/memory
variables (see :func:`is_timing`): wall times and peak memory of the run, and
quantities computed from them. Of those only the dimensions, shape and where they
are NaN (e.g. a baseline not run) are compared. Every other attribute must match as
well. Exit status 1 and a table of the differences when anything disagrees, 0
otherwise.
"""
from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

import numpy as np
import xarray as xr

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


def compare_file(fa: Path, fb: Path, rtol: float) -> tuple[list[str], list[str], int]:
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


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("first", type=Path, help="run directory (holds results/)")
    p.add_argument("second", type=Path, help="run directory to compare with")
    p.add_argument("--rtol", type=float, default=0.0, help="relative tolerance (default: exact)")
    p.add_argument("--json", type=Path, help="also write the verdict and counts to this JSON file")
    args = p.parse_args(argv)
    rc, counts = _compare(args)
    if args.json:
        args.json.write_text(json.dumps(counts, indent=1) + "\n")
    return rc


def _compare(args):
    """Compare the two runs; returns the exit status and the counts for ``--json``."""
    files_a = {f.relative_to(args.first) for f in (args.first / "results").rglob("*.nc")}
    files_b = {f.relative_to(args.second) for f in (args.second / "results").rglob("*.nc")}
    problems: dict[str, list[str]] = {}
    if not files_a and not files_b:
        print(f"compare: no netCDF files under {args.first}/results or {args.second}/results")
        return 1, {"equal": False, "files": 0}
    for f in sorted(files_a ^ files_b):
        problems[str(f)] = [f"only in {args.first if f in files_a else args.second}"]
    n_vars = n_timing = 0
    for f in sorted(files_a & files_b):
        diffs, skipped, compared = compare_file(args.first / f, args.second / f, args.rtol)
        n_vars += compared
        n_timing += len(skipped)
        note = f" (timing, values not compared: {', '.join(skipped)})" if skipped else ""
        print(f"  {'DIFFERS' if diffs else 'equal  '}  {f}  {compared} variables{note}")
        if diffs:
            problems[str(f)] = diffs
    if problems:
        print(f"\ncompare: {args.first} and {args.second} DISAGREE in {len(problems)} file(s):")
        for f, diffs in problems.items():
            print(f"  {f}")
            for d in diffs:
                print(f"      {d}")
    counts = {"equal": not problems, "rtol": args.rtol, "files": len(files_a | files_b),
              "variables": n_vars, "timing_variables": n_timing, "differing_files": sorted(problems)}
    if problems:
        return 1, counts
    tol = "exactly" if not args.rtol else f"to rtol={args.rtol:g}"
    print(f"compare: {len(files_a)} netCDF files, {n_vars} variables and coordinates "
          f"equal {tol}; {n_timing} timing/memory variables: same shape and NaN pattern, "
          f"values not compared ({args.first} vs {args.second})")
    return 0, counts


if __name__ == "__main__":
    sys.exit(main())
