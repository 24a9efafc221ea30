"""Config validation: a bad config stops before any job runs, with a message naming the key."""

import pytest

from conftest import run_snakemake, tiny_config


def _dry_run_error(tmp_path, cfg):
    proc = run_snakemake(tmp_path, cfg, "-n", "figures", check=False)
    assert proc.returncode != 0, "a bad config must stop the workflow"
    assert not (tmp_path / "results").exists(), "nothing may run on a bad config"
    return proc.stdout + proc.stderr


def test_shipped_config_is_valid(tmp_path):
    proc = run_snakemake(tmp_path, tiny_config(), "-n", "figures")
    assert "shapes" in proc.stdout


@pytest.mark.slow
def test_unknown_key_is_named(tmp_path):
    cfg = tiny_config()
    cfg["shapes"]["h0_over_l_c"] = [1.0]
    assert "'h0_over_l_c' was unexpected" in _dry_run_error(tmp_path, cfg)


@pytest.mark.slow
def test_negative_radius_is_named(tmp_path):
    cfg = tiny_config()
    name = next(iter(cfg["experiments"]))
    cfg["experiments"][name]["R_m"] = -0.0636
    out = _dry_run_error(tmp_path, cfg)
    assert "R_m" in out and "-0.0636" in out


@pytest.mark.slow
def test_wrong_type_is_named(tmp_path):
    cfg = tiny_config()
    cfg["shapes"]["n_profile_points"] = "many"
    out = _dry_run_error(tmp_path, cfg)
    assert "n_profile_points" in out and "'many' is not of type 'integer'" in out


@pytest.mark.slow
@pytest.mark.parametrize("section", ["shapes", "melts", "plotting"])
def test_missing_section_is_named(tmp_path, section):
    cfg = tiny_config()
    del cfg[section]
    assert f"'{section}' is a required property" in _dry_run_error(tmp_path, cfg)


@pytest.mark.slow
def test_unknown_melt_is_named(tmp_path):
    cfg = tiny_config()
    name = next(iter(cfg["experiments"]))
    cfg["experiments"][name]["melt"] = "honey"
    out = _dry_run_error(tmp_path, cfg)
    assert f"experiments.{name}.melt" in out and "honey" in out


# ------------------------------------------------------------------------- rtgel.config, without Snakemake


def _config():
    from conftest import load_config

    return load_config()


def _hairs(tmp_path, name="mine", text="h_over_lc\n1.0\n2.0\n", **extra):
    path = tmp_path / f"{name}.csv"
    path.write_text(text)
    return {"name": name, "path": str(path), "kind": "hairs", "experiment": "fig1_vps8", **extra}


def test_shipped_config_passes_the_cross_checks():
    from rtgel.config import check_config

    check_config(_config())


@pytest.mark.parametrize(
    "edit, words",
    [
        (lambda c: c["experiments"]["fig1_vps8"].update(melt="honey"), ["experiments.fig1_vps8.melt", "honey"]),
        (lambda c: c["experiments"]["fig1_vps8"].update(omega2_rpm=300.0), ["experiments.fig1_vps8.omega2_rpm", "speed-up"]),
        (lambda c: c["instability"].update(omega1_rpm_range=[900.0, 100.0]), ["instability.omega1_rpm_range"]),
        (lambda c: c["synthetic"]["patterns"].update(nowhere={"alpha_tilde": 2.0, "G_Pa": 40.0, "n": 10}), ["synthetic.patterns.nowhere"]),
        (lambda c: c["experiments"]["fig4b_vps8"].update(omega2_rpm=900.0), ["experiments.fig4b_vps8.omega2_rpm", "644.9"]),
        (lambda c: c["fit"].update(initial="nothing"), ["fit.initial", "nothing"]),
        (lambda c: c["fit"].update(beta_source="fem", use_fem=False), ["fit.beta_source", "use_fem"]),
    ],
)
def test_cross_checks_name_the_key(edit, words):
    from rtgel.config import check_config

    cfg = _config()
    edit(cfg)
    with pytest.raises(ValueError) as err:
        check_config(cfg)
    assert all(w in str(err.value) for w in words), err.value


@pytest.mark.parametrize(
    "entry, words",
    [
        (dict(experiment="nowhere"), ["measurements[mine]", "unknown experiment 'nowhere'"]),
        (dict(experiment="fig2_pdms"), ["measurements[mine]", "no omega2_rpm"]),
        (dict(initial="nothing"), ["measurements[mine]", "initial 'nothing'"]),
    ],
)
def test_measurement_declarations_are_checked(tmp_path, entry, words):
    from rtgel.config import check_config

    cfg = _config()
    cfg["measurements"] = [_hairs(tmp_path, **entry)]
    with pytest.raises(ValueError) as err:
        check_config(cfg)
    assert all(w in str(err.value) for w in words), err.value


def test_duplicate_measurement_names_are_named(tmp_path):
    from rtgel.config import check_config

    cfg = _config()
    cfg["measurements"] = [_hairs(tmp_path), _hairs(tmp_path)]
    with pytest.raises(ValueError, match=r"duplicate names \['mine'\]"):
        check_config(cfg)


