# Loaded automatically by Snakemake (workflow/profiles/default): this machine has 2 cores.
cores: 2
rerun-incomplete: true
