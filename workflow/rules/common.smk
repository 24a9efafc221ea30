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
