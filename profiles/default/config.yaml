# Loaded automatically by Snakemake (profiles/default: a top-level Snakefile looks there): this machine has 2 cores.
cores: 2
# Snakemake's default ILP scheduler runs the CBC solver as a child process at each
# scheduling round: on the whole DAG that was 26 s of CPU taken from the jobs on these
# 2 cores. The greedy scheduler respects the same dependencies and resources at a
# fraction of the cost. (The rounds themselves are kept from multiplying by
# nlsph.pipeline.runner.patches; docs/notes/speed.md, section 10.)
scheduler: greedy
rerun-incomplete: true
# Freshness is decided from content (nlsph.pipeline.freshness.reconcile dates every output newer
# than its inputs when fresh, older when stale), so Snakemake acts on those dates alone:
# no checksum shortcut for inputs (it would keep a stale job whose sources are unchanged)
# and no trigger from Snakemake's own run records in .snakemake/metadata (a clone has
# none, so every dry run would end with "N jobs have missing provenance/metadata"):
# a change of code, config or inputs changes the job's stamp, and that re-dates it.
max-checksum-file-size: 0
rerun-triggers: [mtime]
# `snakemake --report`: open on the description and the claims (workflow/report/metadata.yaml),
# not on the rule graph
report-metadata: workflow/report/metadata.yaml
report-stylesheet: workflow/report/style.css
