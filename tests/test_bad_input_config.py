"""Bad config values stop the workflow at start-up, naming the key (before any job runs).

The start-up checks are the schema validation (workflow/schemas/config.schema.yaml, read strictly by
rtgel.config_values.apply_schema from the Snakefile) and rtgel.config.check_config (called from
workflow/rules/common.smk); the fast tests call both the same way, without a workflow (the schema
parsed once). The slow ones run `snakemake --dry-run` to show the same messages there.
"""

import copy
import os
from functools import lru_cache
from pathlib import Path

import pytest
import yaml
from jsonschema import Draft202012Validator

from conftest import ROOT, run_snakemake
from conftest import tiny_config as _tiny_config
from rtgel.config import check_config
from rtgel.config_values import apply_schema, check_config_files, key_path, read_workflow_config

SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"
NAN, INF = float("nan"), float("inf")


@lru_cache(maxsize=1)
def _schema_validator():
    return Draft202012Validator(yaml.safe_load(SCHEMA.read_text()))


@lru_cache(maxsize=1)
def _tiny():
    return _tiny_config()


def tiny_config():
    """A fresh copy of the tests' tiny configuration (read once)."""
    return copy.deepcopy(_tiny())


def start_up(cfg):
    """What the workflow does with a config before any job (the Snakefile): validate against the schema
    with its defaults (rtgel.config_values.apply_schema), then cross-check."""
    apply_schema(cfg)
    check_config(cfg)


def refusal(cfg) -> str:
    with pytest.raises(Exception) as info:
        start_up(cfg)
    return str(info.value)


def named(msg, path) -> bool:
    """The message names the key: as rtgel.config does (shapes.h0_over_lc[1]) or as the schema's
    validator does (instance['shapes']['h0_over_lc'][1])."""
    return key_path(path) in msg or "instance" + "".join(f"[{p!r}]" for p in path) in msg


def edited(path, value):
    cfg = tiny_config()
    *parents, last = path
    node = cfg
    for key in parents:
        node = node[key]
    node[last] = value
    return cfg


