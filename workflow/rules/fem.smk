# Finite elements (paper Figs. 2-3): one job per seed drop, then one dataset of the family.


def fem_keys():
    """One key per drop of the shape family: h<h0/l_c> per configured height, 'limit' for the fold."""
    keys = [f"h{float(v):g}" for v in sorted(set(float(v) for v in config["shapes"]["h0_over_lc"]))]
    if config["shapes"]["include_stability_limit"]:
        keys.append("limit")
    return keys


rule fem:
    wildcard_constraints:
        key="h[0-9.e+-]+|limit",
    input:
        shapes=f"{RESULTS}/shapes/shapes.nc",
    output:
        f"{RESULTS}/fem/curves/{{key}}.nc",
    log:
        f"{RESULTS}/logs/fem/{{key}}.log",
    params:
        fem=config["fem"],
    threads: config["fem"]["threads"]
    resources:
        mem_mb=1000,
        runtime=30,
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
