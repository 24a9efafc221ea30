"""A result is never older than its data (docs/design.md#freshness).

A data file's content, not its modification time, decides whether the jobs that read it rerun (its
sha256 is a params entry); a damaged dataset is found at start-up and remade; the order the drops
are written in and the thread count rerun nothing. The fast tests check the pieces against what
they stand for (the checksum against content and mtime, the damage check against what the NetCDF
reader can open); the slow ones run the workflow on the tests' tiny config.
"""

import os
import shutil

import numpy as np
import pytest
import xarray as xr

from conftest import run_snakemake
from rtgel.datasets import read_dataset, write_dataset
from rtgel.measurements import MeasurementError
from rtgel.runs import dataset_damage, file_checksums, remove_damaged_datasets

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


def test_only_damaged_datasets_are_removed(tmp_path):
    results = tmp_path / "results" / "fem"
    results.mkdir(parents=True)
    _small_dataset(results / "good.nc")
    data = (results / "good.nc").read_bytes()
    (results / "cut.nc").write_bytes(data[:1000])
    (results / ".cut.nc.abcd1234.part").write_bytes(data[:1000])  # a write in progress: not a result
    (results / "table.csv").write_text("a\n1\n")
    removed = remove_damaged_datasets("results", workdir=tmp_path)
    assert [(str(p), r.split(":")[0]) for p, r in removed] == [("results/fem/cut.nc", "truncated")]
    assert sorted(p.name for p in results.iterdir()) == [".cut.nc.abcd1234.part", "good.nc", "table.csv"]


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
