"""The workflow's configuration read into the library: cross-checks, process parameters, data sets,
FEM job keys and solver settings.

Kept apart from the physics modules: this is glue between config.yaml (validated against
workflow/schemas/config.schema.yaml first) and the library. The Snakemake rules call these
functions with the resolved config; everything here is plain Python, tested without a workflow.
"""

from __future__ import annotations

import copy
import math
import os
from collections import Counter

from .config_limits import (BUBBLE_ELEMENTS, DEFAULT_CELL_RADIUS, MAX_HEIGHTS, MAX_LOAD_POINTS, STABILITY_LIMIT_H0,
                            WEDGE_SPEC_DEFAULTS, check_job_sizes, fem_drops, foot_radius_bound, load_points, shown)
from .config_values import bounded_words, check_sections_strictly, check_values, listed, quoted
from .memo import installation_id, read_memo, write_memo

# The Snakefile imports this module at start-up, which must stay quick (docs/design.md#start-up): the
# modules that pull in scipy, pandas or xarray (calibration, stats, fem, measurements) are imported
# in the functions that need them, i.e. only when measurement files are declared or a job runs.

#: Prefix of the data sets the workflow generates (results/synthetic/synthetic_*.csv).
SYNTHETIC_PREFIX = "synthetic_"
#: Prefix of the drop fits' datasets (results/fits/G_drops_<name>.nc), so no other set may start with it.
STRETCHED_PREFIX = "drops_"
#: Measurement kinds whose file is read by rtgel.calibration.read_drops (h0 and h per drop and speed step).
STRETCHED_KIND = "stretched_drops"
#: The initial "set" meaning the paper's mu, sigma (fit.initial, a measurement's initial), so no measurement is named so.
PAPER_INITIAL = "paper"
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


def axis_penalty_from_config(fem_cfg):
    """The consistent penalty on det F - 1 near the axis (rtgel.fem.neohooke.AxisPenalty) from
    config.yaml's `fem.axis_penalty` (absent: off, the plain formulation)."""
    from .fem.neohooke import AxisPenalty

    return AxisPenalty(**(fem_cfg.get("axis_penalty") or {}))


def material_from_config(fem_cfg):
    """The elastic law of config.yaml's `fem` section (rtgel.fem.material.Material; absent:
    neo-Hookean), its parameter checked against the law (ValueError naming fem.material.<key>)."""
    from .fem.material import Material

    return Material.from_config(fem_cfg.get("material"))


def fem3d_material_section(cfg) -> dict:
    """The 3D check's elastic law as a config section: fem3d.material, or where that is absent
    fem.material. The check measures what the circular cell costs the axisymmetric model, so by
    default it runs the law that model runs in the workflow; fem3d.material checks another.
    Resolved here, before the job, so that the rule's params hold the law it runs (docs/design.md#freshness)."""
    section = cfg["fem3d"].get("material")
    if section is None:
        section = cfg["fem"].get("material")
    return copy.deepcopy(dict(section or {}))


def fem3d_params(cfg) -> dict:
    """The settings of the 3D check's job (config.yaml fem3d without its thread count, which changes
    how fast it runs, not its result) with its elastic law resolved (fem3d_material_section)."""
    out = {k: copy.deepcopy(v) for k, v in cfg["fem3d"].items() if k != "threads"}
    out["material"] = fem3d_material_section(cfg)
    return out


def fem3d_check_settings(fem3d_cfg) -> dict:
    """The keyword arguments of rtgel.fem3d.check.check_dataset that the 3D check's settings
    (fem3d_params) set: the wedge's mesh (rtgel.fem3d.wedge.WedgeSpec), the film height, and the
    elastic law of the wedges and of their axisymmetric reference (rtgel.fem.material; absent:
    neo-Hookean; a bad one a ValueError naming fem3d.material.<key>)."""
    from .fem.material import Material
    from .fem3d.wedge import WedgeSpec

    return dict(spec=WedgeSpec(**fem3d_cfg["mesh"]), film_height=fem3d_cfg["film_height"],
                material=Material.from_config(fem3d_cfg.get("material"), key="fem3d.material"))


def solve_drop_settings(fem_cfg, adapt: bool = True) -> dict:
    """The keyword arguments of rtgel.fem.curves.solve_drop that config.yaml's `fem` section sets:
    mesh, Newton and continuation settings, film and cell, element, elastic law, axis penalty and
    (with `adapt`) the refinement. One place, so that the FEM jobs, the figure runs (which never
    refine), the benchmarks and the tests solve the same problem."""
    from .fem.adapt import adapt_from_config

    spec, newton, continuation = settings_from_config(fem_cfg)
    element, condense = element_from_config(fem_cfg)
    return dict(spec=spec, newton=newton, settings=continuation, film_height=fem_cfg["film_height"],
                radius=fem_cfg.get("cell_radius"), element=element, condense=condense,
                adapt=adapt_from_config(fem_cfg) if adapt else None, material=material_from_config(fem_cfg),
                axis_penalty=axis_penalty_from_config(fem_cfg))


