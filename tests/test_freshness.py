"""A result is never older than its data (docs/design.md#freshness).

A data file's content, not its modification time, decides whether the jobs that read it rerun (its
sha256 is a params entry); a damaged intermediate (dataset, table, archive) is found at start-up and remade; the order the drops
are written in and the thread count rerun nothing. The fast tests check the pieces against what
they stand for (the checksum against content and mtime, the damage check against what the NetCDF
reader can open); the slow ones run the workflow on the tests' tiny config.
"""

import json
import os
import shutil
import tarfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from conftest import run_snakemake
from rtgel.datasets import read_dataset, write_dataset
from rtgel.measurements import MeasurementError
from rtgel.archive import write_archive
from rtgel.runs import (REMAKE_RECORD, damaged_files, dataset_damage, file_checksums, file_damage, files_to_remake,
                        remove_damaged_files, run_dag_settings)

OLD = 946684800  # 1 January 2000: an mtime older than any output


def test_the_checksum_follows_the_content_not_the_modification_time(tmp_path):
    path = tmp_path / "h.csv"
    path.write_text("h_over_lc\n1.0\n1.2\n")
    first = file_checksums([path])
    os.utime(path, (OLD, OLD))
    assert file_checksums([path]) == first
    path.write_text("h_over_lc\n1.0\n1.3\n")
    os.utime(path, (OLD, OLD))
    assert file_checksums([path]) != first


def test_the_checksum_refuses_a_fifo_without_opening_it(tmp_path):
    """A FIFO would make the hash wait for a writer for ever: refused from its stat."""
    fifo = tmp_path / "h.csv"
    os.mkfifo(fifo)
    with pytest.raises(MeasurementError, match="FIFO"):
        file_checksums([fifo])


def _small_dataset(path):
    ds = xr.Dataset({"lam": ("alpha", np.linspace(1, 2, 200), {"units": "1", "long_name": "stretch"})},
                    coords={"alpha": ("alpha", np.linspace(0, 10, 200), {"units": "1", "long_name": "load"})},
                    attrs={"title": "test"})
    write_dataset(ds, path, rule="test")


