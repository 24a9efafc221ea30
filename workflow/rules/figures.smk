# One rule per figure; FIGURES lists them for the `figures` target.

FIGURES = ["shape_family"]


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
