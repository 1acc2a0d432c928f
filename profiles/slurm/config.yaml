# SLURM profile (snakemake-executor-plugin-slurm, pinned in environment.lock).
# Usage: snakemake --profile profiles/slurm
# Per-rule threads/mem_mb/runtime come from the rules; set your account/partition below
# or with --default-resources slurm_account=... slurm_partition=...
executor: slurm
jobs: 100
latency-wait: 60
retries: 1
rerun-incomplete: true
printshellcmds: true
default-resources:
  slurm_partition: ""
  slurm_account: ""
  mem_mb: 2000
  runtime: 30