def test_a_truncated_dataset_is_found_as_the_reader_fails_on_it(tmp_path):
    """Independent of the check: the NetCDF reader cannot open the truncated copy, and opens the intact one."""
    good, cut = tmp_path / "good.nc", tmp_path / "cut.nc"
    _small_dataset(good)
    data = good.read_bytes()
    cut.write_bytes(data[: len(data) // 2])
    assert dataset_damage(good) is None and read_dataset(good)["lam"].size == 200
    assert dataset_damage(cut) == f"truncated: {len(data) // 2} of its {len(data)} bytes"
    with pytest.raises(Exception):
        read_dataset(cut)
    (tmp_path / "text.nc").write_text("not netcdf")
    assert dataset_damage(tmp_path / "text.nc") == "not a NetCDF-4 (HDF5) file"


def _small_table(path):
    """A table as the fit scripts write theirs (pandas, float_format %.8g), with a quoted text column."""
    rows = [{"dataset": f"set_{i}", "G_Pa": 1000.0 + 17.3 * i, "n": i, "note": "a, b" if i % 7 == 0 else ""}
            for i in range(300)]
    pd.DataFrame(rows).to_csv(path, index=False, float_format="%.8g")


def _small_archive(path):
    """An archive as the workflow writes it (rtgel.archive.write_archive) of a dataset and a table."""
    root = path.parent / "run"
    (root / "results").mkdir(parents=True)
    _small_dataset(root / "results" / "d.nc")
    _small_table(root / "results" / "t.csv")
    write_archive(path, [root / "results" / "d.nc", root / "results" / "t.csv"], name="t", config={}, root=root)


def _reads_back(kind, path, original):
    """Whether the kind's own reader gives the original's content back from `path` (independent of the check)."""
    try:
        if kind == "nc":
            return read_dataset(path).identical(read_dataset(original))
        if kind == "csv":
            return pd.read_csv(path).equals(pd.read_csv(original))
        with tarfile.open(path, "r:gz") as cut, tarfile.open(original, "r:gz") as whole:
            return [(m.name, cut.extractfile(m).read()) for m in cut if m.isfile()] == \
                   [(m.name, whole.extractfile(m).read()) for m in whole if m.isfile()]
    except Exception:
        return False


KINDS = {"nc": _small_dataset, "csv": _small_table, "tar.gz": _small_archive}


@pytest.mark.parametrize("kind", sorted(KINDS))
@pytest.mark.parametrize("kept", [0.1, 0.5, 0.97])
def test_each_kind_of_intermediate_cut_short_is_found(tmp_path, kind, kept):
    """Every kind of file a later rule reads back (datasets, tables, archives): the intact one passes, a
    copy cut short is found truncated, checked against its own reader, which does not give the
    original back from the cut copy. The cut falls inside a row of a table (one at a row's end is
    invisible to the check, docs/design.md#freshness)."""
    good, cut = tmp_path / f"good.{kind}", tmp_path / f"cut.{kind}"
    KINDS[kind](good)
    data = good.read_bytes()
    end = int(len(data) * kept)
    end -= data[end - 1 : end] == b"\n"
    cut.write_bytes(data[:end])
    assert file_damage(good) is None and _reads_back(kind, good, good)
    assert file_damage(cut).startswith("truncated"), file_damage(cut)
    assert not _reads_back(kind, cut, good)


def test_files_of_the_wrong_kind_or_empty_are_found():
    """Not what its name says (a text file named .nc or .tar.gz), or an empty table."""
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        for name, text, reason in [("x.nc", "text", "not a NetCDF-4 (HDF5) file"), ("x.tar.gz", "text", "not a gzip file"),
                                   ("x.csv", "", "empty"), ("x.csv", "a,b\n1,2", "truncated: its last row has no end of line")]:
            path = Path(folder, name)
            path.write_text(text)
            assert file_damage(path) == reason


def test_only_damaged_files_of_the_workflow_are_removed(tmp_path):
    """Only the workflow's products are judged: a damaged one goes, an intact one and a file of the
    user's stay, whatever they look like (a hairs CSV whose '#' comment lines have commas reads as a
    table cut short); a dry run reports the same files and deletes none."""
    results = tmp_path / "results" / "fem"
    results.mkdir(parents=True)
    _small_dataset(results / "good.nc")
    data = (results / "good.nc").read_bytes()
    (results / "cut.nc").write_bytes(data[:1000])
    (results / ".cut.nc.abcd1234.part").write_bytes(data[:1000])  # a write in progress: not a result
    (results / "table.csv").write_text("a,b\n1,2\n")
    (results / "cut.csv").write_text("a,b\n1,2\n3")
    (results / "figure.png").write_bytes(b"\x89PNG")  # no rule reads a figure back: not checked
    mine = results / "mine.csv"
    shutil.copy(Path(__file__).parents[1] / "data" / "example_hairs.csv", mine)
    assert file_damage(mine) is not None  # it would be taken for a damaged table if it were judged
    products = [f"results/fem/{name}" for name in ("good.nc", "cut.nc", "table.csv", "cut.csv", "figure.png", "gone.nc")]
    everything = sorted(p.name for p in results.iterdir())
    dry = remove_damaged_files(products, workdir=tmp_path, dry_run=True)
    assert sorted(p.name for p in results.iterdir()) == everything
    removed = remove_damaged_files(products, workdir=tmp_path)
    assert removed == dry
    assert [(p, r.split(":")[0]) for p, r in removed] == [("results/fem/cut.csv", "truncated"), ("results/fem/cut.nc", "truncated")]
    assert sorted(p.name for p in results.iterdir()) == [".cut.nc.abcd1234.part", "figure.png", "good.nc", "mine.csv", "table.csv"]


def test_a_removed_file_is_remade_by_the_next_run_until_it_exists(tmp_path):
    """A run stopped before remaking a removed file leaves it missing, no damage a later start-up could see:
    the record keeps it for the next run until it exists again; a file the config no longer makes is
    dropped, and a dry run leaves the record as it is."""
    products = ["results/a.nc", "results/b.nc"]
    assert files_to_remake(["results/a.nc"], products, workdir=tmp_path) == ["results/a.nc"]
    assert files_to_remake([], products, workdir=tmp_path) == ["results/a.nc"]  # still missing: again
    assert files_to_remake(["results/b.nc"], products, workdir=tmp_path, dry_run=True) == ["results/a.nc", "results/b.nc"]
    assert files_to_remake([], ["results/b.nc"], workdir=tmp_path, dry_run=True) == []  # a.nc no longer made
    (tmp_path / "results").mkdir()
    (tmp_path / "results/a.nc").write_bytes(b"made again")
    assert files_to_remake([], products, workdir=tmp_path) == []
    assert json.loads((tmp_path / REMAKE_RECORD).read_text()) == []


def test_outside_a_snakemake_run_there_are_no_dag_settings_to_change():
    """run_dag_settings looks for the run's DAGApi on the call stack: none here (the workflow tests below
    show it found inside a run, where the forced remake happens)."""
    assert run_dag_settings() is None


# ------------------------------------------------------------------ the workflow


def _hairs_config(tiny, path):
    tiny["fit"].update(use_fem=False, beta_source="shapes")
    tiny["figures"]["drop_to_hair"]["G_fit"] = "eq3"
    tiny["measurements"] = [{"name": "mine", "path": str(path), "kind": "hairs", "experiment": "fig1_vps8"}]
    return tiny


@pytest.mark.slow
def test_a_data_file_replaced_with_an_old_mtime_reruns_its_fit(tmp_path, tiny):
    """Before: a measurement file replaced while (or after) its fit_G job ran left the old result, and
    `snakemake -n` said "Nothing to be done". New content with an OLD mtime: the mtime trigger cannot see it."""
    tiny["fit"].update(use_fem=False, beta_source="shapes")
    tiny["figures"]["drop_to_hair"]["G_fit"] = "eq3"
    run_snakemake(tmp_path, tiny, "results/synthetic/synthetic.nc")
    data = tmp_path / "mine.csv"
    shutil.copy(tmp_path / "results/synthetic/synthetic_fig4b_vps8.csv", data)
    cfg = _hairs_config(tiny, data)
    target = "results/fits/G_mine.nc"
    run_snakemake(tmp_path, cfg, target)
    log = (tmp_path / "results/logs/fit_G_mine.log").read_text()
    assert f"data file {data}, sha256 {file_checksums([data])[str(data)]}" in log
    assert "Nothing to be done" in (lambda p: p.stdout + p.stderr)(run_snakemake(tmp_path, cfg, target, "-n"))
    shutil.copy(tmp_path / "results/synthetic/synthetic_fig4c_vps8.csv", data)
    os.utime(data, (OLD, OLD))
    dry = run_snakemake(tmp_path, cfg, target, "-n")
    out = dry.stdout + dry.stderr
    assert "rule fit_G:" in out and "G_mine" in out and "params" in out.lower(), out[-3000:]


@pytest.mark.slow
def test_order_and_threads_rerun_nothing_and_a_truncated_curve_is_remade(tmp_path, tiny):
    """Before: reordering shapes.h0_over_lc or changing fem.threads reran every FEM job; a truncated curve
    made fem_collect fail with an HDF traceback on every rerun until it was deleted by hand."""
    target = "results/fem/lambda_alpha.nc"
    run_snakemake(tmp_path, tiny, target)
    tiny["shapes"]["h0_over_lc"] = tiny["shapes"]["h0_over_lc"][::-1]
    tiny["fem"]["threads"] = 2
    dry = run_snakemake(tmp_path, tiny, target, "-n")
    assert "Nothing to be done" in dry.stdout + dry.stderr, (dry.stdout + dry.stderr)[-3000:]
    # the probe: a truncated curve while fem_collect has to run again (its output gone)
    before = read_dataset(tmp_path / target)
    curve = tmp_path / "results/fem/curves/h0.5.nc"
    data = curve.read_bytes()
    curve.write_bytes(data[: len(data) // 3])
    (tmp_path / target).unlink()
    rerun = run_snakemake(tmp_path, tiny, target)
    assert "removed results/fem/curves/h0.5.nc: truncated" in rerun.stderr
    after = read_dataset(tmp_path / target)
    assert dataset_damage(curve) is None and after["h0_over_lc"].size == 2
    # the remade curve is the one the first run made (the same solve; tolerance for the solver's rounding)
    np.testing.assert_allclose(after["stretch"].values, before["stretch"].values, rtol=1e-9, equal_nan=True)


@pytest.mark.slow
def test_a_truncated_table_is_remade_before_the_rule_that_reads_it(tmp_path, tiny):
    """The table kind in the workflow: a cut copy of results/fits/beta.csv (read by fit_summary) is
    removed at start-up with a message naming it, and remade; the summary is that of the first run
    (checked against it; the same fit, tolerance for its rounding)."""
    tiny["fit"].update(use_fem=False, beta_source="shapes")
    target, table = "results/fits/summary.csv", tmp_path / "results/fits/beta.csv"
    run_snakemake(tmp_path, tiny, target)
    before = pd.read_csv(tmp_path / target)
    data = table.read_bytes()
    table.write_bytes(data[: len(data) - 3])  # inside the last row
    (tmp_path / target).unlink()
    rerun = run_snakemake(tmp_path, tiny, target)
    assert "removed results/fits/beta.csv: truncated" in rerun.stderr, rerun.stderr[-3000:]
    assert file_damage(table) is None
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / target), before, rtol=1e-9)


def test_a_copy_cut_where_its_format_cannot_tell_is_found_by_the_size_its_job_wrote(tmp_path):
    """A table cut at a line end reads as a shorter table (no format check can see it); against the size
    its job recorded it is found, and so is a file that grew. Without a record (a file of a run before the
    records) only the format check judges; an output named by an absolute path keeps its record inside
    the working folder."""
    from rtgel.runs import SIZE_RECORDS, record_sizes, size_damage

    table = tmp_path / "results/fits/beta.csv"
    table.parent.mkdir(parents=True)
    table.write_text("a,b\n1,2\n3,4\n")
    assert damaged_files(["results/fits/beta.csv"], tmp_path) == []  # no record: the format passes it
    record_sizes(["results/fits/beta.csv"], workdir=tmp_path)
    assert damaged_files(["results/fits/beta.csv"], tmp_path) == []
    table.write_text("a,b\n1,2\n")  # cut at a line end: a well-formed table
    assert file_damage(table) is None
    assert damaged_files(["results/fits/beta.csv"], tmp_path) == [
        ("results/fits/beta.csv", "truncated: 8 of the 12 bytes its job wrote")]
    table.write_text("a,b\n1,2\n3,4\n5,6\n")
    assert size_damage("results/fits/beta.csv", tmp_path) == "grown: 16 of the 12 bytes its job wrote"
    outside = tmp_path / "elsewhere.nc"
    outside.write_bytes(b"x")
    record_sizes([str(outside)], workdir=tmp_path)
    assert (tmp_path / SIZE_RECORDS / f"{str(outside).lstrip('/')}.size").read_text() == "1\n"


@pytest.mark.slow
def test_a_table_cut_at_a_line_end_is_found_and_remade(tmp_path, tiny):
    """The probe a format check cannot answer: results/fits/beta.csv cut to its header and first row, at a line
    end, with what reads it (summary.csv) up to date. Found against the size its job wrote, removed, remade
    with what reads it; the summary is that of the first run (the same fit, tolerance for its rounding)."""
    tiny["fit"].update(use_fem=False, beta_source="shapes")
    target, table = "results/fits/summary.csv", tmp_path / "results/fits/beta.csv"
    run_snakemake(tmp_path, tiny, target)
    before = pd.read_csv(tmp_path / target)
    data = table.read_bytes()
    cut = b"".join(data.splitlines(keepends=True)[:2])
    table.write_bytes(cut)
    assert file_damage(table) is None  # a well-formed, shorter table
    rerun = run_snakemake(tmp_path, tiny, target)
    assert f"removed results/fits/beta.csv: truncated: {len(cut)} of the {len(data)} bytes its job wrote" in rerun.stderr, rerun.stderr[-3000:]
    assert table.read_bytes() == data
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / target), before, rtol=1e-9)


