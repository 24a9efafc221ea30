"""Bad measurement files are refused naming the file (and row), at start-up when declared in the config;
a hair pattern no fit can explain is refused instead of written as NaN (rtgel.estimates)."""

import numpy as np
import pytest

from conftest import ROOT, tiny_config
from rtgel import calibration, stats
from rtgel.config import check_config
from rtgel.estimates import estimate_problem, require_estimate
from rtgel.fits import MODELS, fit_pattern, pattern_tables
from rtgel.measurements import MIN_FIT_HEIGHTS, MeasurementError, read_heights

EXAMPLE = ROOT / "data" / "example_hairs.csv"
LC_M = 0.41937e-3  # l_c of the example's process (its header: VPS-8, R = 63.6 mm, Omega1 = 400 rpm)


def _write(tmp_path, content, name="h.csv"):
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


# ------------------------------------------------------------------ one test per kind of bad file

BAD_FILES = {
    "latin1": ("# H\xf6he\nh_mm\n0.7\n1.0\n".encode("latin-1"), {}, "not UTF-8 text: byte 0xf6 on line 1", None),
    "binary": (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", {}, "binary file", None),
    "decimal_comma": ("h_mm\n0,718\n1,04\n", {}, "decimal comma", 1),
    "quoted_decimal_comma": ('h_mm\n0.7\n"1,04"\n', {}, "write decimals with a point", 2),
    "repeated_column": ("h_mm,h_mm\n0.7,0.8\n1.0,1.1\n", {}, "'h_mm' appears more than once", None),
    "two_height_columns": ("h_over_lc,h_mm\n1.0,0.42\n2.0,0.84\n", {}, "several height columns", None),
    "vanishing_height": ("h_mm\n1e-300\n2e-300\n", {}, "below 1e-06 l_c", 1),
    "zero_height": ("h_mm\n0.7\n0\n", {}, "must be positive", 2),
    "negative_height": ("h_mm\n-0.7\n", {}, "must be positive", 1),
    "nan_height": ("h_mm\n0.7\nnan\n", {}, "non-finite", 2),
    "inf_height": ("h_mm\ninf\n0.7\n", {}, "non-finite", 1),
    "one_hair": ("h_mm\n0.7\n", {"min_count": MIN_FIT_HEIGHTS}, "1 height: a fit needs at least 2", None),
}


@pytest.mark.parametrize("case", list(BAD_FILES))
def test_bad_file_is_refused_naming_file_and_row(tmp_path, case):
    """Before: latin-1 gave a bare UnicodeDecodeError, decimal commas were read as their integer part
    (0,718 -> 0), a repeated column took the first, 1e-300 broke a root finder, one hair failed in the job."""
    content, kwargs, words, row = BAD_FILES[case]
    path = _write(tmp_path, content)
    with pytest.raises(MeasurementError) as info:
        read_heights(path, lc_m=LC_M, **kwargs)
    msg = str(info.value)
    assert str(path) in msg and words in msg, msg
    assert info.value.row == row


def test_a_directory_is_not_reported_as_missing(tmp_path):
    with pytest.raises(MeasurementError, match="is a directory"):
        read_heights(tmp_path)
    with pytest.raises(MeasurementError, match="file not found"):
        read_heights(tmp_path / "nope.csv")


def test_a_declared_column_among_two_height_columns_is_read():
    """The ambiguity is the undeclared choice only: naming the column reads it."""
    assert read_heights(EXAMPLE, column="h_mm", lc_m=LC_M).size == 40


def test_drop_listed_twice_at_one_step_is_refused(tmp_path):
    path = _write(tmp_path, "drop,omega2_rpm,h0_mm,h_mm\na,600,0.4,0.5\nb,600,0.5,0.6\na,600,0.4,0.52\n")
    with pytest.raises(MeasurementError, match=r"row 3.*drop 'a' at omega2_rpm 600 is also in row 1"):
        calibration.read_drops(path, lc_m=LC_M)


def test_stretched_drop_file_in_latin1_names_the_file(tmp_path):
    path = _write(tmp_path, "# Tröpfchen\nh0_mm,h_mm\n0.4,0.5\n".encode("latin-1"))
    with pytest.raises(MeasurementError, match="not UTF-8"):
        calibration.read_drops(path, lc_m=LC_M)


# ------------------------------------------------------------------ the same at start-up (config measurements)


def _declare(tmp_path, content, kind="hairs"):
    cfg = tiny_config()
    path = _write(tmp_path, content, name=f"{kind}.csv")
    cfg["measurements"] = [{"name": "mine", "path": str(path), "kind": kind, "experiment": "fig1_vps8"}]
    return cfg, path


@pytest.mark.parametrize("content, words", [
    ("h_mm\n0.7\n", "a fit needs at least 2"),
    ("h_mm\n0,718\n1,04\n", "decimal comma"),
    ("h_mm\n0.7\n1.0\n".encode("utf-16"), "binary file"),
])
def test_declared_hair_file_is_refused_at_start_up(tmp_path, content, words):
    """Before: a one-hair file passed the start-up check and failed in fit_G without the file name."""
    cfg, path = _declare(tmp_path, content)
    with pytest.raises(ValueError) as info:
        check_config(cfg)
    assert str(path) in str(info.value) and words in str(info.value)


def test_declared_drop_file_above_the_stability_limit_is_refused_at_start_up(tmp_path):
    cfg, path = _declare(tmp_path, "h0_over_lc\n1.0\n2.5\n", kind="drops")
    with pytest.raises(ValueError, match=r"row 2: drop height 2\.5 l_c is above the stability limit"):
        check_config(cfg)


def test_drops_of_one_height_give_no_log_normal():
    """Before: ValueError 'sigma must be > 0' (identical drops) or NaN standard errors (nearly identical)."""
    for x in ([1.0, 1.0, 1.0], [1.0, 1.0000001]):  # identical, and identical to six digits
        with pytest.raises(ValueError, match="do not spread"):
            stats.fit_initial(np.array(x))


# ------------------------------------------------------------------ outliers and fits with no answer


def _example_with(extra_mm):
    y = read_heights(EXAMPLE, lc_m=LC_M)
    return np.append(y, np.asarray(extra_mm) * 1e-3 / LC_M)


def test_one_absurd_height_leaves_the_robust_fit_finite():
    """1e6 mm among 40 good heights is what the robust model's contamination is for: a finite alpha~ near the
    one without it (reference: the fit of the 40 alone), and the absurd hair flagged."""
    clean = fit_pattern(read_heights(EXAMPLE, lc_m=LC_M), 0.29, LC_M, 10.0, 1070.0)
    pf = fit_pattern(_example_with([1e6]), 0.29, LC_M, 10.0, 1070.0)
    a = pf.fits["eq3"].alpha_tilde
    assert np.isfinite(a) and all(np.isfinite(pf.shear_modulus("eq3")))
    assert abs(a / clean.fits["eq3"].alpha_tilde - 1) < 0.05
    assert estimate_problem(pf) is None
    assert bool(pf.influence("eq3").flagged[-1])


def test_one_absurd_height_is_refused_by_the_exact_model_with_its_row():
    """Eq. 4 needs every hair from a drop below the stability limit: the 1e6 mm hair needs alpha~ ~ 1.8e6, beyond
    the bounds. Before: exit 0 with alpha~ nan and G nan [nan, inf]."""
    pf = fit_pattern(_example_with([1e6]), 0.29, LC_M, 10.0, 1070.0, model="exact")
    with pytest.raises(ValueError, match=r"hairs\.csv: no alpha~ within the bounds explains the largest height.*row 41"):
        require_estimate(pf, "hairs.csv")


def test_compared_model_without_an_estimate_says_why_in_the_dataset():
    """The fit_G dataset carries both models; the exact one's NaN comes with its reason, not as a result."""
    y = _example_with([1e6])
    robust, exact = (fit_pattern(y, 0.29, LC_M, 10.0, 1070.0, model=m) for m in MODELS)
    ds, _ = pattern_tables("mine", robust, "value", compare=[exact])
    assert np.isfinite(float(ds["alpha_tilde_eq3"])) and np.isnan(float(ds["alpha_tilde_eq3_exact"]))
    assert "row 41" in ds.attrs["no_estimate_exact"]


def test_heights_that_fit_no_hair_are_refused_by_the_robust_model():
    """Hairs a hundred times below every drop of the pattern (a wrong unit): all contamination, no estimate."""
    pf = fit_pattern(np.array([0.01, 0.02, 0.015]), 0.29, LC_M)
    with pytest.raises(ValueError, match="3 of 3 heights fit no hair of the pattern"):
        require_estimate(pf, "small.csv")


@pytest.mark.parametrize("options, words", [
    ({"bounds": (60.0, 0.001)}, "bounds"), ({"mu": float("nan")}, "mu"), ({"sigma": float("inf")}, "sigma"),
    ({"level": 1.5}, "confidence level"),
])
def test_fit_options_that_give_no_answer_are_refused(options, words):
    """Before: reversed bounds gave NaN alpha~ (log-likelihood -inf); mu nan a root finder's message."""
    with pytest.raises(ValueError, match=words):
        fit_pattern(read_heights(EXAMPLE, lc_m=LC_M), 0.29, LC_M, **options)


def test_fem_beta_without_converged_points_is_refused():
    """beta_source fem with no converged FEM point in fit.fem_alpha_range gave beta NaN to every G fit."""
    import xarray as xr

    from rtgel.fits import select_beta

    ds = xr.Dataset({"beta_fem_ref": ((), np.nan), "reference_h0_over_lc": ((), 0.9)}, attrs={"alpha_range": [0.0, 0.1]})
    with pytest.raises(ValueError, match=r"no beta at h0/l_c = 0\.9.*fit\.fem_alpha_range"):
        select_beta(ds, "fem", None)


def test_valid_patterns_have_an_estimate():
    """Principle check against over-refusal: the shipped example and a synthetic pattern of the paper's
    parameters (Fig. 4B, alpha~ = 1.93) fit with both models without a refusal."""
    rng = np.random.default_rng(1)
    synthetic = stats.HairDistribution(1.93, beta=0.29).rvs(200, rng)
    for y in (read_heights(EXAMPLE, lc_m=LC_M), synthetic):
        for model in MODELS:
            assert estimate_problem(fit_pattern(y, 0.29, LC_M, model=model)) is None


# ------------------------------------------------------------------ through the workflow's fit_G rule


@pytest.mark.slow
@pytest.mark.parametrize("model", MODELS)
def test_fit_G_of_a_declared_file_with_an_absurd_height(tmp_path, model):
    """Before: G_<name>.nc written full of NaN (exit 0). Now the robust model (default) writes finite alpha~ and G,
    the exact one's NaN beside them with its reason; with fit.model exact the job fails naming file and row,
    and no G_<name>.nc is left."""
    import xarray as xr

    from conftest import run_snakemake

    cfg, path = _declare(tmp_path, open(EXAMPLE).read() + "1000000\n")
    cfg["fit"].update(use_fem=False, model=model)
    target = "results/fits/G_mine.nc"
    proc = run_snakemake(tmp_path / "run", cfg, target, check=False)
    out = tmp_path / "run" / target
    if model == "robust":
        assert proc.returncode == 0, proc.stderr[-3000:]
        with xr.open_dataset(out) as ds:
            assert np.isfinite([float(ds[v]) for v in ("alpha_tilde_eq3", "G_eq3", "G_eq3_low", "G_eq3_high")]).all()
            assert "row 41" in ds.attrs["no_estimate_exact"]
    else:
        assert proc.returncode != 0 and not out.exists()
        log = (tmp_path / "run" / "results" / "logs").glob("fit_G_mine*")
        text = proc.stdout + proc.stderr + "".join(p.read_text() for p in log)
        assert "row 41" in text and str(path) in text


# ------------------------------------------------------------------ a declared unit against the column's own, on every path


@pytest.mark.parametrize("kind, column", [("hairs", "h_over_lc"), ("drops", "h0_over_lc")])
def test_config_unit_contradicting_the_column_is_refused_at_start_up(tmp_path, kind, column):
    """The config's measurements[].unit reaches read_heights like the options: unit mm on a column stating l_c is
    refused at start-up, naming the file, the column and the unit; unit lc on it is read."""
    cfg, path = _declare(tmp_path, f"{column}\n0.8\n1.2\n", kind=kind)
    cfg["measurements"][0]["unit"] = "mm"
    with pytest.raises(ValueError) as info:
        check_config(cfg)
    assert str(path) in str(info.value) and f"column {column!r} states its unit, lc," in str(info.value)
    cfg["measurements"][0]["unit"] = "lc"
    check_config(cfg)


@pytest.mark.parametrize("option", ["--unit", "--drops-unit"])
def test_cli_unit_contradicting_the_column_is_refused(tmp_path, capsys, option):
    """fit-hairs --unit mm on h_over_lc (and --drops-unit mm on h0_over_lc): exit 2 naming the column and the
    unit, no fit; before, the heights in l_c were read as millimetres."""
    from rtgel.cli import main

    hairs = _write(tmp_path, "h_over_lc\n" + "\n".join(f"{v:.6g}" for v in stats.HairDistribution(1.93).rvs(50, random_state=3)) + "\n")
    drops = _write(tmp_path, "h0_over_lc\n0.8\n1.0\n1.2\n", name="d.csv")
    args = ["fit-hairs", str(hairs), "--lc-mm", "0.42", "--drops", str(drops), option, "mm"]
    assert main(args) == 2
    column = "h_over_lc" if option == "--unit" else "h0_over_lc"
    err = capsys.readouterr().err
    assert f"column {column!r} states its unit, lc, but the unit declared is 'mm'" in err, err


# ------------------------------------------------------------------ the speeds of a drop file


def _drop_file(tmp_path, speed):
    return _write(tmp_path, f"drop,omega2_rpm,h0_mm,h_mm\na,500,0.4,0.5\na,{speed},0.4,0.55\n", name="steps.csv")


@pytest.mark.parametrize("cell", ["600", "1e6", "1000000.5", "5e8", "1e308", "0", "-600", "1e-300", "nan", "inf", "fast"])
def test_drop_file_speeds_are_refused_as_the_omega2_option_refuses_them(tmp_path, cell):
    """Before: omega2_rpm was read as a height: 5e8 rpm passed (G 4e13 Pa), 1e308 was 'no hair is that long'.
    A speed of the file is refused exactly when --omega2 refuses it (rtgel.ranges.SPEED), by file, row and
    column, in the option's words for a finite number; the message is about a speed, never a height."""
    import argparse

    from rtgel.cli.options import speed

    try:
        speed(cell)
        refused_by_option = None
    except argparse.ArgumentTypeError as exc:
        refused_by_option = str(exc)
    path = _drop_file(tmp_path, cell)
    if refused_by_option is None:
        assert calibration.read_drops(path, lc_m=LC_M).omega2_rpm[1] == float(cell)
        return
    with pytest.raises(MeasurementError) as info:
        calibration.read_drops(path, lc_m=LC_M)
    msg = str(info.value)
    assert msg.startswith(f"{path}, row 2 (line 3): ") and "speed" in msg and "'omega2_rpm'" in msg, msg
    assert "height" not in msg and "hair" not in msg
    if cell not in ("nan", "inf", "fast"):
        assert refused_by_option in msg


@pytest.mark.parametrize("cell", ["6_00", "６００"])
def test_drop_file_speed_that_is_no_plain_number_is_refused(tmp_path, cell):
    """The speeds are cells like the heights: a digit group or other digits are refused, not read as 600."""
    with pytest.raises(MeasurementError, match=f"row 2 \\(line 3\\): non-numeric speed '{cell}' in column 'omega2_rpm'"):
        calibration.read_drops(_drop_file(tmp_path, cell), lc_m=LC_M)


def test_drop_file_heights_and_errors_take_the_plain_number_rule_too(tmp_path):
    """h0, h and the error columns of a drop file are read as heights: '0.4_1' is refused by row and column."""
    for header, row, column in [("h0_mm,h_mm", "0.4_1,0.5", "h0_mm"), ("h0_mm,h_mm,h_err_mm", "0.4,0.5,0_01", "h_err_mm")]:
        with pytest.raises(MeasurementError, match=f"row 1 \\(line 2\\): non-numeric height '.*' in column '{column}'"):
            calibration.read_drops(_write(tmp_path, f"{header}\n{row}\n"), lc_m=LC_M)


def test_drop_ids_longer_than_the_limit_are_refused(tmp_path):
    """A drop id is held as a fixed-width string per row (MAX_DROP_ID_CHARS): an id of the limit is read, a longer
    one refused by row; an empty or missing id is the row's number."""
    from rtgel.calibration.drops import MAX_DROP_ID_CHARS

    ok = "x" * MAX_DROP_ID_CHARS
    path = _write(tmp_path, f"h0_mm,h_mm,drop\n0.4,0.5,{ok}\n0.4,0.5,\n0.4,0.5\n")
    assert calibration.read_drops(path, lc_m=LC_M).drop.tolist() == [ok, "row 2", "row 3"]
    path = _write(tmp_path, f"h0_mm,h_mm,drop\n0.4,0.5,a\n0.4,0.5,{ok}y\n")
    with pytest.raises(MeasurementError, match=f"row 2 \\(line 3\\): drop id of {MAX_DROP_ID_CHARS + 1} characters"):
        calibration.read_drops(path, lc_m=LC_M)


def test_drop_file_rows_are_limited_like_the_hair_files(tmp_path, monkeypatch):
    """read_drops reads through rtgel.measurements.table, so MAX_ROWS (lowered to 3) bounds a drop file too."""
    from rtgel import measurements

    monkeypatch.setattr(measurements, "MAX_ROWS", 3)
    path = _write(tmp_path, "h0_mm,h_mm\n" + "0.4,0.5\n" * 3)
    assert calibration.read_drops(path, lc_m=LC_M).h.size == 3
    path = _write(tmp_path, "h0_mm,h_mm\n" + "0.4,0.5\n" * 4)
    with pytest.raises(MeasurementError, match="more than 3 data rows"):
        calibration.read_drops(path, lc_m=LC_M)
