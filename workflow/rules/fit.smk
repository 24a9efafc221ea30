# Maximum-likelihood fits (paper Eq. 4, Fig. 4): synthetic data sets, the initial log-normal, beta
# from the shapes and the FEM curves, alpha~ and G per stretched pattern, G from individual stretched
# drops (Figs. 2C, 3), and a summary table.


# A data set is never named drops_*: G_drops_<name> is the drop fit's (rule fit_G_drops).
wildcard_constraints:
    dataset="(?!drops_)[A-Za-z0-9][A-Za-z0-9_-]*",
    stretched="[A-Za-z0-9][A-Za-z0-9_-]*",


# synthetic.hair_model fem stretches the patterns with the FEM surface, so they wait for the FEM stage.
rule synthetic_data:
    input:
        shapes=SHAPES,
        fem=[FEM_DATASET] if config["synthetic"]["hair_model"] == "fem" else [],
    output:
        csv=expand(
            f"{SYNTHETIC}/synthetic_{{name}}.csv",
            name=["initial"] + list(config["synthetic"]["patterns"]),
        ),
        nc=f"{SYNTHETIC}/synthetic.nc",
    log:
        f"{LOGS}/synthetic_data.log",
    priority: LONGEST_CHAIN
    params:
        synthetic=config["synthetic"],
    script:
        "../../scripts/synthetic_data.py"


rule fit_initial:
    input:
        heights=heights_input,
        shapes=SHAPES,
    output:
        nc=f"{FITS}/initial_{{dataset}}.nc",
        csv=f"{FITS}/initial_{{dataset}}.csv",
    log:
        f"{LOGS}/fit_initial_{{dataset}}.log",
    priority: LONGEST_CHAIN
    params:
        spec=spec_param,
        experiment=experiment_param,
        cut=config["fit"]["cut_at_stability_limit"],
        data=heights_checksum,
    script:
        "../../scripts/fit_initial.py"


rule fit_beta:
    input:
        shapes=SHAPES,
        initial=initial_fit_file(config["fit"]["initial"]),
        fem=fem_input(),
    output:
        nc=f"{FITS}/beta.nc",
        csv=f"{FITS}/beta.csv",
    log:
        f"{LOGS}/fit_beta.log",
    priority: LONGEST_CHAIN
    params:
        fit=config["fit"],
    script:
        "../../scripts/fit_beta.py"


# alpha~ and G of one pattern. With a drop set as its initial set (not 'paper'), alpha~ is fitted jointly with
# mu, sigma on those drops and the hairs (profile-likelihood interval); with 'paper', mu, sigma are held fixed.
# The dataset's attribute fit_method says which (joint | fixed). Both hair-fit models are fitted; fit.model
# (robust | exact, with fit.measurement_error, measurement_error_floor, contamination) says which carries the plain names.
rule fit_G:
    input:
        heights=heights_input,
        shapes=SHAPES,
        beta=f"{FITS}/beta.nc",
        initial=initial_fit_input,
        fem=fem_input,
    output:
        nc=f"{FITS}/G_{{dataset}}.nc",
        csv=f"{FITS}/G_{{dataset}}.csv",
    log:
        f"{LOGS}/fit_G_{{dataset}}.log",
    params:
        spec=spec_param,
        experiment=experiment_param,
        fit=config["fit"],
        truth=truth_param,
        data=heights_checksum,
    script:
        "../../scripts/fit_G.py"


# G of one declared stretched-drop file (measurements kind stretched_drops): each drop's h0 and its steady
# heights at the speed steps against the FEM surface, errors in h0 and h (rtgel.calibration).
rule fit_G_drops:
    input:
        drops=stretched_drops_input,
        fem=FEM_DATASET,
    output:
        nc=f"{FITS}/G_drops_{{stretched}}.nc",
        csv=f"{FITS}/G_drops_{{stretched}}.csv",
    log:
        f"{LOGS}/fit_G_drops_{{stretched}}.log",
    params:
        drops=stretched_drops_param,
        level=config["fit"]["ci_level"],
        data=stretched_drops_checksum,
    script:
        "../../scripts/fit_G_drops.py"


rule fit_summary:
    input:
        initial=expand(f"{FITS}/initial_{{dataset}}.csv", dataset=drop_sets(config)),
        beta=f"{FITS}/beta.csv",
        hairs=expand(f"{FITS}/G_{{dataset}}.csv", dataset=hair_sets(config)),
        drops=drop_fit_files("csv"),
    output:
        f"{FITS}/summary.csv",
    log:
        f"{LOGS}/fit_summary.log",
    script:
        "../../scripts/fit_summary.py"


# How far Eq. 3 can be trusted for G: FEM-surface patterns over alpha~ up to the surface's end, fitted with
# Eq. 3 and the FEM surface in one process (rtgel.eq3_bias; config eq3_bias, the fit settings of fit).
rule eq3_bias:
    input:
        shapes=SHAPES,
        beta=f"{FITS}/beta.nc",
        fem=FEM_DATASET,
    output:
        f"{FITS}/eq3_bias.nc",
    log:
        f"{LOGS}/eq3_bias.log",
    priority: LONGEST_CHAIN
    params:
        study=config["eq3_bias"],
        synthetic=config["synthetic"],
        fit=config["fit"],
    script:
        "../../scripts/eq3_bias.py"
