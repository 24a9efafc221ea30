# One rule per figure; FIGURES lists them for the `figures` target.

FIGURES = ["shape_family", "instability"]


rule figure_shape_family:
    input:
        shapes=f"{RESULTS}/shapes/shapes.nc",
    output:
        pdf=f"{RESULTS}/figures/shape_family.pdf",
        png=f"{RESULTS}/figures/shape_family.png",
        data=f"{RESULTS}/figures/shape_family.csv",
    log:
        f"{RESULTS}/logs/figure_shape_family.log",
    params:
        plotting=config["plotting"],
    script:
        "../../scripts/figure_shape_family.py"


rule figure_instability:
    input:
        sweep=f"{RESULTS}/shapes/instability.nc",
    output:
        pdf=f"{RESULTS}/figures/instability.pdf",
        png=f"{RESULTS}/figures/instability.png",
        data=f"{RESULTS}/figures/instability.csv",
    log:
        f"{RESULTS}/logs/figure_instability.log",
    params:
        plotting=config["plotting"],
    script:
        "../../scripts/figure_instability.py"
