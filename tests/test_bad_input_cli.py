"""Bad command-line input: exit 2 with a one-line message naming the option (or the file), never exit 0
with NaN where a number was asked for."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT
from rtgel.cli import build_parser, main

EXAMPLE = str(ROOT / "data" / "example_hairs.csv")
DROPS = str(ROOT / "data" / "synthetic_drops_fig2_pdms.csv")
#: Arguments that make each command's parse succeed, so that one bad option is the only error.
BASE_ARGS = {
    "fit-hairs": [EXAMPLE],
    "fit-drops": [DROPS],
    "predict": ["--G", "40", "--omega2", "1000"],
    "fem-threshold": ["--kH", "2"],
}


def exit_code(argv):
    """main's exit code, whether argparse exits (usage error) or main returns."""
    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code


def _numeric_options():
    """(command, option) for every option of the fit, calibration and FEM commands that takes a number."""
    parser = build_parser()
    sub = next(a for a in parser._actions if a.choices and "fit-hairs" in a.choices)
    for command in BASE_ARGS:
        for action in sub.choices[command]._actions:
            if action.option_strings and action.type is not None and action.type is not str:
                yield command, action.option_strings[-1]


NUMERIC_OPTIONS = list(_numeric_options())


# ------------------------------------------------------------------ the issue's cases


@pytest.mark.parametrize("args, option", [
    (["--mu", "nan"], "--mu"),
    (["--omega2", "nan"], "--omega2"),
    (["--g-eff", "inf"], "--g-eff"),
    (["--lc-mm", "-0.4"], "--lc-mm"),
    (["--level", "0"], "--level"),
    (["--level", "1.5"], "--level"),
    (["--sigma", "-1"], "--sigma"),
    (["--beta", "2"], "--beta"),
    (["--cut", "inf"], "--cut"),
])
def test_fit_hairs_bad_option_is_named(args, option, capsys):
    """Before: --mu nan gave a root finder's message, --omega2 nan and --g-eff inf exit 0 with G nan or inf,
    --lc-mm -0.4 blamed the hair heights, --level 0 was accepted and --level 1.5 failed without the option."""
    assert exit_code(["fit-hairs", EXAMPLE, *args]) == 2
    err = capsys.readouterr().err
    assert f"argument {option}:" in err and "hair heights" not in err