@pytest.mark.slow
def test_a_truncated_curve_is_remade_when_nothing_after_it_is_out_of_date(tmp_path, tiny):
    """The start-up says of a truncated curve 'its job makes it again'. With lambda_alpha.nc (which reads it) up
    to date, Snakemake does not remake a missing intermediate, so the curve stayed missing after a plain run that
    said 'Nothing to be done'. Checked against the first run's curve (the same solve; tolerance for rounding)."""
    target = "results/fem/lambda_alpha.nc"
    run_snakemake(tmp_path, tiny, target)
    curve = tmp_path / "results/fem/curves/h0.5.nc"
    before = read_dataset(curve)
    data = curve.read_bytes()
    curve.write_bytes(data[: len(data) // 2])
    rerun = run_snakemake(tmp_path, tiny, target)
    assert "removed results/fem/curves/h0.5.nc: truncated" in rerun.stderr
    assert curve.exists() and dataset_damage(curve) is None, (rerun.stdout + rerun.stderr)[-2000:]
    np.testing.assert_allclose(read_dataset(curve)["stretch"].values, before["stretch"].values, rtol=1e-9, equal_nan=True)


@pytest.mark.slow
def test_a_dry_run_deletes_nothing_and_a_file_of_the_user_is_left_alone(tmp_path, tiny):
    """`snakemake -n` with a truncated curve: the curve survives, the run says it would remove it and plans its
    job; a CSV of the user's under results/ (a hairs file, which a damage check takes for a table cut short)
    is neither judged nor removed, by the dry run or by the run, which remakes the curve."""
    target = "results/fem/lambda_alpha.nc"
    run_snakemake(tmp_path, tiny, target)
    curve = tmp_path / "results/fem/curves/h0.5.nc"
    data = curve.read_bytes()
    curve.write_bytes(data[: len(data) // 2])
    mine = tmp_path / "results/fits/G_mine.csv"  # the name of a fit_G output, of a measurement not declared
    mine.parent.mkdir(parents=True, exist_ok=True)
    shutil.copy(Path(__file__).parents[1] / "data" / "example_hairs.csv", mine)
    for dry_flag in ("-n", "--dry-run"):
        dry = run_snakemake(tmp_path, tiny, target, dry_flag)
        assert "would remove results/fem/curves/h0.5.nc: truncated" in dry.stderr, dry.stderr[-2000:]
        assert curve.read_bytes() == data[: len(data) // 2]
        assert "rule fem:" in dry.stdout + dry.stderr and "Nothing to be done" not in dry.stdout + dry.stderr
    rerun = run_snakemake(tmp_path, tiny, target)
    assert "removed results/fem/curves/h0.5.nc: truncated" in rerun.stderr
    assert dataset_damage(curve) is None
    assert "G_mine.csv" not in rerun.stderr and mine.read_bytes() == (Path(__file__).parents[1] / "data" / "example_hairs.csv").read_bytes()
