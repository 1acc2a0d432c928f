# Local single-node test cluster (tests/cluster/slurm_local.sh): use AFTER the project profile,
#   snakemake --profile profiles/slurm --profile profiles/slurm-local ...
# Only what differs on that cluster: partition, account and how job status is queried.
default-resources:
  slurm_partition: debug
  slurm_account: ""
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 1
