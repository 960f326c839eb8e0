"""Benchmark of the chapter-4 1D experiments: ``python -m nlsph.ch4.dirichlet1d.benchmark``.

Runs each banded-solve experiment of the ``ch4_1d`` config block once (``dirichlet_1d``,
``dirichlet_1d_hypotheses``, ``dirichlet_1d_truncation``; the block's other experiments,
stress tests, work-precision and particle schemes, are timed by their own jobs' stamps
and ``benchmark:`` files) and writes ``results/benchmarks/ch4_1d.csv``: wall and CPU time per job, the number of banded
solves and of unknowns solved for, unknowns per second, and the load average at the
start (the machine is shared, so timings are noisy).
"""

from __future__ import annotations

import argparse
import importlib
import os
import time
from pathlib import Path

import pandas as pd
import yaml

from .checks import EXPERIMENTS

REPO = Path(__file__).resolve().parents[4]


def main(config=REPO / "config" / "config.yaml", out=REPO / "results" / "benchmarks" / "ch4_1d.csv"):
    """Time every ch4_1d experiment of ``config`` and write the CSV ``out``."""
    block = yaml.safe_load(Path(config).read_text())["ch4_1d"]
    rows = []
    for name, cfg in block.items():
        if name not in EXPERIMENTS:
            continue
        mod = importlib.import_module(EXPERIMENTS[name])
        load = os.getloadavg()[0]
        t0, c0 = time.perf_counter(), time.process_time()
        ds = mod.run(cfg)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        n_unk = int(ds.attrs.get("n_unknowns", 0))
        rows.append({"job": name, "wall_s": wall, "cpu_s": cpu, "n_solves": int(ds.attrs.get("n_solves", 0)),
                     "n_unknowns": n_unk, "unknowns_per_s": n_unk / wall if n_unk else float("nan"),
                     "load_avg_1min": load, "cpus": os.cpu_count()})
    df = pd.DataFrame(rows)
    total = {"job": "total", "wall_s": df.wall_s.sum(), "cpu_s": df.cpu_s.sum(),
             "n_solves": df.n_solves.sum(), "n_unknowns": df.n_unknowns.sum(),
             "unknowns_per_s": df.n_unknowns.sum() / df.wall_s.sum(),
             "load_avg_1min": os.getloadavg()[0], "cpus": os.cpu_count()}
    df = pd.concat([df, pd.DataFrame([total])], ignore_index=True)
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(out, index=False, float_format="%.4g")
    return df


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=REPO / "config" / "config.yaml")
    ap.add_argument("--out", default=REPO / "results" / "benchmarks" / "ch4_1d.csv")
    a = ap.parse_args()
    print(main(a.config, a.out).to_string(index=False))
