"""Wall time of each chapter's full-config set, run from scratch with `snakemake -j2`.

Usage: .venv/bin/python workflow/scripts/benchmark.py [chapter ...]
Writes results/benchmarks/wall_time.csv (chapter, targets, wall seconds, cores) and
leaves the per-job `benchmark:` files and the chapter summaries (e.g. ch2.csv) in
build/benchmark/results/benchmarks/.
"""
import csv
import os
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
# chapter -> the final targets that stand for its whole set
SETS = {
    "ch2": ["results/benchmarks/ch2.csv", "figures/fig2_5.pdf"],
}


def main(chapters):
    work = REPO / "build" / "benchmark"
    rows = []
    for ch in chapters or SETS:
        targets = SETS[ch]
        cmd = [str(SNAKEMAKE), "-s", str(REPO / "Snakefile"), "-j2", "--forceall", "-q",
               "--directory", str(work), *targets]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, cwd=REPO)
        wall = time.perf_counter() - t0
        rows.append({"chapter": ch, "targets": " ".join(targets), "wall_time_s": round(wall, 2),
                     "cores": 2, "cpu_count": os.cpu_count()})
        print(f"{ch}: {wall:.1f} s")
    out = REPO / "results" / "benchmarks" / "wall_time.csv"
    out.parent.mkdir(parents=True, exist_ok=True)
    with out.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main(sys.argv[1:])
