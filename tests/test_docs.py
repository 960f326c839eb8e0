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


# --- the README and docs/: size, and every repository path they name exists

README_MAX_BYTES = 20_000
#: top-level directories whose paths the documents name (a path is checked where it starts)
PATH_ROOTS = ("src", "workflow", "results", "config", "figures", "docs", "tests", "profiles")
PATH_RE = re.compile(r"(?<![\w./<>{}*-])((?:%s)/(?:[^\s`'\"()|,;{]|\{[^{}\s]*\})*)" % "|".join(PATH_ROOTS))
LINK_RE = re.compile(r"\]\(([^)\s]+)\)")


def _documents() -> list[Path]:
    return [REPO / "README.md", *sorted((REPO / "docs").rglob("*.md"))]


def _expand(pattern: str) -> list[str]:
    """Brace alternatives ``a{b,c}`` -> ``ab``, ``ac`` (nested: expanded left to right)."""
    m = re.search(r"\{([^{}]*)\}", pattern)
    if not m:
        return [pattern]
    return [p for alt in m[1].split(",") for p in _expand(pattern[:m.start()] + alt + pattern[m.end():])]


def _exists(path: str, base: Path = REPO) -> bool:
    """Whether ``path`` names something in the repository.  Placeholders (``<name>``),
    ``*``, brace alternatives and optional parts (``[/<level>]``) are patterns; a stem
    without extension (``figures/fig4_particles_1d``) names the files ``stem.*``."""
    path = path.split("::")[0].rstrip(".:")             # a pytest node id names its file
    path = re.sub(r"\[[^\]]*\]", "", path)                 # optional parts: the short variant
    for alt in _expand(path):
        glob = re.sub(r"\*+", "*", re.sub(r"<[^<>]*>", "*", alt).replace("…", "*"))
        if "*" not in glob and (base / glob).exists():
            continue
        if any(base.glob(glob.rstrip("/"))) or any(base.glob(glob.rstrip("/") + ".*")):
            continue
        return False
    return True


def _named_paths(doc: Path) -> list[str]:
    text = doc.read_text()
    paths = [m for m in PATH_RE.findall(text)]
    for target in LINK_RE.findall(text):
        if re.match(r"[a-z]+:|#", target):                 # URLs and anchors
            continue
        target = target.split("#")[0]
        rel = (doc.parent / target).resolve()
        paths.append(str(rel.relative_to(REPO)) if rel.is_relative_to(REPO) else target)
    return paths


def test_documents_name_only_paths_that_exist():
    """Every path the README and docs/*.md name (``src/...``, ``results/...``, a relative
    link, ...) exists in the repository, so a reader never follows a dead one."""
    missing = [f"{doc.relative_to(REPO)}: {p}" for doc in _documents() for p in _named_paths(doc)
               if not _exists(p)]
    assert not missing, "paths that do not exist:\n" + "\n".join(missing)


def test_prose_leaves_out_generated_blocks():
    text = ("a issue\n<!-- BEGIN generated:x -->\nIssue 13\n<!-- END generated:x -->\nb\n"
            ".. BEGIN generated:y\n\nIssue 4\n\n.. END generated:y\nc\n")
    assert _prose(text) == "a issue\n\nb\n\nc\n"


def test_path_check_catches_a_dead_path(tmp_path):
    (tmp_path / "src" / "a").mkdir(parents=True)
    (tmp_path / "src" / "a" / "b.py").write_text("")
    (tmp_path / "figures").mkdir()
    (tmp_path / "figures" / "f_1d.pdf").write_text("")
    assert _exists("src/a/b.py", tmp_path) and _exists("src/<pkg>/b.py", tmp_path)
    assert _exists("src/a/{b,b}.py", tmp_path) and _exists("figures/f_{1d}", tmp_path)
    assert not _exists("src/a/c.py", tmp_path) and not _exists("src/a/{b,c}.py", tmp_path)
    assert PATH_RE.findall("see `workflow/rules/ch3.smk`, not ../src/x") == ["workflow/rules/ch3.smk"]
    assert PATH_RE.findall("`results/t/{a,b}.{csv,md}`, and") == ["results/t/{a,b}.{csv,md}"]
    assert _exists("src/a/b.py::test_x[1]", tmp_path)


def test_readme_is_short():
    """The README is read in five minutes: at most 20 kB; the details live in docs/."""
    size = len((REPO / "README.md").read_bytes())
    assert size <= README_MAX_BYTES, f"README.md is {size} bytes (at most {README_MAX_BYTES})"


def _prose(text: str) -> str:
    """``text`` without its generated blocks (their text comes from the results), in Markdown
    (``<!-- BEGIN generated:NAME -->``) or reStructuredText (``.. BEGIN generated:NAME``)."""
    text = re.sub(r"<!-- BEGIN generated:([\w.-]+) -->\n.*?<!-- END generated:\1 -->", "", text, flags=re.S)
    return re.sub(r"^\.\. BEGIN generated:([\w.-]+)$.*?^\.\. END generated:\1$", "", text, flags=re.S | re.M)


def test_documents_speak_of_the_project_not_of_issues():
    """The hand-written text of the README, docs/ and the report's pages speaks of the project,
    the thesis and the experiments: a reader has the repository, not an issue tracker."""
    docs = _documents() + sorted((REPO / "workflow" / "report").glob("*.*"))
    hits = [f"{doc.relative_to(REPO)}:{n}: {line.strip()[:100]}"
            for doc in docs for n, line in enumerate(_prose(doc.read_text()).splitlines(), 1)
            if re.search(r"\bissues?\b", line, re.I)]
    assert not hits, "\n".join(hits)
