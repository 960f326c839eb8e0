"""Wall time of whole pipeline runs and of each chapter, each measured from the outside.

Usage: .venv/bin/python workflow/scripts/benchmark.py [--repeats N] [run ...]
(default: every run, three times; named runs replace their rows of wall_time.csv and
keep the others')

Runs (all ``snakemake -j2``, in build/benchmark/, one after another):

``all-cold``    config.yaml, every target, in a fresh directory: no results and an empty
                numba cache (what a fresh clone pays once);
``all-warm``    the same directory again with ``--forceall``: every job reruns, the
                compiled kernels load from the cache;
``quick-cold``, ``quick-warm``   the same for config/quick.yaml;
``chapter-<block>``   one chapter's targets (``chapter_ch2`` ...), ``--forceall``, warm.

The named runs are repeated N times, one round after another (so that the VM's drift
falls on every run alike, not on one), and each row reports the median wall time, the
fastest and slowest run and every run's time, and the median job time.  On the shared
2-core VM this was built on one run of the same tree varied by up to 15 %, so a
single run could both meet and miss a target.

Writes results/benchmarks/wall_time.csv: run, config, targets, numba cache, median wall
time and its range, the sum of the jobs' own times from their stamps (start-up to output
written), their CPU seconds and their JIT phases (medians), the number of jobs, the
repeats, the cores and the CPU (:func:`nlsph.pipeline.io.cpu_model`; rows measured on different
processors do not compare), the project's targets (whole DAG <= 90 s, quick <= 30 s)
and the commit. The README's "pipeline
wall time" block is generated from it. The chapters' per-job ``benchmark:`` files stay
in the run directories (from the last round).
"""
import argparse
import csv
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

from nlsph.pipeline.io import cpu_model

REPO = Path(__file__).resolve().parents[2]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
WORK = REPO / "build" / "benchmark"
FULL, QUICK = REPO / "config" / "config.yaml", REPO / "config" / "quick.yaml"
TARGET_S = {"all": 90.0, "quick": 30.0}        # the project's targets: whole DAG <= 90 s, quick config <= 30 s
CHAPTERS = ("ch2", "ch3", "ch4_1d", "ch4_2d")
# run -> (config, targets, directory, fresh directory?); the numba cache column is what the
# directory held when the run started (a "-warm" run on a new directory starts empty)
RUNS = {"all-cold": (FULL, ["all"], "full", True), "all-warm": (FULL, ["all"], "full", False),
        "quick-cold": (QUICK, ["all"], "quick", True), "quick-warm": (QUICK, ["all"], "quick", False),
        **{f"chapter-{ch}": (FULL, [f"chapter_{ch}"], "full", False) for ch in CHAPTERS}}


def job_times(results: Path) -> tuple[float, float, float, int]:
    """Sum of the jobs' own wall times (the phases of their timing files,
    results/benchmarks/<rule>[/<level>].json), CPU seconds and JIT phases (numba's cache
    loaded, or the kernels compiled), and the job count."""
    wall = cpu = jit = 0.0
    n = 0
    for js in results.rglob("benchmarks/**/*.json"):
        try:
            timing = json.loads(js.read_text()).get("timing")
        except (OSError, ValueError, AttributeError):
            continue
        if not timing:
            continue
        wall += sum(timing.get(k, 0.0) for k in ("startup_s", "inputs_s", "jit_s", "compute_s", "write_s"))
        cpu += timing.get("cpu_s", 0.0)
        jit += timing.get("jit_s", 0.0)
        n += 1
    return wall, cpu, jit, n


def _git(*args) -> str:
    return subprocess.run(["git", *args], cwd=REPO, capture_output=True, text=True).stdout.strip()