def shape_keys(shapes_cfg) -> list[str]:
    """Job keys of the shape family, known before the shapes exist: 'h<value>' per configured
    h0/l_c (as written with %g) and 'limit' for the stability-limit drop if it is included."""
    keys = [f"h{float(v):g}" for v in sorted(set(float(v) for v in shapes_cfg["h0_over_lc"]))]
    if shapes_cfg.get("include_stability_limit", False):
        keys.append("limit")
    return keys


# --------------------------------------------------------------------------------------------------
# the sensitivity stage: the FEM family under variants of its settings

#: Keys of `fem` that a sensitivity variant replaces whole instead of merging key by key: a law's
#: parameter belongs to its law, so a variant naming another law names its parameter too.
WHOLE_OVERRIDES = ("material",)


#: Names a sensitivity variant cannot take: the error budget's entries of its own (rtgel.error_budget) and
#: the sensitivity figure's default curve, compared without case.
RESERVED_ENTRIES = {"statistical", "eq3", "beta_shapes", "beta_fem", "default"}


def sensitivity_variants(cfg) -> list[str]:
    """The names of the sensitivity variants (config.yaml sensitivity.variants), in their order."""
    return [v["name"] for v in cfg["sensitivity"]["variants"]]


def sensitivity_keys(cfg) -> list[str]:
    """FEM job keys of the sensitivity stage's drops (sensitivity.h0_over_lc), as shape_keys writes them."""
    return shape_keys({"h0_over_lc": cfg["sensitivity"]["h0_over_lc"]})


def variant_fem(cfg, name) -> dict:
    """The `fem` section of the sensitivity variant `name`: the main one with the variant's `fem`
    overrides merged in, nested mappings key by key (mesh: {maxh_rel: 0.1} keeps the other mesh
    sizes), WHOLE_OVERRIDES replaced whole."""
    variant = next(v for v in cfg["sensitivity"]["variants"] if v["name"] == name)
    return _merged(cfg["fem"], variant["fem"])


def variant_source(cfg, name) -> str:
    """What the sensitivity variant `name` changes, as the error budget groups it: the `fem` keys it
    overrides, e.g. fem.film_height, fem.material (several keys joined by '+')."""
    variant = next(v for v in cfg["sensitivity"]["variants"] if v["name"] == name)
    return "+".join(f"fem.{key}" for key in sorted(variant["fem"]))


