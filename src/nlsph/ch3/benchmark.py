"""Chapter-3 speed summary: wall time per experiment and symbol evaluations per second.

``benchmark_table(paths, out_csv)`` reads the result files (wall time of ``run``) and
the Snakemake ``benchmark:`` files beside them (job time including interpreter start),
and measures the throughput of ``half_disk_symbol`` (evaluations of the 2-vector
``lam^n_delta(xi)`` per second) on a (2K+1) x (2K+1) lattice times ``n_count`` unit
vectors, per kernel and delta, plus the direct 2D quadrature for contrast.  The sizes
are the config entry ``ch3.benchmark_ch3`` (the paper config: K = 64, a 129 x 129
lattice, 16 vectors, best of 3; the quick config measures a smaller lattice, whose
arrays stay in cache, so its throughput reads higher).  Run standalone with
``python -m nlsph.ch3.benchmark [results/ch3/*.nc]``.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from nlsph.pipeline.io import open_result, wall_time
from . import symbols
from .kernels import REGISTRY


def symbol_throughput(K: int = 64, n_count: int = 16, deltas=(0.1, 0.4), repeats: int = 3):
    """Rows (kernel, delta, evaluations, seconds, evaluations per second) for the Jacobi-Anger path."""
    r = np.arange(-K, K + 1).astype(float)
    xi = np.stack(np.meshgrid(r, r, indexing="ij"), axis=-1).reshape(-1, 2)
    th = 2 * np.pi * np.arange(n_count) / n_count
    rows = []
    for name in REGISTRY:
        for d in deltas:
            best = np.inf
            for _ in range(repeats):
                t0 = time.perf_counter()
                symbols.half_disk_symbol(xi[None], th[:, None], name, d)
                best = min(best, time.perf_counter() - t0)
            n = xi.shape[0] * n_count
            rows.append({"kind": "symbol", "name": name, "delta": d, "evaluations": n,
                         "seconds": best, "per_second": n / best})
    xs = xi[:: max(1, xi.shape[0] // 200)][:200]
    t0 = time.perf_counter()
    symbols.half_disk_symbol_quadrature(xs, 0.3, "constant", 0.4, q_r=120, q_theta=160)
    dt = time.perf_counter() - t0
    rows.append({"kind": "symbol_2d_quadrature", "name": "constant", "delta": 0.4,
                 "evaluations": xs.shape[0], "seconds": dt, "per_second": xs.shape[0] / dt})
    return rows


def benchmark_table(paths, out_csv, **sizes) -> pd.DataFrame:
    """Experiment wall times (run and Snakemake job) and symbol throughput, written to
    ``out_csv``; ``sizes`` (K, n_count, deltas, repeats) go to :func:`symbol_throughput`."""
    rows = []
    for p in paths:
        p = Path(p)
        ds = open_result(p)
        name = ds.attrs["experiment"]
        tsv = p.parents[1] / "benchmarks" / f"{name}.tsv"
        job = float(pd.read_csv(tsv, sep="\t")["s"].iloc[-1]) if tsv.exists() else np.nan
        rows.append({"kind": "experiment", "name": name, "seconds": wall_time(p),
                     "job_seconds": job})
    if rows:
        rows.append({"kind": "experiment_total", "name": "ch3",
                     "seconds": sum(r["seconds"] for r in rows),
                     "job_seconds": sum(r["job_seconds"] for r in rows)})
    rows += symbol_throughput(**sizes)
    out = pd.DataFrame(rows)
    out["load_avg_1min"] = os.getloadavg()[0]
    out["cpus"] = os.cpu_count()
    Path(out_csv).parent.mkdir(parents=True, exist_ok=True)
    out.to_csv(out_csv, index=False, float_format="%.6g")
    return out


if __name__ == "__main__":
    paths = sys.argv[1:] or sorted(Path("results/ch3").glob("*.nc"))
    print(benchmark_table(paths, "results/benchmarks/ch3.csv").to_string())
