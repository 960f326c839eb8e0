"""Config validation: JSON schema per chapter, then the experiments' own checks.

Messages name the config key and the rule that would run it, and are raised
before any job starts (this module is called when the Snakefile is parsed).
"""

from __future__ import annotations

import importlib
from pathlib import Path

import jsonschema
import yaml


class ConfigError(ValueError):
    """A bad value in the config, reported with its key and rule."""


def _key(path) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "<root>"


def schema_errors(block: dict, schema_file, prefix: str) -> list[str]:
    """All schema violations of ``block`` as 'key: message (rule name)' strings."""
    schema = yaml.safe_load(Path(schema_file).read_text())
    validator = jsonschema.Draft202012Validator(schema)
    msgs = []
    for err in sorted(validator.iter_errors(block), key=lambda e: list(e.absolute_path)):
        path = list(err.absolute_path)
        rule = path[0] if path and isinstance(path[0], str) else prefix
        msgs.append(f"config key {prefix}.{_key(path)}: {err.message} (rule {rule})")
    return msgs


def validate_chapter(config: dict, chapter: str, schema_file, module: str | None = None) -> None:
    """Validate ``config[chapter]`` against its schema and the module's ``check(name, cfg)``.

    ``module`` (e.g. ``nlsph.ch2.experiments``) may define ``check(name, cfg)``
    raising ``ValueError`` for constraints a schema cannot express (CFL bounds).
    """
    block = config.get(chapter)
    if block is None:
        return
    msgs = schema_errors(block, schema_file, chapter)
    if not msgs and module is not None:
        mod = importlib.import_module(module)
        for name, cfg in block.items():
            try:
                mod.check(name, cfg)
            except ValueError as exc:
                msgs.append(f"config key {chapter}.{name}: {exc} (rule {name})")
    if msgs:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(msgs))
