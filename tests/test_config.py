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


def test_unknown_key_is_named(tmp_path):
    cfg = tiny_config()
    cfg["shapes"]["h0_over_l_c"] = [1.0]
    assert "'h0_over_l_c' was unexpected" in _dry_run_error(tmp_path, cfg)


def test_negative_radius_is_named(tmp_path):
    cfg = tiny_config()
    name = next(iter(cfg["experiments"]))
    cfg["experiments"][name]["R_m"] = -0.0636
    out = _dry_run_error(tmp_path, cfg)
    assert "R_m" in out and "-0.0636" in out


def test_wrong_type_is_named(tmp_path):
    cfg = tiny_config()
    cfg["shapes"]["n_profile_points"] = "many"
    out = _dry_run_error(tmp_path, cfg)
    assert "n_profile_points" in out and "'many' is not of type 'integer'" in out


@pytest.mark.parametrize("section", ["shapes", "melts", "plotting"])
def test_missing_section_is_named(tmp_path, section):
    cfg = tiny_config()
    del cfg[section]
    assert f"'{section}' is a required property" in _dry_run_error(tmp_path, cfg)


def test_unknown_melt_is_named(tmp_path):
    cfg = tiny_config()
    name = next(iter(cfg["experiments"]))
    cfg["experiments"][name]["melt"] = "honey"
    out = _dry_run_error(tmp_path, cfg)
    assert f"experiments.{name}.melt" in out and "honey" in out
