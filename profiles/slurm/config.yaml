# Run the workflow on a SLURM cluster through snakemake-executor-plugin-slurm:
#   snakemake --workflow-profile profiles/slurm figures
# (this replaces profiles/default). Site settings: add slurm_account / slurm_partition under
# default-resources below, or keep them in your own global profile (--profile <site>).
# Without slurmdbd (no accounting) add `--slurm-status-command squeue`; sacct is the plugin's default.
executor: slurm
jobs: 100
printshellcmds: true
rerun-triggers: [mtime, params, input, software-env, code]
# a job an interruption left incomplete (its outputs marked so) is rerun, not refused
rerun-incomplete: true
latency-wait: 60          # shared file systems can show a job's output late
retries: 1                # one resubmission covers a node lost mid-job

# Measured (benchmarks/slurm_resources.md, benchmarks/rule_resources.py): every rule uses one core,
# at most ~440 MB (the job's Snakemake process included) and well under a minute on the shipped
# config; requests are 2-3x the peak memory and >= 10x the time, so slower nodes stay inside.
default-resources:
  runtime: 10             # minutes
  mem_mb: 1000
  cpus_per_task: 1
# The FEM rules (fem, sensitivity_fem, fem_figure_*) ask for the memory their config's largest mesh needs
# (rtgel.config_limits.fem_job_mb: 1000 MB at the defaults, more with a finer fem.mesh or a larger
# fem.adapt.max_dofs), so they are not set here: a value here would replace that estimate.
set-resources:
  fem:                    # one job per drop shape: 4-15 CPU s and 395 MB at the default mesh;
    runtime: 30           # time grows faster than the dofs (finer fem.mesh, larger fem.adapt.max_dofs)
  sensitivity_fem:        # the FEM job of one drop under one sensitivity variant: as fem
    runtime: 30
  # error_budget_pattern (the refits of one pattern, 2-5 CPU s, 210 MB) and the budget's figures take the
  # default resources above
  fem3d_axisymmetry:      # the 3D check (snakemake all): ~9 CPU min at the default 3D mesh (28-35k dofs),
    runtime: 60           # UMFPACK's fill-in grows about as dofs^2.5 (docs/physics.md#the-hexagonal-cell-in-3d)
    mem_mb: 4000
# cpus_per_task of fem follows its threads: (config fem.threads, 1 by default: 2 threads did not help).
