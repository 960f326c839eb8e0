# Config validation, code hashes and the list of final targets.
# Every chapter file appends its figures and tables to ALL_TARGETS.
import hashlib

from snakemake.utils import validate

from nlsph.config import validate_chapter

SRC = REPO / "src" / "nlsph"
SCHEMAS = REPO / "workflow" / "schemas"
ALL_TARGETS = []


def code_hash(*parts):
    """Hash of the library sources a job depends on (Snakemake does not see imports).

    Passed as a param, so editing a module reruns exactly the jobs that use it.
    """
    h = hashlib.sha256()
    for part in parts:
        path = SRC / part
        files = sorted(path.rglob("*.py")) if path.is_dir() else [path]
        if not files or not all(f.is_file() for f in files):
            raise ValueError(f"code_hash: no source file at {path}")
        for f in files:
            h.update(f.relative_to(SRC).as_posix().encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:16]


def canonical(block):
    """Config block with keys sorted recursively: reordering keys in a YAML file must
    not look like a parameter change to Snakemake."""
    if isinstance(block, dict):
        return {k: canonical(block[k]) for k in sorted(block)}
    if isinstance(block, list):
        return [canonical(v) for v in block]
    return block


def chapter_config(chapter, schema, module=None):
    """Validate config[chapter] (schema, then module.check); return it with sorted keys."""
    validate_chapter(config, chapter, SCHEMAS / schema, module)
    if chapter in config:
        validate(config[chapter], str(SCHEMAS / schema))
    return canonical(config.get(chapter, {}))


def figure_outputs(stem):
    return {"pdf": f"figures/{stem}.pdf", "png": f"figures/{stem}.png"}


def table_outputs(name):
    return {"csv": f"results/tables/{name}.csv", "md": f"results/tables/{name}.md"}
