# One rule per figure; FIGURE_NAMES (rules/common.smk) lists them for the `figures` target.


rule figure_shape_family:
    input:
        shapes=SHAPES,
    output:
        **figure_outputs("shape_family"),
    log:
        f"{LOGS}/figure_shape_family.log",
    params:
        plotting=figure_plotting("shape_family"),
    script:
        "../../scripts/figure_shape_family.py"


rule figure_instability:
    input:
        sweep=f"{SHAPES_DIR}/instability.nc",
    output:
        **figure_outputs("instability"),
    log:
        f"{LOGS}/figure_instability.log",
    params:
        plotting=figure_plotting("instability"),
    script:
        "../../scripts/figure_instability.py"


rule figure_lambda_alpha:
    input:
        fem=FEM_DATASET,
        shapes=SHAPES,
        measured=figure_measured("lambda_alpha"),
        drop_fits=drop_fit_files("nc"),
    output:
        **figure_outputs("lambda_alpha"),
    log:
        f"{LOGS}/figure_lambda_alpha.log",
    params:
        plotting=figure_plotting("lambda_alpha"),
        data=data_checksums(figure_measured("lambda_alpha")),
    script:
        "../../scripts/figure_lambda_alpha.py"


rule figure_mean_stress:
    input:
        fem=FEM_DATASET,
    output:
        **figure_outputs("mean_stress"),
    log:
        f"{LOGS}/figure_mean_stress.log",
    params:
        plotting=figure_plotting("mean_stress"),
    script:
        "../../scripts/figure_mean_stress.py"


rule figure_drop_to_hair:
    input:
        drops=f"{FEM_FIGURES}/drop_to_hair.nc",
    output:
        **figure_outputs("drop_to_hair"),
    log:
        f"{LOGS}/figure_drop_to_hair.log",
    params:
        plotting=figure_plotting("drop_to_hair"),
    script:
        "../../scripts/figure_drop_to_hair.py"


rule figure_stretching:
    input:
        drops=f"{FEM_FIGURES}/stretching.nc",
        measured=figure_measured("stretching"),
    output:
        **figure_outputs("stretching"),
    log:
        f"{LOGS}/figure_stretching.log",
    params:
        plotting=figure_plotting("stretching"),
        data=data_checksums(figure_measured("stretching")),
    script:
        "../../scripts/figure_stretching.py"


rule figure_hairs:
    input:
        initial=f"{FITS}/initial_{initial_drop_set()}.nc",
        hairs=expand(f"{FITS}/G_{{dataset}}.nc", dataset=hair_sets(config)),
    output:
        **figure_outputs("hairs"),
    log:
        f"{LOGS}/figure_hairs.log",
    params:
        plotting=figure_plotting("hairs"),
    script:
        "../../scripts/figure_hairs.py"


rule figure_evolution:
    input:
        initial=f"{FITS}/initial_{initial_drop_set()}.nc",
        beta=f"{FITS}/beta.nc",
    output:
        **figure_outputs("evolution"),
    log:
        f"{LOGS}/figure_evolution.log",
    params:
        beta_source=config["fit"]["beta_source"],
        beta_value=config["fit"]["beta_value"],
        plotting=figure_plotting("evolution"),
    script:
        "../../scripts/figure_evolution.py"


rule figure_fem_vs_model:
    input:
        fits=expand(f"{FITS}/G_{{dataset}}.nc", dataset=fem_vs_model_sets(config)),
    output:
        **figure_outputs("fem_vs_model"),
    log:
        f"{LOGS}/figure_fem_vs_model.log",
    params:
        plotting=figure_plotting("fem_vs_model"),
    script:
        "../../scripts/figure_fem_vs_model.py"


rule figure_eq3_bias:
    input:
        study=f"{FITS}/eq3_bias.nc",
    output:
        **figure_outputs("eq3_bias"),
    log:
        f"{LOGS}/figure_eq3_bias.log",
    priority: LONGEST_CHAIN
    params:
        plotting=figure_plotting("eq3_bias"),
    script:
        "../../scripts/figure_eq3_bias.py"
