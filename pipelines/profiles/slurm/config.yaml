# A Snakemake profile for a Slurm cluster (docs/STUDIES.md "On a cluster"): every job but the
# workflow's bookkeeping (localrules) is submitted with sbatch by Snakemake's own Slurm executor.
# The repository (with build/bin) must be on a file system the compute nodes share.
#
#   snakemake -s pipelines/Snakefile --profile pipelines/profiles/slurm
#
# Set your account and partition here (or with --default-resources on the command line); without
# them Snakemake asks sacct and sinfo for defaults.
slurm: true
jobs: 100                 # jobs queued at once
latency-wait: 60          # s to wait for a job's outputs to appear on the shared file system
restart-times: 1          # a job that failed (e.g. a preempted node) is submitted once more
rerun-incomplete: true
printshellcmds: true
default-resources:
  - runtime=30            # minutes per job (an execute shard of 500 trials takes a few seconds here)
  - mem_mb=2000
  # - slurm_account=YOUR_ACCOUNT
  # - slurm_partition=YOUR_PARTITION
