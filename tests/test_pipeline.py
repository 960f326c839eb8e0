"""The workflow layer: configuration that cannot surprise, the quick DAG end to end in an
isolated copy, exact rerun sets after edits, one job per level, corrupt inputs, and a
fresh clone of the repository that is up to date."""

import os
import re
import shutil
import subprocess

import numpy as np
import pytest
import xarray as xr
import yaml

from conftest import REPO, load_config, planned_jobs, snakemake
from nlsph.pipeline import io
from nlsph.pipeline.config import ConfigError, validate_chapter, validate_config
from nlsph.pipeline.registry import chapters, plan

SCHEMA = REPO / "workflow" / "schemas" / "ch2.schema.yaml"
GLOBAL = {"summary", "claims", "manifest", "all"}     # read every table / every result


@pytest.mark.parametrize("key,value,message", [
    ("N", [-5, 160], r"config key ch2.model1_fixed.N\[0\]: -5 is less than the minimum of 8 \(rule model1_fixed\)"),
    ("delta", 0.0, r"ch2.model1_fixed.delta: 0.0 is less than or equal to the minimum of 0 \(rule model1_fixed\)"),
    ("schemes", [3], r"ch2.model1_fixed.schemes\[0\]: 3 is not one of \[1, 2\] \(rule model1_fixed\)"),
    ("kernel", "gauss", r"ch2.model1_fixed.kernel: 'gauss' is not one of"),
    ("c_dt", 0.3, r"ch2.model1_fixed: c_dt=0.3 exceeds the CFL bound 0.2759 of Lemma 2 .*\(rule model1_fixed\)"),
])
def test_bad_values_name_key_and_rule(key, value, message):
    cfg = load_config()
    cfg["ch2"]["model1_fixed"][key] = value
    with pytest.raises(ConfigError, match=message):
        validate_chapter(cfg, "ch2", SCHEMA, "nlsph.ch2.experiments")


def test_allow_unstable_admits_large_steps():
    cfg = load_config()
    cfg["ch2"]["model1_fixed"].update(c_dt=0.3, allow_unstable=True)
    validate_chapter(cfg, "ch2", SCHEMA, "nlsph.ch2.experiments")


@pytest.mark.parametrize("edit,message", [
    (lambda c: c.update(chp3=c.pop("ch3")), r"unknown top-level key\(s\) \['chp3'\]"),
    (lambda c: c["ch3"]["stokes_steady"].update(delta=[0.1, float("nan")]),
     r"config key ch3.stokes_steady.delta\[1\]: NaN and infinity are not accepted \(rule stokes_steady\)"),
    (lambda c: c["ch4_2d"]["dirichlet_2d"].update(h_ratio=float("inf")),
     r"config key ch4_2d.dirichlet_2d.h_ratio: NaN and infinity"),
    (lambda c: c.clear(), r"no chapter block"),
    (lambda c: c["ch3"]["benchmark_ch3"].update(K=0),
     r"config key ch3.benchmark_ch3.K: 0 is less than the minimum of 2 \(rule benchmark_ch3\)"),
    (lambda c: c["ch3"]["benchmark_ch3"].update(lattice=9),
     r"config key ch3.benchmark_ch3: Additional properties are not allowed \('lattice' was unexpected\) "
     r"\(rule benchmark_ch3\)"),
])
def test_whole_config_rejected_before_any_job(edit, message):
    cfg = load_config()
    edit(cfg)
    with pytest.raises(ConfigError, match=message):
        validate_config(cfg, chapters(), REPO / "workflow" / "schemas")


def test_a_summary_with_its_own_config_entry_gets_it_and_others_do_not():
    cfg = load_config()                                  # the quick config
    jobs = {j.rule: j for j in plan(cfg)}
    assert jobs["benchmark_ch3"].spec["cfg"] == cfg["ch3"]["benchmark_ch3"] == {
        "K": 16, "n_count": 16, "deltas": [0.1, 0.4], "repeats": 3}
    assert "cfg" not in jobs["benchmark_ch2"].spec and "cfg" not in jobs["summary"].spec


