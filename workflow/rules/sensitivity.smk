# The sensitivity of the FEM family to its modelling choices (issue 21): the family of the drops
# sensitivity.h0_over_lc rerun under every variant of sensitivity.variants, a name plus overrides of
# `fem` (rtgel.config.variant_fem). One job per variant and drop, then one dataset per variant with
# the main family's validity and stop information. In `snakemake all`, not in `figures`.

SENSITIVITY = f"{RESULTS}/sensitivity"


wildcard_constraints:
    variant="[A-Za-z0-9][A-Za-z0-9_-]*",


def variant_params(wildcards):
    """The variant's merged `fem` section without its thread count (the jobs' rerun trigger)."""
    fem = variant_fem(config, wildcards.variant)
    return {k: v for k, v in fem.items() if k != "threads"}


def variant_curves(wildcards):
    return expand(
        f"{SENSITIVITY}/curves/{wildcards.variant}/{{key}}.nc",
        key=sensitivity_keys(config),
    )


rule sensitivity_fem:
    input:
        shapes=SHAPES,
    output:
        f"{SENSITIVITY}/curves/{{variant}}/{{key}}.nc",
    log:
        f"{LOGS}/sensitivity/{{variant}}/{{key}}.log",
    params:
        fem=variant_params,
    threads: config["fem"]["threads"]
    resources:
        mem_mb=1000,
        runtime=30,
    script:
        "../../scripts/fem_curve.py"


rule sensitivity_collect:
    input:
        curves=variant_curves,
        shapes=SHAPES,
    output:
        f"{SENSITIVITY}/lambda_alpha_{{variant}}.nc",
    log:
        f"{LOGS}/sensitivity_collect_{{variant}}.log",
    params:
        fem=variant_params,
    script:
        "../../scripts/fem_collect.py"


# The families, and the per-drop curves, named here so that the archive (dataset_targets) holds every
# dataset of the stage.
rule sensitivity:
    input:
        expand(
            f"{SENSITIVITY}/lambda_alpha_{{variant}}.nc",
            variant=sensitivity_variants(config),
        ),
        expand(
            f"{SENSITIVITY}/curves/{{variant}}/{{key}}.nc",
            variant=sensitivity_variants(config),
            key=sensitivity_keys(config),
        ),
