"""The claims ledger (nlsph.publish.claims): every fitted series belongs to one claim, every
claim names what exists, the outcomes against the archive are what the ledger says, and no
text the project ships speaks of issues."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from nlsph.publish import claims as cl

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "results"
WORD = re.compile(r"\bissues?\b", re.I)


@pytest.fixture(scope="module")
def archive():
    """Claims and series evaluated against results/ as it is in the repository."""
    return cl.evaluate(RESULTS)


def _claim(df, claim_id):
    row = df[df["id"] == claim_id]
    assert len(row) == 1, claim_id
    return row.iloc[0]


# ----------------------------------------------------------------------------- coverage
def test_every_fitted_series_of_the_archive_belongs_to_exactly_one_claim():
    own = cl.ownership(RESULTS)
    assert own == {"unowned": [], "multiple": []}
    assert len(cl.fitted_series(RESULTS)) == len(pd.read_csv(RESULTS / "summary.csv"))


def _tiny_results(tmp_path, extra_table=None):
    (tmp_path / "tables").mkdir()
    shutil.copy(RESULTS / "tables" / "model1_fixed.csv", tmp_path / "tables")
    if extra_table is not None:
        extra_table.to_csv(tmp_path / "tables" / "demo_orphan.csv", index=False)
    return tmp_path


def test_a_series_no_claim_owns_is_reported(tmp_path):
    h = 2.0 ** -np.arange(4)
    orphan = pd.DataFrame({"method": "x", "level": range(4), "x_name": "delta", "x": h, "error": h,
                           "observed_order": np.nan, "lsq_order": 1.0, "expected_order": 1.0,
                           "window_low": 0.8, "window_high": 1.2, "pass": True, "reason": ""})
    res = _tiny_results(tmp_path, orphan)
    ledger = [cl.get("Theorem 2"), cl.get("Theorem 3"), cl.get("Figure 2.1")]
    own = cl.ownership(res, ledger)
    assert own["unowned"] == [("demo_orphan", "method=x")] and own["multiple"] == []
    twice = [cl.get("Theorem 2"), cl.Claim("dup", "2.1", "rate", "twice", (cl.Series("model1_fixed", "scheme=1"),))]
    assert cl.ownership(res, twice)["multiple"] == [("model1_fixed", "scheme=1")]


def test_every_claim_names_what_exists():
    assert cl.problems(RESULTS) == []


@pytest.mark.parametrize("test,message", [
    (cl.Series("no_such_table", ""), "is no registered table"),
    (cl.Series("model1_fixed", "scheme=7"), "no series of model1_fixed matches"),
    (cl.Check("model1_fixed", "rows", "(x > 0).all()", "scheme == 7"), "no row matches"),
])
def test_a_claim_naming_what_does_not_exist_is_reported(test, message):
    bad = cl.Claim("Bogus", "0", "rate", "names nothing", (test,))
    assert any(message in p for p in cl.problems(RESULTS, [bad]))


def test_a_pending_experiment_reads_not_yet_measured(tmp_path):
    res = _tiny_results(tmp_path)
    c = cl.Claim("Later", "2.1", "rate", "waits", pending=("stationary",))
    df, _ = cl.evaluate(res, [c])
    assert df["outcome"].iloc[0] == "not yet measured" and "stationary" in df["reason"].iloc[0]


def test_ledger_lists_every_numbered_result():
    ids = {c.id for c in cl.claims()}
    numbered = ({f"Theorem {i}" for i in range(1, 13)} | {f"Proposition {i}" for i in range(1, 13)}
                | {f"Lemma {i}" for i in range(1, 22)} | {f"Remark {i}" for i in range(1, 6)}
                | {f"Figure 2.{i}" for i in range(1, 6)} | {"Table 4.2.1", "Morris in 2D (4.2.1)"}
                | {"(A2)", "(A2s)", "(A3)"})
    assert numbered <= ids
    assert all(c.kind in cl.KINDS for c in cl.claims())
    assert all(c.question == (c.id not in numbered) for c in cl.claims())


def test_claims_md_lists_every_numbered_result_with_an_outcome(tmp_path, archive):
    csv, md, series = cl.write_claims(RESULTS, tmp_path / "claims.csv", tmp_path / "claims.md")
    text = md.read_text()
    df = pd.read_csv(csv, keep_default_na=False)
    assert len(df) == len(cl.claims()) and set(df["outcome"]) <= set(cl.OUTCOMES) | {"not yet measured"}
    rows = [ln for ln in text.splitlines() if ln.startswith("| **")]
    assert len(rows) == len(df)
    for c in cl.claims():
        assert any(f"| {c.id}" in ln for ln in rows), c.id
    assert len(pd.read_csv(series)) == len(archive[1])


# ----------------------------------------------------------------------------- the rule
def _orders(orders, x0=0.2):
    e = [1.0]
    for p in orders:
        e.append(e[-1] / 2 ** p)
    return x0 * 2.0 ** -np.arange(len(e)), np.array(e)


def test_pre_asymptotic_rule():
    # a transient that settles on the order passes on its finest levels, all-level fit beside it
    a = cl.assess(*_orders((1.9, 1.6, 1.3, 1.05, 1.01, 1.0)), 1.0, (0.8, 1.25))
    assert a["status"] == "in window" and a["order_all"] > 1.25
    # radial Morris, 0.1-perturbed, delta/h = 2: observed orders 1.80, 0.44, 0.06
    s = cl.assess(*_orders((1.80, 0.44, 0.06)), 1.0, (0.7, 1.3))
    assert s["status"] == "stalled" and 0.7 <= s["order_all"] <= 1.3
    assert cl.assess(*_orders((2.0, 2.0, 2.0)), 1.0, (0.8, 1.25))["status"] == "faster"
    assert cl.assess(*_orders((0.0, 0.0)), 0.0, (-0.15, 0.15))["status"] == "in window"


# ----------------------------------------------------------------------------- the archive
def test_outcomes_against_the_archive(archive):
    df, series = archive
    assert _claim(df, "Morris in 2D (4.2.1)")["outcome"] == "refuted"
    assert "u(x*)" in _claim(df, "Morris in 2D (4.2.1)")["reason"]
    for cid in ("Proposition 9", "Proposition 10", "Proposition 11", "Proposition 12", "Theorem 2",
                "Theorem 5", "Lemma 20", "Figure 2.5", "Theorem 11", "(A2)", "(A3)", "(A2s)"):
        assert _claim(df, cid)["outcome"] == "holds", cid
    assert _claim(df, "Theorem 7")["outcome"] == "holds, sharper than stated"
    # convergence without a rate: holds, with the measured rate reported
    for cid in ("Proposition 3", "Proposition 6"):
        row = _claim(df, cid)
        assert row["kind"] == "convergence" and row["outcome"] == "holds" and "measured order" in row["reason"]
    for cid in ("Proposition 2", "Proposition 5", "Lemma 21", "Remark 5"):
        assert _claim(df, cid)["outcome"] == "not measurable", cid
    # the results measured by the stationary-particle, truncation, 3D and L2 experiments
    for cid in ("Theorem 1", "Theorem 4", "Theorem 9", "Theorem 10", "Theorem 12", "Lemma 1", "Lemma 3",
                "Lemma 5", "Lemma 7", "Lemma 2", "Lemma 6", "Lemma 18"):
        assert _claim(df, cid)["outcome"] == "holds", cid
    # questions beyond the thesis never carry a thesis outcome
    q = df[df["beyond_thesis"]]
    assert not set(q["outcome"]) & {"holds", "holds, sharper than stated", "refuted"}
    assert len(df[~df["beyond_thesis"] & (df["outcome"] == "refuted")]) == 1


def test_particle_morris_in_2d_is_compared_with_the_continuum_order(archive):
    _, s = archive
    p2 = s[(s["table"] == "dirichlet_particles_2d")
           & s["series"].str.match(r"method=morris(_radial)?, ")]
    assert len(p2) == 24 and (p2["expected"] == 2.0).all()
    assert (p2["status"] == "in window").sum() == 14
    stalled = p2[p2["series"] == "method=morris_radial, layout=perturbed_0.1, ratio=2"].iloc[0]
    assert stalled["status"] == "stalled" and stalled["last_order"] < 0.1


def test_navier_dynamic_lambda_100_is_a_pre_asymptotic_transient(archive):
    _, s = archive
    lam = s[(s["table"] == "navier_dynamic") & s["series"].str.contains("lame_lambda=100,")
            & s["series"].str.endswith("fit=all")]
    assert len(lam) == 6 and lam["order_all"].max() > 1.25
    assert (lam["status"] == "in window").all()


def test_report_and_readme_claims_blocks_are_current():
    from nlsph.publish.summary import BLOCK_RE, RST_BLOCK_RE, render_block

    readme = {m["name"]: m["body"] for m in BLOCK_RE.finditer((REPO / "README.md").read_text())}
    if "claims" in readme:
        assert readme["claims"] == render_block("claims", RESULTS), "README.md: run workflow/scripts/update_readme.py"
    rst = {m["name"]: m["body"] for m in RST_BLOCK_RE.finditer((REPO / "workflow/report/workflow.rst").read_text())}
    assert rst["claims-rst"] == render_block("claims-rst", RESULTS) + "\n", "workflow.rst: run update_readme.py"


# ----------------------------------------------------------------------------- the word
def _hits(paths) -> list[str]:
    out = []
    for p in paths:
        try:
            text = Path(p).read_text(errors="replace")
        except (OSError, UnicodeDecodeError):
            continue
        out += [f"{Path(p).relative_to(REPO)}:{i}" for i, ln in enumerate(text.splitlines(), 1) if WORD.search(ln)]
    return out


def test_no_issue_in_registries_report_docs_and_ledger():
    from nlsph.pipeline.registry import chapters, global_tables

    texts = [t.title for t in global_tables()]
    for ch in chapters().values():
        texts.append(ch.title)
        for e in ch.experiments:
            texts += [t.title for t in e.tables] + [f.caption for f in e.figures]
    for c in cl.claims():
        texts += [c.statement, c.how, c.reason, c.prediction] + [getattr(t, "note", "") or getattr(t, "says", "")
                                                                for t in c.tests]
    assert [t for t in texts if WORD.search(t)] == []
    files = [*(REPO / "workflow" / "report").rglob("*"), *(REPO / "workflow" / "notes").glob("*.md"),
             *(REPO / "docs").rglob("*"), REPO / "config" / "README.md"]
    assert _hits(f for f in files if f.is_file()) == []


def test_no_issue_in_results():
    """results/**/*.md, *.csv and the netCDF global attributes (the archive as regenerated
    from this code; fails on an archive written before the word was purged)."""
    import netCDF4

    files = [p for p in RESULTS.rglob("*") if p.suffix in (".md", ".csv")]
    hits = _hits(files)
    for nc in sorted(RESULTS.rglob("*.nc")):
        with netCDF4.Dataset(nc) as ds:
            hits += [f"{nc.relative_to(REPO)}:{k}" for k in ds.ncattrs() if WORD.search(str(ds.getncattr(k)))]
    assert hits == []


def test_no_issue_in_readme_or_docs():
    assert _hits([REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]) == []