def write(tmp_path, cfg, name="cfg.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(cfg))
    return path


def test_snakemake_stops_before_any_job(tmp_path):
    cfg = load_config()
    cfg["ch2"]["model2_ac"]["c_dt"] = 0.5
    out = snakemake("-n", "--configfile", write(tmp_path, cfg), "--directory", tmp_path, check=False)
    text = out.stdout + out.stderr
    assert out.returncode != 0
    assert "config key ch2.model2_ac: c_dt=0.5 exceeds the CFL bound" in text and "(rule model2_ac)" in text
    assert not (tmp_path / "results").exists()


def test_chapter_summaries_and_their_experiments_go_first(tmp_path):
    # the greedy scheduler ranks ready jobs by (priority, input size): a block summary and
    # the experiments it reads have priority 1 so that benchmark_ch3 does not run alone at
    # the end; the global summary, the manifest and everything else keep 0
    out = snakemake("-n", "--forceall", "--configfile", REPO / "config/quick.yaml", "--directory", tmp_path).stdout
    prio, rule = {}, None
    for line in out.splitlines():
        m = re.match(r"^(?:local)?rule (\w+):", line)
        if m:
            rule = m.group(1)
        m = re.match(r"^\s+priority: (\d+)", line)
        if m and rule:
            prio[rule] = int(m.group(1))
    first = {r for r, p in prio.items() if p > 0}
    quick = load_config()
    expected = set()
    for ch in chapters().values():                # each chapter summary and the experiments it reads
        configured = [e.name for e in ch.experiments if e.name in quick.get(ch.block, {})]
        for s in ch.summaries:
            ins = [i for i in (s.inputs or configured) if i in configured]
            if ins:
                expected |= {s.name, *ins}
    # level experiments: only the merge job (the experiment's name) reads as the summary's input
    assert first == expected
    assert "rule summary:" in out and "rule manifest:" in out      # planned, at priority 0 (not printed)


def test_every_job_command_sets_threads_and_numpys_hugepage_default(tmp_path):
    # jobs use the threads their rule declares and, unless the environment says otherwise,
    # NumPy without madvise hugepages (nlsph.pipeline.runner.client): served or not, every job the same
    out = snakemake("-n", "-p", "--forceall", "--configfile", REPO / "config/quick.yaml",
                    "--directory", tmp_path).stdout
    commands = [line for line in out.splitlines() if "-m nlsph.pipeline.jobs" in line]
    assert len(commands) > 100
    for c in commands:
        assert "OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1" in c and "NUMBA_NUM_THREADS=1" in c
        assert "NUMPY_MADVISE_HUGEPAGE=${NUMPY_MADVISE_HUGEPAGE:-0}" in c


def test_size_guard_names_key_and_can_be_overridden(tmp_path):
    cfg = {"ch2": {"model2_fixed": {**load_config()["ch2"]["model2_fixed"], "N": [80, 1_000_000_000]}}}
    out = snakemake("-n", "--configfile", write(tmp_path, cfg), "--directory", tmp_path, check=False)
    text = out.stdout + out.stderr
    assert out.returncode != 0
    assert "config key ch2.model2_fixed: estimated memory" in text and "limits.max_mem_gib" in text
    assert "(rule model2_fixed)" in text
    cfg["limits"] = {"max_mem_gib": 1e9, "max_runtime_min": 1e18}   # explicit override: planned
    out = snakemake("-n", "--configfile", write(tmp_path, cfg), "--directory", tmp_path)
    assert planned_jobs(out.stdout)["model2_fixed"] == 1


def test_configfile_is_the_whole_configuration(tmp_path):
    """A file with one chapter runs that chapter only: nothing falls back to config.yaml."""
    cfg = {"ch3": {"stokes_steady": load_config()["ch3"]["stokes_steady"]}}
    out = snakemake("-n", "--configfile", write(tmp_path, cfg), "--directory", tmp_path)
    assert set(planned_jobs(out.stdout)) == {"stokes_steady", "table_stokes_steady", "benchmark_ch3", *GLOBAL}


# ----------------------------------------------------------------------------- end to end
def _git(root, *args):
    return subprocess.run(["git", *args], cwd=root, check=True, capture_output=True, text=True).stdout


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    """The quick config end to end in a copy of the workflow that runs its own sources."""
    root = tmp_path_factory.mktemp("pipeline")
    for part in ("Snakefile", "workflow", "config", "src", "profiles", "pyproject.toml"):
        src = REPO / part
        (shutil.copytree if src.is_dir() else shutil.copy)(src, root / part,
                                                            **({"ignore": shutil.ignore_patterns("__pycache__")}
                                                               if src.is_dir() else {}))
    _git(root, "init", "-q")
    _git(root, "add", "-A")
    _git(root, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "copy")
    snakemake("-j2", "--configfile", root / "config/quick.yaml", cwd=root, snakefile=root / "Snakefile")
    return root


@pytest.mark.slow
def test_end_to_end_quick(quick_run):
    root = quick_run
    commit = _git(root, "rev-parse", "HEAD").strip()
    for ch in chapters().values():
        for e in ch.experiments:
            ds = xr.open_dataset(root / f"results/{ch.results}/{e.name}.nc")
            assert ds.attrs["git_commit"] == commit, e.name     # the copy's code ran, not the install
            assert ds.attrs["code_hash"] and ds.attrs["job_stamp"]
            for key in ("config_json", "package_versions", "thesis_reproduces"):
                assert key in ds.attrs, (e.name, key)
            assert "wall_time_s" not in ds.attrs                  # it is in results/benchmarks/
            assert io.wall_time(root / f"results/{ch.results}/{e.name}.nc") >= 0, e.name
            for f in e.figures:
                assert (root / f"figures/{f.name}.png").stat().st_size > 0
            for t in e.tables:
                assert "|" in (root / f"results/tables/{t.name}.md").read_text()
    assert not list(root.glob("results/**/*.tmp"))
    mode = (root / "results/ch3/stokes_steady.nc").stat().st_mode & 0o777
    assert mode == 0o666 & ~_umask(), oct(mode)                   # the user's umask, not mkstemp's 0600


def _umask():
    m = os.umask(0)
    os.umask(m)
    return m


@pytest.mark.slow
@pytest.mark.parametrize("module,name,variable", [
    ("nlsph.ch2.experiments.model2_fixed", "model2_fixed", "error"),
    ("nlsph.ch3.experiments.stokes_steady", "stokes_steady", "error"),
    ("nlsph.ch4.experiments.dirichlet_1d_truncation", "dirichlet_1d_truncation", None),
    ("nlsph.ch4.experiments.dirichlet_2d_table", "dirichlet_2d_table", "value"),
])
def test_pipeline_numbers_equal_a_direct_run(quick_run, module, name, variable):
    import importlib

    block = next(b for b, ch in chapters().items() if name in {e.name for e in ch.experiments})
    ds = xr.open_dataset(quick_run / f"results/{chapters()[block].results}/{name}.nc")
    direct = importlib.import_module(module).run(load_config()[block][name])
    names = [variable] if variable else [v for v in direct.data_vars if "error" in v or "trunc" in v][:3]
    assert names
    for v in names:
        np.testing.assert_array_equal(ds[v].values, direct[v].values, err_msg=v)


def dry(root, cfg_path=None):
    cfg_path = cfg_path or root / "config/quick.yaml"
    return planned_jobs(snakemake("-n", "--configfile", cfg_path, cwd=root, snakefile=root / "Snakefile").stdout)


def edited(path, text="\n# edited\n"):
    """Context: append ``text`` to ``path``, restore on exit."""
    class _Edit:
        def __enter__(self):
            self.old = path.read_text()
            path.write_text(self.old + text)

        def __exit__(self, *exc):
            path.write_text(self.old)
    return _Edit()


@pytest.mark.slow
def test_up_to_date_after_a_run(quick_run):
    assert dry(quick_run) == {}


def _figures_drawn_in(module: str) -> set[str]:
    """The figure rules whose function lives in ``module`` (a file under src/nlsph/)."""
    name = "nlsph." + module.removesuffix(".py").replace("/", ".")
    out = set()
    for ch in chapters().values():
        for e in ch.experiments:
            for f in e.figures:
                if f.function.partition(":")[0] == name:
                    out.add(f"figure_{f.name}" if f.name in {x.name for x in ch.experiments} else f.name)
    return out


def _tables_built_in(module: str) -> set[str]:
    """The table rules whose function lives in ``module`` (a file under src/nlsph/)."""
    name = "nlsph." + module.removesuffix(".py").replace("/", ".")
    return {f"table_{t.name}" for ch in chapters().values() for e in ch.experiments for t in e.tables
            if t.function.partition(":")[0] == name}


@pytest.mark.slow
@pytest.mark.parametrize("module,expected", [
    # a figure-only module: its figures, no experiment
    ("ch2/figures.py", _figures_drawn_in("ch2/figures.py")),
    ("ch4/dirichlet1d/figures.py", {"fig4_error", "fig4_profile", "fig4_stability", "fig4_truncation"}),
    # the job runner, the job entry point and the netCDF writer change no number: nothing reruns
    ("pipeline/runner/server.py", set()),
    ("pipeline/runner/client.py", set()),
    ("pipeline/jobs.py", set()),
    ("pipeline/io.py", set()),
    # one chapter-3 experiment: it, its table, its figure, the chapter summary; not navier_dynamic
    ("ch3/experiments/navier_steady.py", {"navier_steady", "table_navier_steady", "fig3_navier",
                                          "benchmark_ch3", "summary", "claims", "manifest"}),
    # a table module shared by the chapter-3 tables
    ("ch3/tables.py", _tables_built_in("ch3/tables.py") | {"summary", "claims"}),
])
def test_edit_reruns_exactly_the_jobs_that_import_it(quick_run, module, expected):
    with edited(quick_run / "src/nlsph" / module):
        assert set(dry(quick_run)) == (expected | {"all"} if expected else set())
    assert dry(quick_run) == {}


@pytest.mark.slow
def test_shared_numerics_module_reruns_its_experiments(quick_run):
    with edited(quick_run / "src/nlsph/ch2/schemes.py"):
        planned = set(dry(quick_run))
    ch2 = {"model1_fixed", "model1_ac", "model2_fixed", "model2_ac", "model_comparison"}
    assert ch2 <= planned
    assert not planned & {"stokes_steady", "dirichlet_1d", "dirichlet_2d_level"}


@pytest.mark.slow
def test_one_config_block_reruns_that_experiment(quick_run, tmp_path):
    cfg = yaml.safe_load((quick_run / "config/quick.yaml").read_text())
    cfg["ch2"]["model2_fixed"]["N"] = [80, 160, 321]
    assert set(dry(quick_run, write(tmp_path, cfg))) == {
        "model2_fixed", "table_model2_fixed", "fig2_3", "benchmark_ch2", *GLOBAL}


@pytest.mark.slow
def test_adding_a_level_runs_that_level_and_the_merge(quick_run, tmp_path):
    cfg = yaml.safe_load((quick_run / "config/quick.yaml").read_text())
    d2 = cfg["ch4_2d"]["dirichlet_2d"]
    d2["deltas"] = [*d2["deltas"], 0.125] if 0.125 not in d2["deltas"] else d2["deltas"]
    planned = dry(quick_run, write(tmp_path, cfg))
    assert planned.pop("dirichlet_2d_level") == len(d2["methods"])    # one per method, new delta only
    assert set(planned) == {"dirichlet_2d", "table_dirichlet_2d", "fig4_2d_error", "fig4_2d_maps",
                            "benchmark_ch4_2d", *GLOBAL}


@pytest.mark.slow
def test_corrupt_result_reruns_its_producer(quick_run):
    path = quick_run / "results/ch3/stokes_unsteady.nc"
    good = path.read_bytes()
    try:
        path.write_bytes(good[:100])                                  # a killed or foreign write
        assert set(dry(quick_run)) == {"stokes_unsteady", "table_stokes_unsteady", "fig3_stokes",
                                       "benchmark_ch3", *GLOBAL}
    finally:
        path.write_bytes(good)
    assert dry(quick_run) == {}


@pytest.mark.slow
def test_stale_tmp_files_are_removed(quick_run):
    from nlsph.pipeline.io import _host

    tmp = quick_run / f"results/ch3/stokes_steady.nc.{_host()}-999999999.abc123.tmp"   # writer gone
    tmp.write_bytes(b"partial")
    dry(quick_run)
    assert not tmp.exists()


# ----------------------------------------------------------------------------- fresh clone
@pytest.mark.slow
def test_fresh_clone_is_up_to_date(tmp_path):
    """A clone of the committed repository plans nothing and a run leaves git status clean."""
    if not (REPO / ".git").exists():
        pytest.skip("not a git checkout")
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "-q", str(REPO), str(clone)], check=True)
    out = snakemake("-j2", cwd=clone, snakefile=clone / "Snakefile")
    assert "Nothing to be done" in out.stdout + out.stderr, out.stdout[-3000:]
    assert _git(clone, "status", "--porcelain") == ""


