"""fit-drops and predict: G from individual drops against the FEM surface (paper Figs. 2-3), and process design.

Data: tests/data/calibration/lambda_alpha_default.nc is the stretch, status and beta of a default run's FEM
family (results/fem/lambda_alpha.nc: h0/l_c = 0.25 ... 2.1528, alpha = 0 ... 20 in steps of 0.25);
fem_direct.csv holds direct FEM runs between family members (benchmarks/fem_direct_runs.py); the synthetic
drop set and its noise-free FEM heights are data/synthetic_drops_fig2_pdms*.csv (scripts/make_synthetic_drops.py).
"""

from __future__ import annotations

import contextlib
import csv
import importlib.util
import io
import json
import math
import warnings

import numpy as np
import pandas as pd
import pytest

from conftest import ROOT, run_snakemake, tiny_config
from rtgel import calibration, model, params, pendant, stats
from rtgel.cli import calibration as cli_calibration
from rtgel.cli import main as rtgel_main
from rtgel.datasets import read_dataset
from rtgel.fem.cell import MeshSpec
from rtgel.fem.continuation import STATUS_CONVERGED
from rtgel.fem.curves import alpha_grid, solve_drop
from rtgel.measurements import MeasurementError

HERE = ROOT / "tests/data/calibration"
FEM_FILE = HERE / "lambda_alpha_default.nc"
SYNTHETIC = ROOT / "data/synthetic_drops_fig2_pdms.csv"
SHAPES = {"h0_over_lc": [0.25, 0.5, 1.0, 2.0], "beta": [0.2872, 0.2876, 0.2893, 0.2992]}
PDMS = params.Experiment(0.021, 1030.0, 0.0636, 400.0)


