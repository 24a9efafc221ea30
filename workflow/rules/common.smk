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
