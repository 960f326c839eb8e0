# SLURM profile (snakemake-executor-plugin-slurm 2.8.0, `pip install --require-hashes --no-deps -r requirements-slurm.lock`):
#   snakemake --profile profiles/slurm --configfile config/config.yaml
# Cluster specifics live here only; threads, mem_mb and runtime of each job are
# declared in the rules and override the defaults below. On another cluster change
# slurm_partition (and add slurm_account if your site requires one; without it the
# plugin uses your default account). `make test-slurm` runs this profile, unchanged,
# on a one-node cluster whose partition is called "main".
executor: slurm
jobs: 50                 # jobs queued or running at once
latency-wait: 60         # seconds to wait for outputs to appear on a shared filesystem
rerun-incomplete: true
default-resources:
  slurm_partition: "main"
  mem_mb: 4000
  runtime: 30            # minutes (sbatch -t)
# No cpus_per_task default: plugin 2.8.0 takes cpus_per_task, when set, over the rule's
# threads, so a default here would give every multi-threaded rule one CPU. Without it
# --cpus-per-task is the rule's threads (1 when it declares none).
# Executor plugin settings (names from the plugin's ExecutorSettings, prefixed slurm-):
# job states come from the accounting database (sacct); squeue is the fallback for
# sites without slurmdbd and needs MinJobAge well above the status-check interval.
slurm-status-command: sacct
slurm-init-seconds-before-status-checks: 20
slurm-keep-successful-logs: true
# Freshness is decided from content (nlsph.pipeline.freshness.reconcile dates every output newer
# than its inputs when fresh, older when stale), so Snakemake acts on those dates alone:
# no checksum shortcut for inputs (it would keep a stale job whose sources are unchanged)
# and no params trigger (report captions are params that follow the tables).
max-checksum-file-size: 0
rerun-triggers: [mtime]   # as profiles/default: freshness comes from the stamps