def _load_synth():
    spec = importlib.util.spec_from_file_location("make_synthetic_drops", ROOT / "scripts/make_synthetic_drops.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


synth = _load_synth()
TRUTH = ROOT / "data" / synth.FEM_FILE


@pytest.fixture(scope="module")
def fem():
    return calibration.FemSurface.from_file(FEM_FILE)


def cli(*argv):
    """(exit code, stdout, stderr) of one command."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = rtgel_main([str(a) for a in argv])
    return code, out.getvalue(), err.getvalue()


def write(path, text):
    path.write_text(text)
    return path


# --------------------------------------------------------------------------------------------------
# The interpolated surface against direct FEM runs
# --------------------------------------------------------------------------------------------------


def test_interpolation_matches_recorded_direct_fem_runs(fem):
    """Against direct FEM runs (fem_direct_runs.py: solve_drop on pendant_drop(h0) with config.yaml's fem settings)
    at h0/l_c = 0.875 and 1.625, between family members, and 1.25, a member: alpha up to 8 in steps of 0.125, so
    half the points lie between the family's alpha grid points. The interpolated lambda is within 0.3% everywhere."""
    with open(HERE / "fem_direct.csv") as f:
        rows = [r for r in csv.DictReader(f)]
    assert {float(r["h0_over_lc"]) for r in rows} >= {0.875, 1.625}
    assert all(int(r["status"]) == STATUS_CONVERGED for r in rows)
    h0, a, lam = (np.array([float(r[k]) for r in rows]) for k in ("h0_over_lc", "alpha", "stretch"))
    assert a.max() == 8.0  # exact by construction: parsed from the file's decimal text "8", no arithmetic
    err = np.abs(fem.stretch(h0, a) / lam - 1)
    assert np.max(err) < 3e-3
    # the cubic Hermite blend across drops of rtgel.stats.SurfaceTransform holds too (0.1%); a linear blend
    # (its blend until it had to be C1, docs/physics.md#transform) would not do: 0.54% at h0 = 0.875
    table = stats.fem_stretch_table(read_dataset(FEM_FILE))
    hermite = stats.SurfaceTransform(*table)
    assert np.max(np.abs(hermite.stretch(h0, a) / lam - 1)) < 3e-3
    members = [stats.SurfaceTransform(np.array([h]), table[1], table[2][[j]]) for j, h in enumerate(table[0])]
    j = np.clip(np.searchsorted(table[0], h0) - 1, 0, table[0].size - 2)
    w = (h0 - table[0][j]) / (table[0][j + 1] - table[0][j])
    per = np.array([m.stretch(np.zeros_like(a), a) for m in members])
    linear = (1 - w) * per[j, np.arange(a.size)] + w * per[j + 1, np.arange(a.size)]
    assert np.max(np.abs(linear / lam - 1)) > 3e-3


COARSE = MeshSpec(maxh_rel=0.3, maxh_max=0.4, refine_foot=0.5, refine_tip=0.5)


@pytest.mark.slow
def test_interpolation_of_a_coarse_family_matches_a_direct_run():
    """Live: a coarse-mesh family at h0/l_c = 0.75, 1.0, 1.25, 1.5 (the real family's spacing) on the alpha grid
    0, 0.5, ..., 8, and a direct coarse run at h0 = 1.125 on 0, 0.25, ..., 8 (off-grid alphas too): the surface
    built from the family reproduces the direct run within 0.3%. (~20 s CPU.)"""

    def run(h0, alphas):
        d = pendant.pendant_drop(h0, n_points=61)
        ds = solve_drop(d.r, d.z, alphas, [], COARSE, threads=1)
        assert np.all(ds.status.values == STATUS_CONVERGED)
        return ds.stretch.values

    members = [0.75, 1.0, 1.25, 1.5]
    grid = alpha_grid(8.0, 0.5)
    surface = calibration.FemSurface(members, grid, np.array([run(h, grid) for h in members]))
    fine = alpha_grid(8.0, 0.25)
    direct = run(1.125, fine)
    assert np.max(np.abs(surface.stretch(np.full(fine.size, 1.125), fine) / direct - 1)) < 3e-3


def test_surface_returns_the_members_and_stops_at_the_reach():
    """On its own nodes the surface is the data; beyond a drop's last converged alpha (the lower of the two
    bracketing drops') it is NaN, and the reach per h0 is that alpha."""
    h0 = np.array([0.5, 1.0, 1.5, 2.0])
    alpha = np.arange(0.0, 10.5, 0.5)
    lam = np.array([model.stretch(alpha, 0.28 + 0.01 * k) for k in range(4)])
    lam[1, alpha > 6.0] = np.nan  # the drop at 1.0 stops converging beyond alpha = 6
    s = calibration.FemSurface(h0, alpha, lam)
    assert s.stretch(np.full(alpha.size, 1.5), alpha) == pytest.approx(lam[2], rel=1e-6)
    assert s.reach_alpha([0.7, 1.2, 1.7]).tolist() == [6.0, 6.0, 10.0]
    assert np.isnan(s.stretch(np.array([1.2]), np.array([6.5]))[0])
    assert np.isfinite(s.stretch(np.array([1.7]), np.array([9.0]))[0])


# --------------------------------------------------------------------------------------------------
# The synthetic drop set: G = 224 Pa recovered
# --------------------------------------------------------------------------------------------------


def test_synthetic_drop_set_recovers_G():
    """The synthetic set made with the FEM itself (make_synthetic_drops.py: stepped_drops at G = 224 Pa, Fig. 2
    conditions, 22 drops x 6 steps, 3% noise, seed 20261214): G within 3% of 224 Pa and the interval covers it;
    the file says it is synthetic."""
    path = SYNTHETIC
    assert path.read_text().startswith("# SYNTHETIC")
    code, out, err = cli("fit-drops", path, "--rho", 1030, "--fem", FEM_FILE, "--json")
    assert code == 0, err
    r = json.loads(out)
    assert {"G_Pa", "G_low_Pa", "G_high_Pa", "n_used", "model"} <= set(r)  # the keys issue 11 names
    assert r["model"] == "fem" and r["n_used"] == 132
    assert abs(r["G_Pa"] / 224.0 - 1) < 0.03
    assert r["G_low_Pa"] < 224.0 < r["G_high_Pa"]
    assert not r["outliers"]


def test_noise_free_fem_heights_give_G_exactly(fem):
    """Against the FEM runs themselves: without noise the fit returns the G they were made with (224 Pa) to 0.2%,
    which bounds the surface's interpolation error as seen by the fit (stepped_drops' drops are not family members)."""
    truth = synth.read_truth(TRUTH)
    lc = PDMS.lc_m
    h0 = np.array([r[2] for r in truth]) * 1e-3 / lc
    h = np.array([r[3] for r in truth]) * 1e-3 / lc
    w = np.array([r[1] for r in truth])
    drops = calibration.Drops("truth", np.array([r[0] for r in truth]), h0, h, 0.03 * h0, 0.03 * h, w)
    f = calibration.fit_drops(drops, fem, lc, PDMS.rho_kg_per_m3, params.acceleration_jump(PDMS.R_m, PDMS.omega1_rpm, w))
    assert f.G_Pa == pytest.approx(224.0, rel=2e-3)


@pytest.mark.slow
def test_interval_coverage_over_seeds(fem):
    """Against the truth the set was made with (224 Pa): 40 realisations of the 3% noise (seeds 101-140) on the FEM
    heights: at least 34 intervals (85%) cover 224 Pa (nominal 95%; 200 seeds give 96%, benchmarks/coverage_drops.py)
    and at least 34 fits fall within 3%."""
    truth = synth.read_truth(TRUTH)
    lc, w = PDMS.lc_m, np.array([r[1] for r in truth])
    g = params.acceleration_jump(PDMS.R_m, PDMS.omega1_rpm, w)
    covered = within = 0
    for seed in range(101, 141):
        rows = synth.noisy_rows(truth, seed)
        h0, h = (np.array([r[k] for r in rows]) * 1e-3 / lc for k in (2, 3))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            f = calibration.fit_drops(calibration.Drops("mc", np.array([r[0] for r in rows]), h0, h, 0.03 * h0, 0.03 * h, w),
                                      fem, lc, PDMS.rho_kg_per_m3, g)
        covered += f.G_low_Pa <= 224.0 <= f.G_high_Pa
        within += abs(f.G_Pa / 224.0 - 1) < 0.03
    assert covered >= 34 and within >= 34


def test_eq3_model_recovers_G_of_eq3_drops(tmp_path):
    """Against the closed form: drops stretched by Eq. 3 with the shapes' beta(h0) at G = 100 Pa, no noise, are fitted
    back to 100 Pa by --model eq3, and the interval shrinks with the stated error."""
    s = calibration.Eq3Surface(SHAPES["h0_over_lc"], SHAPES["beta"])
    lc = PDMS.lc_m
    lines = ["drop,omega2_rpm,h0_over_lc,h_over_lc"]
    for i, x in enumerate([0.6, 0.9, 1.3, 1.7, 1.95]):
        for w in (700.0, 1000.0, 1300.0):
            a = PDMS.rho_kg_per_m3 * float(params.acceleration_jump(PDMS.R_m, 400.0, w)) * lc * x / 100.0
            lines.append(f"d{i},{w:g},{x:.10g},{x * float(model.stretch(a, s.beta(x))):.10g}")
    path = write(tmp_path / "eq3.csv", "\n".join(lines) + "\n")
    drops = calibration.read_drops(path, lc_m=lc)
    fit = calibration.fit_drops(drops, s, lc, PDMS.rho_kg_per_m3, params.acceleration_jump(PDMS.R_m, 400.0, drops.omega2_rpm))
    assert fit.G_Pa == pytest.approx(100.0, rel=1e-6)
    assert fit.G_low_Pa < 100.0 < fit.G_high_Pa and fit.model == "eq3"
    tight = calibration.fit_drops(calibration.read_drops(path, lc_m=lc, rel_err=0.003), s, lc, PDMS.rho_kg_per_m3,
                                  params.acceleration_jump(PDMS.R_m, 400.0, drops.omega2_rpm))
    assert (tight.G_high_Pa - tight.G_low_Pa) == pytest.approx((fit.G_high_Pa - fit.G_low_Pa) / 10, rel=0.05)


# --------------------------------------------------------------------------------------------------
# Files and drops that cannot be used
# --------------------------------------------------------------------------------------------------


def test_missing_column_names_the_file(tmp_path):
    path = write(tmp_path / "d.csv", "h0_mm,height\n0.4,0.5\n")
    with pytest.raises(MeasurementError, match=r"d\.csv: missing columns"):
        calibration.read_drops(path, lc_m=4e-4)


def test_non_numeric_cell_names_file_and_row(tmp_path):
    """The rtgel.measurements errors: file, data row and file line."""
    path = write(tmp_path / "d.csv", "# a comment\nh0_mm,h_mm\n0.4,0.5\n0.4,abc\n")
    with pytest.raises(MeasurementError, match=r"d\.csv, row 2 \(line 4\): non-numeric height 'abc' in column 'h_mm'"):
        calibration.read_drops(path, lc_m=4e-4)
    bad_speed = write(tmp_path / "w.csv", "h0_mm,h_mm,omega2_rpm\n0.4,0.5,fast\n")
    with pytest.raises(MeasurementError, match=r"w\.csv, row 1 \(line 2\).*omega2_rpm"):
        calibration.read_drops(bad_speed, lc_m=4e-4)


def test_error_columns_and_units(tmp_path):
    """h0_err_mm, h_err_mm are absolute sds in mm (read as l_c like the heights); um columns are accepted."""
    path = write(tmp_path / "d.csv", "h0_um,h_um,h0_err_mm,h_err_mm\n400,500,0.01,0.02\n")
    d = calibration.read_drops(path, lc_m=4e-4)
    assert d.h0[0] == pytest.approx(1.0) and d.h[0] == pytest.approx(1.25)
    assert d.h0_err[0] == pytest.approx(0.025) and d.h_err[0] == pytest.approx(0.05)
    assert d.drop.tolist() == ["row 1"]


def test_unstretched_drops_are_refused_and_a_weak_stretch_too(tmp_path):
    """Reference: the likelihood itself: drops that are not longer than their h0 put no upper bound on G
    (lambda -> 1 as G -> inf), so there is no estimate (a named error, not a crash); a few drops stretched by
    less than their error bound G from below only: the interval's high end is the search's ceiling, not a
    crossing, so the answer is refused too, with the lower bound on G in words (before: exit 0, G_high inf)."""
    short = write(tmp_path / "short.csv", "h0_mm,h_mm,omega2_rpm\n0.5,0.4,800\n0.6,0.55,900\n")
    code, _, err = cli("fit-drops", short, "--fem", FEM_FILE)
    assert code == 2 and "short.csv" in err and "no upper bound" in err
    weak = write(tmp_path / "weak.csv", "h0_mm,h_mm,omega2_rpm\n0.5,0.52,800\n0.6,0.5,900\n0.7,0.8,900\n")
    code, out, err = cli("fit-drops", weak, "--fem", FEM_FILE, "--json")
    assert code == 2 and out == "" and "weak.csv" in err and "has no upper end (G >= " in err


def test_an_interval_of_G_at_the_fem_reach_is_refused(tmp_path):
    """Reference: the FEM family computed only to alpha = 2: below the G that keeps every used drop within it the
    likelihood cannot be evaluated, so an interval ending there ends at the family's reach, not at a crossing.
    Before: exit 0 with the low end at the reach (a note in words only). Now exit 2, the reach's G in words."""
    import xarray as xr

    short = tmp_path / "alpha2.nc"
    with xr.open_dataset(FEM_FILE) as ds:
        ds.sel(alpha=slice(0, 2.0)).to_netcdf(short)
    code, out, err = cli("fit-drops", SYNTHETIC, "--fem", short, "--rho", 1030)
    assert code == 2 and out == "" and "interval of G reaches the fem model's stable reach (G = " in err


def test_shortened_drop_is_flagged(tmp_path):
    """A row with h < h0 is kept (noise can do it) but named in the output."""
    path = write(tmp_path / "d.csv", "h0_over_lc,h_over_lc\n1.0,1.3\n1.5,1.45\n0.8,1.0\n")
    code, out, err = cli("fit-drops", path, "--omega2", 1000, "--fem", FEM_FILE)
    assert code == 0, err
    assert "rows with h < h0" in out and "[2]" in out


def test_drops_out_of_range_or_reach_are_left_out(tmp_path, fem):
    """A drop above the family's h0 range and one stretched past the FEM's reach are listed with their reasons and
    left out with a warning; the others are fitted."""
    path = write(tmp_path / "d.csv", "drop,h0_over_lc,h_over_lc\nbig,3.0,3.5\nfar,1.0,9.0\nok1,1.0,1.3\nok2,1.5,2.0\n")
    code, out, err = cli("fit-drops", path, "--omega2", 1000, "--fem", FEM_FILE, "--json")
    assert code == 0, err
    r = json.loads(out)
    assert r["n_used"] == 2
    reasons = {e["drop"]: e["reason"] for e in r["excluded"]}
    assert "outside the family's range" in reasons["big"]
    assert "beyond the FEM's stable reach" in reasons["far"]
    assert "warning:" in err and "2 rows left out" in err


def test_no_drop_left_is_a_clear_error(tmp_path):
    path = write(tmp_path / "d.csv", "h0_over_lc,h_over_lc\n3.0,3.5\n0.1,0.12\n")
    code, out, err = cli("fit-drops", path, "--omega2", 1000, "--fem", FEM_FILE)
    assert code == 2
    assert "no drop left to fit" in err


def test_missing_fem_dataset_says_which_command_makes_it(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = write(tmp_path / "d.csv", "h0_over_lc,h_over_lc\n1.0,1.2\n")
    code, out, err = cli("fit-drops", path, "--omega2", 1000)
    assert code == 2
    assert "snakemake results/fem/lambda_alpha.nc" in err


def test_outlier_is_named(tmp_path):
    """A row far off the model (|r| > 3) is named with its drop id."""
    lines = ["drop,omega2_rpm,h0_over_lc,h_over_lc"]
    fem = calibration.FemSurface.from_file(FEM_FILE)
    for i, x in enumerate(np.linspace(0.7, 2.0, 12)):
        a = PDMS.rho_kg_per_m3 * float(params.acceleration_jump(PDMS.R_m, 400.0, 1200.0)) * PDMS.lc_m * x / 224.0
        y = x * float(fem.stretch(np.array([x]), np.array([a]))[0]) * (1.3 if i == 5 else 1.0)
        lines.append(f"drop{i},1200,{x:.6f},{y:.6f}")
    path = write(tmp_path / "d.csv", "\n".join(lines) + "\n")
    code, out, err = cli("fit-drops", path, "--rho", 1030, "--fem", FEM_FILE, "--json")
    r = json.loads(out)
    assert [o["drop"] for o in r["outliers"]] == ["drop5"]


# --------------------------------------------------------------------------------------------------
# predict
# --------------------------------------------------------------------------------------------------


def test_predict_forward_json_and_eq3_numbers():
    """Fig. 1 process (VPS-8, R = 63.6 mm, 400 -> 1000 rpm, G = 54.9 Pa: alpha~ = 4.8, within the FEM reach): l_c, wavelength, g_eff, alpha~ from rtgel.params; the
    Eq. 3 median and largest hair from rtgel.model.hair_height at the median drop and at the cut; the mode against a
    direct search of rtgel.stats.HairDistribution's density."""
    code, out, err = cli("predict", "--G", 54.9, "--omega1", 400, "--omega2", 1000, "--fem", FEM_FILE, "--json")
    assert code == 0, err
    r = json.loads(out)
    assert {"omega2_rpm", "alpha_tilde", "median_h_mm"} <= set(r)  # the keys issue 11 names
    exp = params.Experiment(0.021, 1070.0, 0.0636, 400.0, 1000.0)
    lc_mm = exp.lc_m * 1e3
    assert r["omega2_rpm"] == 1000.0 and r["lc_mm"] == pytest.approx(lc_mm)
    assert r["wavelength_mm"] == pytest.approx(2 * math.pi * math.sqrt(2) * lc_mm)
    assert r["alpha_tilde"] == pytest.approx(exp.alpha_tilde(54.9))
    x_med = float(stats.TruncatedLogNormal().ppf(0.5))
    assert r["eq3"]["median_h_mm"] == pytest.approx(float(model.hair_height(x_med, r["alpha_tilde"])) * lc_mm, rel=1e-9)
    assert r["eq3"]["max_h_mm"] == pytest.approx(float(model.hair_height(stats.DEFAULT_CUT, r["alpha_tilde"])) * lc_mm, rel=1e-9)
    y = np.linspace(0.3, 4.0, 20001)
    y_mode = y[np.argmax(stats.HairDistribution(r["alpha_tilde"]).pdf(y))]
    assert r["eq3"]["mode_h_mm"] == pytest.approx(y_mode * lc_mm, rel=0.01)
    assert r["median_h_mm"] == r["fem"]["median_h_mm"]  # the top-level heights are the FEM's when it is there
    assert r["fem"]["q05_h_mm"] < r["fem"]["median_h_mm"] < r["fem"]["q95_h_mm"] < r["fem"]["max_h_mm"]


def test_predict_inverse_round_trips():
    """The Omega2 found for a target alpha~ (rtgel.params.omega2_for_alpha_tilde) and for a target median hair
    gives that alpha~ and that median back when predicted forward."""
    code, out, _ = cli("predict", "--G", 41.5, "--target-alpha-tilde", 3.0, "--fem", FEM_FILE, "--json")
    r = json.loads(out)
    assert r["alpha_tilde"] == pytest.approx(3.0, rel=1e-9)
    code, out, _ = cli("predict", "--G", 41.5, "--target-median-h-mm", 0.8, "--fem", FEM_FILE, "--json")
    r = json.loads(out)
    assert r["median_h_mm"] == pytest.approx(0.8, rel=1e-6) and r["target"]["model"] == "fem"
    code, out, _ = cli("predict", "--G", 41.5, "--omega2", r["omega2_rpm"], "--fem", FEM_FILE, "--json")
    assert json.loads(out)["fem"]["median_h_mm"] == pytest.approx(0.8, rel=1e-6)


def test_predict_refuses_a_target_beyond_the_fem_reach(fem):
    code, out, err = cli("predict", "--G", 41.5, "--target-alpha-tilde", 8.0, "--fem", FEM_FILE)
    assert code == 2 and "beyond the FEM's stable reach" in err and "past the last converged FEM point" in err
    code, out, err = cli("predict", "--G", 41.5, "--target-median-h-mm", 1.5, "--fem", FEM_FILE)
    assert code == 2 and "reach" in err
    # forward beyond the reach: Eq. 3 numbers, and the FEM's are refused with the reason
    code, out, err = cli("predict", "--G", 20, "--omega2", 1000, "--fem", FEM_FILE, "--json")
    r = json.loads(out)
    assert r["fem"] is None and "beyond the FEM's stable reach" in r["fem_note"] and r["eq3"]["median_h_mm"] > 0


def test_predict_without_fem_dataset_uses_eq3_and_says_so(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli("predict", "--G", 41.5, "--omega2", 1000, "--json")
    assert code == 0, err
    r = json.loads(out)
    assert "snakemake results/fem/lambda_alpha.nc" in r["fem_note"] and r["median_h_mm"] == r["eq3"]["median_h_mm"]


def test_predict_melt_from_config(tmp_path):
    cfg = write(tmp_path / "config.yaml", "melts:\n  PDMS: {gamma_N_per_m: 0.021, rho_kg_per_m3: 1030.0}\n")
    code, out, err = cli("predict", "--G", 224, "--omega2", 1000, "--melt", "PDMS", "--config", cfg, "--fem", tmp_path / "none.nc", "--model", "eq3", "--json")
    assert code == 0, err
    assert json.loads(out)["rho_kg_per_m3"] == 1030.0  # exact by construction: the config's number echoed, no arithmetic
    code, out, err = cli("predict", "--G", 224, "--omega2", 1000, "--melt", "glass", "--config", cfg, "--model", "eq3")
    assert code == 2 and "unknown melt 'glass'" in err


def test_register_adds_both_subcommands():
    """The CLI module's register(subparsers), as rtgel.cli discovers its command modules."""
    import argparse

    parser = argparse.ArgumentParser()
    cli_calibration.register(parser.add_subparsers(dest="command"))
    assert parser.parse_args(["fit-drops", "x.csv"]).func is cli_calibration.run_fit_drops
    assert parser.parse_args(["predict", "--G", "1", "--omega2", "900"]).func is cli_calibration.run_predict


# --------------------------------------------------------------------------------------------------
# The workflow: measurements of kind stretched_drops
# --------------------------------------------------------------------------------------------------


def _stretched(tmp_path, text=None, **extra):
    """A tiny config declaring one stretched-drop file (the synthetic Fig. 2 set unless text is given)."""
    cfg = tiny_config()
    (tmp_path / "data").mkdir(parents=True, exist_ok=True)
    path = tmp_path / "data/steps.csv"
    path.write_text(SYNTHETIC.read_text() if text is None else text)
    cfg["measurements"] = [{"name": "steps", "path": "data/steps.csv", "kind": "stretched_drops", "experiment": "fig2_pdms", **extra}]
    return cfg


@pytest.mark.parametrize(
    "text, extra, words",
    [
        ("drop,omega2_rpm,h0_mm,h_mm\nd1,800,0.4,0.5\nd1,900,0.4,x\n", {}, ["steps.csv, row 2", "non-numeric"]),
        ("drop,h0_mm,h_mm\nd1,0.4,0.5\n", {}, ["no omega2_rpm column"]),
        ("drop,omega2_rpm,h0_mm,h_mm\nd1,300,0.4,0.5\n", {}, ["steps.csv, row 1", "must exceed"]),
        (None, {"column": "h_mm"}, ["do not apply to kind stretched_drops"]),
    ],
)
def test_stretched_drop_declarations_are_checked_at_start_up(tmp_path, monkeypatch, text, extra, words):
    """Against the error contract of data/README.md: a bad stretched-drop file or declaration stops the config
    check, naming the file and row (rtgel.config.check_config, run before any job)."""
    from rtgel.config import check_config

    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError) as err:
        check_config(_stretched(tmp_path, text, **extra))
    assert all(w in str(err.value) for w in words), err.value


@pytest.mark.workflow
def test_stretched_drops_are_planned_and_the_default_run_is_not(tmp_path):
    """Against the rule graph: a declared set gets fit_G_drops and enters summary.csv and Fig. 3; the shipped
    config declares none (the default run's outputs stay as they were)."""
    from conftest import load_config

    assert not [m for m in load_config()["measurements"] if m["kind"] == "stretched_drops"]
    proc = run_snakemake(tmp_path, _stretched(tmp_path), "-n", "results/fits/summary.csv", "results/figures/lambda_alpha.png")
    assert "fit_G_drops" in proc.stdout and "results/fits/G_drops_steps.nc" in proc.stdout


@pytest.mark.workflow
@pytest.mark.slow
def test_workflow_fits_a_declared_stretched_drop_set(tmp_path):
    """Against the rule contract (results/fits/G_drops_<name>.nc, summary rows, Fig. 3), on the tiny config's coarse
    FEM family (h0/l_c 0.5, 1; alpha <= 2): the few small drops it covers are fitted, the others left out and listed.
    Only the steps up to 800 rpm: with the faster ones the interval of G reaches the family's reach and is refused
    (test_an_interval_of_G_at_the_fem_reach_is_refused). G itself is not checked here: a reach of alpha <= 2 leaves
    out the drops stretched most, which biases G; the full family's recovery of 224 Pa is
    test_synthetic_drop_set_recovers_G."""
    lines = SYNTHETIC.read_text().splitlines()
    slow = [ln for ln in lines if ln.startswith(("#", "drop")) or int(ln.split(",")[1]) <= 800]
    run_snakemake(tmp_path, _stretched(tmp_path, "\n".join(slow) + "\n"), "results/fits/G_drops_steps.nc", "results/figures/lambda_alpha.png")
    ds = read_dataset(tmp_path / "results/fits/G_drops_steps.nc")
    a = ds.attrs
    assert a["generating_rule"] == "fit_G_drops" and a["synthetic"] == "true" and a["model"] == "fem"
    assert 0 < a["n_used"] < ds.sizes["row"] and a["excluded"] != "none"
    assert 0 < a["G_low_Pa"] <= a["G_Pa"] <= a["G_high_Pa"] < math.inf
    rows = pd.read_csv(tmp_path / "results/fits/G_drops_steps.csv")
    assert set(rows.quantity) >= {"G_Pa", "n_used"} and set(rows.dataset) == {"steps"}
    assert (tmp_path / "results/figures/lambda_alpha.png").stat().st_size > 0
    # its log is whole: the rule, the data file with its checksum, the fit, the end (before: the script reopened
    # the log after job_log and wrote over its first lines)
    log = (tmp_path / "results/logs/fit_G_drops_steps.log").read_text()
    assert log.startswith("rule fit_G_drops (stretched=steps)\ndata file data/steps.csv, sha256 "), log[:300]
    assert "steps: G = " in log and "\ndone: results/fits/G_drops_steps.nc" in log and "\x00" not in log


def test_fig2c_reads_a_multi_step_drop_file(tmp_path):
    """Against the file itself: Fig. 2C's measured points from a stretched-drop file (omega2_rpm as Omega, heights
    in mm; l_c columns converted with the run's l_c) are the file's rows."""
    from rtgel.plotting import stretching

    m = stretching.read_measured(SYNTHETIC)
    raw = pd.read_csv(SYNTHETIC, comment="#")
    assert list(m.omega_rpm) == list(raw.omega2_rpm) and list(m.h_mm) == list(raw.h_mm)
    lc = write(tmp_path / "lc.csv", "drop,omega2_rpm,h0_over_lc,h_over_lc\nd1,800,1.0,1.2\n")
    mm = stretching._measured_mm(stretching.read_measured(lc), 0.5)
    assert mm.h_mm.tolist() == [0.6] and mm.h0_mm.tolist() == [0.5]
    with pytest.raises(ValueError, match="missing columns"):
        stretching.read_measured(write(tmp_path / "bad.csv", "drop,h0_mm\nd1,0.4\n"))
