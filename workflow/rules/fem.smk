# Finite elements (paper Figs. 2-3): one job per seed drop, then one dataset of the family.


rule fem:
    input:
        shapes=f"{RESULTS}/shapes/shapes.nc",
    output:
        f"{RESULTS}/fem/curves/{{key}}.nc",
    log:
        f"{RESULTS}/logs/fem/{{key}}.log",
    wildcard_constraints:
        key="h[0-9.e+-]+|limit",
    threads: config["fem"]["threads"]
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        fem=config["fem"],
    script:
        "../../scripts/fem_curve.py"


rule fem_collect:
    input:
        curves=expand(f"{RESULTS}/fem/curves/{{key}}.nc", key=fem_keys()),
        shapes=f"{RESULTS}/shapes/shapes.nc",
    output:
        f"{RESULTS}/fem/lambda_alpha.nc",
    log:
        f"{RESULTS}/logs/fem_collect.log",
    params:
        fem=config["fem"],
    script:
        "../../scripts/fem_collect.py"
