# Finite elements (paper Figs. 2-3): one job per seed drop, then one dataset of the family; and the
# FEM runs of the given drops that Figs. 1A and 2B-C draw.


wildcard_constraints:
    key="h[0-9.e+-]+|limit",


rule fem:
    input:
        shapes=SHAPES,
    output:
        f"{FEM_CURVES}/{{key}}.nc",
    log:
        f"{LOGS}/fem/{{key}}.log",
    priority: LONGEST_CHAIN
    params:
        fem=without_threads("fem"),
    threads: config["fem"]["threads"]
    resources:
        # the estimate at the most dofs its mesh can reach (rtgel.config_limits.fem_job_mb), >= 1000
        mem_mb=fem_job_mb(config),
        runtime=30,
    script:
        "../../scripts/fem_curve.py"


rule fem_collect:
    input:
        curves=expand(f"{FEM_CURVES}/{{key}}.nc", key=shape_keys(config["shapes"])),
        shapes=SHAPES,
    output:
        FEM_DATASET,
    log:
        f"{LOGS}/fem_collect.log",
    priority: LONGEST_CHAIN
    params:
        fem=without_threads("fem"),
    script:
        "../../scripts/fem_collect.py"


rule fem_figure_drop_to_hair:
    input:
        fit=f"{FITS}/G_{config['figures']['drop_to_hair']['G_from']}.nc",
    output:
        f"{FEM_FIGURES}/drop_to_hair.nc",
    log:
        f"{LOGS}/fem_figure_drop_to_hair.log",
    params:
        figure=config["figures"]["drop_to_hair"],
        experiment=experiment_params(
            config, config["figures"]["drop_to_hair"]["experiment"]
        ),
        fem=fem_settings(),
        shapes=shape_settings(),
    threads: config["fem"]["threads"]
    resources:
        mem_mb=fem_job_mb(config, adapt=False),  # the figures' runs never refine
        runtime=30,
    script:
        "../../scripts/fem_figure_drop_to_hair.py"


rule fem_figure_stretching:
    output:
        f"{FEM_FIGURES}/stretching.nc",
    log:
        f"{LOGS}/fem_figure_stretching.log",
    params:
        figure=config["figures"]["stretching"],
        experiment=experiment_params(
            config, config["figures"]["stretching"]["experiment"]
        ),
        fem=fem_settings(),
        shapes=shape_settings(),
    threads: config["fem"]["threads"]
    resources:
        mem_mb=fem_job_mb(config, adapt=False),  # the figures' runs never refine
        runtime=30,
    script:
        "../../scripts/fem_figure_stretching.py"
