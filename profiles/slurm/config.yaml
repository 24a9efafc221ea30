# Run the workflow on a SLURM cluster through snakemake-executor-plugin-slurm:
#   snakemake --workflow-profile profiles/slurm figures
# (replaces profiles/default). Site settings (account, partition, qos) belong in your own global
# profile, combined with this one: --profile ~/.config/snakemake/<site> --workflow-profile profiles/slurm
executor: slurm
jobs: 100
printshellcmds: true
rerun-triggers: [mtime, params, input, software-env, code]
latency-wait: 60          # shared file systems can show a job's output late
retries: 1                # one resubmission covers a node lost mid-job
# Without slurmdbd (no accounting) use `--slurm-status-command squeue`; sacct is the plugin's default.

# Measured here (benchmarks/RESOURCES.md): every rule but the FEM fits in one core, well under
# 500 MB and a minute; requests are rounded up so that a slower node does not hit the limits.
default-resources:
  runtime: 10             # minutes
  mem_mb: 1000
  cpus_per_task: 1
