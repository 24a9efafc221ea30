"""The workflow's configuration read into the library: cross-checks, process parameters, data sets,
FEM job keys and solver settings.

Kept apart from the physics modules: this is glue between config.yaml (validated against
workflow/schemas/config.schema.yaml first) and the library. The Snakemake rules call these
functions with the resolved config; everything here is plain Python, tested without a workflow.
"""

from __future__ import annotations

from .calibration.drops import DEFAULT_REL_ERR, read_drops
from .measurements import read_heights
from .params import Experiment, omega2_for_alpha_tilde

#: Prefix of the data sets the workflow generates (results/synthetic/synthetic_*.csv).
SYNTHETIC_PREFIX = "synthetic_"
#: Prefix of the drop fits' datasets (results/fits/G_drops_<name>.nc), so no other set may start with it.
STRETCHED_PREFIX = "drops_"
#: Measurement kinds whose file is read by rtgel.calibration.read_drops (h0 and h per drop and speed step).
STRETCHED_KIND = "stretched_drops"
#: Relative mismatch allowed between a configured omega2_rpm and the one a pattern's alpha~ and G give.
OMEGA2_RTOL = 1e-3


def settings_from_config(fem_cfg):
    """(MeshSpec, NewtonSettings, ContinuationSettings) from config.yaml's `fem` section.

    `newton` and `continuation` are overrides of the dataclasses' defaults (absent or empty: the
    defaults, which are documented there).
    """
    from .fem.cell import MeshSpec
    from .fem.continuation import ContinuationSettings
    from .fem.newton import NewtonSettings

    return (
        MeshSpec(**fem_cfg["mesh"]),
        NewtonSettings(**(fem_cfg.get("newton") or {})),
        ContinuationSettings(**(fem_cfg.get("continuation") or {})),
    )


def element_from_config(fem_cfg):
    """(element, condense) from config.yaml's `fem` section: the mixed element
    (rtgel.fem.neohooke.ELEMENTS; absent: taylor_hood) and whether its element-local dofs are
    condensed (absent: true; Taylor-Hood has none)."""
    return fem_cfg.get("element", "taylor_hood"), bool(fem_cfg.get("condense", True))


def shape_keys(shapes_cfg) -> list[str]:
    """Job keys of the shape family, known before the shapes exist: 'h<value>' per configured
    h0/l_c (as written with %g) and 'limit' for the stability-limit drop if it is included."""
    keys = [f"h{float(v):g}" for v in sorted(set(float(v) for v in shapes_cfg["h0_over_lc"]))]
    if shapes_cfg.get("include_stability_limit", False):
        keys.append("limit")
    return keys


# --------------------------------------------------------------------------------------------------
# experiments and data sets


def experiment_params(cfg, name) -> dict:
    """The process parameters of one experiment, with its melt's properties merged in."""
    exp = dict(cfg["experiments"][name])
    exp.update(cfg["melts"][exp["melt"]])
    return exp


def user_measurements(cfg, kind=None) -> dict:
    """Declared measurement files of one kind ('hairs', 'drops' or 'stretched_drops'; None: all), by name."""
    return {m["name"]: m for m in cfg["measurements"] if kind is None or m["kind"] == kind}


def drop_sets(cfg) -> list[str]:
    """Every drop set: the synthetic initial pattern (Fig. 4A), then the declared drop files."""
    return [f"{SYNTHETIC_PREFIX}initial"] + list(user_measurements(cfg, "drops"))


def hair_sets(cfg) -> list[str]:
    """Every hair set: the synthetic stretched patterns (Fig. 4B-D), then the declared hair files."""
    return [f"{SYNTHETIC_PREFIX}{p}" for p in cfg["synthetic"]["patterns"]] + list(user_measurements(cfg, "hairs"))


def stretched_drop_sets(cfg) -> list[str]:
    """The declared stretched-drop files (Fig. 2C: drops before and after each speed step), fitted for G."""
    return list(user_measurements(cfg, STRETCHED_KIND))


def stretched_drops_params(cfg, name) -> dict:
    """What rule fit_G_drops needs of a stretched-drop set: its experiment's process parameters and the
    relative error of heights without error columns."""
    m = user_measurements(cfg, STRETCHED_KIND)[name]
    return {"experiment": experiment_params(cfg, m["experiment"]), "rel_err": float(m.get("rel_err", DEFAULT_REL_ERR))}


def height_spec(cfg, dataset) -> dict:
    """How to read a data set's heights: column, unit (None: from the column name)."""
    if dataset == f"{SYNTHETIC_PREFIX}initial":
        return {"column": "h0_over_lc", "unit": "lc"}
    if dataset.startswith(SYNTHETIC_PREFIX):
        return {"column": "h_over_lc", "unit": "lc"}
    m = user_measurements(cfg)[dataset]
    return {"column": m.get("column"), "unit": m.get("unit")}


def initial_set(cfg, dataset) -> str:
    """The drop set whose mu, sigma a hair fit uses ('paper' for the paper's values)."""
    m = user_measurements(cfg).get(dataset, {})
    return m.get("initial", cfg["fit"]["initial"])


