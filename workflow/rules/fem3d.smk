# The 3D check of the axisymmetric cell: the hexagonal unit cell of the drop lattice against the
# circular one (rtgel.fem3d, docs/physics.md#the-hexagonal-cell-in-3d). In the `all` target only:
# its four 3D curves take several minutes.

FEM3D_DATASET = f"{RESULTS}/fem3d/lambda_alpha_hex.nc"


rule fem3d_axisymmetry:
    output:
        FEM3D_DATASET,
    log:
        f"{LOGS}/fem3d_axisymmetry.log",
    params:
        fem3d=fem3d_params(config),  # with its elastic law: fem3d.material, or fem.material
        shapes=shape_settings(),
    threads: config["fem3d"]["threads"]
    resources:
        mem_mb=4000,
        runtime=60,
    script:
        "../../scripts/fem3d_axisymmetry.py"


rule figure_axisymmetry_check:
    input:
        check=FEM3D_DATASET,
    output:
        **figure_outputs("axisymmetry_check"),
    log:
        f"{LOGS}/figure_axisymmetry_check.log",
    params:
        plotting=figure_plotting("axisymmetry_check"),
    script:
        "../../scripts/figure_axisymmetry_check.py"
