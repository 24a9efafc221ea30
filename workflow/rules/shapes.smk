# Seed drops (paper Eq. 5) and the liquid instability that makes them.


rule shapes:
    output:
        SHAPES,
    log:
        f"{LOGS}/shapes.log",
    params:
        shapes=shapes_params(),
    script:
        "../../scripts/shapes.py"


rule instability:
    output:
        table=f"{SHAPES_DIR}/instability.csv",
        sweep=f"{SHAPES_DIR}/instability.nc",
    log:
        f"{LOGS}/instability.log",
    params:
        experiments={
            name: experiment_params(config, name) for name in config["experiments"]
        },
        instability=config["instability"],
        melts=config["melts"],
        cylinders_R_m=config["cylinders_R_m"],
    script:
        "../../scripts/instability.py"
