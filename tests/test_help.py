"""`make help` quotes the benchmark's wall times (workflow/scripts/help_times.py)."""

import importlib.util
import subprocess

from conftest import REPO

_spec = importlib.util.spec_from_file_location("help_times", REPO / "workflow" / "scripts" / "help_times.py")
help_times = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(help_times)


def test_placeholders_are_filled_from_the_benchmark_table(tmp_path):
    table = tmp_path / "wall_time.csv"
    table.write_text("run,config,wall_time_s\nquick-warm,config/quick.yaml,28.7\nall-cold,c,94.9\n")
    times = help_times.wall_times(table)
    assert times == {"quick-warm": "28.7", "all-cold": "94.9"}
    assert help_times.fill("quick ({quick-warm}, {quick-cold})", times) == "quick (28.7 s, ? s)"
    assert help_times.wall_times(tmp_path / "missing.csv") == {}


def test_make_help_quotes_the_archived_benchmark():
    times = help_times.wall_times()
    out = subprocess.run(["make", "-s", "help"], cwd=REPO, capture_output=True, text=True, check=True).stdout
    quick = next(line for line in out.splitlines() if line.startswith("quick "))
    assert "{" not in out and "seconds" not in quick
    if times:
        assert f"{times['quick-warm']} s" in quick and f"{times['quick-cold']} s" in quick
