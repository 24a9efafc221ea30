# Seed drops (paper Eq. 5) and the liquid instability that makes them.


rule shapes:
    output:
        f"{RESULTS}/shapes/shapes.nc",
    log:
        f"{RESULTS}/logs/shapes.log",
    params:
        shapes=config["shapes"],
    script:
        "../../scripts/shapes.py"


rule instability:
    output:
        table=f"{RESULTS}/shapes/instability.csv",
        sweep=f"{RESULTS}/shapes/instability.nc",
    log:
        f"{RESULTS}/logs/instability.log",
    params:
        experiments={name: experiment_params(name) for name in config["experiments"]},
        instability=config["instability"],
        melts=config["melts"],
        cylinders_R_m=config["cylinders_R_m"],
    script:
        "../../scripts/instability.py"
