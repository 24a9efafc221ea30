"""`python -m rtgel fit-hairs`: table and JSON output, process options, bad files."""

import json
import subprocess
import sys

import numpy as np
import pytest

from rtgel import params, stats
from rtgel.cli import main
from rtgel.measurements import write_heights


@pytest.fixture
def hairs(tmp_path):
    y = stats.HairDistribution(1.93).rvs(380, random_state=21)
    p = tmp_path / "hairs.csv"
    write_heights(p, y, ["example, synthetic"])
    return p, y


def test_json_matches_the_library_fit(hairs, capsys):
    """Reference: rtgel.stats.fit_alpha_tilde on the same heights, and G = rho g_eff l_c / alpha~ by hand."""
    p, y = hairs
    assert main(["fit-hairs", str(p), "--omega2", "644.92", "--model", "exact", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    f = stats.fit_alpha_tilde(y)
    assert out["alpha_tilde"] == pytest.approx(f.alpha_tilde, rel=1e-7)
    assert out["alpha_tilde_low"] <= out["alpha_tilde"] <= out["alpha_tilde_high"]
    lc = params.capillary_length(0.021, 1070, 0.0636, 400)
    g = params.acceleration_jump(0.0636, 400, 644.92)
    assert out["G_Pa"] == pytest.approx(1070 * g * lc / f.alpha_tilde, rel=1e-7)
    assert out["G_low_Pa"] <= out["G_Pa"] <= out["G_high_Pa"]


def test_lc_and_g_eff_directly_and_h_mm(tmp_path, capsys):
    """Reference: the same pattern given in mm with l_c, g_eff passed directly gives the same alpha~ and G."""
    y = stats.HairDistribution(6.36).rvs(300, random_state=3)
    lc_mm, g = 0.4194, 250.0
    p = tmp_path / "mm.csv"
    p.write_text("h_mm\n" + "\n".join(f"{v * lc_mm:.12g}" for v in y) + "\n")
    main(["fit-hairs", str(p), "--lc-mm", str(lc_mm), "--g-eff", str(g), "--model", "exact", "--json"])
    out = json.loads(capsys.readouterr().out)
    f = stats.fit_alpha_tilde(y)
    assert out["alpha_tilde"] == pytest.approx(f.alpha_tilde, rel=1e-8)
    assert out["G_Pa"] == pytest.approx(1070 * g * lc_mm * 1e-3 / f.alpha_tilde, rel=1e-8)


def test_table_output_via_python_m(hairs):
    """Reference: the documented command line, run as a subprocess; the table names alpha~ and G with intervals."""
    p, _ = hairs
    r = subprocess.run([sys.executable, "-m", "rtgel", "fit-hairs", str(p), "--omega2", "644.92"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "alpha~" in r.stdout and "G (Pa)" in r.stdout and "95% interval" in r.stdout


def test_without_omega2_there_is_no_G(hairs, capsys):
    """Reference: G needs g_eff; alpha~ alone is still fitted."""
    p, _ = hairs
    main(["fit-hairs", str(p), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert "G_Pa" not in out and np.isfinite(out["alpha_tilde"])


def test_bad_file_exits_with_the_named_error(tmp_path, capsys):
    """Reference: the measurement error contract (file and row in the message), exit code 2."""
    p = tmp_path / "bad.csv"
    p.write_text("h_over_lc\n1.0\n-2\n")
    assert main(["fit-hairs", str(p)]) == 2
    err = capsys.readouterr().err
    assert str(p) in err and "row 2" in err
