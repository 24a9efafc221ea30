"""Archives: reproducible writing, verification (tampering detected), comparison of result sets."""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
import tarfile
import time

import numpy as np
import pytest
import xarray as xr
import yaml

from rtgel import archive
from rtgel.archive import verify_archive, write_archive
from rtgel.cli.archive import compare_main, verify_main
from rtgel.compare import Tolerances, compare, compare_variable
from rtgel.datasets import write_dataset

CONFIG = {"shapes": {"h0_over_lc": [0.5, 1.0]}, "archive": {"name": "test", "compare": {"rtol": 1e-6, "atol": 1e-10}}}


def lambda_dataset(alpha, h0=(0.5, 1.0), mesh_error=0.0):
    """A stand-in for results/fem/lambda_alpha.nc: lambda(h0, alpha), with a 'mesh' perturbation."""
    alpha = np.asarray(alpha, float)
    h0 = np.asarray(h0, float)
    lam = 1 + np.outer(h0, alpha) * 0.3 * (1 + mesh_error)
    return xr.Dataset(
        {
            "lambda": (("h0_over_lc", "alpha"), lam, {"units": "1", "long_name": "stretch"}),
            "status": (("h0_over_lc", "alpha"), np.zeros(lam.shape, np.int8), {"units": "1", "long_name": "solver status"}),
        },
        coords={
            "h0_over_lc": ("h0_over_lc", h0, {"units": "1", "long_name": "h0 / l_c"}),
            "alpha": ("alpha", alpha, {"units": "1", "long_name": "alpha"}),
        },
        attrs={"title": "stretch lambda(h0, alpha)"},
    )


def make_results(workdir, alpha=np.linspace(0, 1, 11), mesh_error=0.0):
    """A small results folder: a NetCDF dataset, a table, and things an archive must leave out."""
    res = workdir / "results"
    write_dataset(lambda_dataset(alpha, mesh_error=mesh_error), res / "fem/lambda_alpha.nc", rule="collect_fem")
    (res / "fits").mkdir(parents=True)
    (res / "fits/summary.csv").write_text("experiment,G_Pa,beta\nfig1,1200.5,0.29\nfig3,800.25,0.3\n")
    (res / "figures").mkdir()
    (res / "figures/plot.csv").write_text("x\n1\n")  # figure data: not a dataset of the run
    (res / "fem/.lambda_alpha.nc.abc.part").write_bytes(b"partial")  # an interrupted write
    return sorted(p.relative_to(workdir) for p in res.rglob("*") if p.is_file() and archive.is_dataset_path(p.relative_to(res)))


def build(workdir, name="run.tar.gz", **kw):
    files = make_results(workdir, **kw)
    path = workdir / name
    write_archive(path, files, name="test", config=CONFIG, root=workdir)
    return path


def rewrite(src, dst, change):
    """Copy archive `src` to `dst` member by member through `change(name, data) -> data | None`.

    Returning None drops the member; `change` may also return a list of (name, data) to add members.
    The manifest is copied unchanged (unless `change` changes it), as a forger would.
    """
    with tarfile.open(src, "r:gz") as tin, tarfile.open(dst, "w:gz") as tout:
        for m in tin:
            out = change(m.name, tin.extractfile(m).read())
            if out is None:
                continue
            for name, data in out if isinstance(out, list) else [(m.name, out)]:
                info = tarfile.TarInfo(name)
                info.size = len(data)
                tout.addfile(info, io.BytesIO(data))


# ---------------------------------------------------------------------------------------------- writing


