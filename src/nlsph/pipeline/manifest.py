"""The archive's manifest: which commit and code produced each result file.

``python -m nlsph.pipeline.manifest [RESULTS] [--output PATH]`` lists every
``<chapter>/<name>.nc`` under a results directory with the provenance recorded
inside it (``experiment``, ``git_commit``, ``git_dirty``, ``code_hash`` when the
writer recorded one) and the file's SHA-256, and writes ``RESULTS/MANIFEST.tsv``.
The manifest has no dates, so an unchanged archive gives a byte-identical
manifest. :func:`stale` names the files whose code hash is not the current one.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Mapping
from pathlib import Path

from nlsph.pipeline.io import atomic_write, result_files, sha256

__all__ = ["COLUMNS", "PROVENANCE", "manifest_rows", "write_manifest", "stale",
           "main"]

#: Columns of MANIFEST.tsv, in order.
COLUMNS = ("path", "experiment", "git_commit", "code_hash", "sha256", "git_dirty", "status")
#: Provenance attributes every result file carries (:func:`nlsph.pipeline.io.provenance`).
PROVENANCE = ("experiment", "thesis", "thesis_reproduces", "git_commit", "git_dirty",
              "config_json", "package_versions", "host_cpus", "host_cpu")


def manifest_rows(results) -> list[dict[str, str]]:
    """One row per result file under ``results``.

    Parameters
    ----------
    results : path
        A results directory (``results/`` or ``build/quick/results/``).

    Returns
    -------
    list of dict
        Keys :data:`COLUMNS`; ``path`` is relative to the parent of ``results``
        (``results/ch2/model1_fixed.nc``); ``code_hash`` is empty when the file does
        not record one; ``status`` is ``ok``, ``missing provenance: ...`` or
        ``unreadable: ...`` (then only path and sha256 are filled).

    Examples
    --------
    >>> rows = manifest_rows("results")  # doctest: +SKIP
    >>> rows[0]["path"], rows[0]["git_commit"][:7]  # doctest: +SKIP
    ('results/ch2/model1_ac.nc', 'ab7dd39')
    """
    import netCDF4

    root = Path(results)
    if not root.is_dir():
        raise ValueError(f"results directory {root} does not exist")
    rows = []
    for path in result_files(root):
        row = dict.fromkeys(COLUMNS, "")
        row["path"] = path.relative_to(root.parent).as_posix()
        row["sha256"] = sha256(path)
        try:
            with netCDF4.Dataset(path, "r") as nc:
                attrs = {k: nc.getncattr(k) for k in nc.ncattrs()}
        except (OSError, RuntimeError) as exc:
            row["status"] = f"unreadable: {exc}".replace("\t", " ").replace("\n", " ")
            rows.append(row)
            continue
        for key in ("experiment", "git_commit", "code_hash", "git_dirty"):
            if key in attrs:
                row[key] = str(attrs[key])
        lacking = [k for k in PROVENANCE if k not in attrs]
        row["status"] = "ok" if not lacking else "missing provenance: " + ", ".join(lacking)
        rows.append(row)
    return rows


def write_manifest(results, output=None, rows=None) -> Path:
    """Write ``MANIFEST.tsv`` (columns :data:`COLUMNS`) for ``results``; return its path.

    Parameters
    ----------
    results : path
        The results directory.
    output : path, optional
        Default ``<results>/MANIFEST.tsv``. Written atomically, with the umask's
        permissions.
    rows : list of dict, optional
        :func:`manifest_rows` of ``results``, when already computed.
    """

    rows = manifest_rows(results) if rows is None else rows
    output = Path(output) if output is not None else Path(results) / "MANIFEST.tsv"
    text = "\t".join(COLUMNS) + "\n" + "".join(
        "\t".join(row[c] for c in COLUMNS) + "\n" for row in rows)
    with atomic_write(output) as tmp:
        Path(tmp).write_text(text)
    return output


def job(inputs, output) -> None:
    """Pipeline entry (role ``summary``): ``MANIFEST.tsv`` of the results directory holding ``output``."""
    write_manifest(Path(output).parent, output)


def stale(rows, current: Mapping[str, str] | Callable[[str], str]) -> list[str]:
    """Paths of the result files not produced by the current code.

    Parameters
    ----------
    rows : list of dict
        :func:`manifest_rows`.
    current : mapping or callable
        experiment -> the current code hash of its producer.

    Returns
    -------
    list of str
        Paths whose ``code_hash`` is missing or differs, or that are not ``ok``.
    """
    get = current if callable(current) else current.get
    return [r["path"] for r in rows
            if r["status"] != "ok" or not r["code_hash"] or r["code_hash"] != get(r["experiment"])]


def main(argv=None) -> int:
    """Command line: write the manifest; exit 1 when a file is unreadable or lacks provenance."""
    parser = argparse.ArgumentParser(prog="python -m nlsph.pipeline.manifest",
                                     description="List result files with commit, code hash "
                                                 "and SHA-256 (MANIFEST.tsv).")
    parser.add_argument("results", nargs="?", default="results", type=Path)
    parser.add_argument("--output", type=Path, default=None,
                        help="default: RESULTS/MANIFEST.tsv")
    args = parser.parse_args(argv)
    rows = manifest_rows(args.results)
    out = write_manifest(args.results, args.output, rows)
    bad = [r for r in rows if r["status"] != "ok"]
    for r in bad:
        print(f"{r['path']}: {r['status']}", file=sys.stderr)
    print(out)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
