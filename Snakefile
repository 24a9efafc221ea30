# rtgel: elastic amplification of the Rayleigh-Taylor instability in solidifying melts.
# `snakemake figures` (the default target) renders every figure from scratch, with the table of
# fitted numbers; `snakemake all` adds the instability table, the archive of the run's datasets and
# the 3D check of the axisymmetric cell (figure axisymmetry_check).

import sys

from snakemake.utils import min_version, validate

from rtgel.runs import claim_workdir

min_version("9.0")


configfile: "config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/shapes.smk"
include: "workflow/rules/fem.smk"
include: "workflow/rules/fem3d.smk"
include: "workflow/rules/fit.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/archive.smk"


# The locks and temporaries of a killed run go before this run takes its own (rtgel.runs).
if workflow.is_main_process:
    for leftover in claim_workdir(RESULTS):
        print(f"removed {leftover}, left by a run that was killed", file=sys.stderr)


rule figures:
    default_target: True
    input:
        figure_targets(),
        rules.fit_summary.output,


rule all:
    input:
        rules.figures.input,
        rules.instability.output,
        rules.archive.output,
        rules.figure_axisymmetry_check.output,
