# One rule per figure; FIGURES lists them for the `figures` target.

FIGURES = [
    "shape_family",
    "instability",
    "lambda_alpha",
    "drop_to_hair",
    "stretching",
    "hairs",
    "evolution",
]
if config["fit"]["use_fem"]:
    FIGURES.append("fem_vs_model")


rule figure_shape_family:
    input:
        shapes=f"{RESULTS}/shapes/shapes.nc",
    output:
        **figure_outputs("shape_family"),
    log:
        f"{RESULTS}/logs/figure_shape_family.log",
    params:
        plotting=figure_plotting("shape_family"),
    script:
        "../../scripts/figure_shape_family.py"


rule figure_instability:
    input:
        sweep=f"{RESULTS}/shapes/instability.nc",
    output:
        **figure_outputs("instability"),
    log:
        f"{RESULTS}/logs/figure_instability.log",
    params:
        plotting=figure_plotting("instability"),
    script:
        "../../scripts/figure_instability.py"


rule figure_lambda_alpha:
    input:
        fem=f"{RESULTS}/fem/lambda_alpha.nc",
        shapes=f"{RESULTS}/shapes/shapes.nc",
        measured=lambda_alpha_measured(),
    output:
        **figure_outputs("lambda_alpha"),
    log:
        f"{RESULTS}/logs/figure_lambda_alpha.log",
    params:
        plotting=figure_plotting("lambda_alpha"),
    script:
        "../../scripts/figure_lambda_alpha.py"


rule fem_figure_drop_to_hair:
    input:
        fit=f"{RESULTS}/fits/G_{config['figures']['drop_to_hair']['G_from']}.nc",
    output:
        f"{RESULTS}/fem/figures/drop_to_hair.nc",
    log:
        f"{RESULTS}/logs/fem_figure_drop_to_hair.log",
    threads: config["fem"]["threads"]
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        figure=config["figures"]["drop_to_hair"],
        experiment=experiment_params(config["figures"]["drop_to_hair"]["experiment"]),
        fem=fem_settings(),
        shapes=shape_settings(),
    script:
        "../../scripts/fem_figure_drop_to_hair.py"


rule fem_figure_stretching:
    output:
        f"{RESULTS}/fem/figures/stretching.nc",
    log:
        f"{RESULTS}/logs/fem_figure_stretching.log",
    threads: config["fem"]["threads"]
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        figure=config["figures"]["stretching"],
        experiment=experiment_params(config["figures"]["stretching"]["experiment"]),
        fem=fem_settings(),
        shapes=shape_settings(),
    script:
        "../../scripts/fem_figure_stretching.py"


rule figure_drop_to_hair:
    input:
        drops=f"{RESULTS}/fem/figures/drop_to_hair.nc",
    output:
        **figure_outputs("drop_to_hair"),
    log:
        f"{RESULTS}/logs/figure_drop_to_hair.log",
    params:
        plotting=figure_plotting("drop_to_hair"),
    script:
        "../../scripts/figure_drop_to_hair.py"


rule figure_stretching:
    input:
        drops=f"{RESULTS}/fem/figures/stretching.nc",
        measured=stretching_measured(),
    output:
        **figure_outputs("stretching"),
    log:
        f"{RESULTS}/logs/figure_stretching.log",
    params:
        plotting=figure_plotting("stretching"),
    script:
        "../../scripts/figure_stretching.py"


rule figure_hairs:
    input:
        initial=f"{RESULTS}/fits/initial_{initial_drop_set()}.nc",
        hairs=expand(f"{RESULTS}/fits/G_{{dataset}}.nc", dataset=hair_sets()),
    output:
        **figure_outputs("hairs"),
    log:
        f"{RESULTS}/logs/figure_hairs.log",
    params:
        plotting=figure_plotting("hairs"),
    script:
        "../../scripts/figure_hairs.py"


rule figure_evolution:
    input:
        initial=f"{RESULTS}/fits/initial_{initial_drop_set()}.nc",
        beta=f"{RESULTS}/fits/beta.nc",
    output:
        **figure_outputs("evolution"),
    log:
        f"{RESULTS}/logs/figure_evolution.log",
    params:
        beta_source=config["fit"]["beta_source"],
        beta_value=config["fit"]["beta_value"],
        plotting=figure_plotting("evolution"),
    script:
        "../../scripts/figure_evolution.py"


rule figure_fem_vs_model:
    input:
        fit=f"{RESULTS}/fits/G_{config['plotting']['fem_vs_model']['dataset']}.nc",
    output:
        **figure_outputs("fem_vs_model"),
    log:
        f"{RESULTS}/logs/figure_fem_vs_model.log",
    params:
        plotting=figure_plotting("fem_vs_model"),
    script:
        "../../scripts/figure_fem_vs_model.py"