def test_the_message_is_one_line_after_the_usage():
    """Through `python -m rtgel`: exit 2, the last line of stderr names the option, nothing on stdout."""
    proc = subprocess.run([sys.executable, "-m", "rtgel", "fit-hairs", EXAMPLE, "--lc-mm", "-0.4"],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.strip().splitlines()[-1] == (
        "python -m rtgel fit-hairs: error: argument --lc-mm: must be a positive finite number, got -0.4")


@pytest.mark.parametrize("args, words", [
    (["--omega2", "300"], "--omega2 (300 rpm) must exceed --omega1 (400 rpm)"),
    (["--omega2", "1000", "--g-eff", "5"], "pass --g-eff or --omega2, not both"),
])
def test_fit_hairs_inconsistent_process_is_named(args, words, capsys):
    assert exit_code(["fit-hairs", EXAMPLE, *args]) == 2
    assert words in capsys.readouterr().err


def test_predict_slow_down_is_named(capsys):
    assert exit_code(["predict", "--G", "40", "--omega2", "300"]) == 2
    assert "--omega2 (300 rpm) must exceed --omega1 (400 rpm)" in capsys.readouterr().err


def _outlier_file(tmp_path):
    path = tmp_path / "outlier.csv"
    path.write_text(open(EXAMPLE).read() + "1000000\n")
    return str(path)


def test_fit_hairs_absurd_height_robust_gives_finite_numbers(tmp_path, capsys):
    """One height of 1e6 mm among 40 good ones: the robust model (default) gives a finite alpha~ and G."""
    assert exit_code(["fit-hairs", _outlier_file(tmp_path), "--omega2", "1000", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert all(isinstance(r[k], float) for k in ("alpha_tilde", "alpha_tilde_low", "alpha_tilde_high", "G_Pa", "G_low_Pa", "G_high_Pa"))


def test_fit_hairs_absurd_height_exact_is_refused(tmp_path, capsys):
    """--model exact: before, exit 0 with alpha~ nan and G nan [nan, inf]; now exit 2 naming file and row."""
    path = _outlier_file(tmp_path)
    assert exit_code(["fit-hairs", path, "--omega2", "1000", "--model", "exact"]) == 2
    out = capsys.readouterr()
    assert out.out == "" and path in out.err and "row 41" in out.err


@pytest.mark.parametrize("content, words", [
    ("h_mm\n0.7\n", "1 height: a fit needs at least 2"),
    ("h_mm\n1e-300\n2e-300\n3e-300\n", "below 1e-06 l_c"),
    ("h_over_lc\n0.01\n0.02\n0.015\n", "fit no hair of the pattern"),
])
def test_fit_hairs_file_that_gives_no_fit_is_named(tmp_path, content, words, capsys):
    """Before: one hair gave an error without the file; 1e-300 mm a root finder's message ('f(a) and f(b) must
    have different signs'); hairs below every drop an alpha~ of 1 made of contamination."""
    path = tmp_path / "h.csv"
    path.write_text(content)
    assert exit_code(["fit-hairs", str(path)]) == 2
    err = capsys.readouterr().err
    assert str(path) in err and words in err


@pytest.mark.parametrize("argv, option", [
    (["fit-drops", DROPS, "--level", "1"], "--level"),
    (["fit-drops", DROPS, "--rel-err", "nan"], "--rel-err"),
    (["fit-drops", DROPS, "--lc-mm", "0"], "--lc-mm"),
    (["fit-drops", DROPS, "--g-eff", "-9.8"], "--g-eff"),
    (["predict", "--G", "nan", "--omega2", "1000"], "--G"),
    (["predict", "--G", "40", "--target-alpha-tilde", "inf"], "--target-alpha-tilde"),
    (["predict", "--G", "40", "--omega2", "1000", "--mu", "inf"], "--mu"),
])
def test_calibration_commands_bad_option_is_named(argv, option, capsys):
    assert exit_code(argv) == 2
    assert f"argument {option}:" in capsys.readouterr().err


# ------------------------------------------------------------------ the principle, over every numeric option


@pytest.mark.parametrize("command, option", NUMERIC_OPTIONS, ids=[f"{c} {o}" for c, o in NUMERIC_OPTIONS])
@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_every_numeric_option_refuses_non_finite_values_naming_it(command, option, value, capsys):
    """Principle: every number from the command line is checked finite before any work, with the option named
    and exit code 2 (argparse's code for bad usage)."""
    assert exit_code([command, *BASE_ARGS[command], option, value]) == 2
    assert option in capsys.readouterr().err


def test_the_principle_covers_the_options_of_the_issue():
    names = {o for _, o in NUMERIC_OPTIONS}
    assert {"--mu", "--omega2", "--g-eff", "--lc-mm", "--level", "--G", "--kH", "--rel-err"} <= names


@pytest.mark.parametrize("text, words", [
    ("melts: [\n", "is not readable YAML"),
    ("fit: {}\n", "has no melts section"),
    ("melts:\n  PDMS: {gamma_N_per_m: 0.02}\n", "melts.PDMS has no rho_kg_per_m3"),
    ("melts:\n  PDMS: {gamma_N_per_m: .nan, rho_kg_per_m3: 1030}\n", "melts.PDMS.gamma_N_per_m must be a finite number, got nan"),
])
def test_predict_melt_from_a_bad_config_is_named(tmp_path, text, words, capsys):
    """Before: a YAML traceback, or a KeyError traceback for a melt without its density."""
    path = tmp_path / "config.yaml"
    path.write_text(text)
    assert exit_code(["predict", "--G", "40", "--omega2", "1000", "--melt", "PDMS", "--config", str(path)]) == 2
    assert words in capsys.readouterr().err


@pytest.mark.parametrize("argv, option, what", [
    (["fit-drops", DROPS, "--fem", "{fifo}"], "--fem", "FEM dataset"),
    (["predict", "--G", "40", "--omega2", "1000", "--model", "fem", "--fem", "{fifo}"], "--fem", "FEM dataset"),
    (["predict", "--G", "40", "--omega2", "1000", "--fem", "{fifo}"], "--fem", "FEM dataset"),
    (["predict", "--G", "40", "--omega2", "1000", "--melt", "PDMS", "--config", "{fifo}"], "--config", "config file"),
])
def test_a_fifo_input_is_named_a_fifo_not_missing(tmp_path, argv, option, what, capsys):
    """Before: 'no FEM dataset at …' or 'no …' for a FIFO, which exists. Refused by its stat (a reader would
    wait for a writer for ever), naming the option and what the file is."""
    fifo = tmp_path / "m_fifo.nc"
    os.mkfifo(fifo)
    assert exit_code([a.format(fifo=fifo) for a in argv]) == 2
    err = capsys.readouterr().err
    assert f"{option} {fifo}: is a FIFO (named pipe), not a regular file: the {what} must be one" in err, err
    assert "no FEM dataset" not in err and f"no {fifo}" not in err


def test_a_fifo_given_as_drops_is_named_by_its_option(tmp_path, capsys):
    """Before: 'error: <path>: is a FIFO …' without the option, as if it were the hairs file."""
    fifo = tmp_path / "drops_fifo.csv"
    os.mkfifo(fifo)
    assert exit_code(["fit-hairs", EXAMPLE, "--omega2", "1000", "--drops", str(fifo)]) == 2
    assert f"--drops {fifo}: is a FIFO (named pipe), not a regular file" in capsys.readouterr().err


@pytest.mark.parametrize("kind", ["fifo", "device"])
def test_compare_output_that_is_a_fifo_or_device_is_refused_before_comparing(tmp_path, kind, capsys):
    """-o naming a FIFO (a writer would wait for a reader) or a device (/dev/null: the report would be lost,
    and its temporary renamed over the device): refused by its stat, naming -o; the inputs are missing, so
    only a check made before the comparison can answer first."""
    out = tmp_path / "report_fifo.md" if kind == "fifo" else Path("/dev/null")
    if kind == "fifo":
        os.mkfifo(out)
    assert exit_code(["compare", str(tmp_path / "a"), str(tmp_path / "b"), "-o", str(out)]) == 2
    what = "is a FIFO (named pipe)" if kind == "fifo" else "is a character device"
    err = capsys.readouterr().err
    assert f"-o {out}: {what}, not a regular file" in err and str(tmp_path / "a") not in err, err


def test_compare_output_into_a_directory_is_refused_before_comparing(tmp_path, capsys):
    """Before: the comparison ran, then 'cannot write the report: [Errno 21] Is a directory', naming no option.
    Both inputs are missing here: only a check made before the comparison can name -o first."""
    out = tmp_path / "reports"
    out.mkdir()
    assert exit_code(["compare", str(tmp_path / "a"), str(tmp_path / "b"), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"-o {out}: is a directory, not a regular file" in err and str(tmp_path / "a") not in err, err
    assert list(out.iterdir()) == []  # no temporary of the report left in it
    assert exit_code(["compare", str(tmp_path / "a"), str(tmp_path / "b"), "-o", str(tmp_path / "no" / "r.md")]) == 2
    assert f"-o {tmp_path / 'no' / 'r.md'}: the folder {tmp_path / 'no'} does not exist" in capsys.readouterr().err


# ------------------------------------------------------------------ the library refuses what the CLI refuses


def _library_refusal(call) -> str:
    with pytest.raises(ValueError) as info:
        call()
    return str(info.value)


def _fit_hairs_call(**options):
    import numpy as np

    from rtgel.fits import fit_pattern

    y = np.linspace(1.0, 3.0, 40)  # hairs h/l_c; the values are refused before any fit
    return lambda: fit_pattern(y, options.pop("beta", 0.6), 1e-3, 9.8, 1000.0, **options)


def _fit_drops_call(level):
    from rtgel import calibration

    drops = calibration.read_drops(DROPS, lc_m=1.5e-3)
    fem = calibration.FemSurface.from_file(ROOT / "tests" / "data" / "calibration" / "lambda_alpha_default.nc")
    return lambda: calibration.fit_drops(drops, fem, 1.5e-3, 1000.0, 9.8, level=level)


def _read_drops_call(rel_err):
    from rtgel import calibration

    return lambda: calibration.read_drops(DROPS, lc_m=1.5e-3, rel_err=rel_err)


# (CLI option, its argparse type's name in rtgel.cli.options, the library call, its argument's name,
# values the option refuses)
REFUSED = ["0.0", "1.0", "2.0", "-0.3", "nan", "inf"]
LIBRARY_RANGES = [
    ("--level", "level", lambda v: _fit_hairs_call(level=v), "level", REFUSED + ["1e-08", "0.49"]),
    ("--beta", "beta_exponent", lambda v: _fit_hairs_call(beta=v), "beta", REFUSED),
    ("--level", "level", _fit_drops_call, "level", REFUSED + ["1e-08", "0.49"]),
    ("--rel-err", "relative_error", _read_drops_call, "rel_err", REFUSED + ["1e-08"]),
]


@pytest.mark.parametrize("option, type_name, call, name, text",
                         [(o, t, c, n, v) for o, t, c, n, values in LIBRARY_RANGES for v in values],
                         ids=[f"{n}-{i}-{v}" for i, (_, _, _, n, values) in enumerate(LIBRARY_RANGES) for v in values])
def test_the_library_refuses_what_the_cli_refuses_in_its_words(option, type_name, call, name, text):
    """Checked against the command line's own refusal (rtgel.ranges, one definition for both): every
    value its argparse type refuses, the library refuses too, with the same sentence after the name."""
    import argparse

    from rtgel.cli import options

    with pytest.raises(argparse.ArgumentTypeError) as refused:
        getattr(options, type_name)(text)
    cli = str(refused.value)
    message = _library_refusal(call(float(text)))
    assert message.endswith(f"{name} {cli}"), (message, cli)


def test_the_library_accepts_the_ends_the_cli_accepts():
    """The closed end of each range passes both (a level of 0.5, the smallest relative error), so the
    check refuses no more than the CLI does."""
    from rtgel.cli import options
    from rtgel.ranges import LEVEL, RELATIVE_ERROR

    assert options.level("0.5") == LEVEL.require(0.5, "level") == 0.5  # parsed text, no arithmetic: exact
    assert options.relative_error("1e-06") == RELATIVE_ERROR.require(1e-6, "rel_err") == 1e-6
    _read_drops_call(1e-6)()


def test_compare_refuses_a_relative_tolerance_that_passes_anything(tmp_path):
    """Principle 4 (the command line as the config): --rtol lies in [0, 1) as archive.compare.rtol does; at 1
    and above |a - b| <= rtol max(|a|, |b|) passes any two numbers of one sign."""
    proc = subprocess.run([sys.executable, "-m", "rtgel", "compare", str(tmp_path), str(tmp_path), "--rtol", "1e308"],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "--rtol" in proc.stderr and "[0, 1)" in proc.stderr, proc.stderr


# ------------------------------------------------------------------ the second sweep's cases

FEM = str(ROOT / "tests" / "data" / "calibration" / "lambda_alpha_default.nc")


@pytest.mark.parametrize("model", ["exact", "robust"])
@pytest.mark.parametrize("heights", [["1.0", "1.0"], ["1.0", "1.0000001", "1.0"], ["1.0"] * 10])
def test_drops_that_do_not_spread_are_refused_by_both_models(tmp_path, model, heights, capsys):
    """Property: a log-normal has no maximum-likelihood sigma for drops of one height (sd of log h0 -> 0).
    Before, --model exact printed mu 4.8e23 +- nan, a G of 4.5e-7 Pa, or an OverflowError traceback."""
    drops = tmp_path / "drops.csv"
    drops.write_text("h0_over_lc\n" + "\n".join(heights) + "\n")
    assert exit_code(["fit-hairs", EXAMPLE, "--omega2", "1000", "--drops", str(drops), "--model", model]) == 2
    out = capsys.readouterr()
    assert out.out == "" and f"--drops {drops}" in out.err and "do not spread" in out.err


def test_drops_above_the_cut_are_named_by_option_file_and_row(capsys):
    """The hair file given as drops: its four heights above the stability limit are named by row and value."""
    assert exit_code(["fit-hairs", EXAMPLE, "--omega2", "1000", "--drops", EXAMPLE]) == 2
    err = capsys.readouterr().err
    assert f"--drops {EXAMPLE}: 4 drop heights exceed the cut 2.1528 l_c" in err and "rows 2 (2.488), 11 (2.398)" in err


def _dataset_of_another_kind(tmp_path):
    """A valid NetCDF file without the variables of a FEM family or of the shapes (as a fit's dataset is)."""
    import xarray as xr

    path = tmp_path / "other.nc"
    xr.Dataset({"x": ("n", [1.0, 2.0])}).to_netcdf(path)
    return str(path)


@pytest.mark.parametrize("argv", [
    ["fit-drops", DROPS, "--rho", "1030", "--fem", "{other}"],
    ["predict", "--G", "100", "--omega2", "1000", "--fem", "{other}", "--model", "fem"],
    ["fit-drops", DROPS, "--rho", "1030", "--model", "eq3", "--shapes", "{other}"],
])
def test_a_dataset_of_another_kind_is_named(tmp_path, argv, capsys):
    """Before: a KeyError traceback ("No variable named 'stretch'"); now exit 2 naming the file and what it lacks."""
    other = _dataset_of_another_kind(tmp_path)
    assert exit_code([a.format(other=other) for a in argv]) == 2
    out = capsys.readouterr()
    assert out.out == "" and f"{other}: no '" in out.err and "Traceback" not in out.err


def test_a_shapes_file_given_is_never_passed_over(tmp_path, capsys):
    """--shapes naming no file: before, the FEM dataset's beta was taken silently (exit 0); now exit 2 naming --shapes."""
    assert exit_code(["fit-drops", DROPS, "--rho", "1030", "--model", "eq3", "--shapes", str(tmp_path / "none.nc"), "--fem", FEM]) == 2
    assert "--shapes " in capsys.readouterr().err


@pytest.mark.parametrize("value, words", [
    ("1.0e7", "rho_kg_per_m3 must be a number in [1, 100000], got 10000000.0"),
    ("1.0e-3", "rho_kg_per_m3 must be a number in [1, 100000], got 0.001"),
    ("true", "rho_kg_per_m3 must be a number, got True"),
    ("[1, 2]", "rho_kg_per_m3 must be a number, got [1, 2]"),
    ("abc", "rho_kg_per_m3 must be a number, got 'abc'"),
])
def test_a_melt_of_the_config_is_checked_like_the_options(tmp_path, value, words, capsys):
    """A melt's density from --config takes the range --rho takes (rtgel.ranges.DENSITY), by its key; before,
    1e7 and true were used (l_c from rho = 1), a list gave a TypeError traceback."""
    config = tmp_path / "config.yaml"
    config.write_text(f"melts:\n  m: {{rho_kg_per_m3: {value}, gamma_N_per_m: 0.02}}\n")
    assert exit_code(["predict", "--G", "100", "--omega2", "1000", "--melt", "m", "--config", str(config)]) == 2
    err = capsys.readouterr().err
    assert f"--melt m: {config}'s melts.m.{words}" in err


def test_a_config_file_is_not_read_beyond_its_size_limit(tmp_path, capsys):
    """A sparse file one byte over MAX_CONFIG_BYTES is refused by its size before it is read (before, a 5 GB
    sparse file was read whole: 10.6 GB of memory). No disk is used: the file is sparse."""
    from rtgel.config_values import MAX_CONFIG_BYTES

    config = tmp_path / "sparse.yaml"
    with open(config, "wb") as f:
        f.truncate(MAX_CONFIG_BYTES + 1)
    assert exit_code(["predict", "--G", "100", "--omega2", "1000", "--melt", "m", "--config", str(config)]) == 2
    assert f"is {MAX_CONFIG_BYTES + 1} bytes, more than the {MAX_CONFIG_BYTES}" in capsys.readouterr().err


@pytest.mark.parametrize("argv, words", [
    (["predict", "--G", "100", "--omega2", "1000", "--melt", "PDMS", "--rho", "2000"], "pass --melt or --rho/--gamma, not both"),
    (["predict", "--G", "100", "--omega2", "1000", "--melt", "PDMS", "--gamma", "0.05"], "pass --melt or --rho/--gamma, not both"),
    (["predict", "--G", "100", "--target-alpha-tilde", "2", "--omega2", "1000", "--model", "eq3"], "pass --omega2 or a target"),
    (["fit-hairs", EXAMPLE, "--lc-mm", "0.42", "--gamma", "5", "--omega2", "1000"], "pass --lc-mm or --gamma, not both"),
    (["fit-drops", DROPS, "--lc-mm", "0.42", "--gamma", "5", "--fem", FEM], "pass --lc-mm or --gamma, not both"),
])
def test_options_that_would_be_dropped_are_refused(argv, words, capsys):
    """Of two options that set the same value one was silently ignored (the PDMS result whatever --rho, the
    target's Omega2 whatever --omega2, l_c whatever --gamma); now the pair is refused by name."""
    cwd = os.getcwd()
    os.chdir(ROOT)  # --melt reads ./config.yaml
    try:
        assert exit_code(argv) == 2
    finally:
        os.chdir(cwd)
    assert words in capsys.readouterr().err


@pytest.mark.parametrize("argv, words", [
    (["predict", "--G", "1e12", "--target-alpha-tilde", "1000", "--model", "eq3"], "needs Omega2 = 1.788e+09 rpm"),
    (["predict", "--G", "1e-6", "--omega2", "1000"], "alpha~ = rho g_eff l_c / G = 2.629e+08"),
    (["predict", "--G", "40", "--target-median-h-mm", "1e4", "--model", "eq3"], "reach alpha~ <= 1000 (median 127.7 mm there): the largest alpha~ of a design"),
])
def test_a_design_beyond_any_process_is_refused(argv, words, capsys):
    """A design is made only within the ranges its options take: before, Omega2 = 1.8e9 rpm (the option takes
    at most 1e6), hairs of 1.5e8 mm at alpha~ = 2.6e8, and an Eq. 3 target blamed 'the FEM's continuation'."""
    assert exit_code(argv) == 2
    out = capsys.readouterr()
    assert out.out == "" and words in out.err


def test_a_level_is_never_rounded_in_the_output(capsys):
    """0.9999999 was printed as '100% interval' (six digits), 0.999999999 as 'the 1 interval'."""
    assert exit_code(["fit-drops", DROPS, "--rho", "1030", "--fem", FEM, "--level", "0.9999999"]) == 0
    assert "99.99999% interval" in capsys.readouterr().out
    assert exit_code(["fit-hairs", EXAMPLE, "--omega2", "1000", "--level", "0.999999999"]) == 2
    assert "the 0.999999999 interval of alpha~" in capsys.readouterr().err


@pytest.mark.parametrize("text", ["6_00", "1e3_0", "１０００", "١٠٠٠", "0x10", "1,5"])
def test_a_number_option_is_a_plain_decimal_number(text, capsys):
    """float() reads '6_00' as 600 and fullwidth or Arabic-Indic digits as digits: an option takes what a CSV
    cell takes (rtgel.ranges.spelled_as_number), so --omega2 6_00 is refused, not run at 600 rpm."""
    assert exit_code(["fit-hairs", EXAMPLE, "--omega2", text]) == 2
    assert f"argument --omega2: not a plain decimal number: {text!r}" in capsys.readouterr().err


@pytest.mark.parametrize("text, value", [("1000", 1000.0), (" 1e3 ", 1000.0), ("+1000.", 1000.0), ("1.0E+03", 1000.0)])
def test_plain_spellings_of_a_number_option_are_read(text, value):
    """The usual spellings of a float (signs, a trailing point, an exponent in either case, spaces) still parse."""
    from rtgel.cli.options import speed

    assert speed(text) == value  # exact: parsing a decimal string is correctly rounded, on any processor


def test_a_drop_fit_says_when_its_errors_cannot_be_right(capsys):
    """Goodness of fit (a property of chi2 on its dof): the synthetic drops at their own 3% errors give
    chi2 = 126 on 131 dof, no warning; the same drops at --rel-err 1e-6 give chi2 = 1.1e11, where the interval
    (223.3 [223.3, 223.3] Pa) takes impossible errors as given: before, nothing said so."""
    assert exit_code(["fit-drops", DROPS, "--rho", "1030", "--fem", FEM, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["goodness_warning"] is None
    assert exit_code(["fit-drops", DROPS, "--rho", "1030", "--fem", FEM, "--rel-err", "1e-6"]) == 0
    out = capsys.readouterr().out
    # chi2 as printed (4 digits of a solver's result) is not compared: only that it is flagged, on its dof
    assert "warning: chi2 = " in out and "e+11 on 131 degrees of freedom (p = 0)" in out and "is too narrow" in out
