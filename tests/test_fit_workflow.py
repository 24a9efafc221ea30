"""The fit stage through Snakemake on a tiny config: synthetic sets, fits, summary; bad measurement files."""

import pandas as pd
import pytest

from conftest import run_snakemake, tiny_config
from rtgel.datasets import read_dataset

pytestmark = [pytest.mark.workflow, pytest.mark.slow]


def fit_config():
    cfg = tiny_config()
    cfg["fit"]["use_fem"] = False  # the FEM stage is tested on its own; here beta comes from the shapes
    return cfg


@pytest.mark.slow
def test_fit_stage_from_scratch(tmp_path):
    """Reference: the generating parameters of the synthetic sets (config.yaml), and the data/README contract
    that synthetic sets say so; a user measurement declared in config is fitted too."""
    cfg = fit_config()
    (tmp_path / "data").mkdir(parents=True)
    from rtgel import stats
    from rtgel.measurements import write_heights

    write_heights(tmp_path / "data/mine.csv", stats.HairDistribution(6.36).rvs(300, random_state=9), ["example"])
    cfg["measurements"] = [{"name": "mine", "path": "data/mine.csv", "kind": "hairs", "experiment": "fig1_vps8"}]
    run_snakemake(tmp_path, cfg, "results/fits/summary.csv")
    s = pd.read_csv(tmp_path / "results/fits/summary.csv")
    assert {"synthetic_initial", "shapes", "synthetic_fig4b_vps8", "mine"} <= set(s.dataset)
    for name, pat in cfg["synthetic"]["patterns"].items():
        ds = read_dataset(tmp_path / f"results/fits/G_synthetic_{name}.nc")
        assert ds.attrs["synthetic"] == "true" and ds.attrs["generating_rule"] == "fit_G"
        # the set was drawn with beta = 0.29 and fitted with the shape beta: compare the identified product; the
        # initial set is a data set, so alpha~ is fitted jointly with mu, sigma and its interval carries their error
        assert ds.attrs["fit_method"] == "joint" and ds.attrs["n_drops"] == cfg["synthetic"]["initial"]["n"]
        prod = cfg["synthetic"]["beta"] * pat["alpha_tilde"]
        lo, hi = float(ds.alpha_tilde_eq3_low) * ds.attrs["beta"], float(ds.alpha_tilde_eq3_high) * ds.attrs["beta"]
        assert lo <= prod <= hi
    syn = read_dataset(tmp_path / "results/synthetic/synthetic.nc")
    assert syn.attrs["synthetic"] == "true"
    assert (tmp_path / "results/synthetic/synthetic_initial.csv").read_text().startswith("# SYNTHETIC")


@pytest.mark.parametrize(
    "text, message",
    [("", "empty file"), ("h_over_lc\n1.0\n-1\n", "row 2")],  # each kind is tested in test_measurements
)
def test_bad_measurement_stops_before_any_job(tmp_path, text, message):
    """Reference: the error contract of docs/design.md#errors: bad input data stops before any job runs, naming file and row."""
    cfg = fit_config()
    (tmp_path / "data").mkdir(parents=True)
    (tmp_path / "data/bad.csv").write_text(text)
    cfg["measurements"] = [{"name": "bad", "path": "data/bad.csv", "kind": "hairs", "experiment": "fig1_vps8"}]
    proc = run_snakemake(tmp_path, cfg, "results/fits/summary.csv", check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "data/bad.csv" in out and message in out
    assert not (tmp_path / "results").exists()


def test_unknown_unit_in_config_is_named(tmp_path):
    """Reference: the unit contract of data/README.md."""
    cfg = fit_config()
    (tmp_path / "data").mkdir(parents=True)
    (tmp_path / "data/h.csv").write_text("height\n1.0\n")
    cfg["measurements"] = [{"name": "h", "path": "data/h.csv", "kind": "hairs", "experiment": "fig1_vps8", "column": "height", "unit": "inch"}]
    proc = run_snakemake(tmp_path, cfg, "-n", "results/fits/summary.csv", check=False)
    assert proc.returncode != 0 and "unknown unit 'inch'" in proc.stdout + proc.stderr