def test_members_manifest_and_fixed_metadata(tmp_path):
    path = build(tmp_path)
    raw = path.read_bytes()
    assert raw[:2] == b"\x1f\x8b" and raw[4:8] == b"\0\0\0\0", "gzip header must carry no time"
    assert not raw[3] & 0x08, "gzip header must carry no file name"
    with tarfile.open(path, "r:gz") as tar:
        members = tar.getmembers()
        names = [m.name for m in members]
        manifest = json.load(tar.extractfile("manifest.json"))
        config = yaml.safe_load(tar.extractfile("config.yaml"))
    assert names == ["manifest.json", "config.yaml", "results/fem/lambda_alpha.nc", "results/fits/summary.csv"]
    assert {(m.mtime, m.uid, m.gid, m.uname, m.gname, m.mode) for m in members} == {(archive.MEMBER_MTIME, 0, 0, "", "", 0o644)}
    assert config == CONFIG
    assert set(manifest["files"]) == set(names) - {"manifest.json"}
    nc = tmp_path / "results/fem/lambda_alpha.nc"
    assert manifest["files"]["results/fem/lambda_alpha.nc"] == {"sha256": archive.sha256_file(nc), "size": nc.stat().st_size}
    for key in ("ngsolve", "numpy", "scipy", "snakemake", "xarray", "netCDF4", "python", "platform", "rtgel"):
        assert manifest["software"][key], key
    assert manifest["rtgel_version"] and manifest["format"] == archive.ARCHIVE_FORMAT
    assert len(manifest["git"]["commit"]) == 40 and isinstance(manifest["git"]["dirty"], bool)


def test_identical_results_give_byte_identical_archives(tmp_path):
    first = build(tmp_path, "a.tar.gz")
    time.sleep(1.1)
    for p in (tmp_path / "results").rglob("*"):  # same content, new times
        os.utime(p)
    files = [p.relative_to(tmp_path) for p in (tmp_path / "results").rglob("*.nc")] + [
        tmp_path / "results/fits/summary.csv"  # absolute or relative: the member name is the same
    ]
    second = tmp_path / "b.tar.gz"
    write_archive(second, files, name="test", config=CONFIG, root=tmp_path)
    assert first.read_bytes() == second.read_bytes()


def test_file_outside_root_is_refused(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "x.csv").write_text("a\n1\n")
    with pytest.raises(archive.ArchiveError, match="not under the archive root"):
        write_archive(tmp_path / "a/out.tar.gz", [tmp_path / "x.csv"], name="t", config={}, root=tmp_path / "a")


# ----------------------------------------------------------------------------------------- verification


def test_good_archive_verifies(tmp_path, capsys):
    path = build(tmp_path)
    assert verify_archive(path).ok
    assert verify_main([str(path)]) == 0
    assert "OK" in capsys.readouterr().out


def _flip_byte(data: bytes) -> bytes:
    i = len(data) // 2
    return data[:i] + bytes([data[i] ^ 0x01]) + data[i + 1 :]


@pytest.mark.parametrize(
    "change, member, words",
    [
        (lambda n, d: _flip_byte(d) if n.endswith(".nc") else d, "results/fem/lambda_alpha.nc", "modified"),
        (lambda n, d: d[:-10] if n.endswith(".csv") else d, "results/fits/summary.csv", "truncated"),
        (lambda n, d: None if n.endswith(".csv") else d, "results/fits/summary.csv", "missing member"),
        (lambda n, d: _flip_byte(d) if n == "config.yaml" else d, "config.yaml", "modified"),
        (
            lambda n, d: [(n, d), ("results/fits/extra.csv", b"a\n1\n")] if n.endswith(".csv") else d,
            "results/fits/extra.csv",
            "foreign member",
        ),
        (
            lambda n, d: json.dumps({k: v for k, v in json.loads(d).items() if k != "git"}).encode() if n == "manifest.json" else d,
            "manifest.json",
            "missing keys",
        ),
        (lambda n, d: None if n == "manifest.json" else d, "manifest.json", "missing"),
    ],
    ids=["flipped-byte", "truncated", "removed", "config-edited", "extra-member", "manifest-edited", "no-manifest"],
)
def test_tampering_is_detected_and_named(tmp_path, capsys, change, member, words):
    good = build(tmp_path)
    bad = tmp_path / "bad.tar.gz"
    rewrite(good, bad, change)
    check = verify_archive(bad)
    assert not check.ok
    assert any(p.startswith(member) and words in p for p in check.problems), check.problems
    assert verify_main([str(bad)]) == 1
    assert member in capsys.readouterr().err


