"""Generated summary (nlsph.publish.summary) and README blocks (workflow/scripts/update_readme.py)
on small synthetic results."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from nlsph.pipeline import io
from nlsph.publish import summary
from nlsph.analysis.rates import series_rows, write_table

REPO = Path(__file__).resolve().parents[1]
SCRIPT = REPO / "workflow" / "scripts" / "update_readme.py"


@pytest.fixture
def results(tmp_path) -> Path:
    root = tmp_path / "results"
    deltas = np.array([0.2, 0.1, 0.05, 0.025])
    # order 2 at the coarse levels, order 1 on the finest three: lsq ~1.3, finest 3 = 1
    bent = np.array([0.4, 0.1, 0.05, 0.025])
    rows = (series_rows({"method": "proposed", "kernel": "constant"}, deltas, 3 * deltas**2,
                        2, (1.85, 2.15), "delta")
            + series_rows({"method": "constant", "kernel": "constant"}, deltas, bent,
                          1, (0.9, 1.2), "delta"))
    df = pd.DataFrame(rows)
    df["time_s"] = 0.5
    write_table(df, root / "tables" / "demo_rates.csv", root / "tables" / "demo_rates.md",
                title="Prop 99: demo orders")
    ds = xr.Dataset({"error": (("delta",), deltas)}, {"delta": deltas})
    nc = io.write_netcdf(ds, root / "ch9" / "demo_rates.nc", experiment="demo_rates", cfg={})
    io.write_timing(io.timing_path(nc), {"wall_time_s": 12.5})      # results/benchmarks/demo_rates.json
    # a table without a result file, and one without fitted orders
    two = pd.DataFrame(series_rows({"path": "4h"}, [0.1, 0.05], [0.2, 0.1], 1, (0.8, 1.2), "h"))
    write_table(two, root / "tables" / "orphan.csv", root / "tables" / "orphan.md",
                title="Orphan claim")
    pd.DataFrame({"delta": [0.1], "value": [1.0]}).to_csv(root / "tables" / "plain.csv",
                                                          index=False)
    return root


def test_build_summary(results):
    df = summary.build_summary(results)
    assert list(df.columns) == list(summary.COLUMNS)
    assert list(df["experiment"]) == ["demo_rates", "demo_rates", "orphan"]
    p, c, o = (df.iloc[i] for i in range(3))
    assert p["chapter"] == "ch9" and p["claim"] == "Prop 99: demo orders"
    assert p["series"] == "method=proposed, kernel=constant"
    assert p["order_all"] == pytest.approx(2.0) and p["order_finest3"] == pytest.approx(2.0)
    assert p["verdict"] == "pass" and p["window"] == "[1.85, 2.15]"
    assert p["wall_time_s"] == pytest.approx(12.5) and p["n_levels"] == 4
    assert c["order_finest3"] == pytest.approx(1.0)
    assert c["order_all"] > 1.2 and c["verdict"] == "FAIL"
    assert o["chapter"] == "" and np.isnan(o["wall_time_s"]) and np.isnan(o["order_finest3"])


def test_write_summary(results):
    csv, md = summary.write_summary(results)
    assert csv == results / "summary.csv" and md == results / "summary.md"
    back = pd.read_csv(csv)
    assert len(back) == 3 and set(back["verdict"]) == {"pass", "FAIL"}
    text = md.read_text()
    assert text.startswith("# ") and text.count("\n| ch9 |") == 2
    assert "| FAIL |" in text and "Prop 99: demo orders" in text


def test_at_a_glance(results):
    text = summary.at_a_glance(summary.build_summary(results))
    lines = text.splitlines()
    assert len(lines) == 4  # header, rule, one row per experiment
    row = next(ln for ln in lines if "demo_rates" in ln)
    assert "1 pass, 1 FAIL (of 2)" in row and "12.5 s" in row and "1–2" in row


README = """# Title

