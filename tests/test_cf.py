"""Every NetCDF file of a (tiny) workflow run passes the IOOS compliance checker's CF-1.8 test.

The datasets' conventions are in rtgel/datasets.py (docs/design.md#conventions). The checker runs
in-process over all files (one load of its plugins instead of one process per file).
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from conftest import run_snakemake
from rtgel.datasets import CONVENTIONS, check_metadata, read_dataset, write_dataset

CHECK = "cf:" + CONVENTIONS.removeprefix("CF-")


def cf_findings(suite, path) -> dict[str, list[str]]:
    """The checker's failed high and medium priority results of one file: {"high": [...], "medium": [...]}.

    Exceptions inside the checker itself (it cannot test the monotonicity of a text coordinate such
    as the instability's `melt`) are its own limits, not findings, as on its command line.
    """
    ds = suite.load_dataset(str(path))
    try:
        groups, _ = suite.run_all(ds, [CHECK], skip_checks=[])[CHECK]
    finally:
        ds.close()
    findings = {"high": [], "medium": []}
    for result in groups:
        level = {3: "high", 2: "medium"}.get(result.weight)
        if level and result.value[1] and result.value[0] < result.value[1]:
            findings[level].append(f"{result.name}: " + "; ".join(result.msgs))
    return findings


@pytest.mark.workflow
@pytest.mark.slow
def test_every_dataset_of_a_run_passes_the_cf_checker(tmp_path, tiny):
    runner = pytest.importorskip("compliance_checker.runner")
    suite = runner.CheckSuite()
    suite.load_all_available_checkers()
    run_snakemake(tmp_path, tiny, "all")
    files = sorted((tmp_path / "results").rglob("*.nc"))
    stages = {p.relative_to(tmp_path / "results").parts[0] for p in files}
    assert {"shapes", "fem", "fits", "synthetic"} <= stages, stages
    failures = []
    for path in files:
        for level, msgs in cf_findings(suite, path).items():
            failures += [f"{path.relative_to(tmp_path)} [{level}] {m}" for m in msgs]
    assert not failures, "CF findings:\n" + "\n".join(failures)


def _dataset(index, title="a test dataset"):
    return xr.Dataset(
        {"z": ("x", np.linspace(0, 1, len(index)), {"units": "1", "long_name": "z"})},
        coords={"x": ("x", index, {"units": "1", "long_name": "x"})},
        attrs={"title": title} if title else {},
    )


def test_writer_stores_cf_integers_and_no_coordinate_fill_value(tmp_path):
    write_dataset(_dataset(np.arange(3, dtype=np.int64)), tmp_path / "d.nc", rule="test")
    back = read_dataset(tmp_path / "d.nc")
    assert back["x"].dtype == np.int32 and back["x"].values.tolist() == [0, 1, 2]
    assert "_FillValue" not in back["x"].encoding and "_FillValue" in back["z"].encoding
    assert back.attrs["history"] == f"rtgel {back.attrs['rtgel_version']}, Snakemake rule test: `snakemake {tmp_path / 'd.nc'}`"
    assert back.attrs["references"].endswith("doi:10.1073/pnas.2020701118")
    with pytest.raises(ValueError, match="beyond int32"):
        write_dataset(_dataset(np.array([0, 2**40])), tmp_path / "big.nc", rule="test")
    assert not (tmp_path / "big.nc").exists()


def test_a_dataset_without_title_is_refused():
    with pytest.raises(ValueError, match="title"):
        check_metadata(_dataset(np.arange(2), title=None))
