"""Code hashes of pipeline jobs, from what their entry modules import.

Snakemake does not see Python imports, so each job carries, as a parameter, a hash
of the ``nlsph`` source files its entry module imports, transitively.  The imports
are read from the source (``ast``), not executed, so hashing is cheap and sees
every ``import nlsph.x``, ``from ..x import y`` and ``from . import x`` (a module
or a package ``__init__``), including imports inside functions.

Example
-------
>>> files = closure(["nlsph.ch3.tables"])          # doctest: +SKIP
>>> code_hash(["nlsph.ch3.tables"])                # doctest: +SKIP
'3f1c0d9a7e2b4c51'
"""

from __future__ import annotations

import ast
import hashlib
from functools import lru_cache
from pathlib import Path

SRC = Path(__file__).resolve().parents[1]      # .../src/nlsph
PACKAGE = SRC.name

#: The version of the result files' format (netCDF attributes and encoding written by
#: nlsph.pipeline.io, stamps): bump it when a change there should rewrite every result.
RESULT_FORMAT = 2
#: 2: no run-dependent attribute (wall_time_s, created; date_created is the commit's date,
#: history names no path): those moved to results/benchmarks/ (nlsph.pipeline.io)

#: Modules that never change a number: the job runner, the writer of result files (its
#: format is RESULT_FORMAT), freshness.  Imports of them are not followed, and their
#: sources enter no code hash, so editing them plans no job.
EXCLUDED = ("nlsph.pipeline.runner", "nlsph.pipeline.jobs", "nlsph.pipeline.io",
            "nlsph.pipeline.freshness")


def excluded(name: str) -> bool:
    """Whether module ``name`` is outside every code hash (see EXCLUDED)."""
    return any(name == e or name.startswith(e + ".") for e in EXCLUDED)


@lru_cache(maxsize=None)
def module_file(name: str) -> Path | None:
    """Source file of module ``name`` (``nlsph.a.b``), or None if it is not in the package."""
    parts = name.split(".")
    if parts[0] != PACKAGE:
        return None
    base = SRC.joinpath(*parts[1:])
    for cand in (base.with_suffix(".py"), base / "__init__.py"):
        if cand.is_file():
            return cand
    return None


def _module_name(path: Path) -> str:
    rel = path.relative_to(SRC.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _statements(tree: ast.Module):
    """Every statement of ``tree``, nested ones included (function and class bodies,
    branches, handlers, match cases); expressions, which hold no import, are skipped:
    a third of ``ast.walk``'s time over the package at each parse."""
    todo = list(tree.body)
    while todo:
        node = todo.pop()
        yield node
        for field in ("body", "orelse", "finalbody", "handlers", "cases"):
            todo.extend(getattr(node, field, ()))


@lru_cache(maxsize=None)
def _imports(path: Path) -> tuple[str, ...]:
    """Modules of the package that ``path`` imports (anywhere in the file)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    me = _module_name(path)
    pkg = me if path.name == "__init__.py" else me.rpartition(".")[0]
    out = set()
    for node in _statements(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")
                base = base[: len(base) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            out.add(mod)
            out.update(f"{mod}.{a.name}" for a in node.names)   # `from pkg import module`
    # importing a.b.c runs a/__init__ and a/b/__init__ too
    full = set()
    for mod in out:
        parts = mod.split(".")
        full.update(".".join(parts[: i + 1]) for i in range(len(parts)))
    return tuple(sorted(m for m in full if module_file(m) is not None and not excluded(m)))


def closure(modules) -> list[Path]:
    """Source files of ``modules`` and of every package module they import, transitively."""
    seen: dict[Path, None] = {}
    todo = []
    for m in modules:
        f = module_file(m)
        if f is None:
            raise ValueError(f"code_hash: no source file for module {m!r} under {SRC}")
        todo.append(f)
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen[f] = None
        todo.extend(module_file(m) for m in _imports(f))
    return sorted(seen)


def code_hash(modules, extra_files=(), salt: str = "") -> str:
    """16-hex-digit hash of the sources of ``modules`` (with imports), ``extra_files``
    and ``salt`` (the result format)."""
    h = hashlib.sha256(salt.encode())
    for f in sorted(set(closure(modules)) | {Path(e) for e in extra_files}):
        h.update(f.relative_to(SRC).as_posix().encode())
        h.update(b"\0")
        h.update(f.read_bytes())
    return h.hexdigest()[:16]
