"""Rewrite the generated blocks of README.md and of the report's first page from the results.

    python workflow/scripts/update_readme.py [--readme FILE ...] [--results results] [--check]

Every block between ``<!-- BEGIN generated:NAME -->`` and ``<!-- END generated:NAME -->``
(in reStructuredText: the comment lines ``.. BEGIN generated:NAME`` and ``.. END
generated:NAME``) is replaced by ``nlsph.publish.summary.render_block(NAME, results)``;
text outside the blocks is never touched. Without ``--readme`` the files are README.md
and workflow/report/workflow.rst (the claims table of the report). ``--check`` writes
nothing and exits with 1 (printing a diff) when a file differs from what the results give.
"""
import argparse
import difflib
import sys
from pathlib import Path

from nlsph.publish.summary import update_blocks


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--readme", type=Path, action="append", default=None,
                        help="a file with generated blocks (repeatable; default: README.md and "
                             "workflow/report/workflow.rst)")
    parser.add_argument("--results", type=Path, default=Path("results"))
    parser.add_argument("--check", action="store_true",
                        help="exit 1 when the README is not up to date; write nothing")
    args = parser.parse_args(argv)
    files = args.readme or [Path("README.md"), Path("workflow/report/workflow.rst")]
    return max(_update(f, args.results, args.check) for f in files)


def _update(readme: Path, results: Path, check: bool) -> int:
    old = readme.read_text()
    try:
        new = update_blocks(old, results)
    except ValueError as exc:
        print(f"{readme}: {exc}", file=sys.stderr)
        return 2
    if check:
        if new != old:
            sys.stdout.writelines(difflib.unified_diff(
                old.splitlines(keepends=True), new.splitlines(keepends=True),
                f"{readme} (as is)", f"{readme} (from {results})"))
            print(f"{readme} differs from {results}: run "
                  "workflow/scripts/update_readme.py", file=sys.stderr)
            return 1
        return 0
    if new != old:
        readme.write_text(new)
    return 0

if __name__ == "__main__":
    sys.exit(main())