def _merged(base, overrides):
    out = copy.deepcopy(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict) and key not in WHOLE_OVERRIDES:
            out[key] = _merged(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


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


def fem_vs_model_sets(cfg) -> list[str]:
    """The hair sets figure fem_vs_model draws, one panel each, in their order (config
    plotting.fem_vs_model.datasets; checked by _check_figures)."""
    return list(cfg["plotting"].get("fem_vs_model", {}).get("datasets", []))


def stretched_drop_sets(cfg) -> list[str]:
    """The declared stretched-drop files (Fig. 2C: drops before and after each speed step), fitted for G."""
    return list(user_measurements(cfg, STRETCHED_KIND))


def stretched_drops_params(cfg, name) -> dict:
    """What rule fit_G_drops needs of a stretched-drop set: its experiment's process parameters and the
    relative error of heights without error columns."""
    from .calibration.drops import DEFAULT_REL_ERR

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
    from .params import omega2_for_alpha_tilde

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


def check_config(cfg, colour_memo=None, schema_memo=None) -> None:
    """What the JSON schema cannot express; stops before any job runs, naming the key (and, for a bad
    measurement file, the file and row): every number finite, integers ints, ordered pairs ordered
    (rtgel.config_values), then every cross-reference resolved and no two inputs sharing a job key.

    Reads every declared measurement file once. `colour_memo`: see check_colours; `schema_memo`: see
    rtgel.config_values.apply_schema.
    """
    try:
        check_values(cfg, schema_memo)
        check_job_sizes(cfg)
        _check_process_values(cfg)
        _check_experiments(cfg)
        _check_synthetic(cfg)
        _check_fit(cfg)
        _check_measurements(cfg)
        _check_job_keys(cfg)
        _check_fem(cfg)
        _check_fem3d(cfg)
        _check_sensitivity(cfg, None if schema_memo is None else os.path.splitext(str(schema_memo))[0] + ".variants.json")
        _check_figures(cfg)
        _check_archive(cfg)
        check_colours(cfg["plotting"], colour_memo)
    except ValueError as exc:
        # every message names its key; a value it quotes whole (a colour, a cross-reference) is cut short
        short = bounded_words(str(exc))
        if short != str(exc):
            raise ValueError(short) from None
        raise


#: The workflow's output folder (workflow/rules/common.smk RESULTS): its jobs remove and rewrite what lies there.
RESULTS = "results"


def _inside_results(path) -> bool:
    """True for `path` (relative to the working folder) at or below results/."""
    from pathlib import Path

    here, results = Path(path).resolve(), Path(RESULTS).resolve()
    return here == results or results in here.parents


def _outside_results(key, path):
    """An input file a config key names lies outside results/ (ValueError naming the key): a job removes its
    outputs before it runs, so a measurement kept among them (results/fits/G_<name>.csv) would be deleted."""
    if _inside_results(path):
        raise ValueError(f"config: {key} = {quoted(path)} lies inside {RESULTS}/, the workflow's output folder, whose jobs "
                         "remove and rewrite the files there: keep inputs outside it")


def _check_process_values(cfg):
    """The melts', cylinders', experiments' and the instability sweep's values within the ranges the command
    line takes (rtgel.ranges), and the acceleration omega^2 R of every speed on its cylinder too: they set l_c,
    g_eff and G of every fit (and the sweep's growth times, as l_c^4), and an absurd one over- or underflows
    there. The sweep's viscosity and thickness have the schema's ranges."""
    from .ranges import DENSITY, RADIUS, SPEED, SURFACE_TENSION

    for name, melt in cfg["melts"].items():
        DENSITY.require(melt["rho_kg_per_m3"], f"config: melts.{name}.rho_kg_per_m3")
        SURFACE_TENSION.require(melt["gamma_N_per_m"], f"config: melts.{name}.gamma_N_per_m")
    for k, R in enumerate(cfg["cylinders_R_m"]):
        RADIUS.require(R, f"config: cylinders_R_m[{k}]")
    for name, exp in cfg["experiments"].items():
        RADIUS.require(exp["R_m"], f"config: experiments.{name}.R_m")
        for key in ("omega1_rpm", "omega2_rpm"):
            if exp.get(key) is not None:
                SPEED.require(exp[key], f"config: experiments.{name}.{key}")
        _acceleration(f"experiments.{name}.omega1_rpm", exp["omega1_rpm"], exp["R_m"], f"experiments.{name}.R_m")
    for k, w in enumerate(cfg["instability"]["omega1_rpm_range"]):
        SPEED.require(w, f"config: instability.omega1_rpm_range[{k}]")
        for j, R in enumerate(cfg["cylinders_R_m"]):
            _acceleration(f"instability.omega1_rpm_range[{k}]", w, R, f"cylinders_R_m[{j}]")


def _acceleration(key, rpm, R, radius_key):
    """The acceleration omega^2 R of a speed (rpm) on a cylinder within rtgel.ranges.ACCELERATION (ValueError
    naming both keys): a speed of 1e-300 rpm is positive, but its l_c is no number."""
    from .params import centrifugal_acceleration  # the one formula (R and the speed are in range by now)
    from .ranges import ACCELERATION

    g = float(centrifugal_acceleration(R, rpm))
    problem = ACCELERATION.problem(g, shown=f"{g:.3g}")
    if problem is not None:
        raise ValueError(f"config: {key} = {rpm} on {radius_key} = {R} m: its acceleration omega^2 R (m/s^2) {problem}")


def _check_archive(cfg):
    """archive.reference, if set: an archive file or a results folder that exists, outside results/ (the
    comparison's report is written there), and not the archive this run writes (it would replace it)."""
    from pathlib import Path

    from .measurements import MeasurementError, require_regular_file

    ref = cfg["archive"]["reference"]
    if ref is None:
        return
    key = "config: archive.reference"
    own = Path(RESULTS, "archive", f"{cfg['archive']['name']}.tar.gz")
    if Path(ref).exists() and Path(ref).resolve() == own.resolve():
        raise ValueError(f"{key} = {quoted(ref)} is the archive this run writes ({own}): the run would replace its own "
                         "reference; copy it elsewhere first")
    if Path(ref).is_dir():
        if _inside_results(ref):
            raise ValueError(f"{key} = {quoted(ref)} lies inside {RESULTS}/, the folder the comparison's report is written "
                             "to: compare with a copy kept outside it")
        return
    try:
        require_regular_file(ref, "archive or results folder")
    except MeasurementError as exc:
        raise ValueError(f"{key}: {exc}") from None


def _check_experiments(cfg):
    for name, exp in cfg["experiments"].items():
        if exp["melt"] not in cfg["melts"]:
            raise ValueError(
                f"config: experiments.{name}.melt = {exp['melt']!r} is not one of melts: {listed(sorted(cfg['melts']))}"
            )
        if "omega2_rpm" in exp and exp["omega2_rpm"] <= exp["omega1_rpm"]:
            raise ValueError(
                f"config: experiments.{name}.omega2_rpm ({exp['omega2_rpm']}) must exceed omega1_rpm "
                f"({exp['omega1_rpm']}): the hairs form on a speed-up"
            )


def _check_synthetic(cfg):
    """Every pattern has its experiment, a shear modulus in the command line's range (rtgel.ranges.MODULUS),
    and the omega2 its alpha~ and G give (fit_experiment) is a speed-up within rtgel.ranges.SPEED: a G of
    1e-300 Pa gave omega2 = omega1, one of 1e300 Pa 7.9e151 rpm."""
    from .ranges import MODULUS, SPEED

    for name, pattern in cfg["synthetic"]["patterns"].items():
        if name not in cfg["experiments"]:
            raise ValueError(f"config: synthetic.patterns.{name}: no experiment of that name in experiments")
        MODULUS.require(pattern["G_Pa"], f"config: synthetic.patterns.{name}.G_Pa")
        exp = fit_experiment(cfg, f"{SYNTHETIC_PREFIX}{name}")
        w1, w2 = exp["omega1_rpm"], exp["omega2_rpm"]
        problem = SPEED.problem(w2, shown=f"{w2:.4g}") or (None if w2 > w1 else f"must exceed omega1_rpm ({w1}), got {w2:.17g}")
        if problem is not None:
            raise ValueError(f"config: synthetic.patterns.{name}: the omega2_rpm its alpha_tilde and G_Pa give (Eq. 3) {problem}")


def _repeated(names, key=None) -> list:
    """The names that appear more than once (after `key`, e.g. str.casefold), sorted; linear in their number."""
    keys = [n if key is None else key(n) for n in names]
    counts = Counter(keys)
    return sorted({n for n, k in zip(names, keys) if counts[k] > 1})


def _check_measurements(cfg):
    """Distinct names (not only in case: they name result files), none reserved, then each declared file
    (_check_measurement), its errors named by the entry (config: measurements[<name>]: <file>: ...)."""
    names = [m["name"] for m in cfg["measurements"]]
    dup = _repeated(names)
    if dup:
        raise ValueError(f"config: measurements: duplicate names {listed(dup)}")
    same = _repeated(names, str.casefold)  # results/fits/G_<name>.nc: one file on a case-insensitive disk
    if same:
        raise ValueError(f"config: measurements: names {listed(same)} differ only in case (their result files would collide)")
    if PAPER_INITIAL in names:
        raise ValueError(f"config: measurements: the name {PAPER_INITIAL!r} is reserved (an initial set of {PAPER_INITIAL!r} "
                         "means the paper's mu, sigma); rename the measurement")
    if not cfg["measurements"]:
        return
    from .measurements import MeasurementError

    known = set(drop_sets(cfg)) | {PAPER_INITIAL}
    for k, m in enumerate(cfg["measurements"]):
        _outside_results(f"measurements[{k}].path", m["path"])
        where = f"config: measurements[{m['name']}]"
        try:
            _check_measurement(cfg, m, where, known)
        except MeasurementError as exc:  # its message begins with the file (and row)
            raise ValueError(f"{where}: {exc}") from None


def _check_measurement(cfg, m, where, known):
    """One declared measurement: its experiment, the keys of its kind, its own initial set (fit.initial, its
    default, is checked by _check_fit) and its file, read once."""
    from .measurements import MIN_FIT_HEIGHTS, read_heights
    from .params import Experiment

    if m["experiment"] not in cfg["experiments"]:
        raise ValueError(f"{where}: unknown experiment {m['experiment']!r}")
    exp = experiment_params(cfg, m["experiment"])
    if m["kind"] == STRETCHED_KIND:
        _check_stretched(cfg, m, where, exp)
        return
    if "rel_err" in m:
        raise ValueError(f"{where}: rel_err is for kind {STRETCHED_KIND} only")
    if m["kind"] == "hairs" and exp.get("omega2_rpm") is None:
        raise ValueError(f"{where}: experiment {m['experiment']!r} has no omega2_rpm, needed for G")
    if "initial" in m and m["initial"] not in known:
        raise ValueError(f"{where}: initial {m['initial']!r} is not a drop set ({listed(sorted(known))})")
    h = read_heights(m["path"], lc_m=Experiment.from_mapping(exp).lc_m, min_count=MIN_FIT_HEIGHTS, **height_spec(cfg, m["name"]))
    if h.size > MAX_HEIGHTS:
        raise ValueError(f"{where}: {m['path']} holds {h.size} heights, more than the limit {MAX_HEIGHTS} "
                         "(each fit evaluates every height per likelihood call)")
    if m["kind"] == "drops" and cfg["fit"]["cut_at_stability_limit"]:
        _check_below_cut(m["path"], h)


def _check_below_cut(path, h0):
    """A drop file's heights at most the stability limit (drops above it drip; fit.cut_at_stability_limit)."""
    import numpy as np

    from .measurements import MeasurementError
    from .stats import DEFAULT_CUT

    above = np.flatnonzero(h0 > DEFAULT_CUT)
    if above.size:
        raise MeasurementError(path, f"drop height {h0[above[0]]:.4g} l_c is above the stability limit {DEFAULT_CUT:.4f} l_c "
                                     f"({above.size} such): drops that tall drip (fit.cut_at_stability_limit)", row=int(above[0]) + 1)


def _check_stretched(cfg, m, where, exp):
    """A stretched-drop file: fixed columns (no column, unit, initial), read once, and a speed for every row."""
    from .calibration.drops import DEFAULT_REL_ERR, read_drops
    from .params import Experiment

    extra = sorted({"column", "unit", "initial"} & set(m))
    if extra:
        raise ValueError(f"{where}: {extra} do not apply to kind {STRETCHED_KIND} (its columns are fixed: data/README.md)")
    drops = read_drops(m["path"], lc_m=Experiment.from_mapping(exp).lc_m, rel_err=float(m.get("rel_err", DEFAULT_REL_ERR)))
    if drops.omega2_rpm is None and exp.get("omega2_rpm") is None:
        raise ValueError(f"{where}: {m['path']} has no omega2_rpm column and experiment {m['experiment']!r} no omega2_rpm")
    if drops.omega2_rpm is not None and (drops.omega2_rpm <= exp["omega1_rpm"]).any():
        row = int((drops.omega2_rpm <= exp["omega1_rpm"]).argmax()) + 1
        raise ValueError(f"{where}: {m['path']}, row {row}: omega2_rpm must exceed the experiment's omega1_rpm ({exp['omega1_rpm']})")


def _check_fit(cfg):
    """fit.initial is a drop set (a measurement of kind drops, not of hairs); the FEM fits have FEM points to
    fit: fit.beta_source fem some requested alpha in fit.fem_alpha_range, and (with fit.use_fem, which runs
    the eq3_bias study) the study's alpha~ grid a start below the end of the FEM surface."""
    fit = cfg["fit"]
    known = set(drop_sets(cfg)) | {PAPER_INITIAL}
    if fit["initial"] not in known:
        raise ValueError(f"config: fit.initial {fit['initial']!r} is not a drop set ({listed(sorted(known))})")
    if fit["beta_source"] == "fem" and not fit["use_fem"]:
        raise ValueError("config: fit.beta_source is fem but fit.use_fem is false")
    fem, (low, high) = cfg["fem"], fit["fem_alpha_range"]
    if fit["beta_source"] == "fem" and not _grid_meets(fem["alpha_step"], fem["alpha_max"], low, high):
        # rtgel.stats.beta_from_curve fits the curves' points with 0 < alpha in the range
        raise ValueError(f"config: fit.fem_alpha_range = [{low:g}, {high:g}] holds none of the FEM's requested alphas "
                         f"0, {fem['alpha_step']:g}, ..., {fem['alpha_max']:g} above 0 (fem.alpha_step, fem.alpha_max): "
                         "fit.beta_source fem would have no FEM point to fit beta to")
    end = fem["alpha_max"] / STABILITY_LIMIT_H0
    if fit["use_fem"] and fit["fem_extrapolate"] == "none" and not cfg["eq3_bias"]["alpha_tilde_min"] < end:
        # the surface covers a drop x up to alpha = alpha~ x <= fem.alpha_max, and the study's drops reach the cut
        raise ValueError(f"config: eq3_bias.alpha_tilde_min = {cfg['eq3_bias']['alpha_tilde_min']:g} is not below the FEM "
                         f"surface's end, which is at most fem.alpha_max / {STABILITY_LIMIT_H0} = {end:.4g} (the largest drop "
                         "of the study reaches the stability limit)")


def _grid_meets(step, alpha_max, low, high) -> bool:
    """Some alpha i * step (0 < i * step <= alpha_max, rtgel.fem.curves.alpha_grid) lies in [low, high]."""
    first = max(1, math.ceil(low / step - 1e-9))
    return first * step <= min(high, alpha_max) * (1 + 1e-12)


def _check_job_keys(cfg):
    """Distinct drops of the shape family get distinct FEM job keys (h%g keeps six digits)."""
    keys = {}
    for v in cfg["shapes"]["h0_over_lc"]:
        key = f"h{float(v):g}"
        if key in keys:
            raise ValueError(f"config: shapes.h0_over_lc: {keys[key]} and {v} both give the job key {key!r} "
                             "(six significant digits); keep one or make them differ sooner")
        keys[key] = v


def _check_fem(cfg, drops=None):
    """The FEM's alpha grid exists and holds every alpha it is to save (rtgel.fem.curves drops any other);
    the element-size floor is below its cap (else the cap alone sets the size); a bubble element has the
    fem.mesh.order it is defined for (its only order); the cell is wider than the foot of every drop run
    with it (`drops`; default every drop of the main section, config_limits.fem_drops); the elastic law has
    the parameter it takes and no other (the schema bounds each parameter). The grid's size is checked in
    rtgel.config_limits."""
    fem = cfg["fem"]
    material_from_config(fem)
    n = load_points(fem["alpha_max"], fem["alpha_step"], "fem", MAX_LOAD_POINTS)
    for k, a in enumerate(fem["save_alpha"]):
        # the grid's alphas are round(i * step, 12) (rtgel.fem.curves.alpha_grid)
        i = min(max(round(a / fem["alpha_step"]), 0), n - 1)
        if not abs(round(i * fem["alpha_step"], 12) - a) <= 1e-12:
            raise ValueError(f"config: fem.save_alpha[{k}] = {a} is not one of the requested alphas "
                             f"0, {fem['alpha_step']:g}, ..., {fem['alpha_max']:g} (fem.alpha_step, fem.alpha_max)")
    mesh = fem["mesh"]
    if mesh["maxh_min"] > mesh["maxh_max"]:
        raise ValueError(f"config: fem.mesh.maxh_min ({mesh['maxh_min']}) must not exceed fem.mesh.maxh_max ({mesh['maxh_max']})")
    if mesh.get("base_zone_r", 0) > 0 and mesh.get("base_zone_h", 0) <= 0:
        # a zone with a radius but no element size would be left out silently
        raise ValueError(f"config: fem.mesh.base_zone_r = {mesh['base_zone_r']} asks for a base zone, so "
                         f"fem.mesh.base_zone_h (its element size, l_c) must be given and positive")
    element = fem.get("element", "taylor_hood")
    if element in BUBBLE_ELEMENTS and mesh["order"] != BUBBLE_ELEMENTS[element][0]:
        k, bubble, pressure = BUBBLE_ELEMENTS[element]
        raise ValueError(f"config: fem.mesh.order = {mesh['order']}: fem.element {element} (P{k} + bubbles of order {bubble} / "
                         f"discontinuous P{pressure}) is an order-{k} element, so fem.mesh.order must be {k}")
    _check_thresholds(fem)
    radius = fem.get("cell_radius", DEFAULT_CELL_RADIUS)
    for h0 in fem_drops(cfg) if drops is None else drops:
        if not radius > foot_radius_bound(h0):
            raise ValueError(f"config: fem.cell_radius = {radius} is not wider than the foot of the drop h0 = {h0:g} l_c "
                             f"(at least {foot_radius_bound(h0):.4f} l_c, Eq. 5): its cell cannot be built")


def _check_thresholds(fem):
    """The refinement's thresholds inside the validity band (docs/physics.md#adaptive-refinement): an element
    is refined where its sampled det F leaves [1/j_threshold, j_threshold], so at or beyond j_factor the
    point is invalid before any refinement is asked for, and the curve stops at `resolution` unrefined."""
    from .fem.adapt import AdaptSettings
    from .fem.continuation import ContinuationSettings

    adapt = fem.get("adapt") or {}
    j_factor = (fem.get("continuation") or {}).get("j_factor", ContinuationSettings.j_factor)
    for key in ("j_threshold", "mark_threshold"):
        value = adapt.get(key, getattr(AdaptSettings, key))
        if not value < j_factor:
            raise ValueError(f"config: fem.adapt.{key} = {shown(value)} must lie below fem.continuation.j_factor = {j_factor:g}, "
                             "inside the validity band: det F beyond it makes the point invalid before a refinement")


def _check_sensitivity(cfg, variants_memo=None):
    """The sensitivity stage: distinct variant names (they name files, so not only in case), drops of
    the shape family (whose shapes the jobs read), and each variant's merged `fem` section as good as
    the main one: the schema read strictly, the job sizes and the cross-checks of `fem`, refused
    naming the variant. `variants_memo`: remembers the variants' schema checks
    (rtgel.config_values.check_sections_strictly)."""
    sens = cfg["sensitivity"]
    names = sensitivity_variants(cfg)
    same = _repeated(names, str.casefold)
    if same:
        raise ValueError(f"config: sensitivity.variants: names {listed(same)} appear twice or differ only in case (they name result files)")
    taken = sorted({n for n in names if n.casefold() in RESERVED_ENTRIES})
    if taken:
        raise ValueError(f"config: sensitivity.variants: names {listed(taken)} are taken by the error budget's own entries "
                         f"{sorted(RESERVED_ENTRIES)} and the sensitivity figure's default curve: choose others")
    family = set(shape_keys(cfg["shapes"]))
    for k, h0 in enumerate(sens["h0_over_lc"]):
        if f"h{float(h0):g}" not in family:
            raise ValueError(f"config: sensitivity.h0_over_lc[{k}] = {h0} is not one of shapes.h0_over_lc "
                             f"{listed(cfg['shapes']['h0_over_lc'])} (the stage reruns drops of the shape family)")
    shown = cfg["plotting"].get("sensitivity", {}).get("h0_over_lc", 1.0)
    if f"h{float(shown):g}" not in set(sensitivity_keys(cfg)):
        raise ValueError(f"config: plotting.sensitivity.h0_over_lc = {shown} is not one of sensitivity.h0_over_lc "
                         f"{listed(sens['h0_over_lc'])} (the figure draws a drop of the stage; default 1.0)")
    merged = [variant_fem(cfg, name) for name in names]
    # the keys each variant overrides, merged (the others passed with the whole config)
    check_sections_strictly([("fem", {key: fem[key] for key in sens["variants"][k]["fem"]}, ("sensitivity", "variants", k, "fem"))
                             for k, fem in enumerate(merged)], variants_memo)
    for k, (name, fem) in enumerate(zip(names, merged)):
        try:
            check_job_sizes({**cfg, "fem": fem})
            _check_fem({**cfg, "fem": fem}, drops=sens["h0_over_lc"])
        except (ValueError, ArithmeticError) as exc:  # an overflow too is named by its variant
            raise ValueError(f"config: sensitivity.variants[{k}] ({name}): {str(exc).removeprefix('config: ')}") from None


def _experiment_of(cfg, key, name, need_omega2=False):
    """The experiment a figure names, checked: it exists and, for a stretching jump, has omega2_rpm."""
    if name not in cfg["experiments"]:
        raise ValueError(f"config: {key} = {name!r} is not one of experiments: {listed(sorted(cfg['experiments']))}")
    exp = cfg["experiments"][name]
    if need_omega2 and exp.get("omega2_rpm") is None:
        raise ValueError(f"config: {key} = {name!r}: that experiment has no omega2_rpm, the speed that stretches the drops")
    return exp


def _check_data_file(key, path):
    """A data file a config key names is a regular file (not missing, a FIFO or a device), named by key."""
    from .measurements import MAX_FILE_BYTES, MeasurementError, require_regular_file

    if path is not None:
        _outside_results(key, path)
        try:
            require_regular_file(path, "data file", MAX_FILE_BYTES)
        except MeasurementError as exc:
            raise ValueError(f"config: {key}: {exc}") from None


def _check_measured_points(key, figure, path):
    """A figure's file of measured points holds the columns the figure draws (rtgel.measured_points), read
    from its header as the measurement files are read (rtgel.measurements.table), named by key."""
    from .measured_points import missing_message
    from .measurements import MeasurementError, table

    if path is None:
        return
    try:
        header, _ = table(path)
    except MeasurementError as exc:
        raise ValueError(f"config: {key}: {exc}") from None
    if problem := missing_message(figure, path, header):
        raise ValueError(f"config: {key}: {problem}")


def _check_figures(cfg):
    """The experiments, hair sets and drops the figures name exist; the speed steps are speed-ups within
    rtgel.ranges.SPEED, the stretching figure's G within rtgel.ranges.MODULUS."""
    from .ranges import MODULUS, SPEED

    figs, hairs = cfg["figures"], hair_sets(cfg)
    _experiment_of(cfg, "figures.drop_to_hair.experiment", figs["drop_to_hair"]["experiment"], need_omega2=True)
    sources = {"figures.drop_to_hair.G_from": figs["drop_to_hair"]["G_from"]}
    # the schema refuses an empty list and a repeated set
    sources.update({f"plotting.fem_vs_model.datasets[{k}]": name for k, name in enumerate(fem_vs_model_sets(cfg))})
    for key, name in sources.items():
        if name not in hairs:
            raise ValueError(f"config: {key} = {name!r} is not a hair set: {listed(hairs)}")
    if cfg["fit"]["use_fem"] and not fem_vs_model_sets(cfg):
        raise ValueError("config: plotting.fem_vs_model.datasets is not set: list the hair sets the figure fem_vs_model "
                         f"draws with fit.use_fem true, one panel each, from {listed(hairs)}")
    if figs["drop_to_hair"]["G_fit"] == "fem" and not cfg["fit"]["use_fem"]:
        raise ValueError("config: figures.drop_to_hair.G_fit is fem but fit.use_fem is false (no FEM fit of G)")
    st = figs["stretching"]
    MODULUS.require(st["G_Pa"], "config: figures.stretching.G_Pa")
    for k, w in enumerate(st["omega_steps_rpm"]):
        SPEED.require(w, f"config: figures.stretching.omega_steps_rpm[{k}]")
    w1 = _experiment_of(cfg, "figures.stretching.experiment", st["experiment"])["omega1_rpm"]
    slow = [w for w in st["omega_steps_rpm"] if not w > w1]
    if slow:
        raise ValueError(f"config: figures.stretching.omega_steps_rpm {listed(slow)} must exceed the experiment's omega1_rpm ({w1}): "
                         "each step is a speed-up")
    for name in ("lambda_alpha", "stretching"):
        _check_data_file(f"figures.{name}.measured", figs[name]["measured"])
        _check_measured_points(f"figures.{name}.measured", name, figs[name]["measured"])
    shown = cfg["plotting"].get("stretching", {}).get("shown_h0_over_lc")
    if shown is not None and not any(abs(shown - h) <= 1e-9 * h for h in st["h0_over_lc"]):
        raise ValueError(f"config: plotting.stretching.shown_h0_over_lc = {shown} is not one of "
                         f"figures.stretching.h0_over_lc {listed(st['h0_over_lc'])}")


def _check_fem3d(cfg):
    """The 3D check as the FEM stage: its alpha grid a multiple of its step (rtgel.config_limits), its
    element-size floor below the cap, and its own elastic law, if it has one, with the parameter that
    law takes and no other (absent, it runs fem.material's, checked in _check_fem)."""
    if cfg["fem3d"].get("material") is not None:
        from .fem.material import Material

        Material.from_config(cfg["fem3d"]["material"], key="fem3d.material")
    mesh = {**WEDGE_SPEC_DEFAULTS, **cfg["fem3d"]["mesh"]}
    h_min, h_max = mesh["h_min"], mesh["h_max"]
    if h_min > h_max:
        raise ValueError(f"config: fem3d.mesh.h_min ({h_min}) must not exceed fem3d.mesh.h_max ({h_max})")


#: The plotting keys naming a matplotlib colormap, and those naming a colour.
COLORMAP_KEYS = ("colormap", "energy_colormap")
COLOR_KEYS = ("fill_color",)


def _colour_settings(plotting):
    """(dotted key, 'colormap' or 'colour', value) of every colour setting of the plotting section."""
    sections = {"": plotting, **{f"{k}.": v for k, v in plotting.items() if isinstance(v, dict)}}
    for prefix, settings in sections.items():
        for key, value in settings.items():
            if key in COLORMAP_KEYS + COLOR_KEYS:
                yield f"plotting.{prefix}{key}", "colormap" if key in COLORMAP_KEYS else "colour", value


def check_colours(plotting, memo=None) -> None:
    """ValueError naming the first colour or colormap of the plotting section that matplotlib does not
    know (here, not as a traceback in the figure job); matplotlib.colors and its colormap registry
    only, never pyplot. `memo`: a JSON file remembering the names this matplotlib accepted, so that a
    start-up whose names are all remembered does not import matplotlib (0.1-0.3 s of every no-op run,
    docs/design.md#start-up)."""
    settings = list(_colour_settings(plotting))
    key = installation_id("matplotlib")
    remembered = read_memo(memo).get(key)
    known = {tuple(x) for x in remembered if isinstance(x, list)} if isinstance(remembered, list) else set()
    if all((kind, value) in known for _, kind, value in settings):
        return
    from matplotlib import colormaps
    from matplotlib.colors import is_color_like

    for where, kind, value in settings:
        if kind == "colormap" and value not in colormaps:
            raise ValueError(f"config: {where} = {value!r} is not a matplotlib colormap "
                             f"(e.g. viridis, magma, cividis; matplotlib.colormaps lists them)")
        if kind == "colour" and not is_color_like(value):
            raise ValueError(f"config: {where} = {value!r} is not a matplotlib colour (a name such as 'tab:blue', "
                             "'#4477aa' or 'C0')")
    if memo is not None:
        write_memo(memo, {key: sorted(known | {(kind, value) for _, kind, value in settings})})


