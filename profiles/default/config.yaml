# Loaded automatically by Snakemake (profiles/default: a top-level Snakefile looks there): this machine has 2 cores.
cores: 2
# Snakemake's default ILP scheduler runs the CBC solver at each scheduling round, and
# every job that finishes leaves one more 1-s re-evaluation timer running (its
# max-jobs-per-timespan limiter), so rounds multiply through a run: with it the
# whole DAG's Snakemake process used 29 s of CPU and its CBC children 26 s, taken from
# the jobs on these 2 cores. The greedy scheduler picks the same kind of jobs for a
# DAG this size at a fraction of the cost (workflow/notes/speed.md, section 10).
scheduler: greedy
rerun-incomplete: true
# Freshness is decided from content (nlsph.freshness.reconcile dates every output newer
# than its inputs when fresh, older when stale), so Snakemake acts on those dates alone:
# no checksum shortcut for inputs (it would keep a stale job whose sources are unchanged)
# and no params trigger (report captions are params that follow the tables).
max-checksum-file-size: 0
rerun-triggers: [mtime, input, code, software-env]
