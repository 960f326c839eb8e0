"""Config validation through Snakemake, an end-to-end quick run, and selective reruns."""

import shutil
import subprocess

import pytest
import xarray as xr
import yaml

from conftest import REPO, load_config, planned_jobs, snakemake
from nlsph.config import ConfigError, validate_chapter

SCHEMA = REPO / "workflow" / "schemas" / "ch2.schema.yaml"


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


def test_snakemake_stops_before_any_job(tmp_path):
    cfg = load_config()
    cfg["ch2"]["model2_ac"]["c_dt"] = 0.5
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(cfg))
    out = snakemake("-n", "--configfile", bad, "--directory", tmp_path, check=False)
    assert out.returncode != 0
    assert "config key ch2.model2_ac: c_dt=0.5 exceeds the CFL bound" in out.stdout + out.stderr
    assert "(rule model2_ac)" in out.stdout + out.stderr
    assert not (tmp_path / "results").exists()


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    """The quick config end to end, in a copy of the workflow so sources can be edited."""
    root = tmp_path_factory.mktemp("pipeline")
    for part in ("Snakefile", "workflow", "config", "src"):
        src = REPO / part
        (shutil.copytree if src.is_dir() else shutil.copy)(src, root / part)
    subprocess.run(["git", "init", "-q"], cwd=root, check=True)
    snakemake("-j2", "--configfile", root / "config/quick.yaml", cwd=root,
              snakefile=root / "Snakefile")
    return root


def test_end_to_end_quick(quick_run):
    for fig in range(1, 6):
        assert (quick_run / f"figures/fig2_{fig}.pdf").stat().st_size > 0
        assert (quick_run / f"figures/fig2_{fig}.png").stat().st_size > 0
    ds = xr.open_dataset(quick_run / "results/ch2/model_comparison.nc")
    assert ds.error.dims == ("model", "path", "scheme", "N")
    assert list(ds.model.values) == ["I", "II"] and "reused" in ds.attrs["model_II_from"]
    for key in ("git_commit", "git_dirty", "config_json", "package_versions", "wall_time_s",
                "created", "thesis_reproduces"):
        assert key in ds.attrs
    assert not list(quick_run.glob("results/**/*.tmp"))
    table = (quick_run / "results/tables/model2_fixed.csv").read_text()
    assert "lsq_order" in table and "expected_order" in table


def test_selective_reruns(quick_run):
    quick = quick_run / "config/quick.yaml"
    dry = lambda: planned_jobs(snakemake("-n", "--configfile", quick, cwd=quick_run,
                                         snakefile=quick_run / "Snakefile").stdout)
    assert dry() == {}
    # one experiment's parameters: that experiment and what reads it
    cfg = yaml.safe_load(quick.read_text())
    cfg["ch2"]["model2_fixed"]["N"] = [80, 160, 321]
    quick.write_text(yaml.safe_dump(cfg))
    assert set(dry()) == {"model2_fixed", "table_model2_fixed", "fig2_3", "benchmark_ch2", "all"}
    cfg["ch2"]["model2_fixed"]["N"] = load_config()["ch2"]["model2_fixed"]["N"]
    quick.write_text(yaml.safe_dump(cfg))
    assert dry() == {}
    # a library module: the jobs that use it, and only those
    fig_module = quick_run / "src/nlsph/ch2/figures.py"
    fig_module.write_text(fig_module.read_text() + "\n# edited\n")
    assert set(dry()) == {"fig2_1", "fig2_2", "fig2_3", "fig2_4", "fig2_5", "all"}
    schemes = quick_run / "src/nlsph/ch2/schemes.py"
    schemes.write_text(schemes.read_text() + "\n# edited\n")
    assert {"model1_fixed", "model1_ac", "model2_fixed", "model2_ac",
            "model_comparison"} <= set(dry())
