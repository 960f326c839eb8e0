"""Config validation: JSON schema per chapter, then the experiments' own checks.

Messages name the config key and the rule that would run it, and are raised
before any job starts (this module is called when the Snakefile is parsed).
"""

from __future__ import annotations

import copy
import importlib
import math
from pathlib import Path

import jsonschema
import yaml

# Top-level keys besides the chapter blocks.  ``limits`` caps what one job may need
# (estimated at parse time); raise it explicitly to run a larger job on purpose.
LIMITS_DEFAULT = {"max_mem_gib": 16.0, "max_runtime_min": 240.0}

# libyaml's loader when PyYAML has it: the same documents, read 6x faster at each parse
_YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class ConfigError(ValueError):
    """A bad value in the config, reported with its key and rule."""


def _key(path) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "<root>"


def schema_errors(block: dict, schema_file, prefix: str) -> list[str]:
    """All schema violations of ``block`` as 'key: message (rule name)' strings."""
    schema = yaml.load(Path(schema_file).read_text(), Loader=_YAML_LOADER)
    validator = jsonschema.Draft202012Validator(schema)
    msgs = []
    for err in sorted(validator.iter_errors(block), key=lambda e: list(e.absolute_path)):
        path = list(err.absolute_path)
        rule = path[0] if path and isinstance(path[0], str) else prefix
        msgs.append(f"config key {prefix}.{_key(path)}: {err.message} (rule {rule})")
    return msgs


def _own_module(package: str, name: str):
    """``package.name`` when it is a module with its own ``check``, else None."""
    try:
        m = importlib.import_module(f"{package}.{name}")
    except ModuleNotFoundError as exc:
        if exc.name != f"{package}.{name}" and not f"{package}.{name}".startswith(str(exc.name)):
            raise
        return None
    return m if hasattr(m, "check") else None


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
                m = _own_module(module, name) or mod     # the experiment's module checks itself
                m.check(name, cfg)
            except ValueError as exc:
                msgs.append(f"config key {chapter}.{name}: {exc} (rule {name})")
    if msgs:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(msgs))


def non_finite(obj, path=()) -> list[str]:
    """Keys (dotted) whose value is NaN or +-inf, anywhere in ``obj``."""
    if isinstance(obj, dict):
        return [k for key, v in obj.items() for k in non_finite(v, (*path, key))]
    if isinstance(obj, list):
        return [k for i, v in enumerate(obj) for k in non_finite(v, (*path, i))]
    if isinstance(obj, float) and not math.isfinite(obj):
        return [_key(path)]
    return []


def load_config(configfiles, overrides: dict, default: Path) -> dict:
    """The whole configuration: the ``--configfile`` files if any were given (no
    fallback to the paper file), else ``default``; ``--config`` overrides on top."""
    files = [Path(f) for f in configfiles] or [Path(default)]
    cfg: dict = {}
    for f in files:
        data = yaml.load(Path(f).read_text(), Loader=_YAML_LOADER) or {}
        if not isinstance(data, dict):
            raise ConfigError(f"config file {f} must hold a mapping of chapter blocks")
        _deep_update(cfg, data)
    _deep_update(cfg, copy.deepcopy(overrides))
    return cfg


def _deep_update(base: dict, new: dict) -> None:
    for k, v in new.items():
        if isinstance(v, dict) and isinstance(base.get(k), dict):
            _deep_update(base[k], v)
        else:
            base[k] = v


def validate_config(config: dict, chapters: dict, schemas: Path) -> dict:
    """Validate the whole configuration before any job: known top-level keys, finite
    numbers, each block's schema and ``check``; returns the limits in force."""
    known = set(chapters) | {"limits"}
    unknown = sorted(set(config) - known)
    if unknown:
        raise ConfigError(f"invalid configuration: unknown top-level key(s) {unknown}; "
                          f"expected chapter blocks {sorted(chapters)} (and optional 'limits')")
    if not any(b in config for b in chapters):
        raise ConfigError(f"invalid configuration: no chapter block; expected some of {sorted(chapters)}")
    bad = non_finite(config)
    if bad:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(
            f"config key {k}: NaN and infinity are not accepted (rule {_rule_of(k)})" for k in bad))
    limits = {**LIMITS_DEFAULT, **(config.get("limits") or {})}
    for k, v in limits.items():
        if k not in LIMITS_DEFAULT or not isinstance(v, (int, float)) or v <= 0:
            raise ConfigError(f"config key limits.{k}: expected a positive number for one of "
                              f"{sorted(LIMITS_DEFAULT)}, got {v!r}")
    for block, ch in chapters.items():
        if block in config:
            if not isinstance(config[block], dict) or not config[block]:
                raise ConfigError(f"config key {block}: expected a mapping of experiments (and summaries' sizes), got {config[block]!r}")
            validate_chapter(config, block, schemas / ch.schema, ch.package)
    return limits


def check_resources(jobs, limits: dict) -> None:
    """Refuse, before any job, a job whose estimated memory or run time exceeds ``limits``."""
    msgs = []
    for job in jobs:
        mem = job.resources.get("mem_mb", 0) / 1024
        rt = job.resources.get("runtime", 0)
        where = job.spec.get("experiment", job.rule)
        key = f"{job.block}.{where}" + (f" (level {job.level})" if job.level else "")
        if mem > limits["max_mem_gib"]:
            msgs.append(f"config key {key}: estimated memory {mem:.1f} GiB exceeds "
                        f"limits.max_mem_gib = {limits['max_mem_gib']:g} (rule {job.rule}); "
                        "reduce the sizes or raise limits.max_mem_gib explicitly")
        if rt > limits["max_runtime_min"]:
            msgs.append(f"config key {key}: estimated run time {rt} min exceeds "
                        f"limits.max_runtime_min = {limits['max_runtime_min']:g} (rule {job.rule}); "
                        "reduce the sizes or raise limits.max_runtime_min explicitly")
    if msgs:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(msgs))


def _rule_of(key: str) -> str:
    parts = key.split(".")
    return parts[1].split("[")[0] if len(parts) > 1 else parts[0]
