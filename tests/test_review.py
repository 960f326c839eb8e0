"""Archive comparison (nlsph.publish.review) on small synthetic results directories."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from nlsph.publish import review
from nlsph.analysis.rates import series_rows


def make_results(root, *, deltas=(0.2, 0.1, 0.05, 0.025), scale=1.0, order_shift=0.0,
                 extra=None):
    """results/ch9/demo.nc and results/tables/demo.csv: error = C delta^2 per method."""
    deltas = np.asarray(deltas)
    methods = ["proposed", "morris"]
    err = np.array([[3.0], [0.5]]) * deltas ** (2 + order_shift) * scale
    ds = xr.Dataset({"error": (("method", "delta"), err),
                     "error_coarse": (("method", "delta"), 2 * err),
                     "time_s": (("method", "delta"), np.random.rand(2, deltas.size))},
                    coords={"method": methods, "delta": deltas})
    if extra:
        ds = ds.assign(**extra)
    (root / "ch9").mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(root / "ch9" / "demo.nc")
    rows = []
    for i, m in enumerate(methods):
        rows += series_rows({"method": m}, deltas, err[i], 2, (1.7, 2.3), "delta")
    df = pd.DataFrame(rows)
    df["time_s"] = 1.0
    (root / "tables").mkdir(exist_ok=True)
    df.to_csv(root / "tables" / "demo.csv", index=False, float_format="%.6g")
    return root


@pytest.fixture
def archive(tmp_path):
    return make_results(tmp_path / "A")


def verdicts(rev):
    return {(r.experiment, r.series, r.quantity): r.verdict for r in rev.rows}


def test_identical_directories_agree(archive, capsys):
    assert review.main([str(archive), str(archive)]) == 0
    out = capsys.readouterr().out
    assert "AGREE" in out and "DIFFERS" not in out
    for col in ("experiment", "series", "quantity", "max difference", "tolerance", "verdict"):
        assert col in out


def test_rounding_level_changes_agree(archive, tmp_path):
    b = make_results(tmp_path / "B", scale=1 + 1e-9)
    rev = review.compare_results(archive, b)
    assert rev.ok
    v = verdicts(rev)
    assert v[("demo", "error", "error")] == "ok"
    assert v[("demo", "method=proposed", "lsq_order")] == "ok"


def test_changed_errors_disagree(archive, tmp_path, capsys):
    b = make_results(tmp_path / "B", scale=1 + 1e-4)
    assert review.main([str(archive), str(b)]) == 1
    out = capsys.readouterr().out
    assert "DISAGREE" in out
    line = next(ln for ln in out.splitlines() if ln.startswith("demo") and " error " in ln)
    assert "DIFFERS" in line and "0.0001" in line
    # the same order: the fitted orders agree
    v = verdicts(review.compare_results(archive, b))
    assert v[("demo", "method=morris", "lsq_order")] == "ok"
    # a looser tolerance accepts it
    assert review.main([str(archive), str(b), "--rtol-error", "1e-3"]) == 0


def test_changed_order_disagrees(archive, tmp_path):
    b = make_results(tmp_path / "B", order_shift=0.01)
    v = verdicts(review.compare_results(archive, b))
    assert v[("demo", "method=proposed", "lsq_order")] == "DIFFERS"
    assert v[("demo", "error", "error")] == "DIFFERS"
    rev = review.compare_results(archive, b, rtol_error=1.0, atol_order=0.1)
    assert rev.ok


def test_fewer_levels_compared_on_common_levels(archive, tmp_path):
    """The quick config has fewer levels: errors compared there, orders not compared."""
    quick = make_results(tmp_path / "Q", deltas=(0.1, 0.05, 0.025))
    rev = review.compare_results(quick, archive)
    v = verdicts(rev)
    assert v[("demo", "error", "error")] == "ok"
    assert v[("demo", "method=proposed", "lsq_order")] == "not compared (levels differ)"
    assert rev.ok
    wrong = make_results(tmp_path / "W", deltas=(0.1, 0.05, 0.025), scale=1.01)
    assert not review.compare_results(wrong, archive).ok


def test_nan_against_number_disagrees():
    assert review.max_relative_difference([1.0, np.nan], [1.0, np.nan]) == 0.0
    assert review.max_relative_difference([1.0, np.nan], [1.0, 2.0]) == np.inf
    assert review.max_relative_difference([0.0, 1e-17], [0.0, 3e-17], atol=1e-13) == 0.0


def test_missing_files_listed(archive, tmp_path, capsys):
    b = make_results(tmp_path / "B")
    (b / "tables" / "demo.csv").unlink()
    (b / "ch9" / "other.nc").write_bytes((archive / "ch9" / "demo.nc").read_bytes())
    rev = review.compare_results(archive, b)
    assert rev.only_a == ["tables/demo.csv"] and rev.only_b == ["ch9/other.nc"]
    assert rev.ok  # listed, not a disagreement
    assert review.main([str(archive), str(b)]) == 0
    out = capsys.readouterr().out
    assert "only in A: tables/demo.csv" in out and "only in B: ch9/other.nc" in out
    # an experiment asked for by name must be on both sides
    assert review.main([str(archive), str(b), "--experiments", "other"]) == 1


def test_experiments_filter(archive, tmp_path):
    b = make_results(tmp_path / "B", scale=2.0)
    (b / "ch9" / "demo.nc").rename(b / "ch9" / "demo2.nc")
    make_results(tmp_path / "C")
    rev = review.compare_results(archive, b, experiments=["demo"])
    assert {r.experiment for r in rev.rows} == {"demo"}
    assert [r.quantity for r in rev.rows] == ["lsq_order", "lsq_order"]


def test_variable_on_one_side_disagrees(archive, tmp_path):
    b = make_results(tmp_path / "B", extra={"error_extra": ("delta", np.ones(4))})
    v = verdicts(review.compare_results(archive, b))
    assert v[("demo", "error_extra", "error")] == "DIFFERS (only in B)"


def test_series_columns():
    df = pd.DataFrame(columns=["path", "scheme", "level", "x_name", "x", "error",
                               "observed_order", "lsq_order", "expected_order", "window_low",
                               "window_high", "pass", "N"])
    assert review.series_columns(df) == ["path", "scheme"]


def test_missing_directory_is_a_usage_error(archive, tmp_path):
    with pytest.raises(SystemExit) as exc:
        review.main([str(archive), str(tmp_path / "nope")])
    assert exc.value.code == 2


def test_error_names():
    assert review.is_error_name("error") and review.is_error_name("error_level")
    assert review.is_error_name("p_error") and review.is_error_name("discretization_error")
    assert not review.is_error_name("time_s") and not review.is_error_name("route_difference")


def test_suffix_error_variables_compared(archive, tmp_path):
    b = make_results(tmp_path / "B", extra={"p_error": ("delta", np.ones(4))})
    a = make_results(tmp_path / "A2", extra={"p_error": ("delta", 1.1 * np.ones(4))})
    v = verdicts(review.compare_results(a, b))
    assert v[("demo", "p_error", "error")] == "DIFFERS"


def test_config_difference_named(tmp_path):
    a = make_results(tmp_path / "A")
    b = make_results(tmp_path / "B", scale=1.5)
    for root, h in ((a, 4), (b, 8)):
        with xr.open_dataset(root / "ch9" / "demo.nc") as f:
            ds = f.load()
        ds.attrs["config_json"] = f'{{"h_ratio": {h}, "deltas": [0.2]}}'
        ds.to_netcdf(root / "ch9" / "demo.nc")
    # h_ratio is not a level coordinate: a different computation, not a disagreement ...
    v = verdicts(review.compare_results(a, b))
    assert v[("demo", "error", "error")] == "not comparable (config differs: h_ratio)"
    # ... unless the experiment is named (a full-size review must reproduce it)
    v = verdicts(review.compare_results(a, b, experiments=["demo"]))
    assert v[("demo", "error", "error")] == "DIFFERS; config differs: h_ratio"


def test_uncompared_rows_counted_unless_all(archive, tmp_path, capsys):
    quick = make_results(tmp_path / "Q", deltas=(0.1, 0.05, 0.025))
    review.main([str(quick), str(archive)])
    out = capsys.readouterr().out
    assert "(2 series)" in out and "method=proposed" not in out
    review.main([str(quick), str(archive), "--all"])
    out = capsys.readouterr().out
    assert "method=proposed" in out and "method=morris" in out


def test_nothing_compared_fails(tmp_path, capsys):
    (tmp_path / "A").mkdir()
    (tmp_path / "B").mkdir()
    assert review.main([str(tmp_path / "A"), str(tmp_path / "B")]) == 1
    assert "NOTHING COMPARED" in capsys.readouterr().out


def _runs(error, unstable):
    """A chapter-2-like result: error and unstable_step per (case, T)."""
    coords = {"case": ["a", "b"], "T": [1.0, 8.0]}
    return xr.Dataset({"error": (("case", "T"), np.asarray(error, float)),
                       "unstable_step": (("case", "T"), np.asarray(unstable))}, coords=coords)


def test_runs_that_blew_up_are_compared_by_their_blow_up_step():
    base = _runs([[1e-3, 2e-3], [1e-3, 17.3]], [[-1, -1], [-1, 463]])
    # the last iterate of the run that blew up (case b, T = 8) amplifies rounding: not compared
    rows = review.compare_errors("x", base, _runs([[1e-3, 2e-3], [1e-3, 19.9]], [[-1, -1], [-1, 463]]))
    assert {r.quantity: r.verdict for r in rows} == {"unstable_step": "ok", "error": "ok"}
    # ... but the step at which it blew up must agree, and so must every run that did not
    rows = review.compare_errors("x", base, _runs([[1e-3, 2e-3], [1e-3, 17.3]], [[-1, -1], [-1, 470]]))
    assert [r.verdict for r in rows if r.quantity == "unstable_step"] == ["DIFFERS"]
    rows = review.compare_errors("x", base, _runs([[1e-3, 2.1e-3], [1e-3, 17.3]], [[-1, -1], [-1, 463]]))
    assert [r.verdict for r in rows if r.quantity == "error"] == ["DIFFERS"]
    # a run that blew up in one result only is a difference of the step
    rows = review.compare_errors("x", base, _runs([[1e-3, 2e-3], [1e-3, 17.3]], [[-1, 40], [-1, 463]]))
    assert [r.verdict for r in rows if r.quantity == "unstable_step"] == ["DIFFERS"]


def _profile_run(root, deltas, x0, scale_at=None):
    """A dirichlet_1d-like result: an error profile over xi per delta whose value at
    xi = 0 is a rounding residue (x0 per delta), and a convergence error per delta."""
    deltas = np.asarray(deltas)
    xi = np.linspace(0.0, 1.0, 9)
    prof = 0.12 * np.sin(np.pi * xi / 2)[None, :] * (deltas[:, None] / 0.2) ** 2
    prof[:, 0] = x0
    err = 0.5 * deltas ** 2
    if scale_at is not None:
        err = np.where(np.isclose(deltas, scale_at), err * 1.05, err)
    ds = xr.Dataset({"error_profile": (("delta", "xi"), prof), "error": (("delta",), err)},
                    coords={"delta": deltas, "xi": xi})
    ds.attrs["config_json"] = '{"deltas": %s}' % list(deltas)
    (root / "ch4").mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(root / "ch4" / "dirichlet_demo.nc")
    return root


def test_a_profile_is_compared_where_both_runs_computed_it_relative_to_its_scale(tmp_path, capsys):
    """Archive (4 deltas) against a quick run (2 of them): the profiles agree at the
    deltas both have although the rounding residues at xi = 0 differ by a factor 2.7
    (2.6e-12 against 7e-12, the profile's scale 0.12); the same archive with one error
    five percent off disagrees, and the review names experiment, series and level."""
    archive = _profile_run(tmp_path / "A", [0.2, 0.1, 0.05, 0.025], 2.6e-12)
    quick = _profile_run(tmp_path / "B", [0.2, 0.1], 7.0e-12)
    assert review.main([str(archive), str(quick)]) == 0
    out = capsys.readouterr().out
    assert "AGREE" in out and f"{review.ZERO_FRACTION:g} x the series' largest |value|" in out
    bad = _profile_run(tmp_path / "C", [0.2, 0.1, 0.05, 0.025], 2.6e-12, scale_at=0.1)
    assert review.main([str(bad), str(quick)]) == 1
    out = capsys.readouterr().out
    line = next(ln for ln in out.splitlines() if "DIFFERS" in ln)
    assert line.split()[:3] == ["dirichlet_demo", "error", "error"] and "delta=0.1" in line
    assert "0.0476" in line                                # 0.05 / 1.05
    # a relative difference per entry would have failed the untouched pair on the residue
    assert review.max_relative_difference([2.6e-12, 0.1], [7e-12, 0.1]) > 0.5


def _run_dir(root, *, value=1.0, wall=0.5, attr="x"):
    ds = xr.Dataset({"error": (("delta",), np.array([0.1, value * 0.025])),
                     "time_s": (("delta",), np.array([wall, 2 * wall]), {"units": "s"})},
                    coords={"delta": [0.2, 0.1]})
    ds.attrs.update(created=f"now {wall}", note=attr)      # provenance differs, note must not
    (root / "ch9").mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(root / "ch9" / "demo.nc")
    return root


def test_exact_mode_compares_every_number_but_timings(tmp_path, capsys):
    """--exact (make test-slurm): two runs of the same code agree when only provenance and
    timing values differ; any other value or attribute makes them disagree."""
    a = _run_dir(tmp_path / "a")
    b = _run_dir(tmp_path / "b", wall=0.7)
    assert review.main([str(a), str(b), "--exact", "--json", str(tmp_path / "v.json")]) == 0
    assert "1 timing/memory variables" in capsys.readouterr().out
    import json
    counts = json.loads((tmp_path / "v.json").read_text())
    assert counts["equal"] and counts["files"] == 1 and counts["timing_variables"] == 1
    c = _run_dir(tmp_path / "c", value=1 + 1e-12)
    assert review.main([str(a), str(c), "--exact"]) == 1
    assert "error: 1 of 2 values differ" in capsys.readouterr().out
    assert review.main([str(a), str(c), "--exact", "--rtol", "1e-9"]) == 0
    d = _run_dir(tmp_path / "d", attr="y")
    assert review.main([str(a), str(d), "--exact"]) == 1
    assert "attribute 'note'" in capsys.readouterr().out