@pytest.mark.slow
def test_report_contains_every_figure_and_table(quick_run):
    """`snakemake --report` of the quick run: every figure and table page is in it, and
    producing it ran no job."""
    stamps = {p: p.read_bytes() for p in quick_run.glob("results/stamps/**/*.json")}   # a job rewrites its stamp
    snakemake("--configfile", quick_run / "config/quick.yaml", "--report", quick_run / "report.html",
              cwd=quick_run, snakefile=quick_run / "Snakefile")
    html = (quick_run / "report.html").read_text()
    for ch in chapters().values():
        for e in ch.experiments:
            for f in e.figures:
                assert f"{f.name}.png" in html, f.name
            for t in e.tables:
                assert f"{t.name}.html" in html, t.name
    assert "Readings of the thesis" in html
    assert "fitted series; expected order" in html      # captions carry the verdicts (common.smk: REPORT)
    assert {p: p.read_bytes() for p in quick_run.glob("results/stamps/**/*.json")} == stamps


def test_archive_is_current():
    """Every archived output was produced by the current code and config (its stamp
    matches); a stale archive is reported with the files concerned."""
    from nlsph.pipeline.config import load_config as load_all
    from nlsph.pipeline.freshness import is_fresh
    from nlsph.pipeline.registry import assign_stamps, plan

    cfg = load_all([], {}, REPO / "config" / "config.yaml")
    jobs = plan(cfg)
    assign_stamps(jobs)
    cwd = os.getcwd()
    try:
        os.chdir(REPO)
        stale = [f"{j.rule}{'[' + j.level + ']' if j.level else ''}: {', '.join(j.outputs.values())}"
                 for j in jobs if not is_fresh(j)]
    finally:
        os.chdir(cwd)
    assert not stale, "stale archive (regenerate with `make figures`):\n  " + "\n  ".join(stale)


def test_config_readme_is_current():
    """config/README.md is generated from the schemas and configs (run the script to update)."""
    out = subprocess.run([os.sys.executable, str(REPO / "workflow/scripts/config_readme.py"), "--check"],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


@pytest.mark.slow
def test_rerun_figure_is_byte_identical(quick_run):
    """No creation dates or other run-dependent bytes in the figures."""
    files = [quick_run / "figures/fig3_rho.pdf", quick_run / "figures/fig3_rho.png"]
    before = [f.read_bytes() for f in files]
    snakemake("-j1", "--configfile", quick_run / "config/quick.yaml", "--forcerun", "fig3_rho", "fig3_rho",
              cwd=quick_run, snakefile=quick_run / "Snakefile")
    assert [f.read_bytes() for f in files] == before
