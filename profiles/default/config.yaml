# Loaded automatically by Snakemake (profiles/default: a top-level Snakefile looks there): this machine has 2 cores.
cores: 2
rerun-incomplete: true
