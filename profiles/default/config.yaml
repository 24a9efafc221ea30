# Picked up by a bare `snakemake`: run locally on every core of the machine.
cores: all
printshellcmds: true
rerun-triggers: [mtime, params, input, software-env, code]
# a job an interruption left incomplete (its outputs marked so) is rerun, not refused
rerun-incomplete: true
