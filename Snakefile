# rtgel: elastic amplification of the Rayleigh-Taylor instability in solidifying melts.
# `snakemake figures` (the default target) renders every figure from scratch, with the table of
# fitted numbers; `snakemake all` adds the instability table, the archive of the run's datasets and
# the 3D check of the axisymmetric cell (figure axisymmetry_check).

from snakemake.utils import min_version, validate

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