def run(name: str) -> dict:
    config, targets, sub, fresh = RUNS[name]
    work = WORK / sub
    if fresh and work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True, exist_ok=True)
    cache = work / ".snakemake" / "numba-cache"         # the jobs' NUMBA_CACHE_DIR (set below)
    warm = cache.is_dir() and any(cache.rglob("*.nbi"))
    stamps = work / "results" / "stamps"
    if stamps.exists():                         # count only this run's jobs: every job reruns,
        shutil.rmtree(stamps)                   # and the timing files are this run's alone
    for js in (work / "results" / "benchmarks").rglob("*.json"):
        js.unlink()
    cmd = [str(SNAKEMAKE), "-s", str(REPO / "Snakefile"), "-j2", "-q", "--configfile", str(config),
           "--directory", str(work), *([] if fresh else ["--forceall"]), *targets]
    t0 = time.perf_counter()
    # a cache of this run's own, emptied with its directory for a fresh round (the
    # pipeline's default is a per-user cache shared by every checkout: common.smk)
    subprocess.run(cmd, check=True, cwd=REPO, env=dict(os.environ, NUMBA_CACHE_DIR=str(cache)))
    wall = time.perf_counter() - t0
    jt, cpu, jit, n = job_times(work / "results")
    print(f"{name}: {wall:.1f} s wall, {jt:.1f} s of job time, {jit:.1f} s of it JIT ({n} jobs)", flush=True)
    return {"wall": wall, "job": jt, "cpu": cpu, "jit": jit, "jobs": n, "warm": warm}


def row(name: str, runs: list[dict]) -> dict:
    """One CSV row from the repeats of one run: medians, the wall-time range and every time."""
    config, targets, _sub, _fresh = RUNS[name]
    walls = [r["wall"] for r in runs]
    kind = "quick" if config == QUICK else ("all" if targets == ["all"] else "chapter")
    return {"run": name, "config": config.relative_to(REPO).as_posix(), "targets": " ".join(targets),
            "numba_cache": "warm" if runs[0]["warm"] else "empty",
            "wall_time_s": round(statistics.median(walls), 1),
            "wall_min_s": round(min(walls), 1), "wall_max_s": round(max(walls), 1),
            "wall_times_s": " ".join(f"{w:.1f}" for w in walls),
            "job_time_s": round(statistics.median(r["job"] for r in runs), 1),
            "job_cpu_s": round(statistics.median(r["cpu"] for r in runs), 1),
            "job_jit_s": round(statistics.median(r["jit"] for r in runs), 1),
            "jobs": runs[-1]["jobs"], "repeats": len(runs), "cores": os.cpu_count(), "cpu": cpu_model(),
            "target_s": TARGET_S.get(kind, ""), "commit": _git("rev-parse", "--short", "HEAD"),
            "dirty": bool(_git("status", "--porcelain", "--untracked-files=no", "src", "config",
                               "Snakefile", "workflow/rules", "workflow/scripts"))}


def main(argv):
    ap = argparse.ArgumentParser(description="wall time of whole pipeline runs (make benchmark)")
    ap.add_argument("--repeats", type=int, default=3, help="rounds of the named runs (default 3)")
    ap.add_argument("runs", nargs="*", help=f"runs to time (default: all of {list(RUNS)})")
    args = ap.parse_args(argv)
    names = args.runs or list(RUNS)
    unknown = sorted(set(names) - set(RUNS))
    if unknown:
        raise SystemExit(f"unknown run(s) {unknown}; known: {list(RUNS)}")
    if args.repeats < 1:
        raise SystemExit(f"--repeats must be at least 1, got {args.repeats}")
    timed = {n: [] for n in names}
    for _ in range(args.repeats):
        for n in names:
            timed[n].append(run(n))
    new = {n: row(n, timed[n]) for n in names}
    out = REPO / "results" / "benchmarks" / "wall_time.csv"
    out.parent.mkdir(parents=True, exist_ok=True)
    old = {}
    if out.exists():                    # rerunning some runs keeps the others' rows
        with out.open(newline="") as fh:
            old = {r["run"]: r for r in csv.DictReader(fh)}
    fields = list(next(iter(new.values())))
    rows = [new.get(n) or old[n] for n in RUNS if n in new or n in old]
    with out.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {out.relative_to(REPO)}")


if __name__ == "__main__":
    main(sys.argv[1:])
