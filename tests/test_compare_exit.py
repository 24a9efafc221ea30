"""`python -m rtgel compare` exit codes mean what README.md says: 0 agree, 1 differ, 2 cannot compare.

Every probe below is an input with which no comparison can be made (an unreadable tolerance config,
a tolerance that is not a finite number >= 0, a side that is missing, of the wrong kind, truncated,
without manifest or without datasets, a report that cannot be written): each must exit 2 with a
message naming what is wrong, never 1, which a script would read as "the results differ".
"""

from __future__ import annotations

import subprocess
import sys
import tarfile

import pytest
import yaml

from rtgel.archive import write_archive
from rtgel.cli.archive import compare_main
from rtgel.compare import Tolerances
from test_archive import CONFIG, build, make_results, rewrite


@pytest.fixture
def sides(tmp_path, monkeypatch):
    """An archive and the results folder it was made from (they agree), in a folder without
    config.yaml, which is the current folder (compare reads ./config.yaml when present)."""
    monkeypatch.chdir(tmp_path)
    return build(tmp_path / "a"), tmp_path / "a"


def run_cli(cwd, *args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rtgel", "compare", *map(str, args)], cwd=cwd, capture_output=True, text=True)


def test_malformed_config_in_current_folder_case_exits_2_naming_it(sides, tmp_path):
    """The issue's case: a malformed ./config.yaml gave a YAML traceback and exit 1 ("differ")."""
    a, folder = sides
    (tmp_path / "config.yaml").write_text("archive: {compare: [1, 2\n")
    proc = run_cli(tmp_path, a, folder)
    assert proc.returncode == 2, proc.stderr
    assert "config.yaml: cannot read the tolerances" in proc.stderr and "--config FILE" in proc.stderr
    assert "Traceback" not in proc.stderr
    # named explicitly it is refused the same way; another file (or none) compares
    assert compare_main([str(a), str(folder), "--config", "config.yaml"]) == 2
    assert compare_main([str(a), str(folder), "--config", "/dev/null"]) == 0


@pytest.mark.parametrize(
    "option",
    [["--rtol", "-1"], ["--atol", "nan"], ["--rtol", "inf"], ["--atol=-1e-3"], ["--rtol", "abc"], ["--atol", "-inf"]],
    ids=lambda o: "".join(o),
)
def test_tolerance_option_case_not_finite_nonnegative_exits_2_naming_it(sides, capsys, option):
    """Probe: --rtol -1 (which failed identical values) and --atol nan (which passed anything) were
    accepted; every tolerance option must be a finite number >= 0."""
    a, folder = sides
    with pytest.raises(SystemExit) as exit_:
        compare_main([str(a), str(folder), *option])
    assert exit_.value.code == 2
    assert f"argument {option[0].split('=')[0]}" in capsys.readouterr().err


@pytest.mark.parametrize(
    "text, named",
    [
        ("- 1\n", "not a config"),
        ("archive: 3\n", "not a config"),
        ("archive: {compare: [1]}\n", "archive.compare: must be a mapping"),
        ("archive: {compare: {rtol: -1.0e-6}}\n", "archive.compare.rtol"),
        ("archive: {compare: {atol: .nan}}\n", "archive.compare.atol"),
        ("archive: {compare: {rtol: abc}}\n", "archive.compare.rtol"),
        ("archive: {compare: {variables: {lambda: 3}}}\n", "archive.compare.variables.lambda"),
        ("archive: {compare: {variables: {lambda: {rtol: .inf}}}}\n", "archive.compare.variables.lambda.rtol"),
        ("archive: {compare: {variables: {lambda: {rtool: 1.0e-3}}}}\n", "archive.compare.variables.lambda"),
    ],
    ids=["list", "archive-number", "compare-list", "negative-rtol", "nan-atol", "text-rtol", "variable-number", "variable-inf", "variable-typo"],
)
def test_tolerance_config_case_exits_2_naming_file_and_key(sides, tmp_path, capsys, text, named):
    """Probe: a --config file whose archive.compare is not a mapping of finite tolerances >= 0 gave
    an AttributeError traceback (exit 1), a bare float() message, or was silently ignored."""
    a, folder = sides
    (tmp_path / "tol.yaml").write_text(text)
    assert compare_main([str(a), str(folder), "--config", "tol.yaml"]) == 2
    err = capsys.readouterr().err
    assert "tol.yaml" in err and named in err, err


def test_missing_config_file_case_exits_2(sides, capsys):
    a, folder = sides
    assert compare_main([str(a), str(folder), "--config", "nope.yaml"]) == 2
    assert "nope.yaml" in capsys.readouterr().err


def _truncated(path, out):
    data = path.read_bytes()
    out.write_bytes(data[: len(data) // 2])


def _without_manifest(path, out):
    rewrite(path, out, lambda name, data: None if name == "manifest.json" else data)


def _text_file(path, out):
    out.write_text("not an archive\n")


def _plain_netcdf(path, out):
    out.write_bytes((path.parent / "results/fem/lambda_alpha.nc").read_bytes())


def _no_datasets(path, out):
    write_archive(out, [], name="empty", config=CONFIG, root=path.parent)


def _plain_tar_of_results(path, out):
    with tarfile.open(out, "w:gz") as tar:
        tar.add(path.parent / "results/fem/lambda_alpha.nc", arcname="results/fem/lambda_alpha.nc")


BROKEN_SIDES = {
    "truncated-archive": _truncated,
    "archive-without-manifest": _without_manifest,
    "text-file-as-archive": _text_file,
    "netcdf-file-as-side": _plain_netcdf,
    "archive-without-datasets": _no_datasets,
    "tar-without-manifest": _plain_tar_of_results,
}


@pytest.mark.parametrize("kind", sorted(BROKEN_SIDES))
def test_side_that_cannot_be_read_case_exits_2_naming_it(sides, tmp_path, capsys, kind):
    """Probe: a truncated archive, one without manifest or without datasets (it compared as
    "everything only in B", exit 1, or against another empty one as "agree", exit 0), a text or
    NetCDF file given as an archive."""
    a, folder = sides
    broken = tmp_path / f"{kind}.tar.gz"
    BROKEN_SIDES[kind](a, broken)
    for args in ([broken, folder], [folder, broken], [broken, broken]):
        assert compare_main([str(x) for x in args]) == 2, (kind, args)
        assert broken.name in capsys.readouterr().err


def test_missing_side_and_unreadable_dataset_case_exit_2(sides, tmp_path, capsys):
    """Probe: a side that does not exist, and a results folder with a file that is no NetCDF."""
    a, folder = sides
    assert compare_main([str(a), str(tmp_path / "nowhere")]) == 2
    bad = tmp_path / "bad"
    make_results(bad)
    (bad / "results/fem/lambda_alpha.nc").write_text("a: 1\n")
    assert compare_main([str(a), str(bad)]) == 2
    assert "lambda_alpha.nc: cannot be read as a dataset" in capsys.readouterr().err


def test_report_that_cannot_be_written_case_exits_2(sides, tmp_path, capsys):
    """Probe: -o into a folder that cannot be created (under a plain file): refused before the comparison,
    naming -o and why (before: the comparison ran, then 'cannot write the report')."""
    a, folder = sides
    (tmp_path / "plain").write_text("")
    assert compare_main([str(a), str(folder), "-o", str(tmp_path / "plain/report.md")]) == 2
    assert f"-o {tmp_path / 'plain/report.md'}: {tmp_path / 'plain'} is not a folder" in capsys.readouterr().err


def test_tolerances_refuse_negative_and_nonfinite_values():
    """Tolerances checks its values however it is built (the compare_reference rule builds it from
    the config), naming the key."""
    for kwargs, named in (({"rtol": -1}, "rtol"), ({"atol": float("nan")}, "atol"), ({"variables": {"x": {"atol": -1}}}, "x.atol")):
        with pytest.raises(ValueError, match=named):
            Tolerances(**kwargs)
    assert Tolerances(rtol=0, atol=0).for_variable("d", "v") == (0.0, 0.0)


def test_principle_exit_codes_mean_agree_differ_cannot_compare(sides, tmp_path):
    """Principle: 0 when the sides agree, 1 only after a finished comparison that found differences,
    2 whenever no comparison was made (the real command line, as a script would call it)."""
    a, folder = sides
    other = build(tmp_path / "b", mesh_error=1e-3)
    (tmp_path / "tol.yaml").write_text(yaml.safe_dump({"archive": {"compare": {"rtol": 1e-6, "atol": 0}}}))
    assert run_cli(tmp_path, a, folder).returncode == 0
    differ = run_cli(tmp_path, a, other, "--config", "tol.yaml")
    assert differ.returncode == 1 and "FAIL" in differ.stdout
    assert run_cli(tmp_path, a, other, "--config", "tol.yaml", "--rtol", "-1").returncode == 2
    assert run_cli(tmp_path, a, tmp_path / "nowhere").returncode == 2


@pytest.mark.parametrize("option", ["-o", "--output", "--config"])
def test_empty_path_case_exits_2_naming_the_option(sides, capsys, option):
    """Probe: `compare A B -o ''` wrote the report to standard output (an empty path read as "no -o") and
    exited 0; `--config ''` read ./config.yaml instead. An empty path names no file: exit 2, one line
    naming the option, nothing on standard output."""
    a, folder = sides
    assert compare_main([str(a), str(folder), option, ""]) == 2
    out, err = capsys.readouterr()
    named = "-o" if option == "--output" else option
    assert out == "" and err == f"error: cannot compare: {named} '': an empty path names no file\n"


def test_dataset_that_decodes_over_the_bound_case_exits_2_naming_it(sides, tmp_path, monkeypatch, capsys):
    """Probe: a NetCDF dataset whose variables decode to more than rtgel.archive.MAX_DECODED_BYTES (lowered
    here to one byte under lambda_alpha.nc's) exits 2, naming the file, the variable and the size, in one
    line without traceback; at the bound it compares (exit 0)."""
    from rtgel import archive

    a, folder = sides
    decoded = 8 * (2 * 11 * 2 + 2 + 11)  # lambda and status (h0 2 x alpha 11), their coordinates: float64 each
    monkeypatch.setattr(archive, "MAX_DECODED_BYTES", decoded - 1)
    for args in ([folder, a], [a, folder]):
        assert compare_main([str(x) for x in args]) == 2
        err = capsys.readouterr().err
        assert "lambda_alpha.nc" in err and "variable 'lambda' (2, 11) decodes to 176 bytes" in err, err
        assert err.count("\n") == 1 and "Traceback" not in err
    monkeypatch.setattr(archive, "MAX_DECODED_BYTES", decoded)
    assert compare_main([str(a), str(folder)]) == 0
