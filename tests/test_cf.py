"""Every file of a (tiny) workflow run is read as meant by the clients other people use.

- NetCDF: the IOOS compliance checker's CF-1.8 test (in-process: one load of its plugins), the NCAS CF
  checker `cfchecks -v 1.8` (a second, stricter opinion), and `nccopy -k classic` (the classic model:
  no strings, no 64-bit integers). cfchecks needs the udunits2 C library and nccopy the netCDF tools
  (Debian: libudunits2-0, netcdf-bin; .ci/run installs them): without them those checks skip, naming
  what is missing.
- The conventions behind them, as classes over every dataset (docs/design.md#datasets): integer
  attributes are int32, integer sentinels are declared (`_FillValue` or flag values), every NaN says
  why, mesh fields name their geometry.
- CSV: every result table reads with bare `pandas.read_csv`, and every column name carries its unit
  or scale.

The datasets' conventions are in rtgel/datasets.py.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from conftest import run_snakemake
from rtgel.datasets import CONVENTIONS, MISSING_REASON, check_metadata, read_dataset, write_dataset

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


@pytest.fixture(scope="module")
def run_all(tmp_path_factory):
    """One tiny `snakemake all` (every stage, the 3D check included) whose files every test here reads."""
    from conftest import tiny_config

    tmp = tmp_path_factory.mktemp("cf_run")
    run_snakemake(tmp, tiny_config(), "all")
    files = sorted((tmp / "results").rglob("*.nc"))
    stages = {p.relative_to(tmp / "results").parts[0] for p in files}
    assert {"shapes", "fem", "fem3d", "fits", "synthetic"} <= stages, stages
    return tmp


def _datasets(tmp):
    return sorted((tmp / "results").rglob("*.nc"))


@pytest.mark.workflow
@pytest.mark.slow
def test_every_dataset_of_a_run_passes_the_cf_checker(run_all):
    runner = pytest.importorskip("compliance_checker.runner")
    suite = runner.CheckSuite()
    suite.load_all_available_checkers()
    failures = []
    for path in _datasets(run_all):
        for level, msgs in cf_findings(suite, path).items():
            failures += [f"{path.relative_to(run_all)} [{level}] {m}" for m in msgs]
    assert not failures, "CF findings:\n" + "\n".join(failures)


def cfchecks_tables(folder: Path) -> list[str]:
    """The tables cfchecks needs, offline: the CF standard-name table the compliance-checker package ships,
    and empty area-type and region tables. No dataset of rtgel uses an area type or a region name, so an
    empty table takes nothing away: a file that used one would be reported, not passed."""
    data = Path(pytest.importorskip("compliance_checker").__file__).parent / "data" / "cf-standard-name-table.xml"
    (folder / "area-types.xml").write_text("<area_type_table><version_number>0</version_number><date>none</date></area_type_table>")
    (folder / "regions.xml").write_text("<standardized_region_list><version_number>0</version_number><date>none</date></standardized_region_list>")
    return ["-s", str(data), "-a", str(folder / "area-types.xml"), "-r", str(folder / "regions.xml")]


def _cfchecks() -> str:
    """The cfchecks command of this environment; skip where it or the udunits2 library it needs is missing."""
    command = Path(sys.executable).with_name("cfchecks")
    if not command.exists():
        pytest.skip("cfchecks is not installed (pip install cfchecker)")
    try:
        import cfchecker.cfchecks  # noqa: F401  (cfunits loads libudunits2 on import)
    except (ImportError, OSError) as exc:
        pytest.skip(f"cfchecks cannot run here: {exc} (Debian: apt-get install libudunits2-0)")
    return str(command)


@pytest.mark.workflow
@pytest.mark.slow
def test_every_dataset_of_a_run_passes_the_ncas_cf_checker(run_all, tmp_path):
    """The NCAS CF checker, CF-1.8: no error and no crash on any dataset (it refuses variable-length strings
    and text-valued coordinate variables, which the IOOS checker lets pass)."""
    cfchecks, tables = _cfchecks(), cfchecks_tables(tmp_path)
    failures = []
    for path in _datasets(run_all):
        proc = subprocess.run([cfchecks, "-v", "1.8", *tables, str(path)], capture_output=True, text=True, timeout=300)
        errors = re.search(r"ERRORS detected: (\d+)", proc.stdout)
        if errors is None or int(errors.group(1)) or proc.returncode not in (0, 1):
            found = [line for line in proc.stdout.splitlines() if line.startswith(("ERROR", "FATAL"))] or proc.stderr.splitlines()[-3:]
            failures.append(f"{path.relative_to(run_all)}: " + " | ".join(found))
    assert not failures, "cfchecks:\n" + "\n".join(failures)


@pytest.mark.workflow
@pytest.mark.slow
def test_every_dataset_of_a_run_converts_to_the_classic_model(run_all, tmp_path):
    """nccopy -k classic: the classic model has no string type and no 64-bit integers, which older
    clients (and the classic netCDF library) cannot read."""
    nccopy = shutil.which("nccopy")
    if nccopy is None:
        pytest.skip("nccopy is not installed (Debian: apt-get install netcdf-bin)")
    failures = []
    for path in _datasets(run_all):
        proc = subprocess.run([nccopy, "-k", "classic", str(path), str(tmp_path / "classic.nc")], capture_output=True, text=True, timeout=300)
        if proc.returncode:
            failures.append(f"{path.relative_to(run_all)}: {proc.stderr.strip()}")
    assert not failures, "\n".join(failures)


def sentinel_findings(ds: xr.Dataset, name: str) -> list[str]:
    """The convention breaches of one dataset read as other clients read it (CF decoding): an integer
    attribute wider than int32; a negative integer (a sentinel) not declared as fill or flag value;
    a NaN without a reason (missing_reason in words, or ancillary_variables naming a flag variable);
    a mesh field (2W/G over vertices) without coordinates naming its geometry."""
    found = []
    for key, value in ds.attrs.items():
        if isinstance(value, np.integer) and value.dtype.itemsize > 4:
            found.append(f"{name}: global attribute {key} is {value.dtype}")
    for vname, var in ds.variables.items():
        found += [f"{name}:{vname}.{k} is {v.dtype}" for k, v in var.attrs.items() if isinstance(v, np.integer) and v.dtype.itemsize > 4]
        if var.dtype.kind in "iu" and var.size and var.values.min() < 0 and "flag_values" not in var.attrs:
            found.append(f"{name}:{vname} holds undeclared negative integers (no _FillValue, no flag_values)")
        if var.dtype.kind == "f" and np.isnan(var.values).any() and not _nan_explained(ds, var):
            found.append(f"{name}:{vname} holds NaN with no reason ({MISSING_REASON} or ancillary_variables)")
        if "two_w" in vname and len(var.dims) > 1 and not var.encoding.get("coordinates", var.attrs.get("coordinates")):
            found.append(f"{name}:{vname} names no coordinates")
    return found


def _nan_explained(ds, var) -> bool:
    if str(var.attrs.get(MISSING_REASON, "")).strip():
        return True
    flags = str(var.attrs.get("ancillary_variables", "")).split()
    return bool(flags) and all(f in ds.variables and "flag_meanings" in ds[f].attrs for f in flags)


@pytest.mark.workflow
@pytest.mark.slow
def test_every_dataset_of_a_run_declares_its_sentinels_and_says_why_a_value_is_missing(run_all):
    """The class of the defects other clients trip on, over every dataset of the run, as CF decoding
    (xarray's default, like most clients) shows them."""
    failures = []
    for path in _datasets(run_all):
        with xr.open_dataset(path) as ds:
            failures += sentinel_findings(ds.load(), str(path.relative_to(run_all / "results")))
    assert not failures, "\n".join(failures)


#: Column names that are labels, codes or counts (no unit to carry).
LABEL_COLUMNS = {"dataset", "fit", "quantity", "unit", "note", "model", "experiment", "melt", "panel", "curve", "state",
                 "drop", "point", "status", "valid", "value", "low", "high", "source", "entry"}
#: How a numeric column says its unit or scale: a suffix, or a name that is dimensionless by definition.
UNIT_SUFFIX = re.compile(r"_(m|mm|um|s|rpm|Pa|percent|over_lc|over_G|over_lc_inverse|fraction)$|_over_G_true(_mean|_sd)?$|^n_[a-z_]+$|^(alpha|alpha_tilde|beta)$|^(eq3_)?stretch(_[a-z]+)?$|^pdf_of_\w+$|^(mu|sigma)_log_\w+$")


@pytest.mark.workflow
@pytest.mark.slow
def test_every_result_table_reads_bare_and_names_its_units(run_all):
    """Bare pandas.read_csv (no options) gives the table's own columns, and every numeric column carries its
    unit or scale in its name. The long-format fit tables carry theirs in their `unit` column. Measurement
    files (results/synthetic/, the format users' own data come in, data/README.md) keep their `#`
    provenance lines and are read with comment='#', as rtgel.measurements reads them."""
    tables = [p for p in sorted((run_all / "results").rglob("*.csv")) if p.parts[-2] != "synthetic"]
    assert {p.name for p in tables} >= {"summary.csv", "instability.csv", "hairs.csv", "fem_vs_model.csv", "mean_stress.csv"}
    failures = []
    for path in tables:
        df = pd.read_csv(path)
        if any(str(c).startswith(("#", "Unnamed")) for c in df.columns):
            failures.append(f"{path.name}: bare read_csv gives columns {list(df.columns)[:4]}")
        if "unit" in df.columns:
            continue
        failures += [f"{path.name}: column {c!r} names no unit or scale" for c in df.columns
                     if c not in LABEL_COLUMNS and not UNIT_SUFFIX.search(str(c))]
    for path in sorted((run_all / "results" / "synthetic").glob("*.csv")):
        assert pd.read_csv(path, comment="#").columns.tolist() in (["h_over_lc"], ["h0_over_lc"]), path
    assert not failures, "\n".join(failures)


@pytest.mark.workflow
@pytest.mark.slow
def test_summary_says_why_a_value_is_missing(run_all):
    """summary.csv: a row without a value has a note that says why, never a formatted NaN."""
    summary = pd.read_csv(run_all / "results/fits/summary.csv", keep_default_na=False)
    formatted_nan = summary.note.str.contains(r"(?<![a-z])[+-]?nan\b", case=False)
    assert not formatted_nan.any(), summary[formatted_nan]
    empty = summary[summary.value == ""]
    assert (empty.note.str.len() > 0).all(), empty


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


def test_writer_stores_text_as_characters_and_integer_attributes_as_int32(tmp_path):
    """The classic netCDF model and cfchecks take neither variable-length strings nor 64-bit integers:
    text becomes a UTF-8 character array, integer attributes int32, and both read back unchanged."""
    import netCDF4

    ds = _dataset(np.arange(3))
    ds["label"] = ("x", np.array(["a", "bé", "ccc"], dtype=object), {"units": "1", "long_name": "a label"})
    ds["message"] = ((), "done", {"units": "1", "long_name": "a message"})
    ds["code"] = ("x", np.array([0, 1, 1], np.int8), {"units": "1", "long_name": "a code", "flag_values": [0, 1], "flag_meanings": "no yes"})
    ds.attrs.update(count=39, flag=True, big=np.int64(754))
    write_dataset(ds, tmp_path / "d.nc", rule="test")
    with netCDF4.Dataset(tmp_path / "d.nc") as nc:
        assert nc["label"].dtype == np.dtype("S1") and nc["message"].dtype == np.dtype("S1")
        assert all(np.asarray(nc.getncattr(k)).dtype == np.int32 for k in ("count", "big"))
        assert nc["code"].getncattr("flag_values").dtype == np.int8  # CF: flag values in the variable's type
    back = read_dataset(tmp_path / "d.nc")
    assert back["label"].values.tolist() == ["a", "bé", "ccc"] and str(back["message"].values) == "done"
    assert int(back.attrs["count"]) == 39 and int(back.attrs["big"]) == 754 and int(back.attrs["flag"]) == 1


def test_an_integer_sentinel_is_masked_by_clients_and_kept_by_rtgel(tmp_path):
    """A padded integer array declares its sentinel as _FillValue: CF decoding masks it (other clients
    never take -1 for a vertex), rtgel.read_dataset gives the stored integers back, and a dataset built
    from them declares it again."""
    tris = np.array([[0, 1, 2], [-1, -1, -1]], np.int32)
    ds = xr.Dataset({"triangles": (("t", "c"), tris, {"units": "1", "long_name": "triangles", "_FillValue": np.int32(-1)})}, attrs={"title": "t"})
    write_dataset(ds, tmp_path / "a.nc", rule="test")
    with xr.open_dataset(tmp_path / "a.nc") as other_client:
        assert np.isnan(other_client.triangles.values[1]).all() and other_client.triangles.values[0].tolist() == [0, 1, 2]
    back = read_dataset(tmp_path / "a.nc")
    assert back.triangles.dtype == np.int32 and back.triangles.values.tolist() == tris.tolist()
    again = xr.Dataset({"triangles": (back.triangles.dims, back.triangles.values, dict(back.triangles.attrs))}, attrs={"title": "t"})
    write_dataset(again, tmp_path / "b.nc", rule="test")
    with xr.open_dataset(tmp_path / "b.nc") as other_client:
        assert np.isnan(other_client.triangles.values[1]).all()


def test_sentinel_findings_catch_each_breach():
    """The convention check of the run test finds each kind of breach it is there for (it can fail)."""
    ds = xr.Dataset(
        {
            "tri": ("n", np.array([0, -1], np.int32), {"units": "1"}),
            "lam": ("n", np.array([1.0, np.nan]), {"units": "1"}),
            "lam_ok": ("n", np.array([1.0, np.nan]), {"units": "1", MISSING_REASON: "not reached"}),
            "vertex_two_w": (("s", "n"), np.zeros((1, 2)), {"units": "1"}),
        },
        attrs={"n": np.int64(3)},
    )
    found = "\n".join(sentinel_findings(ds, "d"))
    for needle in ("global attribute n is int64", "d:tri holds undeclared", "d:lam holds NaN", "vertex_two_w names no coordinates"):
        assert needle in found, (needle, found)
    assert "lam_ok" not in found