def _numeric_leaves(node, path=()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _numeric_leaves(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _numeric_leaves(v, path + (i,))
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield path, node


NUMERIC_KEYS = list(_numeric_leaves(tiny_config()))
INTEGER_KEYS = [(p, v) for p, v in NUMERIC_KEYS if isinstance(v, int)]


# ------------------------------------------------------------------ the cases, one test each


@pytest.mark.parametrize("path, value, key", [
    (("experiments", "fig1_vps8", "R_m"), INF, "experiments.fig1_vps8.R_m"),
    (("fem", "alpha_max"), INF, "fem.alpha_max"),
    (("shapes", "h0_over_lc"), [0.5, NAN], "shapes.h0_over_lc[1]"),
    (("fit", "ci_level"), NAN, "fit.ci_level"),
    (("figures", "stretching", "G_Pa"), INF, "figures.stretching.G_Pa"),
])
def test_yaml_nan_and_inf_are_refused_naming_the_key(path, value, key):
    """`.nan`/`.inf` pass exclusiveMinimum/maximum (every comparison with NaN is false)."""
    msg = refusal(edited(path, value))
    assert key in msg and "finite" in msg


@pytest.mark.parametrize("path, value", [
    (("instability", "n_omega1"), 5.0), (("shapes", "n_profile_points"), 41.0), (("fem", "mesh", "order"), 2.0),
])
def test_integer_key_written_as_float_is_refused(path, value):
    """jsonschema counts 5.0 as an integer; the jobs then fail with a TypeError."""
    msg = refusal(edited(path, value))
    assert key_path(path) in msg and "integer" in msg


@pytest.mark.parametrize("path, value", [
    (("fit", "alpha_tilde_bounds"), [60.0, 0.001]),
    (("fit", "fem_alpha_range"), [6.0, 0.0]),
    (("instability", "omega1_rpm_range"), [1000.0, 100.0]),
])
def test_reversed_pair_is_refused(path, value):
    """A reversed alpha~ bracket made every fit_G job write NaN alpha~ and G."""
    msg = refusal(edited(path, value))
    assert key_path(path) in msg and "increasing" in msg


@pytest.mark.parametrize("path, value, words", [
    (("figures", "drop_to_hair", "experiment"), "nope", ["figures.drop_to_hair.experiment", "'nope'"]),
    (("figures", "drop_to_hair", "experiment"), "fig2_pdms", ["figures.drop_to_hair.experiment", "omega2_rpm"]),
    (("figures", "stretching", "experiment"), "nope", ["figures.stretching.experiment", "'nope'"]),
    (("figures", "drop_to_hair", "G_from"), "nope", ["figures.drop_to_hair.G_from", "hair set"]),
    (("plotting", "fem_vs_model", "datasets"), ["synthetic_fig4b_vps8", "nope"], ["plotting.fem_vs_model.datasets[1]", "'nope'", "hair set"]),
    (("fit", "initial"), "nope", ["fit.initial", "drop set"]),
    (("plotting", "stretching", "shown_h0_over_lc"), 5.0, ["plotting.stretching.shown_h0_over_lc", "figures.stretching.h0_over_lc"]),
    (("figures", "stretching", "omega_steps_rpm"), [300.0, 600.0], ["omega_steps_rpm", "omega1_rpm"]),
])
def test_unresolved_cross_reference_is_named(path, value, words):
    """A figure's experiment, hair set or drop is resolved at start-up, not by a KeyError in a rule."""
    msg = refusal(edited(path, value))
    assert all(w in msg for w in words), msg


def test_unknown_melt_of_an_experiment_is_named():
    cfg = tiny_config()
    cfg["experiments"]["fig1_vps8"]["melt"] = "honey"
    assert "experiments.fig1_vps8.melt" in refusal(cfg)


def test_G_fit_fem_without_the_fem_is_refused():
    cfg = edited(("fit", "use_fem"), False)
    cfg["fit"]["beta_source"] = "shapes"
    cfg["figures"]["drop_to_hair"]["G_fit"] = "fem"
    assert "figures.drop_to_hair.G_fit" in refusal(cfg)


def test_h0_values_sharing_a_job_key_are_refused():
    """0.5 and 0.5000001 both format to the FEM job key h0.5 (%g): one curve would stand for two drops."""
    msg = refusal(edited(("shapes", "h0_over_lc"), [0.5, 0.5000001]))
    assert "shapes.h0_over_lc" in msg and "'h0.5'" in msg


@pytest.mark.parametrize("path, value", [
    (("shapes", "h0_over_lc"), [0.5, 0.5]),
    (("figures", "stretching", "h0_over_lc"), [0.75, 0.75]),
    (("figures", "drop_to_hair", "h0_over_lc"), [1.0, 1.0]),
    (("figures", "stretching", "omega_steps_rpm"), [600.0, 600.0]),
    (("cylinders_R_m",), [0.0636, 0.0636]),
    (("fem", "save_alpha"), [2.0, 2.0]),
])
def test_duplicate_list_entries_are_refused(path, value):
    """A repeated drop, speed or radius would give two rows with the same coordinate."""
    assert "non-unique" in refusal(edited(path, value))


@pytest.mark.parametrize("edit, words", [
    (lambda c: c["fem"].update(alpha_step=0.3), ["fem.alpha_max", "alpha_step"]),
    (lambda c: c["fem"].update(save_alpha=[1.25]), ["fem.save_alpha[0]", "requested alphas"]),
    (lambda c: c["fem"]["mesh"].update(maxh_min=1.0), ["fem.mesh.maxh_min", "maxh_max"]),
    (lambda c: c["fem"].update(element="p3bubble_p2disc"), ["fem.mesh.order", "p3bubble_p2disc", "must be 3"]),
    (lambda c: c["fem"]["mesh"].update(base_zone_r=1.5, base_zone_z=0.05), ["fem.mesh.base_zone_h", "base_zone_r"]),
    (lambda c: c["fem"]["mesh"].update(base_zone_r=1.5, base_zone_h=0.0), ["fem.mesh.base_zone_h", "positive"]),
    (lambda c: c["shapes"].update(h0_over_lc=[0.5, 3.0]), ["3.0", "maximum"]),
])
def test_fem_and_shape_settings_that_a_job_would_drop_or_fail_on(edit, words):
    """Before: the alpha grid failed in every FEM job, an off-grid save alpha was silently not saved, a floor
    above the cap was silently ignored, a drop above the stability limit failed in the shapes job, the
    order-3 element on an order-2 mesh failed in every FEM job (the schema takes the element: the
    refusal is the cross-check's, by key), a base zone with a radius but no element size was left out."""
    cfg = tiny_config()
    edit(cfg)
    msg = refusal(cfg)
    assert all(w in msg for w in words), msg


def test_measurement_named_paper_is_refused(tmp_path):
    """'paper' as an initial set means the paper's mu, sigma: a drop file of that name would be ambiguous."""
    path = tmp_path / "d.csv"
    path.write_text("h0_over_lc\n1.0\n1.2\n")
    cfg = tiny_config()
    cfg["measurements"] = [{"name": "paper", "path": str(path), "kind": "drops", "experiment": "fig1_vps8"}]
    assert "'paper' is reserved" in refusal(cfg)


@pytest.mark.parametrize("names, words", [(["mine", "mine"], "duplicate names"), (["Mine", "mine"], "differ only in case")])
def test_measurements_sharing_a_result_file_are_refused(tmp_path, names, words):
    """Two declared files named alike would write one results/fits/G_<name>.nc (a case-insensitive disk folds case)."""
    path = tmp_path / "h.csv"
    path.write_text("h_over_lc\n1.0\n1.2\n")
    cfg = tiny_config()
    cfg["measurements"] = [{"name": n, "path": str(path), "kind": "hairs", "experiment": "fig1_vps8"} for n in names]
    assert words in refusal(cfg)


def test_duplicate_key_in_the_config_file_is_refused(tmp_path):
    """YAML keeps the last of two equal keys: a second fig1_vps8 would silently replace the first."""
    text = yaml.safe_dump(tiny_config(), sort_keys=False)
    text = text.replace("experiments:\n", "experiments:\n  fig1_vps8:\n    melt: PDMS\n    R_m: 0.03\n    omega1_rpm: 100.0\n", 1)
    path = tmp_path / "config.yaml"
    path.write_text(text)
    with pytest.raises(ValueError, match=r"line \d+: config: key 'fig1_vps8' appears twice"):
        check_config_files([path])


def test_shipped_config_file_has_no_duplicate_key():
    check_config_files([ROOT / "config.yaml"])


class _Workflow:
    """What Snakemake 9's Workflow.configfile reads and writes of its workflow: the command line's
    config (its `overwrite_config`, --configfile files' content and --config merged), the config it
    starts with (a copy of that), the list of config files, the module modifier."""

    def __init__(self, overwrite_config, cli_files=(), replace=False):
        from types import SimpleNamespace

        self.modifier = SimpleNamespace(skip_configfile=False)
        self.config_settings = SimpleNamespace(overwrite_config=overwrite_config, replace_workflow_config=replace,
                                               configfiles=list(cli_files))
        self.configfiles = list(cli_files)
        self.globals = {"config": copy.deepcopy(overwrite_config)}
        self.pathvars = SimpleNamespace(update=lambda _: None)  # the schema refuses a `pathvars` key

    @property
    def config(self):
        return self.globals["config"]

    @property
    def overwrite_configfiles(self):
        return self.config_settings.configfiles


@pytest.mark.parametrize("overwrite, replace", [
    ({}, False),  # a bare run
    ({"fit": {"ci_level": 0.9}, "plotting": {"dpi": 80}}, False),  # --config over nested keys
    ({"instability": {"n_omega1": 7}}, True),  # --replace-workflow-config
])
def test_the_config_file_read_once_gives_the_config_snakemakes_configfile_gives(tmp_path, overwrite, replace):
    """Reference: Snakemake's own Workflow.configfile (`configfile:`, its pure-Python YAML reader and
    its merges) on the same file and command line. read_workflow_config must give the same config, key
    order included (Snakemake compares params by their repr), and list the file the same way."""
    import snakemake.api  # noqa: F401 (snakemake.workflow imported first is a circular import)
    from snakemake.workflow import Workflow

    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(tiny_config(), sort_keys=False))
    theirs, ours = _Workflow(copy.deepcopy(overwrite), replace=replace), _Workflow(copy.deepcopy(overwrite), replace=replace)
    Workflow.configfile(theirs, str(path))
    read_workflow_config(ours, str(path))
    assert repr(ours.config) == repr(theirs.config) and ours.configfiles == theirs.configfiles == [str(path)]


def test_a_missing_config_file_is_refused_unless_the_command_line_gives_the_config(tmp_path):
    """As Snakemake's `configfile:`: no config.yaml is an error naming it, unless --configfile gave a config."""
    from snakemake.exceptions import WorkflowError

    with pytest.raises(WorkflowError, match="configfile .*config.yaml but it is not present"):
        read_workflow_config(_Workflow({}), str(tmp_path / "config.yaml"))
    given = _Workflow({"fit": {"ci_level": 0.9}}, cli_files=[tmp_path / "mine.yaml"])
    read_workflow_config(given, str(tmp_path / "config.yaml"))
    assert given.config == {"fit": {"ci_level": 0.9}} and given.configfiles == [tmp_path / "mine.yaml"]


def test_a_config_file_without_keys_is_refused_naming_it(tmp_path):
    """An empty file (YAML: null) or a list at the top has no config keys; Snakemake's reader refused it too."""
    path = tmp_path / "config.yaml"
    for text in ("", "- 1\n- 2\n"):
        path.write_text(text)
        with pytest.raises(ValueError, match="config.yaml must hold a mapping of keys at its top level"):
            read_workflow_config(_Workflow({}), str(path))


def test_the_config_file_read_once_refuses_a_key_written_twice(tmp_path):
    """The single read keeps the duplicate-key check that the second read made."""
    path = tmp_path / "config.yaml"
    path.write_text("fit:\n  ci_level: 0.9\nfit:\n  ci_level: 0.95\n")
    with pytest.raises(ValueError, match=r"line 3: config: key 'fit' appears twice"):
        read_workflow_config(_Workflow({}), str(path))


def test_the_schema_validator_alone_takes_5_0_as_an_integer():
    """Why rtgel.config_values re-reads the schema strictly: the validator Snakemake uses accepts 5.0 where
    the schema says integer (and NaN where it says a positive number)."""
    _schema_validator().validate(edited(("instability", "n_omega1"), 5.0))
    _schema_validator().validate(edited(("experiments", "fig1_vps8", "R_m"), NAN))


# ------------------------------------------------------------------ the principles, over every key


@pytest.mark.parametrize("path", [p for p, _ in NUMERIC_KEYS], ids=[key_path(p) for p, _ in NUMERIC_KEYS])
def test_every_number_must_be_finite_naming_its_key(path):
    """Principle: every number from the config is checked finite before any job runs, with the key named."""
    msg = refusal(edited(path, NAN))
    assert named(msg, path), msg


#: The numbers of the config a huge value cannot harm, and why (every other one has a range that means something).
HARMLESS_HUGE = {
    "synthetic.seed": "a generator's seed: any integer",
    "eq3_bias.seed": "a generator's seed: any integer",
    "fit.fem_alpha_range[1]": "the upper end of the alphas the FEM beta fit takes: beyond fem.alpha_max it takes them all",
    "fem.mesh.maxh_rel": "an element size capped by fem.mesh.maxh_max (and the other way round): a coarse mesh, flagged by validity",
    "fem.mesh.maxh_max": "an element size capped by fem.mesh.maxh_rel: a coarse mesh, flagged by validity",
    "fem.mesh.root_zone_r": "a zone wider than the cell is the whole cell",
    "fem.mesh.root_zone_z": "a zone higher than the drop is the whole drop",
    "fem.mesh.root_zone_hmin": "an element size capped by the drop's own",
    "fem.adapt.max_refinements": "bounded by fem.adapt.max_dofs, which the job sizes check",
    "fem3d.mesh.h_drop_rel": "an element size capped by fem3d.mesh.h_max (and the other way round)",
    "fem3d.mesh.h_max": "an element size capped by fem3d.mesh.h_drop_rel",
    "fem3d.mesh.h_film": "the film's element size capped by its thickness",
    "archive.compare.atol": "a tolerance in the units of each variable: no bound fits them all (rtol has one, below 1)",
}


@pytest.mark.parametrize("path", [p for p, _ in NUMERIC_KEYS if key_path(p) not in HARMLESS_HUGE],
                         ids=[key_path(p) for p, _ in NUMERIC_KEYS if key_path(p) not in HARMLESS_HUGE])
def test_every_number_has_a_range_naming_its_key(path):
    """Principle: a finite but absurd number (1e300, or an integer of 301 digits) is refused at start-up by its
    key, not passed to a job that overflows, runs forever or fails in a library (before: Gent's J_m, the
    refinement thresholds, Fig. 4F's axes, the scale bars, threads and more passed at 1e300)."""
    value = dict(NUMERIC_KEYS)[path]
    msg = refusal(edited(path, 10**300 if isinstance(value, int) else 1e300))
    # named by its key, by the pair it is one end of (a range must increase), or refused by a job's size with
    # the estimate (a film 1e300 l_c thick asks for a mesh of 1e302 triangles)
    assert named(msg, path) or named(msg, path[:-1]) or "more than the limit" in msg, msg


def test_the_harmless_huge_numbers_are_keys_of_the_config():
    """The exceptions above name keys that exist, so that none hides a typo."""
    assert set(HARMLESS_HUGE) <= {key_path(p) for p, _ in NUMERIC_KEYS}


@pytest.mark.parametrize("path", [p for p, _ in INTEGER_KEYS], ids=[key_path(p) for p, _ in INTEGER_KEYS])
def test_every_integer_must_be_an_int_naming_its_key(path):
    """Principle: integers are integers (a count written 5.0 is refused, not truncated or failed on in a job)."""
    value = dict(INTEGER_KEYS)[path]
    msg = refusal(edited(path, float(value)))
    assert named(msg, path) and "integer" in msg, msg


def test_the_tiny_and_shipped_configs_pass():
    """The checks refuse only bad input: the configurations the tests and the paper's run use pass."""
    from conftest import load_config

    start_up(tiny_config())
    start_up(load_config())


def test_the_shipped_overlays_pass_merged_as_configfile_merges_them():
    """Every overlay in configs/ (e.g. configs/fem_reach.yaml), merged over config.yaml as
    `--configfile` merges it (snakemake.utils.update_config, the merge the Snakefile uses), passes the
    start-up checks (the schema refuses a misspelt key in `fem` and its subsections) and changes the
    config: an overlay that merged to config.yaml itself would be no preset."""
    from conftest import load_config, overlaid_config

    overlays = sorted((ROOT / "configs").glob("*.yaml"))
    assert overlays
    for path in overlays:
        cfg = overlaid_config(path)
        assert cfg != load_config(), path.name
        start_up(cfg)


# ------------------------------------------------------------------ the same at workflow start-up


@pytest.mark.slow
@pytest.mark.parametrize("edit, words", [
    (lambda c: c["experiments"]["fig1_vps8"].update(R_m=INF), ["experiments.fig1_vps8.R_m", "finite"]),
    (lambda c: c["instability"].update(n_omega1=5.0), ["instability.n_omega1", "integer"]),
    (lambda c: c["fit"].update(alpha_tilde_bounds=[60.0, 0.001]), ["fit.alpha_tilde_bounds", "increasing"]),
    (lambda c: c["figures"]["drop_to_hair"].update(experiment="nope"), ["figures.drop_to_hair.experiment", "'nope'"]),
    (lambda c: c["fem3d"].update(material={"law": "mooney_rivlin"}), ["fem3d.material.c2_ratio", "required"]),
])
def test_dry_run_stops_at_start_up_naming_the_key(tmp_path, edit, words):
    """Before: a dry run passed (and a real one ran jobs, writing NaN, or failed late without the key)."""
    cfg = copy.deepcopy(tiny_config())
    edit(cfg)
    proc = run_snakemake(tmp_path, cfg, "-n", "all", check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and all(w in out for w in words), out[-2000:]
    assert not (tmp_path / "results").exists()


@pytest.mark.parametrize("path, value, words", [
    (("synthetic", "hair_model"), "fe", ["'fe' is not one of ['eq3', 'fem']"]),
    (("eq3_bias", "seeds"), 0, ["= 0 is refused (minimum 1)"]),
    (("eq3_bias", "n"), [380, 380], ["non-unique"]),
    (("eq3_bias", "n_alpha_tilde"), 1, ["= 1 is refused (minimum 2)"]),
    (("eq3_bias", "alpha_tilde_min"), 0.0, ["= 0.0 is refused (exclusiveMinimum 0)"]),
])
def test_bad_eq3_bias_and_hair_model_settings_are_refused_naming_the_key(path, value, words):
    """The Eq. 3 study's grid and draws, and the synthetic hair model, stop at start-up, not in the job."""
    msg = refusal(edited(path, value))
    assert named(msg, path) and all(w in msg for w in words), msg


def _schema_range(node):
    """The rtgel.ranges.Range a schema node's numeric keywords give."""
    from rtgel.ranges import Range

    low_open = "exclusiveMinimum" in node
    high_open = "exclusiveMaximum" in node
    return Range(node.get("exclusiveMinimum", node.get("minimum")), node.get("exclusiveMaximum", node.get("maximum")),
                 low_open=low_open, high_open=high_open)


def test_the_config_ranges_of_fit_values_are_the_librarys():
    """Checked against rtgel.ranges, which the library and the CLI use: a value the config schema lets
    through for a fit (fit.ci_level, a stretched-drop set's rel_err, the betas) is one the library
    accepts, so none fails in a job after passing the start-up."""
    from rtgel.ranges import BETA, LEVEL, RELATIVE_ERROR

    schema = yaml.safe_load(SCHEMA.read_text())
    fraction = schema["$defs"]["fraction"]
    fit = schema["properties"]["fit"]["properties"]
    measurement = schema["properties"]["measurements"]["items"]["properties"]
    assert _schema_range(fit["ci_level"]) == LEVEL
    assert _schema_range(measurement["rel_err"]) == RELATIVE_ERROR
    assert fit["beta_value"]["$ref"] == "#/$defs/fraction" and _schema_range(fraction) == BETA


@pytest.mark.parametrize("value, words", [
    ([], ["should be non-empty"]),
    (["synthetic_fig4c_vps8", "synthetic_fig4c_vps8"], ["non-unique"]),
    (["synthetic_fig4b_vps8", "synthetic_fig4z_vps8"], ["datasets[1] = 'synthetic_fig4z_vps8' is not a hair set"]),
    ("synthetic_fig4b_vps8", ["is not of type 'array'"]),
    (None, ["plotting.fem_vs_model.datasets is not set", "fit.use_fem"]),
])
def test_bad_fem_vs_model_datasets_are_refused_naming_the_key(value, words):
    """The hair sets of figure fem_vs_model (one panel each) stop at start-up, not as a missing input of the rule:
    an empty list (no panel), a set twice (two panels of one set), a name that is no hair set, a single name
    instead of a list, and no list at all while the figure is made (fit.use_fem true)."""
    cfg = tiny_config()
    if value is None:
        del cfg["plotting"]["fem_vs_model"]["datasets"]
    else:
        cfg["plotting"]["fem_vs_model"]["datasets"] = value
    msg = refusal(cfg)
    assert "plotting.fem_vs_model.datasets" in msg and all(w in msg for w in words), msg


def test_fem_vs_model_datasets_may_be_unset_without_the_fem():
    """Without fit.use_fem the figure is not made, so its hair sets need not be named; any one hair set is a panel."""
    cfg = tiny_config()
    cfg["fit"].update(use_fem=False, beta_source="shapes")
    cfg["figures"]["drop_to_hair"]["G_fit"] = "eq3"
    del cfg["plotting"]["fem_vs_model"]["datasets"]
    start_up(cfg)
    cfg = tiny_config()
    cfg["plotting"]["fem_vs_model"]["datasets"] = ["synthetic_fig4d_vps8"]
    start_up(cfg)


@pytest.mark.parametrize("material, words", [
    ({"law": "gent", "J_m": -1.0}, ["fem.material.J_m", "exclusiveMinimum 0"]),
    ({"law": "gent", "J_m": INF}, ["fem.material.J_m", "finite"]),
    ({"law": "mooney_rivlin", "c2_ratio": 1.0}, ["fem.material.c2_ratio", "exclusiveMaximum 1"]),
    ({"law": "mooney_rivlin"}, ["fem.material.c2_ratio", "required for law mooney_rivlin"]),
    ({"law": "neo_hookean", "J_m": 20.0}, ["fem.material.J_m", "does not apply"]),
    ({"law": "ogden"}, ["fem.material.law", "'ogden'"]),
])
def test_bad_elastic_law_is_refused_at_start_up_naming_the_key(material, words):
    """fem.material: the schema bounds each parameter, rtgel.config pairs it with its law; both stop
    the workflow before any job, naming the key."""
    msg = refusal(edited(("fem", "material"), material))
    assert all(w in msg for w in words), msg


def test_the_shipped_elastic_law_and_the_others_pass_start_up():
    """The default neo-Hookean law, and each other law with its parameter, pass the start-up checks."""
    for material in ({"law": "neo_hookean"}, {"law": "mooney_rivlin", "c2_ratio": 0.2}, {"law": "gent", "J_m": 20.0}):
        start_up(edited(("fem", "material"), material))
    cfg = tiny_config()
    del cfg["fem"]["material"]
    start_up(cfg)
    assert cfg["fem"]["material"] == {"law": "neo_hookean"}  # the schema's default filled in


@pytest.mark.parametrize("material, words", [
    ({"law": "gent", "J_m": -1.0}, ["fem3d.material.J_m", "exclusiveMinimum 0"]),
    ({"law": "gent", "J_m": INF}, ["fem3d.material.J_m", "finite"]),
    ({"law": "gent"}, ["fem3d.material.J_m", "required for law gent"]),
    ({"law": "gent", "J_m": 20.0, "c2_ratio": 0.2}, ["fem3d.material.c2_ratio", "does not apply", "takes J_m"]),
    ({"law": "mooney_rivlin", "c2_ratio": 1.0}, ["fem3d.material.c2_ratio", "exclusiveMaximum 1"]),
    ({"law": "mooney_rivlin", "c2_ratio": -0.1}, ["fem3d.material.c2_ratio", "minimum 0"]),
    ({"law": "mooney_rivlin"}, ["fem3d.material.c2_ratio", "required for law mooney_rivlin"]),
    ({"law": "neo_hookean", "J_m": 20.0}, ["fem3d.material.J_m", "does not apply"]),
    ({"law": "ogden"}, ["fem3d.material.law", "'ogden'"]),
    ({"J_m": 20.0}, ["fem3d.material", "'law' is a required property"]),
    ({"law": "gent", "J_m": 20.0, "jm": 3.0}, ["fem3d.material", "'jm'"]),
])
def test_bad_elastic_law_of_the_3d_check_is_refused_at_start_up_naming_the_key(material, words):
    """fem3d.material as fem.material: the schema bounds each parameter, rtgel.config pairs it with its
    law; both stop the workflow before any job, naming the 3D check's key (not fem.material's)."""
    msg = refusal(edited(("fem3d", "material"), material))
    assert all(w in msg for w in words) and "config: fem.material" not in msg, msg


def test_the_3d_check_takes_its_own_elastic_law_or_else_that_of_fem():
    """fem3d.material, where given, is the law of the 3D check's job (each law with its parameter passes
    start-up); absent (the schema gives it no default), the job runs fem.material's law, the law of the
    axisymmetric model it checks, and its params hold that law, so a change of fem.material reruns it."""
    from rtgel.config import fem3d_check_settings, fem3d_params
    from rtgel.fem.material import Material

    for material in ({"law": "neo_hookean"}, {"law": "mooney_rivlin", "c2_ratio": 0.2}, {"law": "gent", "J_m": 20.0}):
        cfg = edited(("fem3d", "material"), material)
        cfg["fem"]["material"] = {"law": "gent", "J_m": 50.0}
        start_up(cfg)
        assert fem3d_params(cfg)["material"] == material
        assert fem3d_check_settings(fem3d_params(cfg))["material"] == Material(**material)
    cfg = edited(("fem", "material"), {"law": "mooney_rivlin", "c2_ratio": 0.2})
    start_up(cfg)
    assert "material" not in cfg["fem3d"]
    params = fem3d_params(cfg)
    assert params["material"] == {"law": "mooney_rivlin", "c2_ratio": 0.2} and "threads" not in params
    assert fem3d_check_settings(params)["material"] == Material("mooney_rivlin", c2_ratio=0.2)
    cfg = tiny_config()
    start_up(cfg)
    assert fem3d_check_settings(fem3d_params(cfg))["material"] == Material()  # the shipped default: neo-Hookean


def test_a_measurement_that_is_its_own_jobs_output_is_refused(tmp_path, monkeypatch):
    """Principle 2 (no output over an input): results/fits/G_<name>.csv is what fit_G writes for the measurement
    <name>. Declared as that measurement's path it passed the start-up, and the run deleted it (Snakemake removes a
    job's outputs before it runs) and then failed on the missing file. Refused before any job, naming the path."""
    monkeypatch.chdir(tmp_path)
    table = tmp_path / "results" / "fits" / "G_mine.csv"
    table.parent.mkdir(parents=True)
    table.write_text("h_over_lc\n" + "".join(f"{1.0 + 0.05 * i}\n" for i in range(40)))
    cfg = tiny_config()
    cfg["measurements"] = [{"name": "mine", "path": "results/fits/G_mine.csv", "kind": "hairs", "experiment": "fig1_vps8"}]
    msg = refusal(cfg)
    assert "measurements" in msg and "results/fits/G_mine.csv" in msg and table.exists(), msg


@pytest.mark.parametrize("make, words", [
    (lambda: "missing.tar.gz", ["archive.reference", "missing.tar.gz", "not found"]),
    (lambda: _file("results/archive/rtgel-results.tar.gz"), ["archive.reference", "the archive this run writes"]),
    (lambda: _folder("results"), ["archive.reference", "inside results/"]),
    (lambda: _fifo("ref.tar.gz"), ["archive.reference", "FIFO"]),
])
def test_a_reference_that_is_missing_or_an_output_of_the_run_is_refused(tmp_path, monkeypatch, make, words):
    """Principle 2 (no output over an input) and 4 (every section checked): the reference compare_reference
    reads exists, is no FIFO (which would block the job), and is neither the archive the run writes (the
    run would replace it) nor a folder inside results/ (the report is written there)."""
    monkeypatch.chdir(tmp_path)
    cfg = tiny_config()
    cfg["archive"].update(name="rtgel-results", reference=make())
    msg = refusal(cfg)
    assert all(w in msg for w in words), msg


def _file(path):
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_bytes(b"")
    return path


def _folder(path):
    Path(path).mkdir(parents=True, exist_ok=True)
    return path


def _fifo(path):
    os.mkfifo(path)
    return path


@pytest.mark.parametrize("path, value", [
    (("experiments", "fig1_vps8", "R_m"), 1e308),
    (("experiments", "fig1_vps8", "omega2_rpm"), 1e12),
    (("cylinders_R_m", 0), 1e-308),
    (("melts", "PDMS", "rho_kg_per_m3"), 1e-3),
])
def test_every_process_value_lies_in_the_range_the_commands_take(path, value):
    """Principle 1: the ranges of rtgel.ranges (density, surface tension, radius, speed) hold for the config's
    values as for the command line's options, refused by the dotted key with the range."""
    msg = refusal(edited(path, value))
    assert key_path(path) in msg and "must be a number in " in msg, msg


@pytest.mark.parametrize("key, value, interval", [("measurement_error", 2.0, "(0, 0.3]"), ("contamination", 0.9, "[0, 0.2)")])
def test_a_fit_setting_that_is_null_or_a_number_says_its_range(key, value, interval):
    """Principle 1: the schema's 'null or a number in a range' refusals state the range, not only the key."""
    msg = refusal(edited(("fit", key), value))
    assert f"fit.{key}" in msg and interval in msg, msg


@pytest.mark.parametrize("figure, header, missing", [
    ("stretching", "drop,h0_mm", "['omega_rpm', 'h_mm']"),
    ("stretching", "omega_rpm,h_mm", "['drop']"),
    ("lambda_alpha", "h0_over_lc,alpha", "['lambda']"),
    ("lambda_alpha", "h_mm", "['h0_over_lc', 'alpha', 'lambda']"),
])
def test_a_figures_measured_file_without_its_columns_is_refused_at_start_up(tmp_path, figure, header, missing):
    """Before, figures.stretching.measured: config.yaml passed the start-up and the figure job failed on its
    missing columns; now the header is read at start-up (rtgel.measured_points, as the figure reads it)."""
    path = tmp_path / "measured.csv"
    path.write_text(header + "\n" + ",".join("1" for _ in header.split(",")) + "\n")
    msg = refusal(edited(("figures", figure, "measured"), str(path)))
    assert f"figures.{figure}.measured: {path}: missing columns {missing}" in msg, msg


@pytest.mark.parametrize("figure, header", [
    ("stretching", "drop,omega_rpm,h_mm"),
    ("stretching", "drop,omega2_rpm,h_over_lc,h0_over_lc"),
    ("lambda_alpha", "h0_over_lc,alpha,lambda,alpha_err,lambda_err"),
])
def test_a_figures_measured_file_with_its_columns_passes_and_is_read_by_the_figure(tmp_path, figure, header):
    """What the start-up accepts the figure's reader reads (one definition of the columns, both ways)."""
    import importlib

    path = tmp_path / "measured.csv"
    path.write_text(header + "\n" + ",".join("1" for _ in header.split(",")) + "\n")
    start_up(edited(("figures", figure, "measured"), str(path)))
    table = importlib.import_module(f"rtgel.plotting.{figure}").read_measured(path)
    assert len(table) == 1 and ("omega_rpm" in table or figure == "lambda_alpha")