@pytest.mark.parametrize("damage", ["flip", "truncate"])
def test_damaged_archive_file_is_detected(tmp_path, damage):
    path = build(tmp_path)
    raw = path.read_bytes()
    path.write_bytes(_flip_byte(raw) if damage == "flip" else raw[: len(raw) // 2])
    check = verify_archive(path)
    assert not check.ok
    assert str(path) in check.summary()


def test_cli_verify_and_compare_exit_codes(tmp_path, capsys):
    """The real command line, `python -m rtgel verify|compare`, as a script would call it."""
    from rtgel.cli import main

    good = build(tmp_path)
    bad = tmp_path / "bad.tar.gz"
    rewrite(good, bad, lambda n, d: _flip_byte(d) if n.endswith(".nc") else d)
    failed = subprocess.run([sys.executable, "-m", "rtgel", "verify", str(bad)], capture_output=True, text=True)
    assert failed.returncode == 1 and "results/fem/lambda_alpha.nc: modified" in failed.stderr
    same = subprocess.run([sys.executable, "-m", "rtgel", "compare", str(good), str(tmp_path / "results")], capture_output=True, text=True)
    assert same.returncode == 0 and "PASS" in same.stdout
    # the same parser, in process
    assert main(["verify", str(good)]) == 0
    assert main(["compare", str(bad), str(good)]) == 2
    assert "lambda_alpha.nc" in capsys.readouterr().err


# ------------------------------------------------------------------------------------------- comparison


def test_compare_archive_with_itself_and_its_folder(tmp_path):
    path = build(tmp_path)
    for other in (path, tmp_path / "results", tmp_path):
        rows, md, table = compare(path, other)
        assert rows and all(r.ok for r in rows), [r for r in rows if not r.ok]
        assert {r.variable for r in rows} == {"lambda", "status", "G_Pa", "beta"}
        assert all(r.max_abs == 0 for r in rows)
        assert "PASS" in md
    assert "figures/plot.csv" not in md  # figure data is not compared


def test_mesh_difference_is_reported_against_tolerances(tmp_path, capsys):
    """A 'finer mesh' that shifts lambda by 1e-4 relative: FAIL at rtol 1e-6, PASS at 1e-3."""
    a = build(tmp_path / "a")
    b = build(tmp_path / "b", mesh_error=1e-4)
    rows, md, _ = compare(a, b, Tolerances(rtol=1e-6))
    lam = next(r for r in rows if r.variable == "lambda")
    assert lam.status == "values differ" and lam.compared == 22
    assert lam.max_rel == pytest.approx(0.3e-4 / 1.3, rel=1e-3)  # largest at h0=1, alpha=1
    assert lam.at == "h0_over_lc=1, alpha=1"
    assert next(r for r in rows if r.variable == "status").ok
    assert "FAIL" in md and "**values differ**" in md

    assert compare_main([str(a), str(b), "--rtol", "1e-6"]) == 1
    assert compare_main([str(a), str(b), "--rtol", "1e-3"]) == 0
    assert compare_main([str(a), str(b), "--rtol", "1e-6", "--format", "csv"]) == 1
    out = capsys.readouterr().out
    assert out.count("dataset,variable,status") == 1 and "fem/lambda_alpha.nc,lambda,values differ" in out

    # tolerances from a config file, overridden per variable, and by the command line
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text(yaml.safe_dump({"archive": {"compare": {"rtol": 1e-6, "atol": 0, "variables": {"lambda": {"rtol": 1e-3}}}}}))
    assert compare_main([str(a), str(b), "--config", str(cfg)]) == 0
    cfg.write_text(yaml.safe_dump({"archive": {"compare": {"rtol": 1e-6, "atol": 0}}}))
    assert compare_main([str(a), str(b), "--config", str(cfg)]) == 1
    assert compare_main([str(a), str(b), "--config", str(cfg), "--rtol", "1e-3"]) == 0


def test_alpha_grid_difference_is_reported(tmp_path):
    """A finer alpha grid: compared on the shared alpha values, and reported as a difference."""
    a = build(tmp_path / "a", alpha=np.linspace(0, 1, 11))
    b = build(tmp_path / "b", alpha=np.linspace(0, 1, 21))  # 0.1 * k and 0.05 * 2k need not be equal floats
    rows, md, table = compare(a, b)
    lam = next(r for r in rows if r.variable == "lambda")
    assert lam.status == "coords differ"
    assert lam.compared == 2 * 11 and lam.max_abs < 1e-12
    assert "alpha: 11 shared of 11/21" in lam.note
    assert "coords differ" in table
    assert compare_main([str(a), str(b)]) == 1


def test_missing_datasets_and_variables_are_reported(tmp_path):
    a = build(tmp_path / "a")
    bdir = tmp_path / "b"
    make_results(bdir)
    (bdir / "results/fits/summary.csv").write_text("experiment,G_Pa\nfig1,1200.5\nfig3,800.25\n")
    (bdir / "results/fits/new.csv").write_text("a\n1\n")
    rows, _, _ = compare(a, bdir)
    status = {(r.dataset, r.variable): r.status for r in rows}
    assert status[("fits/summary.csv", "beta")] == "only in A"
    assert status[("fits/new.csv", "*")] == "only in B"
    assert status[("fits/summary.csv", "G_Pa")] == "ok"


def test_unreadable_inputs_give_exit_code_2(tmp_path, capsys):
    assert compare_main([str(tmp_path / "nope.tar.gz"), str(tmp_path)]) == 2
    (tmp_path / "empty").mkdir()
    assert compare_main([str(tmp_path / "empty"), str(tmp_path / "empty")]) == 2
    assert "no datasets" in capsys.readouterr().err


def test_nan_on_one_side_differs_nan_on_both_agrees():
    a = xr.DataArray([1.0, np.nan, np.nan, np.inf, np.inf], dims="x", coords={"x": [0, 1, 2, 3, 4]})
    b = xr.DataArray([1.0, np.nan, 2.0, np.inf, 5.0], dims="x", coords={"x": [0, 1, 2, 3, 4]})
    row = compare_variable("d", "v", a, b, Tolerances())
    assert row.status == "values differ" and "2 NaN or infinite on one side only" in row.note
    assert row.max_abs == 0
    assert compare_variable("d", "v", a, a.copy(), Tolerances()).ok


def test_table_with_empty_text_cells_agrees_with_itself(tmp_path):
    (tmp_path / "t.csv").write_text("quantity,value,note\nbeta,0.29,\nG,41.5,fixed seed\n")
    rows, _, _ = compare(tmp_path, tmp_path)
    assert [(r.variable, r.status) for r in rows] == [("note", "ok"), ("value", "ok")]


def test_metadata_change_is_reported_but_values_decide(tmp_path, capsys):
    """Files from before the CF conventions (length units "l_c", int64 indices) against files after:
    the changed units, comment and stored type are reported as informational rows; the values agree."""
    old, new = tmp_path / "old/results", tmp_path / "new/results"
    ds = lambda_dataset(np.linspace(0, 1, 11))
    ds["tip_height"] = ds["lambda"].assign_attrs(units="l_c", long_name="drop height")
    ds = ds.assign_coords(sample=("sample", np.arange(3), {"units": "1", "long_name": "sample index"}))
    (old / "fem").mkdir(parents=True)
    ds.to_netcdf(old / "fem/lambda_alpha.nc")  # the former writer: int64 kept, units as they were
    ds["tip_height"].attrs.update(units="1", comment="in units of the capillary length l_c")
    write_dataset(ds, new / "fem/lambda_alpha.nc", rule="collect_fem")
    rows, md, table = compare(old, new)
    assert all(r.ok for r in rows), [r for r in rows if not r.ok]
    meta = {r.variable: r.note for r in rows if r.status == "metadata differs"}
    assert set(meta) == {"tip_height", "sample"}
    assert "units: 'l_c' -> '1'" in meta["tip_height"] and "comment: '(none)' -> 'in units of the capillary length l_c'" in meta["tip_height"]
    assert meta["sample"] == "dtype: int64 -> int32"
    value_rows = [r for r in rows if r.status == "ok"]
    assert value_rows and all(r.max_abs == 0 for r in value_rows)
    assert "PASS" in md and "2 variables with changed metadata" in md and "metadata differs" in table
    assert compare_main([str(old), str(new)]) == 0
    # a change of values is still a failure, whatever the metadata does
    ds["tip_height"] = ds["tip_height"] * 1.01
    write_dataset(ds, new / "fem/lambda_alpha.nc", rule="collect_fem")
    assert compare_main([str(old), str(new)]) == 1
    capsys.readouterr()
