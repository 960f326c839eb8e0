"""Rewrite the generated blocks of README.md and docs/*.md from the results.

    python workflow/scripts/update_readme.py [FILE ...] [--results results] [--check]

Every block between ``<!-- BEGIN generated:NAME -->`` and ``<!-- END generated:NAME -->``
is replaced by ``nlsph.publish.summary.render_block(NAME, results)``, and every inline
value ``<!--v EXPR -->...<!--/v-->`` by what EXPR gives; text outside the markers is
never touched (in reStructuredText the markers are the comment lines ``.. BEGIN generated:NAME``
and ``.. END generated:NAME``).  Without FILE (or ``--readme FILE``), the documents are README.md,
every docs/*.md of the repository and workflow/report/workflow.rst.  ``--check`` writes nothing and exits with 1
(printing a diff) when a document differs from what the results give.
"""
import argparse
import difflib
import sys
from pathlib import Path

from nlsph.publish.summary import update_blocks

REPO = Path(__file__).resolve().parents[2]


def documents(root: Path = REPO) -> list[Path]:
    """The documents with generated text: README.md, docs/*.md (not docs/notes/) and the
    report's workflow page."""
    return [root / "README.md", *sorted((root / "docs").glob("*.md")),
            root / "workflow" / "report" / "workflow.rst"]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="*", type=Path,
                        help="documents to update (default: README.md, docs/*.md, workflow/report/workflow.rst)")
    parser.add_argument("--readme", type=Path, action="append", default=[],
                        help="a document to update (repeatable; same as FILE)")
    parser.add_argument("--results", type=Path, default=REPO / "results")
    parser.add_argument("--check", action="store_true",
                        help="exit 1 when a document is not up to date; write nothing")
    args = parser.parse_args(argv)
    files = [*args.files, *args.readme] or documents()
    status = 0
    for path in files:
        old = path.read_text()
        try:
            new = update_blocks(old, args.results)
        except ValueError as exc:
            print(f"{path}: {exc}", file=sys.stderr)
            status = max(status, 2)
            continue
        if new == old:
            continue
        if args.check:
            sys.stdout.writelines(difflib.unified_diff(
                old.splitlines(keepends=True), new.splitlines(keepends=True),
                f"{path} (as is)", f"{path} (from {args.results})"))
            print(f"{path} differs from {args.results}: run make readme", file=sys.stderr)
            status = max(status, 1)
        else:
            path.write_text(new)
    return status


if __name__ == "__main__":
    sys.exit(main())
