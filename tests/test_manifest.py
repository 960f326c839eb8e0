"""The manifest of result files, and the archive check (every archived file opens and
carries its provenance)."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from nlsph.pipeline import io, manifest

REPO = Path(__file__).resolve().parents[1]
ARCHIVE = REPO / "results"


def _write(root: Path, chapter: str, name: str, **attrs) -> Path:
    ds = xr.Dataset({"error": ("delta", np.array([0.1, 0.025]))}, {"delta": [0.2, 0.1]})
    ds.attrs.update(attrs)
    return io.write_netcdf(ds, root / chapter / f"{name}.nc", experiment=name, cfg={})


def test_manifest_rows_and_file(tmp_path):
    results = tmp_path / "results"
    a = _write(results, "ch2", "model1_fixed")
    io.write_netcdf(xr.Dataset({"error": ("delta", [0.1])}, {"delta": [0.1]}),
                    results / "ch4" / "dirichlet_2d.nc", experiment="dirichlet_2d", cfg={},
                    code_hash="abc123")
    (results / "ch3").mkdir()
    (results / "ch3" / "broken.nc").write_bytes(b"not a netCDF file")
    (results / "tables").mkdir()
    (results / "tables" / "x.nc").write_bytes(b"ignored")
    rows = manifest.manifest_rows(results)
    assert [r["path"] for r in rows] == ["results/ch2/model1_fixed.nc", "results/ch3/broken.nc",
                                         "results/ch4/dirichlet_2d.nc"]
    first, broken, last = rows
    assert first["experiment"] == "model1_fixed" and first["status"] == "ok"
    assert first["git_commit"] == io.git_state()[0] and first["code_hash"] == ""
    assert first["sha256"] == hashlib.sha256(a.read_bytes()).hexdigest()
    assert broken["status"].startswith("unreadable") and broken["sha256"]
    assert last["code_hash"] == "abc123"

    out = manifest.write_manifest(results)
    assert out == results / "MANIFEST.tsv"
    lines = out.read_text().splitlines()
    assert lines[0].split("\t") == list(manifest.COLUMNS)
    assert len(lines) == 4 and all(len(ln.split("\t")) == len(manifest.COLUMNS) for ln in lines)
    before = out.read_bytes()
    manifest.write_manifest(results)
    assert out.read_bytes() == before  # no dates: an unchanged archive, an unchanged manifest
    assert out.stat().st_mode & 0o777 == 0o666 & ~io._umask()
    assert not list(results.glob("*.tmp"))

    assert manifest.main([str(results)]) == 1  # the unreadable file


def test_stale():
    rows = [{"path": "r/a.nc", "experiment": "a", "code_hash": "h1", "status": "ok"},
            {"path": "r/b.nc", "experiment": "b", "code_hash": "old", "status": "ok"},
            {"path": "r/c.nc", "experiment": "c", "code_hash": "", "status": "ok"},
            {"path": "r/d.nc", "experiment": "", "code_hash": "", "status": "unreadable: x"}]
    current = {"a": "h1", "b": "h2", "c": "h3"}
    assert manifest.stale(rows, current) == ["r/b.nc", "r/c.nc", "r/d.nc"]
    assert manifest.stale(rows[:1], lambda name: "h1") == []


def test_missing_directory():
    with pytest.raises(ValueError, match="does not exist"):
        manifest.manifest_rows("/nonexistent/results")


ARCHIVED = manifest.result_files(ARCHIVE)


@pytest.mark.skipif(not ARCHIVED, reason="no archive in this checkout")
@pytest.mark.parametrize("path", ARCHIVED, ids=lambda p: p.relative_to(ARCHIVE).as_posix())
def test_archived_file_opens_with_provenance(path):
    """The archive check: every archived result opens and says what produced it."""
    with xr.open_dataset(path, engine="netcdf4", decode_timedelta=False) as ds:
        missing = [k for k in manifest.PROVENANCE if k not in ds.attrs]
        assert not missing, f"{path.name} lacks provenance {missing}"
        assert ds.attrs["experiment"] == path.stem
        assert len(ds.attrs["git_commit"]) == 40 or ds.attrs["git_commit"] == "unknown"
        assert int(ds.attrs["git_dirty"]) in (0, 1)
        assert ds.data_vars, f"{path.name} has no data variables"
        ds.load()


def test_archive_manifest_is_complete():
    if not ARCHIVED:
        pytest.skip("no archive in this checkout")
    rows = manifest.manifest_rows(ARCHIVE)
    bad = [f"{r['path']}: {r['status']}" for r in rows if r["status"] != "ok"]
    assert not bad, bad
