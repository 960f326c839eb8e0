# Loaded automatically by Snakemake (profiles/default: a top-level Snakefile looks there): this machine has 2 cores.
cores: 2
rerun-incomplete: true
# Freshness of parameters and code is decided from content (results/stamps, see
# nlsph.freshness), so Snakemake's params trigger is not used: report captions are
# params that change with the tables and must not rerun anything.
rerun-triggers: [mtime, input, code, software-env]
