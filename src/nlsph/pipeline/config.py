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

#: a config file larger than this is refused before it is parsed (bytes)
MAX_CONFIG_BYTES = 1 << 20
#: ... and one whose document expands (aliases included) to more nodes than this
MAX_CONFIG_NODES = 200_000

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


def read_config_file(path) -> dict:
    """One config file as a mapping, refused with a clear error (file, line) before any
    work when it is too large (:data:`MAX_CONFIG_BYTES`, checked before parsing), not
    UTF-8, not valid YAML (a tab in the indentation, a syntax error) or when its aliases
    expand it beyond :data:`MAX_CONFIG_NODES` nodes (a "YAML bomb")."""
    path = Path(path)
    try:
        size = path.stat().st_size
    except OSError as exc:
        raise ConfigError(f"config file {path}: cannot be read ({exc.strerror or exc})") from None
    if size > MAX_CONFIG_BYTES:
        raise ConfigError(f"config file {path}: {size} bytes; a configuration larger than "
                          f"{MAX_CONFIG_BYTES // (1 << 20)} MB is refused before parsing")
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise ConfigError(f"config file {path}, line {line}, column {col}: not UTF-8 "
                          f"(byte 0x{raw[exc.start]:02x})") from None
    try:
        node = yaml.compose(text, Loader=_YAML_LOADER)
        n = _expanded_nodes(node)
        if n > MAX_CONFIG_NODES:
            raise ConfigError(f"config file {path}: expands to {n} YAML nodes (aliases included); "
                              f"more than {MAX_CONFIG_NODES} are refused")
        data = yaml.load(text, Loader=_YAML_LOADER)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f", line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        what = " ".join(str(x) for x in (exc.context, exc.problem) if x)
        if mark is not None and "\t" in (text.splitlines()[mark.line:mark.line + 1] or [""])[0][:mark.column + 1]:
            what += " (a tab: YAML is indented with spaces)"
        raise ConfigError(f"config file {path}{where}: invalid YAML: {what}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"config file {path}: invalid YAML: {exc}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"config file {path} must hold a mapping of chapter blocks")
    return data


def _expanded_nodes(node) -> int:
    """Nodes of a composed YAML document with every alias expanded (memoized: a shared
    node is counted once per reference without being walked again)."""
    memo: dict[int, int] = {}

    def count(n) -> int:
        if n is None:
            return 0
        key = id(n)
        if key in memo:
            return memo[key]
        memo[key] = 1                              # a recursive alias counts once
        if isinstance(n, yaml.SequenceNode):
            total = 1 + sum(count(c) for c in n.value)
        elif isinstance(n, yaml.MappingNode):
            total = 1 + sum(count(k) + count(v) for k, v in n.value)
        else:
            total = 1
        memo[key] = total
        return total

    return count(node)


def load_config(configfiles, overrides: dict, default: Path) -> dict:
    """The whole configuration: the ``--configfile`` files if any were given (no
    fallback to the paper file), else ``default``; ``--config`` overrides on top."""
    files = [Path(f) for f in configfiles] or [Path(default)]
    cfg: dict = {}
    for f in files:
        _deep_update(cfg, read_config_file(f))
    _deep_update(cfg, copy.deepcopy(overrides))
    return cfg


def _plain(v) -> bool:
    return isinstance(v, (int, float, str)) and not isinstance(v, bool)


def _set_key(v):
    """A value as a set member: 1 and 1.0 are the same level."""
    return float(v) if isinstance(v, (int, float)) else v


def duplicates(obj, path=()) -> list[tuple[str, object]]:
    """(dotted key, value) of every list of plain values (numbers, strings) in ``obj``
    that holds a value twice: levels, parameters and labels of a configuration are
    sets, and a repeated level would be computed twice and fitted as two points.
    A list of vectors (lists of plain values, e.g. directions ``n: [[0, 0, 1], [1, 2, 2]]``)
    must hold each vector once; a vector's own components may repeat."""
    out = []
    if isinstance(obj, dict):
        for k, v in obj.items():
            out += duplicates(v, (*path, k))
    elif isinstance(obj, list):
        vectors = obj and all(isinstance(v, list) and v and all(map(_plain, v)) for v in obj)
        if vectors or all(map(_plain, obj)):
            seen = set()
            for v in obj:
                key = tuple(map(_set_key, v)) if vectors else _set_key(v)
                if key in seen:
                    out.append((_key(path), v))
                    break
                seen.add(key)
        else:
            for i, v in enumerate(obj):
                out += duplicates(v, (*path, i))
    return out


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
    dup = duplicates(config)
    if dup:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(
            f"config key {k}: the value {v!r} appears twice; the entries must be distinct "
            f"(rule {_rule_of(k)})" for k, v in dup))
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


def main(argv=None) -> int:
    """``python -m nlsph.pipeline.config FILE...``: read and validate a configuration
    (the files together, as ``--configfile`` would), before Snakemake reads it; exit
    status 2 with the error (file, line, key, rule) if it is refused."""
    import sys

    from nlsph.pipeline.registry import chapters

    files = sys.argv[1:] if argv is None else argv
    schemas = Path(__file__).resolve().parents[3] / "workflow" / "schemas"
    try:
        cfg = load_config(files, {}, schemas.parent.parent / "config" / "config.yaml")
        validate_config(cfg, chapters(), schemas)
    except ConfigError as exc:
        print(exc, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
