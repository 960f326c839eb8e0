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
        for f in files:
            h.update(f.relative_to(SRC).as_posix().encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:16]


def chapter_config(chapter, schema, module=None):
    """Validate config[chapter] (schema, then module.check) and return it."""
    validate_chapter(config, chapter, SCHEMAS / schema, module)
    if chapter in config:
        validate(config[chapter], str(SCHEMAS / schema))
    return config.get(chapter, {})


def figure_outputs(stem):
    return {"pdf": f"figures/{stem}.pdf", "png": f"figures/{stem}.png"}


def table_outputs(name):
    return {"csv": f"results/tables/{name}.csv", "md": f"results/tables/{name}.md"}
