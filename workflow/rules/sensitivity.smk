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
        # the variant's own estimate: a variant that refines the mesh asks for more
        mem_mb=lambda wildcards: fem_job_mb(config, variant_fem(config, wildcards.variant)),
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


def variant_families(wildcards=None):
    return expand(
        f"{SENSITIVITY}/lambda_alpha_{{variant}}.nc",
        variant=sensitivity_variants(config),
    )


# The error budget of one hair pattern (rtgel.error_budget): G refitted as fit_G fits it, with each
# variant's FEM surface, the other beta and Eq. 3 against the FEM surface, beside its statistical interval.
rule error_budget_pattern:
    input:
        heights=heights_input,
        shapes=SHAPES,
        beta=f"{FITS}/beta.nc",
        initial=initial_fit_input,
        fem=fem_input,
        variants=variant_families,
    output:
        f"{SENSITIVITY}/budget/{{dataset}}.csv",
    log:
        f"{LOGS}/sensitivity/error_budget_{{dataset}}.log",
    params:
        spec=spec_param,
        experiment=experiment_param,
        fit=config["fit"],
        variants=[(v, variant_source(config, v)) for v in sensitivity_variants(config)],
        h0_over_lc=config["sensitivity"]["h0_over_lc"],
        data=heights_checksum,
    script:
        "../../scripts/error_budget_pattern.py"


rule error_budget:
    input:
        expand(f"{SENSITIVITY}/budget/{{dataset}}.csv", dataset=hair_sets(config)),
    output:
        csv=f"{SENSITIVITY}/error_budget.csv",
        nc=f"{SENSITIVITY}/error_budget.nc",
    log:
        f"{LOGS}/sensitivity/error_budget.log",
    script:
        "../../scripts/error_budget.py"


rule figure_error_budget:
    input:
        budget=f"{SENSITIVITY}/error_budget.nc",
    output:
        **figure_outputs("error_budget"),
    log:
        f"{LOGS}/figure_error_budget.log",
    params:
        plotting=figure_plotting("error_budget"),
    script:
        "../../scripts/figure_error_budget.py"


rule figure_sensitivity:
    input:
        fem=FEM_DATASET,
        variants=variant_families,
    output:
        **figure_outputs("sensitivity"),
    log:
        f"{LOGS}/figure_sensitivity.log",
    params:
        plotting=figure_plotting("sensitivity"),
        variants=sensitivity_variants(config),
    script:
        "../../scripts/figure_sensitivity.py"


# The families, the per-drop curves, the budget and its figures, named here so that the archive
# (dataset_targets) holds every dataset of the stage.
rule sensitivity:
    input:
        f"{SENSITIVITY}/error_budget.csv",
        f"{SENSITIVITY}/error_budget.nc",
        expand(f"{FIGURES}/{{name}}.{{ext}}", name=["error_budget", "sensitivity"], ext=["pdf", "png"]),
        expand(
            f"{SENSITIVITY}/lambda_alpha_{{variant}}.nc",
            variant=sensitivity_variants(config),
        ),
        expand(
            f"{SENSITIVITY}/curves/{{variant}}/{{key}}.nc",
            variant=sensitivity_variants(config),
            key=sensitivity_keys(config),
        ),