intro, not generated
<!-- BEGIN generated:results-at-a-glance -->
stale text
<!-- END generated:results-at-a-glance -->
middle
<!-- BEGIN generated:series-orphan -->
<!-- END generated:series-orphan -->
end
"""


def test_update_blocks(results):
    summary.write_summary(results)
    new = summary.update_blocks(README, results)
    assert "stale text" not in new and "`demo_rates`" in new
    assert new.startswith("# Title\n\nintro, not generated\n<!-- BEGIN generated:results")
    assert "middle\n" in new and new.endswith("<!-- END generated:series-orphan -->\nend\n")
    assert "| path=4h |" in new.split("series-orphan")[1]
    assert summary.update_blocks(new, results) == new  # idempotent


def test_bad_markers(results):
    with pytest.raises(ValueError, match="unmatched"):
        summary.update_blocks("<!-- BEGIN generated:results-at-a-glance -->\n", results)
    with pytest.raises(ValueError, match="unknown README block"):
        summary.update_blocks("<!-- BEGIN generated:nope -->\n<!-- END generated:nope -->",
                              results)


def run_script(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True,
                          text=True)


def test_update_readme_script_check(results, tmp_path):
    summary.write_summary(results)
    readme = tmp_path / "README.md"
    readme.write_text(README)
    out = run_script("--readme", readme, "--results", results, "--check")
    assert out.returncode == 1 and "stale text" in out.stdout
    assert readme.read_text() == README  # --check writes nothing
    assert run_script("--readme", readme, "--results", results).returncode == 0
    assert "stale text" not in readme.read_text()
    assert run_script("--readme", readme, "--results", results, "--check").returncode == 0


def test_repository_documents_match_archive():
    """The generated blocks and inline values of README.md and docs/*.md agree with the
    archived results (the script's default documents)."""
    out = run_script("--results", REPO / "results", "--check")
    assert out.returncode == 0, out.stdout + out.stderr


def test_update_readme_script_updates_every_document_it_is_given(results, tmp_path):
    summary.write_summary(results)
    docs = [tmp_path / "README.md", tmp_path / "ch9.md"]
    for doc in docs:
        doc.write_text(README)
    out = run_script(*docs, "--results", results, "--check")
    assert out.returncode == 1 and all(str(doc) in out.stderr for doc in docs)
    assert run_script(*docs, "--results", results).returncode == 0
    assert all("stale text" not in doc.read_text() for doc in docs)


def test_default_documents_are_the_readme_and_docs():
    sys.path.insert(0, str(SCRIPT.parent))
    try:
        import update_readme
    finally:
        sys.path.remove(str(SCRIPT.parent))
    names = [p.relative_to(REPO).as_posix() for p in update_readme.documents()]
    assert names[0] == "README.md" and "docs/ch2.md" in names and "docs/ch4.md" in names
    assert not any(n.startswith("docs/notes/") for n in names)


def test_inline_values_are_recomputed(results):
    """A number quoted in prose is replaced by what the results give, wherever it sits."""
    summary.write_summary(results)
    text = ("order <!--v f(order(\"demo_rates\", \"method=proposed\"), \".2f\") -->9.99<!--/v--> and "
            "<!--v orders(\"demo_rates\", \"kernel=constant, method!=proposed\", fit=\"finest3\") -->x<!--/v-->, "
            "error <!--v f(at(\"demo_rates\", \"method == 'proposed'\"), \".3g\") -->0<!--/v--> "
            "<!--v seq(nc(\"demo_rates\").error, \"g\", \", \") -->?<!--/v-->")
    new = summary.update_blocks(text, results)
    plain = summary.INLINE_RE.sub(lambda m: m["body"], new)
    assert plain == "order 2.00 and 1.00, error 0.00187 0.2, 0.1, 0.05, 0.025"
    assert summary.update_blocks(new, results) == new            # idempotent


def test_inline_value_errors_name_the_expression(results):
    summary.write_summary(results)
    with pytest.raises(ValueError, match=r"order\(\"demo_rates\"\).*2 summary rows"):
        summary.update_blocks("<!--v order(\"demo_rates\") -->1<!--/v-->", results)
    with pytest.raises(ValueError, match="no summary row"):
        summary.update_blocks("<!--v orders(\"nope\") -->1<!--/v-->", results)
    with pytest.raises(ValueError, match="unmatched inline-value markers"):
        summary.update_blocks("<!--v orders(\"demo_rates\") -->1", results)


def test_inline_record_reads_a_json_beside_the_results(results):
    # a run outside the archive (make test-slurm) is quoted from the record it wrote
    note = results.parent / "docs" / "notes" / "run.json"
    note.parent.mkdir(parents=True, exist_ok=True)
    note.write_text('{"jobs_completed": 118, "comparison": {"variables": 632}}')
    text = ('<!--v record("docs/notes/run.json")["jobs_completed"] -->0<!--/v--> jobs, '
            '<!--v record("docs/notes/run.json")["comparison"]["variables"] -->0<!--/v--> variables')
    plain = summary.INLINE_RE.sub(lambda m: m["body"], summary.update_blocks(text, results))
    assert plain == "118 jobs, 632 variables"
    with pytest.raises(ValueError, match="missing.json"):
        summary.update_blocks('<!--v record("docs/notes/missing.json") -->0<!--/v-->', results)


def test_pipeline_wall_time_block_says_whether_each_target_is_met(tmp_path):
    assert "make benchmark" in summary.render_block("pipeline-wall-time", tmp_path)
    (tmp_path / "benchmarks").mkdir()
    pd.DataFrame([
        {"run": "all-warm", "config": "config/config.yaml", "targets": "all", "numba_cache": "warm",
         "wall_time_s": 136.0, "job_time_s": 246.5, "job_cpu_s": 200.0, "jobs": 131, "cores": 2,
         "target_s": 90.0, "commit": "abc1234", "dirty": False},
        {"run": "quick-warm", "config": "config/quick.yaml", "targets": "all", "numba_cache": "warm",
         "wall_time_s": 29.0, "job_time_s": 50.0, "job_cpu_s": 40.0, "jobs": 118, "cores": 2,
         "target_s": 30.0, "commit": "abc1234", "dirty": True},
        {"run": "chapter-ch2", "config": "config/config.yaml", "targets": "chapter_ch2",
         "numba_cache": "warm", "wall_time_s": 20.0, "job_time_s": 35.0, "job_cpu_s": 30.0, "jobs": 30,
         "cores": 2, "target_s": "", "commit": "abc1234", "dirty": False},
    ]).to_csv(tmp_path / "benchmarks" / "wall_time.csv", index=False)
    rows = summary.render_block("pipeline-wall-time", tmp_path).splitlines()[2:]
    assert rows[0].startswith("| all-warm |")
    assert "| 136.0 | (1 run) | 246.5 | - | 131 | ≤ 90 s: not met | abc1234 | - |" in rows[0]  # no JIT, CPU
    assert "≤ 30 s: met | abc1234 (dirty) |" in rows[1]
    assert rows[2].endswith("| 30 |  | abc1234 | - |")


def test_pipeline_wall_time_block_reports_the_median_and_how_many_runs_met_the_target(tmp_path):
    (tmp_path / "benchmarks").mkdir()
    pd.DataFrame([
        {"run": "all-warm", "config": "config/config.yaml", "targets": "all", "numba_cache": "warm",
         "wall_time_s": 88.0, "wall_min_s": 84.0, "wall_max_s": 95.0, "wall_times_s": "95.0 84.0 88.0",
         "job_time_s": 160.0, "job_cpu_s": 150.0, "job_jit_s": 1.5, "jobs": 131, "repeats": 3, "cores": 2,
         "target_s": 90.0, "commit": "abc1234", "dirty": False},
        {"run": "quick-warm", "config": "config/quick.yaml", "targets": "all", "numba_cache": "warm",
         "wall_time_s": 31.0, "wall_min_s": 29.0, "wall_max_s": 33.0, "wall_times_s": "29.0 31.0 33.0",
         "job_time_s": 50.0, "job_cpu_s": 40.0, "job_jit_s": 19.0, "jobs": 118, "repeats": 3, "cores": 2,
         "target_s": 30.0, "commit": "abc1234", "dirty": False, "cpu": "AMD EPYC (avx2)"},
    ]).to_csv(tmp_path / "benchmarks" / "wall_time.csv", index=False)
    rows = summary.render_block("pipeline-wall-time", tmp_path).splitlines()[2:]
    assert "| 88.0 | 84.0–95.0 (3 runs) | 160.0 | 1.5 | 131 | ≤ 90 s: met (2 of 3 runs) |" in rows[0]
    assert "| 31.0 | 29.0–33.0 (3 runs) | 50.0 | 19.0 | 118 | ≤ 30 s: not met (1 of 3 runs) |" in rows[1]
    assert rows[0].endswith("| abc1234 | - |") and rows[1].endswith("| abc1234 | AMD EPYC (avx2) |")


def test_ch2_interactions_block_takes_the_finest_N_and_the_slower_scheme(tmp_path):
    assert "not computed" in summary.render_block("ch2-interactions", tmp_path)
    (tmp_path / "benchmarks").mkdir()
    rows = []
    for exp, path, ns in (("model1_fixed", None, (3.0, 1.2, 1.3)), ("model2_ac", "sqrt_h", (4.0, 1.9, 2.1)),
                          ("model2_ac", "4h", (6.0, 3.5, 3.6)), ("model1_ac", "h2", (12.0, 9.5, 9.9)),
                          ("stress_cfl", None, (1.0, 1.0, 1.0))):
        for N, scheme, v in ((320, 1, ns[0]), (640, 1, ns[1]), (640, 2, ns[2])):
            rows.append({"experiment": exp, "model": "II" if "model2" in exp else "I",
                         "scheme": scheme, "N": N, "interactions": 3 * N * 10,
                         "ns_per_interaction": v, "n_steps": 10, "path": path})
    pd.DataFrame(rows).to_csv(tmp_path / "benchmarks" / "ch2.csv", index=False)
    out = summary.render_block("ch2-interactions", tmp_path).splitlines()[2:]
    assert out == [
        "| Model I | (2.10) / (2.12) | fixed horizon | 640 | 3.0 | 1.20 / 1.30 | ≤ 2 ns: met |",
        "| Model II | (2.21) / (2.23) | δ = √h | 640 | 3.0 | 1.90 / 2.10 | ≤ 2 ns: not met |",
        "| Model II | (2.21) / (2.23) | δ = 4h | 640 | 3.0 | 3.50 / 3.60 |  |",
        "| Model I | (2.10) / (2.12) | δ = h² | 640 | 3.0 | 9.50 / 9.90 | ≤ 10 ns: met |",
    ]


def test_inline_bench_reads_one_run_of_the_wall_time_table(tmp_path):
    (tmp_path / "benchmarks").mkdir()
    pd.DataFrame([
        {"run": "all-warm", "wall_time_s": 88.04, "wall_times_s": "95.0 84.0 88.04", "job_time_s": 160.0},
        {"run": "quick-warm", "wall_time_s": 31.0, "wall_times_s": "31.0", "job_time_s": 50.0},
    ]).to_csv(tmp_path / "benchmarks" / "wall_time.csv", index=False)
    text = ('<!--v f(bench("all-warm").wall_time_s, ".1f") -->0<!--/v--> s of '
            '<!--v f(bench("all-warm").job_time_s, ".0f") -->0<!--/v--> s; '
            '<!--v bench("quick-warm").wall_times_s -->0<!--/v-->')
    plain = summary.INLINE_RE.sub(lambda m: m["body"], summary.update_blocks(text, tmp_path))
    assert plain == "88.0 s of 160 s; 31.0"
    with pytest.raises(ValueError, match="0 rows of run 'all-cold'"):
        summary.update_blocks('<!--v bench("all-cold").wall_time_s -->0<!--/v-->', tmp_path)


def _benchmark_script():
    import importlib.util

    path = Path(__file__).parents[1] / "workflow" / "scripts" / "benchmark.py"
    spec = importlib.util.spec_from_file_location("benchmark_script", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_benchmark_rows_hold_the_median_the_range_and_every_run():
    bm = _benchmark_script()
    runs = [{"wall": w, "job": j, "cpu": j - 5, "jit": k, "jobs": 131, "warm": True}
            for w, j, k in ((95.04, 170.0, 2.0), (84.0, 150.0, 1.0), (88.26, 160.0, 20.0))]
    r = bm.row("all-warm", runs)
    assert (r["wall_time_s"], r["wall_min_s"], r["wall_max_s"]) == (88.3, 84.0, 95.0)
    assert r["wall_times_s"] == "95.0 84.0 88.3"
    assert (r["job_time_s"], r["repeats"], r["numba_cache"], r["target_s"]) == (160.0, 3, "warm", 90.0)
    assert r["job_jit_s"] == 2.0                     # the median of the runs' JIT totals
    with pytest.raises(SystemExit, match="--repeats"):
        bm.main(["--repeats", "0", "all-warm"])
    with pytest.raises(SystemExit, match="unknown run"):
        bm.main(["no-such-run"])
