# The test cluster's override (tests/cluster/slurm_local.sh), given AFTER the project profile:
#   snakemake --profile profiles/slurm --profile profiles/slurm-local ...
# Only what differs on that single-node cluster, which has no accounting database:
default-resources:
  slurm_partition: debug    # its only partition
  slurm_account: ""         # no accounts without accounting
# sacct fails without accounting (the run would never learn that a job ended); squeue
# shows finished jobs for MinJobAge = 300 s there.
slurm-status-command: squeue
# The test's jobs take seconds; the plugin's default first check after 40 s would dominate.
slurm-init-seconds-before-status-checks: 1