def pattern_omega2(exp, pattern) -> float:
    """Omega2 (rpm) that stretches a synthetic pattern: the speed at which its G gives its alpha~
    (alpha~ = rho g_eff l_c / G, Eq. 3; rtgel.params.omega2_for_alpha_tilde)."""
    return float(
        omega2_for_alpha_tilde(
            exp["gamma_N_per_m"],
            exp["rho_kg_per_m3"],
            exp["R_m"],
            exp["omega1_rpm"],
            pattern["G_Pa"],
            pattern["alpha_tilde"],
        )
    )


def fit_experiment(cfg, dataset) -> dict | None:
    """Process parameters of a data set's experiment; a synthetic pattern's omega2 follows from its
    alpha~ and G (a configured omega2_rpm must agree with it). The synthetic initial drops take the
    first pattern's experiment as it is (None without patterns)."""
    if not dataset.startswith(SYNTHETIC_PREFIX):
        return experiment_params(cfg, user_measurements(cfg)[dataset]["experiment"])
    name = dataset[len(SYNTHETIC_PREFIX) :]
    if name == "initial":
        name = next(iter(cfg["synthetic"]["patterns"]), None)
        return experiment_params(cfg, name) if name else None
    exp = experiment_params(cfg, name)
    pat = cfg["synthetic"]["patterns"][name]
    w2 = pattern_omega2(exp, pat)
    if exp.get("omega2_rpm") is not None and abs(exp["omega2_rpm"] / w2 - 1) > OMEGA2_RTOL:
        raise ValueError(
            f"config: experiments.{name}.omega2_rpm = {exp['omega2_rpm']} disagrees with "
            f"synthetic.patterns.{name} (alpha~ {pat['alpha_tilde']}, G {pat['G_Pa']} Pa give {w2:.4f} rpm)"
        )
    exp["omega2_rpm"] = w2
    return exp


# --------------------------------------------------------------------------------------------------
# cross-checks


def check_config(cfg) -> None:
    """Cross-references the JSON schema cannot express; stops before any job runs, naming the key
    (and, for a bad measurement file, the file and row).

    Reads every declared measurement file once.
    """
    _check_experiments(cfg)
    _check_synthetic(cfg)
    _check_measurements(cfg)
    _check_fit(cfg)


def _check_experiments(cfg):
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
        raise ValueError(f"config: instability.omega1_rpm_range must be increasing, got {[lo, hi]}")


def _check_synthetic(cfg):
    for name in cfg["synthetic"]["patterns"]:
        if name not in cfg["experiments"]:
            raise ValueError(f"config: synthetic.patterns.{name}: no experiment of that name in experiments")
        fit_experiment(cfg, f"{SYNTHETIC_PREFIX}{name}")


def _check_measurements(cfg):
    names = [m["name"] for m in cfg["measurements"]]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise ValueError(f"config: measurements: duplicate names {sorted(dup)}")
    known = set(drop_sets(cfg)) | {"paper"}
    for m in cfg["measurements"]:
        where = f"config: measurements[{m['name']}]"
        if m["experiment"] not in cfg["experiments"]:
            raise ValueError(f"{where}: unknown experiment {m['experiment']!r}")
        exp = experiment_params(cfg, m["experiment"])
        if m["kind"] == STRETCHED_KIND:
            _check_stretched(cfg, m, where, exp)
            continue
        if "rel_err" in m:
            raise ValueError(f"{where}: rel_err is for kind {STRETCHED_KIND} only")
        if m["kind"] == "hairs" and exp.get("omega2_rpm") is None:
            raise ValueError(f"{where}: experiment {m['experiment']!r} has no omega2_rpm, needed for G")
        if initial_set(cfg, m["name"]) not in known:
            raise ValueError(f"{where}: initial {initial_set(cfg, m['name'])!r} is not a drop set ({sorted(known)})")
        read_heights(m["path"], lc_m=Experiment.from_mapping(exp).lc_m, **height_spec(cfg, m["name"]))


def _check_stretched(cfg, m, where, exp):
    """A stretched-drop file: fixed columns (no column, unit, initial), read once, and a speed for every row."""
    extra = sorted({"column", "unit", "initial"} & set(m))
    if extra:
        raise ValueError(f"{where}: {extra} do not apply to kind {STRETCHED_KIND} (its columns are fixed: data/README.md)")
    drops = read_drops(m["path"], lc_m=Experiment.from_mapping(exp).lc_m, rel_err=float(m.get("rel_err", DEFAULT_REL_ERR)))
    if drops.omega2_rpm is None and exp.get("omega2_rpm") is None:
        raise ValueError(f"{where}: {m['path']} has no omega2_rpm column and experiment {m['experiment']!r} no omega2_rpm")
    if drops.omega2_rpm is not None and (drops.omega2_rpm <= exp["omega1_rpm"]).any():
        row = int((drops.omega2_rpm <= exp["omega1_rpm"]).argmax()) + 1
        raise ValueError(f"{m['path']}, row {row}: omega2_rpm must exceed the experiment's omega1_rpm ({exp['omega1_rpm']})")


def _check_fit(cfg):
    known = set(drop_sets(cfg)) | {"paper"}
    if cfg["fit"]["initial"] not in known:
        raise ValueError(f"config: fit.initial {cfg['fit']['initial']!r} is not a drop set ({sorted(known)})")
    if cfg["fit"]["beta_source"] == "fem" and not cfg["fit"]["use_fem"]:
        raise ValueError("config: fit.beta_source is fem but fit.use_fem is false")
