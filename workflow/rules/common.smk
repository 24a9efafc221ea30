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
