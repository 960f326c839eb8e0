"""`make help`: the target list (stdin) with ``{run}`` replaced by that run's measured
wall time, from results/benchmarks/wall_time.csv (``make benchmark``: the median of its
rounds, e.g. ``{quick-warm}`` -> ``28.7 s``).  Standard library only: `make help` needs
no .venv."""

import csv
import re
import sys
from pathlib import Path

CSV = Path(__file__).resolve().parents[2] / "results" / "benchmarks" / "wall_time.csv"


def wall_times(path=CSV) -> dict[str, str]:
    """run -> wall_time_s of the benchmark table ({} if there is none)."""
    try:
        with open(path, newline="") as f:
            return {r["run"]: r["wall_time_s"] for r in csv.DictReader(f) if r.get("wall_time_s")}
    except (OSError, KeyError, csv.Error):
        return {}


def fill(text: str, times: dict[str, str]) -> str:
    """``{run}`` -> ``<seconds> s``, or ``? s`` for a run the table does not have."""
    return re.sub(r"\{([a-z0-9_-]+)\}", lambda m: f"{times[m[1]]} s" if m[1] in times else "? s", text)


if __name__ == "__main__":
    sys.stdout.write(fill(sys.stdin.read(), wall_times()))
