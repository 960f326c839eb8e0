# Cluster profile for users who outgrow one machine:
#   pip install snakemake-executor-plugin-slurm==1.*   (not needed on a workstation)
#   snakemake --profile workflow/profiles/slurm
# Every experiment is single-threaded; each job is one netCDF file.
executor: slurm
jobs: 50
latency-wait: 30
rerun-incomplete: true
default-resources:
  runtime: 30
  mem_mb: 4000
  cpus_per_task: 1
