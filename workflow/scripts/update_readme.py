"""Rewrite the generated blocks of README.md from the results.

    python workflow/scripts/update_readme.py [--readme README.md] [--results results] [--check]

Every block between ``<!-- BEGIN generated:NAME -->`` and ``<!-- END generated:NAME -->``
is replaced by ``nlsph.publish.summary.render_block(NAME, results)``; text outside the blocks
is never touched. ``--check`` writes nothing and exits with 1 (printing a diff) when
the README differs from what the results give.
"""
import argparse
import difflib
import sys
from pathlib import Path

from nlsph.publish.summary import update_blocks


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--readme", type=Path, default=Path("README.md"))
    parser.add_argument("--results", type=Path, default=Path("results"))
    parser.add_argument("--check", action="store_true",
                        help="exit 1 when the README is not up to date; write nothing")
    args = parser.parse_args(argv)
    old = args.readme.read_text()
    try:
        new = update_blocks(old, args.results)
    except ValueError as exc:
        print(f"{args.readme}: {exc}", file=sys.stderr)
        return 2
    if args.check:
        if new != old:
            sys.stdout.writelines(difflib.unified_diff(
                old.splitlines(keepends=True), new.splitlines(keepends=True),
                f"{args.readme} (as is)", f"{args.readme} (from {args.results})"))
            print(f"{args.readme} differs from {args.results}: run "
                  "workflow/scripts/update_readme.py", file=sys.stderr)
            return 1
        return 0
    if new != old:
        args.readme.write_text(new)
    return 0


if __name__ == "__main__":
    sys.exit(main())
