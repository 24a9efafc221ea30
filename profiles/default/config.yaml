# Picked up by a bare `snakemake`: run locally on every core of the machine.
cores: all
printshellcmds: true
rerun-triggers: [mtime, params, input, software-env, code]
