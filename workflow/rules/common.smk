# Paths, config cross-checks and the input/param functions shared by the rules.
# The config's logic (cross-checks, process parameters, data sets) is tested Python in rtgel.config.

import functools

from rtgel.config_limits import fem_job_mb
from rtgel.runs import file_checksums
from rtgel.config import (
    check_config,
    drop_sets,
    experiment_params,
    fem3d_params,
    fem_vs_model_sets,
    fit_experiment,
    hair_sets,
    height_spec,
    initial_set,
    sensitivity_keys,
    sensitivity_variants,
    shape_keys,
    stretched_drop_sets,
    stretched_drops_params,
    user_measurements,
    variant_fem,
    variant_source,
)

# Paths, relative to the working folder (REPORT: the figure captions, relative to the rule files).

RESULTS = "results"
LOGS = f"{RESULTS}/logs"
SHAPES_DIR = f"{RESULTS}/shapes"
SHAPES = f"{SHAPES_DIR}/shapes.nc"
FEM_CURVES = f"{RESULTS}/fem/curves"
FEM_DATASET = f"{RESULTS}/fem/lambda_alpha.nc"
FEM_FIGURES = f"{RESULTS}/fem/figures"
SYNTHETIC = f"{RESULTS}/synthetic"
FITS = f"{RESULTS}/fits"
FIGURES = f"{RESULTS}/figures"
ARCHIVE = f"{RESULTS}/archive"
COMPARE = f"{RESULTS}/compare"
REPORT = "../report"

# The longest chain of `figures`: shapes, the FEM jobs, fem_collect, and then fit_beta (which also waits
# for the initial drop set: synthetic_data, fit_initial), eq3_bias (the longest job after the FEM) and its
# figure. On few cores its jobs go first whenever they are ready; the short jobs that wait for none of
# them fill the cores beside it (README: a clean run). Priorities do not enter a job's rerun triggers.
LONGEST_CHAIN = 10


check_config(config, colour_memo=COLOUR_MEMO, schema_memo=SCHEMA_MEMO)


# Params that decide which jobs rerun (docs/design.md#freshness): a job's params hold what its result
# depends on, and only that: the checksums of the data files it reads (so new content reruns it
# whatever its modification time), settings in a canonical order, no thread counts.


def data_checksums(paths):
    """{path: sha256} of the data files among `paths` (those outside results/, which Snakemake tracks)."""
    return file_checksums(p for p in paths if not str(p).startswith(f"{RESULTS}/"))


def heights_checksum(wildcards):
    return data_checksums([heights_input(wildcards)])


def stretched_drops_checksum(wildcards):
    return data_checksums([stretched_drops_input(wildcards)])


def shapes_params():
    """The shape settings with the drops sorted: the shapes job computes the sorted family, so the
    order they are written in changes no job."""
    return {**config["shapes"], "h0_over_lc": sorted(config["shapes"]["h0_over_lc"])}


def without_threads(section):
    """A FEM section without its thread count, which changes how fast a job runs, not its result."""
    return {k: v for k, v in config[section].items() if k != "threads"}


# Finite elements (rules/fem.smk).


def fem_settings():
    """The FEM stage's mesh and solver settings and its elastic law (not its alpha grid, which the
    figure runs do not use)."""
    keys = ("film_height", "cell_radius", "mesh", "newton", "continuation", "material")
    return {k: config["fem"][k] for k in keys if k in config["fem"]}


def shape_settings():
    return {k: config["shapes"][k] for k in ("n_profile_points", "rtol")}


# Fits (rules/fit.smk).


def initial_fit_file(name):
    """The initial-drop fit of drop set `name` (none for 'paper': the paper's mu, sigma)."""
    return [] if name == "paper" else [f"{FITS}/initial_{name}.nc"]


def initial_fit_input(wildcards):
    return initial_fit_file(initial_set(config, wildcards.dataset))


def heights_input(wildcards):
    if wildcards.dataset.startswith("synthetic_"):
        return f"{SYNTHETIC}/{wildcards.dataset}.csv"
    return user_measurements(config)[wildcards.dataset]["path"]


def spec_param(wildcards):
    return height_spec(config, wildcards.dataset)


def experiment_param(wildcards):
    return fit_experiment(config, wildcards.dataset)


def truth_param(wildcards):
    """For a synthetic pattern, the parameters it was drawn with (alpha~, G, n); else nothing."""
    if not wildcards.dataset.startswith("synthetic_"):
        return {}
    return config["synthetic"]["patterns"].get(
        wildcards.dataset[len("synthetic_") :], {}
    )


def stretched_drops_input(wildcards):
    """The declared stretched-drop file of rule fit_G_drops."""
    return user_measurements(config, "stretched_drops")[wildcards.stretched]["path"]


def stretched_drops_param(wildcards):
    return stretched_drops_params(config, wildcards.stretched)


def drop_fit_files(ext):
    """The G fits of every declared stretched-drop set (results/fits/G_drops_<name>.<ext>)."""
    return expand(f"{FITS}/G_drops_{{name}}.{ext}", name=stretched_drop_sets(config))


