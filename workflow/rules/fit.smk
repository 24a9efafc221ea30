# Maximum-likelihood fits (paper Eq. 4, Fig. 4): synthetic data sets, the initial log-normal, beta
# from the shapes and the FEM curves, alpha~ and G per stretched pattern, and a summary table.

from rtgel.fits import process_numbers
from rtgel.measurements import read_heights
from rtgel.params import omega2_for_alpha_tilde

SYNTHETIC = f"{RESULTS}/synthetic"
FITS = f"{RESULTS}/fits"
FEM_DATASET = f"{RESULTS}/fem/lambda_alpha.nc"


def user_measurements(kind):
    """Declared measurement files of one kind ('hairs' or 'drops'), by name."""
    return {m["name"]: m for m in config["measurements"] if m["kind"] == kind}


def drop_sets():
    return ["synthetic_initial"] + list(user_measurements("drops"))


def hair_sets():
    return [f"synthetic_{p}" for p in config["synthetic"]["patterns"]] + list(
        user_measurements("hairs")
    )


def fit_experiment(dataset):
    """Process parameters of a data set's experiment; a synthetic pattern's omega2 follows from its alpha~ and G."""
    if dataset.startswith("synthetic_"):
        name = dataset[len("synthetic_") :]
        if name == "initial":
            name = next(iter(config["synthetic"]["patterns"]), None)
            return experiment_params(name) if name else None
        exp = experiment_params(name)
        pat = config["synthetic"]["patterns"][name]
        w2 = float(
            omega2_for_alpha_tilde(
                exp["gamma_N_per_m"],
                exp["rho_kg_per_m3"],
                exp["R_m"],
                exp["omega1_rpm"],
                pat["G_Pa"],
                pat["alpha_tilde"],
            )
        )
        if exp.get("omega2_rpm") is not None and abs(exp["omega2_rpm"] / w2 - 1) > 1e-3:
            raise ValueError(
                f"config: experiments.{name}.omega2_rpm = {exp['omega2_rpm']} disagrees with "
                f"synthetic.patterns.{name} (alpha~ {pat['alpha_tilde']}, G {pat['G_Pa']} Pa give {w2:.4f} rpm)"
            )
        exp["omega2_rpm"] = w2
        return exp
    m = {x["name"]: x for x in config["measurements"]}[dataset]
    return experiment_params(m["experiment"])


def heights_file(dataset):
    if dataset.startswith("synthetic_"):
        return f"{SYNTHETIC}/{dataset}.csv"
    return {m["name"]: m for m in config["measurements"]}[dataset]["path"]


def height_spec(dataset):
    """How to read a data set's heights: column, unit (None: from the column name)."""
    if dataset == "synthetic_initial":
        return {"column": "h0_over_lc", "unit": "lc"}
    if dataset.startswith("synthetic_"):
        return {"column": "h_over_lc", "unit": "lc"}
    m = {x["name"]: x for x in config["measurements"]}[dataset]
    return {"column": m.get("column"), "unit": m.get("unit")}


def initial_set(dataset):
    """The drop set whose mu, sigma a hair fit uses ('paper' for the paper's values)."""
    m = {x["name"]: x for x in config["measurements"]}.get(dataset, {})
    return m.get("initial", config["fit"]["initial"])


def initial_fit_input(wildcards):
    name = initial_set(wildcards.dataset)
    return [] if name == "paper" else [f"{FITS}/initial_{name}.nc"]


def heights_input(wildcards):
    return heights_file(wildcards.dataset)


def spec_param(wildcards):
    return height_spec(wildcards.dataset)


def experiment_param(wildcards):
    return fit_experiment(wildcards.dataset)


def truth_param(wildcards):
    """For a synthetic pattern, the parameters it was drawn with (alpha~, G, n); else nothing."""
    if not wildcards.dataset.startswith("synthetic_"):
        return {}
    return config["synthetic"]["patterns"].get(
        wildcards.dataset[len("synthetic_") :], {}
    )


def fem_input(wildcards=None):
    return [FEM_DATASET] if config["fit"]["use_fem"] else []


