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
    ("melts:\n  PDMS: {gamma_N_per_m: .nan, rho_kg_per_m3: 1030}\n", "gamma_N_per_m must be positive and finite"),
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
