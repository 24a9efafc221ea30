# Paths and helper functions shared by the rules.


RESULTS = "results"


def figure_targets():
    """Every figure the workflow renders, as PDF and PNG."""
    return expand(
        f"{RESULTS}/figures/{{name}}.{{ext}}",
        name=FIGURES,
        ext=["pdf", "png"],
    )


def experiment_params(name):
    """The process parameters of one experiment, with its melt's properties merged in."""
    exp = dict(config["experiments"][name])
    exp.update(config["melts"][exp["melt"]])
    return exp


def check_config(cfg):
    """Cross-references the JSON schema cannot express; stops before any job runs, naming the key."""
    for name, exp in cfg["experiments"].items():
        if exp["melt"] not in cfg["melts"]:
            raise ValueError(
                f"config: experiments.{name}.melt = {exp['melt']!r} is not one of melts: {sorted(cfg['melts'])}"
            )
        if "omega2_rpm" in exp and exp["omega2_rpm"] <= exp["omega1_rpm"]:
            raise ValueError(
                f"config: experiments.{name}.omega2_rpm ({exp['omega2_rpm']}) must exceed omega1_rpm "
                f"({exp['omega1_rpm']}): the hairs form on a speed-up"
            )
    lo, hi = cfg["instability"]["omega1_rpm_range"]
    if lo >= hi:
        raise ValueError(
            f"config: instability.omega1_rpm_range must be increasing, got {[lo, hi]}"
        )


check_config(config)


# Archive and comparison (rules/archive.smk).

from rtgel.archive import is_dataset_path


def dataset_targets():
    """Every dataset and table the workflow makes: the NetCDF and CSV files under results/.

    Collected from the rules: their outputs without wildcards, and for every file a rule asks for
    (its inputs), all the outputs of the job that makes it (so the .nc beside a per-job .csv that a
    collecting rule expands is archived too). A new stage's datasets are archived without an edit
    here. Figures and their plotted data, logs, archives and reports are left out
    (rtgel.archive.EXCLUDED_DIRS).
    """
    rules_ = list(workflow.rules)
    wanted = set()
    for r in rules_:
        wanted.update(str(f) for f in r.output if "{" not in str(f))
        wanted.update(str(f) for f in r.input if isinstance(f, str) and "{" not in f)
    jobs = set()
    for path in wanted:
        if not path.startswith(f"{RESULTS}/"):
            continue
        producer = next((r for r in rules_ if r.is_producer(path)), None)
        if producer is not None:
            wildcards = producer.get_wildcards(path)
            jobs.update(str(o.apply_wildcards(wildcards)) for o in producer.output)
    return sorted(p for p in jobs if is_dataset_path(p[len(RESULTS) + 1 :]))


def archived_config():
    """The resolved config the archive records: all of it but the plotting settings, which shape no
    dataset (so a plotting change reruns only figures, and leaves the archive byte-identical).
    """
    return {key: value for key, value in config.items() if key != "plotting"}


def archive_path():
    return f"{RESULTS}/archive/{config['archive']['name']}.tar.gz"


def reference_archive(wildcards):
    """The reference named by archive.reference; stops with the key's name when none is set."""
    reference = config["archive"]["reference"]
    if not reference:
        raise ValueError(
            "config: archive.reference is null; set it to an archive (.tar.gz) or a results folder "
            "to compare this run against"
        )
    return reference


# Finite elements (rules/fem.smk).


def fem_keys():
    """One job key per drop of the shape family (rtgel.config.shape_keys)."""
    from rtgel.config import shape_keys

    return shape_keys(config["shapes"])


# Fits (rules/fit.smk).

from rtgel.fits import process_numbers
from rtgel.measurements import read_heights
from rtgel.params import omega2_for_alpha_tilde

SYNTHETIC = f"{RESULTS}/synthetic"
FITS = f"{RESULTS}/fits"
FEM_DATASET = f"{RESULTS}/fem/lambda_alpha.nc"


def user_measurements(kind=None):
    """Declared measurement files of one kind ('hairs' or 'drops'; None: all), by name."""
    return {
        m["name"]: m
        for m in config["measurements"]
        if kind is None or m["kind"] == kind
    }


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
    return experiment_params(user_measurements()[dataset]["experiment"])


def heights_file(dataset):
    if dataset.startswith("synthetic_"):
        return f"{SYNTHETIC}/{dataset}.csv"
    return user_measurements()[dataset]["path"]


def height_spec(dataset):
    """How to read a data set's heights: column, unit (None: from the column name)."""
    if dataset == "synthetic_initial":
        return {"column": "h0_over_lc", "unit": "lc"}
    if dataset.startswith("synthetic_"):
        return {"column": "h_over_lc", "unit": "lc"}
    m = user_measurements()[dataset]
    return {"column": m.get("column"), "unit": m.get("unit")}


def initial_set(dataset):
    """The drop set whose mu, sigma a hair fit uses ('paper' for the paper's values)."""
    m = user_measurements().get(dataset, {})
    return m.get("initial", config["fit"]["initial"])


def initial_fit_file(name):
    """The initial-drop fit of drop set `name` (none for 'paper': the paper's mu, sigma)."""
    return [] if name == "paper" else [f"{FITS}/initial_{name}.nc"]


def initial_fit_input(wildcards):
    return initial_fit_file(initial_set(wildcards.dataset))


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


# Figures (rules/figures.smk).

REPORT = "../report"


def figure_plotting(name):
    """The shared plotting keys plus the figure's own subsection (so only that figure reruns)."""
    shared = {k: v for k, v in config["plotting"].items() if not isinstance(v, dict)}
    return {**shared, **config["plotting"].get(name, {})}


def figure_outputs(name):
    """PDF, PNG (in the report, with its caption) and the figure's data table."""
    return {
        "pdf": f"{RESULTS}/figures/{name}.pdf",
        "png": report(
            f"{RESULTS}/figures/{name}.png",
            caption=f"{REPORT}/{name}.rst",
            category="Figures",
        ),
        "data": f"{RESULTS}/figures/{name}.csv",
    }


def initial_drop_set():
    """The drop set of Fig. 4A: the one the fits use (synthetic_initial if they use the paper's values)."""
    name = config["fit"]["initial"]
    return "synthetic_initial" if name == "paper" else name


def fem_settings():
    """The FEM stage's mesh and solver settings (not its alpha grid, which these runs do not use)."""
    keys = ("film_height", "cell_radius", "mesh", "newton", "continuation")
    return {k: config["fem"][k] for k in keys}


def shape_settings():
    return {k: config["shapes"][k] for k in ("n_profile_points", "rtol")}


def lambda_alpha_measured():
    path = config["figures"]["lambda_alpha"]["measured"]
    return [path] if path else []


def stretching_measured():
    path = config["figures"]["stretching"]["measured"]
    return [path] if path else []
