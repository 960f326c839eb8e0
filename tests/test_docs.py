"""The repository's own documents: licence, citation, and the readings of the thesis
(the same list in workflow/report/readings.md and in the report's workflow page)."""

from __future__ import annotations

import io
import re
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]


def _items(text: str) -> list[tuple[int, str]]:
    return [(int(n), head) for n, head in re.findall(r"^(\d+)\. \*\*(.+?)\.\*\*", text, re.M)]


def test_readings_same_in_markdown_and_report():
    md = _items((REPO / "workflow" / "report" / "readings.md").read_text())
    rst = _items((REPO / "workflow" / "report" / "workflow.rst").read_text())
    assert md == rst
    assert [n for n, _ in md] == list(range(1, len(md) + 1)) and len(md) >= 25


def test_workflow_page_renders_cleanly():
    from docutils.core import publish_parts

    text = (REPO / "workflow" / "report" / "workflow.rst").read_text()
    assert not re.search(r"\{[{%#]", text)  # the report renders it through Jinja first
    warnings = io.StringIO()
    publish_parts(text, writer="html",
                  settings_overrides={"warning_stream": warnings, "report_level": 2})
    assert warnings.getvalue() == ""
    assert "Readings of the thesis" in text


def test_license_and_citation():
    assert "MIT License" in (REPO / "LICENSE").read_text()
    cff = yaml.safe_load((REPO / "CITATION.cff").read_text())
    assert cff["cff-version"] == "1.2.0" and cff["license"] == "MIT"
    thesis = cff["references"][0]
    assert thesis["type"] == "thesis" and thesis["year"] == 2021
    assert thesis["institution"]["name"] == "Columbia University"
    assert thesis["authors"][0]["family-names"] == "Lee"