def check_fit_config():
    """Stop before any job on a bad declaration or a bad measurement file (naming the file and row)."""
    names = [m["name"] for m in config["measurements"]]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise ValueError(f"config: measurements: duplicate names {sorted(dup)}")
    for name in config["synthetic"]["patterns"]:
        if name not in config["experiments"]:
            raise ValueError(
                f"config: synthetic.patterns.{name}: no experiment of that name in experiments"
            )
        fit_experiment(f"synthetic_{name}")
    known = set(drop_sets()) | {"paper"}
    for m in config["measurements"]:
        where = f"config: measurements[{m['name']}]"
        if m["experiment"] not in config["experiments"]:
            raise ValueError(f"{where}: unknown experiment {m['experiment']!r}")
        exp = experiment_params(m["experiment"])
        if m["kind"] == "hairs" and exp.get("omega2_rpm") is None:
            raise ValueError(
                f"{where}: experiment {m['experiment']!r} has no omega2_rpm, needed for G"
            )
        if initial_set(m["name"]) not in known:
            raise ValueError(
                f"{where}: initial {initial_set(m['name'])!r} is not a drop set ({sorted(known)})"
            )
        lc, _, _ = process_numbers(exp)
        read_heights(m["path"], lc_m=lc, **height_spec(m["name"]))
    if config["fit"]["initial"] not in known:
        raise ValueError(
            f"config: fit.initial {config['fit']['initial']!r} is not a drop set ({sorted(known)})"
        )
    if config["fit"]["beta_source"] == "fem" and not config["fit"]["use_fem"]:
        raise ValueError("config: fit.beta_source is fem but fit.use_fem is false")


check_fit_config()


wildcard_constraints:
    dataset="[A-Za-z0-9][A-Za-z0-9_-]*",


rule synthetic_data:
    input:
        shapes=f"{RESULTS}/shapes/shapes.nc",
    output:
        csv=expand(
            f"{SYNTHETIC}/synthetic_{{name}}.csv",
            name=["initial"] + list(config["synthetic"]["patterns"]),
        ),
        nc=f"{SYNTHETIC}/synthetic.nc",
    log:
        f"{RESULTS}/logs/synthetic_data.log",
    params:
        synthetic=config["synthetic"],
    script:
        "../../scripts/synthetic_data.py"


rule fit_initial:
    input:
        heights=heights_input,
        shapes=f"{RESULTS}/shapes/shapes.nc",
    output:
        nc=f"{FITS}/initial_{{dataset}}.nc",
        csv=f"{FITS}/initial_{{dataset}}.csv",
    log:
        f"{RESULTS}/logs/fit_initial_{{dataset}}.log",
    params:
        spec=spec_param,
        experiment=experiment_param,
        cut=config["fit"]["cut_at_stability_limit"],
    script:
        "../../scripts/fit_initial.py"


rule fit_beta:
    input:
        shapes=f"{RESULTS}/shapes/shapes.nc",
        initial=(
            []
            if config["fit"]["initial"] == "paper"
            else f"{FITS}/initial_{config['fit']['initial']}.nc"
        ),
        fem=fem_input(),
    output:
        nc=f"{FITS}/beta.nc",
        csv=f"{FITS}/beta.csv",
    log:
        f"{RESULTS}/logs/fit_beta.log",
    params:
        fit=config["fit"],
    script:
        "../../scripts/fit_beta.py"


# alpha~ and G of one pattern. With a drop set as its initial set (not 'paper'), alpha~ is fitted jointly with
# mu, sigma on those drops and the hairs (profile-likelihood interval); with 'paper', mu, sigma are held fixed.
# The dataset's attribute fit_method says which (joint | fixed).
rule fit_G:
    input:
        heights=heights_input,
        shapes=f"{RESULTS}/shapes/shapes.nc",
        beta=f"{FITS}/beta.nc",
        initial=initial_fit_input,
        fem=fem_input,
    output:
        nc=f"{FITS}/G_{{dataset}}.nc",
        csv=f"{FITS}/G_{{dataset}}.csv",
    log:
        f"{RESULTS}/logs/fit_G_{{dataset}}.log",
    params:
        spec=spec_param,
        experiment=experiment_param,
        fit=config["fit"],
        truth=truth_param,
    script:
        "../../scripts/fit_G.py"


rule fit_summary:
    input:
        initial=expand(f"{FITS}/initial_{{dataset}}.csv", dataset=drop_sets()),
        beta=f"{FITS}/beta.csv",
        hairs=expand(f"{FITS}/G_{{dataset}}.csv", dataset=hair_sets()),
    output:
        f"{FITS}/summary.csv",
    log:
        f"{RESULTS}/logs/fit_summary.log",
    script:
        "../../scripts/fit_summary.py"
