# Loaded automatically by Snakemake (profiles/default: a top-level Snakefile looks there): this machine has 2 cores.
cores: 2
rerun-incomplete: true
# Freshness is decided from content (nlsph.freshness.reconcile dates every output newer
# than its inputs when fresh, older when stale), so Snakemake acts on those dates alone:
# no checksum shortcut for inputs (it would keep a stale job whose sources are unchanged)
# and no params trigger (report captions are params that follow the tables).
max-checksum-file-size: 0
rerun-triggers: [mtime, input, code, software-env]