def test_fem_vs_model_draws_the_listed_hair_sets_and_a_declared_hair_file(tmp_path):
    """The figure's panels are the listed sets in their order; a declared hair file is a hair set it may
    draw, and the first set not among the hair sets is named by its index."""
    from rtgel.config import check_config, fem_vs_model_sets

    cfg = _config()
    assert fem_vs_model_sets(cfg) == [f"synthetic_{p}" for p in ("fig4b_vps8", "fig4c_vps8", "fig4d_vps8")]
    cfg["measurements"] = [_hairs(tmp_path)]
    cfg["plotting"]["fem_vs_model"]["datasets"] = ["mine", "synthetic_fig4d_vps8"]
    check_config(cfg)
    assert fem_vs_model_sets(cfg) == ["mine", "synthetic_fig4d_vps8"]
    cfg["measurements"] = []
    with pytest.raises(ValueError, match=r"plotting\.fem_vs_model\.datasets\[0\] = 'mine' is not a hair set"):
        check_config(cfg)


def test_bad_measurement_file_is_named_with_its_row(tmp_path):
    """The entry's key, then the file and its row."""
    from rtgel.config import check_config

    cfg = _config()
    cfg["measurements"] = [_hairs(tmp_path, text="h_over_lc\n1.0\n-1\n")]
    with pytest.raises(ValueError) as err:
        check_config(cfg)
    assert str(err.value).startswith("config: measurements[mine]: ") and "mine.csv, row 2" in str(err.value)


def test_each_measurement_file_is_read_once(tmp_path, monkeypatch):
    import rtgel.config as config_module
    import rtgel.measurements as measurements_module  # rtgel.config imports its reader when it needs it

    cfg = _config()
    cfg["measurements"] = [_hairs(tmp_path, "a"), _hairs(tmp_path, "b"), _hairs(tmp_path, "c", kind="drops")]
    reads = []
    real = measurements_module.read_heights
    monkeypatch.setattr(measurements_module, "read_heights", lambda path, **kw: reads.append(path) or real(path, **kw))
    config_module.check_config(cfg)
    assert sorted(reads) == sorted(m["path"] for m in cfg["measurements"])


@pytest.mark.parametrize("name", ["fig4b_vps8", "fig4c_vps8", "fig4d_vps8"])
def test_pattern_omega2_gives_back_its_alpha_tilde(name):
    """Omega2 derived from a pattern's alpha~ and G: alpha~ = rho g_eff l_c / G at that speed (Eq. 3)."""
    from rtgel import params
    from rtgel.config import fit_experiment

    cfg = _config()
    pattern = cfg["synthetic"]["patterns"][name]
    exp = fit_experiment(cfg, f"synthetic_{name}")
    assert exp["omega2_rpm"] > exp["omega1_rpm"]
    e = params.Experiment.from_mapping(exp)
    alpha_tilde = params.alpha_tilde(exp["rho_kg_per_m3"], e.g_eff_m_per_s2, e.lc_m, pattern["G_Pa"])
    assert alpha_tilde == pytest.approx(pattern["alpha_tilde"], rel=1e-12)


def test_config_comment_omega2_values():
    """The Omega2 the config's comment quotes for Fig. 4B-D (644.9, 813.6, 1332.5 rpm)."""
    from rtgel.config import fit_experiment

    cfg = _config()
    got = [fit_experiment(cfg, f"synthetic_{n}")["omega2_rpm"] for n in ("fig4b_vps8", "fig4c_vps8", "fig4d_vps8")]
    assert got == pytest.approx([644.9, 813.6, 1332.5], abs=0.05)


def test_experiments_of_data_sets(tmp_path):
    from rtgel.config import drop_sets, experiment_params, fit_experiment, hair_sets, height_spec, initial_set

    cfg = _config()
    cfg["measurements"] = [_hairs(tmp_path, column="h_mm", unit="mm")]
    assert experiment_params(cfg, "fig1_vps8") == {**cfg["experiments"]["fig1_vps8"], **cfg["melts"]["VPS-8"]}
    assert fit_experiment(cfg, "mine") == experiment_params(cfg, "fig1_vps8")
    first = next(iter(cfg["synthetic"]["patterns"]))
    assert fit_experiment(cfg, "synthetic_initial") == experiment_params(cfg, first)
    assert drop_sets(cfg) == ["synthetic_initial"]
    assert hair_sets(cfg) == [f"synthetic_{p}" for p in cfg["synthetic"]["patterns"]] + ["mine"]
    assert height_spec(cfg, "mine") == {"column": "h_mm", "unit": "mm"}
    assert height_spec(cfg, "synthetic_initial") == {"column": "h0_over_lc", "unit": "lc"}
    assert initial_set(cfg, "mine") == cfg["fit"]["initial"]


def test_solver_settings_of_the_shipped_config_are_the_previous_values():
    """fem.newton and fem.continuation are empty overrides: the dataclass defaults, equal to the
    values the config listed before."""
    from dataclasses import asdict

    from rtgel.config import settings_from_config

    _, newton, continuation = settings_from_config(_config()["fem"])
    assert {k: asdict(newton)[k] for k in ("atol", "rtol", "max_iterations", "max_chord_iterations", "reuse_contraction")} == {
        "atol": 1e-9, "rtol": 1e-11, "max_iterations": 6, "max_chord_iterations": 20, "reuse_contraction": 0.2,
    }
    assert {k: asdict(continuation)[k] for k in ("initial_step", "max_step", "grow", "shrink", "easy_iterations", "switch_slope", "max_tip_step", "max_lambda", "max_steps", "control", "max_descent")} == {
        "initial_step": 0.25, "max_step": 1.0, "grow": 1.6, "shrink": 0.5, "easy_iterations": 3, "switch_slope": 2.0,
        "max_tip_step": 0.1, "max_lambda": 30.0, "max_steps": 2000, "control": "tip", "max_descent": 1.0,
    }
    _, newton, _ = settings_from_config({**_config()["fem"], "newton": {"max_iterations": 8}})
    assert newton.max_iterations == 8 and newton.atol == 1e-9  # exact by construction: config values copied