def fem_input(wildcards=None):
    return [FEM_DATASET] if config["fit"]["use_fem"] else []


# Figures (rules/figures.smk): figure_<name> renders each name below, with the settings plotting.<name>.

FIGURE_NAMES = [
    "shape_family",
    "instability",
    "lambda_alpha",
    "mean_stress",
    "drop_to_hair",
    "stretching",
    "hairs",
    "evolution",
]
if config["fit"]["use_fem"]:
    FIGURE_NAMES += ["fem_vs_model", "eq3_bias"]


def figure_targets():
    """Every figure the workflow renders, as PDF and PNG."""
    return expand(f"{FIGURES}/{{name}}.{{ext}}", name=FIGURE_NAMES, ext=["pdf", "png"])


def figure_plotting(name):
    """The shared plotting keys plus the figure's own subsection (so only that figure reruns)."""
    shared = {k: v for k, v in config["plotting"].items() if not isinstance(v, dict)}
    return {**shared, **config["plotting"].get(name, {})}


def figure_outputs(name):
    """PDF, PNG (in the report, with its caption) and the figure's data table."""
    return {
        "pdf": f"{FIGURES}/{name}.pdf",
        "png": report(
            f"{FIGURES}/{name}.png",
            caption=f"{REPORT}/{name}.rst",
            category="Figures",
        ),
        "data": f"{FIGURES}/{name}.csv",
    }


def initial_drop_set():
    """The drop set of Fig. 4A: the one the fits use (synthetic_initial if they use the paper's values)."""
    name = config["fit"]["initial"]
    return "synthetic_initial" if name == "paper" else name


def figure_measured(name):
    """The optional CSV of measurements a figure draws over its curves (figures.<name>.measured)."""
    path = config["figures"][name]["measured"]
    return [path] if path else []


# Archive and comparison (rules/archive.smk).


def _job_making(path, products):
    """(rule, wildcards) of the job that makes `path`, or None: the first of `products` (each rule with
    its products) that matches, as rule.is_producer and rule.get_wildcards find it. A product without
    wildcards is compared as text and a pattern's regex is tried only where its text before the first
    wildcard fits, so that few of Snakemake's regexes are compiled (this runs at every start-up)."""
    for rule, outputs in products:
        for output in outputs:
            pattern = str(output)
            if "{" not in pattern:
                if path == pattern:
                    return rule, {}
            elif path.startswith(output.constant_prefix()) and (found := output.match(path)) is not None:
                return rule, found.groupdict()
    return None


@functools.cache  # asked for at start-up and by the archive's input: collected once, after every rule is read
def workflow_products():
    """Every file under results/ that the workflow makes with this config: the outputs of its jobs.

    Collected from the rules: their outputs without wildcards, and for every file a rule asks for
    (its inputs), all the outputs of the job that makes it (so the .nc beside a per-job .csv that a
    collecting rule expands is counted too). A new stage's files are counted without an edit here.
    A file under results/ that no job of this config makes (one of the user's, a fit of a measurement
    no longer declared) is not among them, even where a rule's pattern would match its name.
    Nor is a file that only an input function names (none is: every file of a tiny `all` run is found).
    """
    rules_ = list(workflow.rules)
    wanted = set()
    for r in rules_:
        wanted.update(str(f) for f in r.output if "{" not in str(f))
        wanted.update(str(f) for f in r.input if isinstance(f, str) and "{" not in f)
    products = [(r, list(r.products())) for r in rules_]
    jobs = set()
    for path in wanted:
        job = _job_making(path, products) if path.startswith(f"{RESULTS}/") else None
        if job is not None:
            producer, wildcards = job
            jobs.update(str(o.apply_wildcards(wildcards)) if wildcards else str(o) for o in producer.output)
    return frozenset(jobs)


def dataset_targets():
    """Every dataset and table the workflow makes: the NetCDF and CSV files under results/
    (workflow_products). Figures and their plotted data, logs, archives and reports are left out
    (rtgel.archive.EXCLUDED_DIRS).
    """
    from rtgel.archive import is_dataset_path  # here, not at every start-up: only the archive asks

    return sorted(p for p in workflow_products() if is_dataset_path(p[len(RESULTS) + 1 :]))


def archived_config():
    """The resolved config the archive records: all of it but the plotting settings, which shape no
    dataset (so a plotting change reruns only figures, and leaves the archive byte-identical), with
    the drops sorted and the FEM sections without their thread counts, as the jobs take them (so that
    neither the order the drops are written in nor a thread count reruns the archive).
    """
    resolved = {key: value for key, value in config.items() if key != "plotting"}
    resolved["shapes"] = shapes_params()
    for section in ("fem", "fem3d"):
        if section in resolved:
            resolved[section] = without_threads(section)
    return resolved


def archive_path():
    return f"{ARCHIVE}/{config['archive']['name']}.tar.gz"


def reference_archive(wildcards):
    """The reference named by archive.reference; stops with the key's name when none is set."""
    reference = config["archive"]["reference"]
    if not reference:
        raise ValueError(
            "config: archive.reference is null; set it to an archive (.tar.gz) or a results folder "
            "to compare this run against"
        )
    return reference
