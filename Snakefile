# rtgel: elastic amplification of the Rayleigh-Taylor instability in solidifying melts.
# `snakemake figures` (the default target) renders every figure from scratch, with the table of
# fitted numbers; `snakemake all` adds the instability table, the archive of the run's datasets and
# the 3D check of the axisymmetric cell (figure axisymmetry_check).

import sys

from snakemake.utils import min_version

from rtgel.config_values import apply_schema, check_config_files, read_workflow_config
from rtgel.runs import (
    claim_workdir,
    files_to_remake,
    force_remake,
    remove_damaged_files,
    run_dag_settings,
    stop_note,
)

min_version("9.0")


# config.yaml, merged with the command line's --config and --configfile as `configfile: "config.yaml"`
# would, but parsed once and by libyaml, a key written twice refused (rtgel.config_values,
# docs/design.md#start-up); the --configfile files are checked for keys written twice too.
read_workflow_config(workflow, "config.yaml")
check_config_files(workflow.overwrite_configfiles)


# The start-up checks remember what they accepted, so that a start-up with the same config, schema
# and packages skips jsonschema and matplotlib (rtgel.memo, docs/design.md#start-up).
SCHEMA_MEMO = ".snakemake/rtgel-schema.json"
COLOUR_MEMO = ".snakemake/rtgel-colours.json"


# The config against workflow/schemas/config.schema.yaml, its defaults filled in: rtgel.config_values
# (stricter than Snakemake's `validate`, naming the key in a message of bounded size, refusing a
# config that expands without bound, and quicker to start).
apply_schema(config, memo=SCHEMA_MEMO)


include: "workflow/rules/common.smk"
include: "workflow/rules/shapes.smk"
include: "workflow/rules/fem.smk"
include: "workflow/rules/fem3d.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/fit.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/archive.smk"


# The locks and temporaries of a killed run go before this run takes its own (rtgel.runs).
if workflow.is_main_process:
    for leftover in claim_workdir(RESULTS):
        print(f"removed {leftover}, left by a run that was killed", file=sys.stderr)


# Snakemake reports a run stopped by SIGTERM or Ctrl-C as failed even when no job failed: say so.
onerror:
    logs = [log] if isinstance(log, str) else list(log or [])  # Snakemake 9 passes a list
    note = stop_note("".join(open(path).read() for path in logs))
    if note:
        print(note, file=sys.stderr)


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
        rules.sensitivity.input,


# A damaged file of the workflow's own (a truncated copy of a dataset, table or archive; rtgel.runs) is
# removed and made again by this run, and what reads it reruns; a dry run only says so. Here, after
# every rule is defined: only the files the workflow makes are judged (workflow_products).
if workflow.is_main_process and (dag_settings := run_dag_settings()) is not None:
    # -n/--dry-run: the output settings have it when the Snakefile is read (workflow.dryrun, not yet)
    dry_run = bool(getattr(workflow.output_settings, "dryrun", False))
    products = workflow_products()
    damaged = remove_damaged_files(products, dry_run=dry_run)
    for path, reason in damaged:
        if dry_run:
            print(f"would remove {path}: {reason}; a run makes it again", file=sys.stderr)
        else:
            print(f"removed {path}: {reason}; its job makes it again", file=sys.stderr)
    force_remake(dag_settings, files_to_remake([p for p, _ in damaged], products, dry_run=dry_run))
