"""`compare` holds at most one dataset per side in memory (issue 22), and reading pair by pair changes
nothing in its report or its errors.

The datasets alive at once are counted through rtgel.archive._load, the one function that turns a
file's or member's bytes into a Dataset: every Dataset it returns is followed by a finalizer, so the
count is of datasets read and not yet released, whatever their size (no timing, no memory threshold).
"""

from __future__ import annotations

import io
import subprocess
import sys
import tarfile
import weakref

import numpy as np
import pytest
import xarray as xr

from rtgel import archive
from rtgel.archive import ArchiveError, load_result_set, write_archive
from rtgel.compare import Tolerances, compare, compare_result_sets, format_csv, format_markdown
from rtgel.datasets import write_dataset

CONFIG = {"archive": {"name": "synthetic"}}
#: Datasets of both sides; B's copy of 'scaled_*' is A's times (1 + SCALE), its 'same_*' are A's.
SHARED = ("same_0", "same_1", "scaled_2", "same_3", "scaled_4")
SCALE = 1e-3


def synthetic_dataset(index: int, scale: float = 0.0) -> xr.Dataset:
    x = np.linspace(0.0, 1.0, 7)
    return xr.Dataset(
        {"field": (("x",), (1.0 + index + x) * (1.0 + scale), {"units": "1", "long_name": "synthetic field"})},
        coords={"x": ("x", x, {"units": "1", "long_name": "synthetic coordinate"})},
        attrs={"title": f"synthetic dataset {index}"},
    )


def make_side(root, side: str):
    """A synthetic results folder: the SHARED datasets, one dataset of this side only, and a table."""
    files = []
    for i, name in enumerate(SHARED):
        scale = SCALE if side == "B" and name.startswith("scaled") else 0.0
        files.append(f"results/synthetic/{name}.nc")
        write_dataset(synthetic_dataset(i, scale), root / files[-1], rule="synthetic")
    files.append(f"results/synthetic/only_{side}.nc")
    write_dataset(synthetic_dataset(9), root / files[-1], rule="synthetic")
    files.append("results/synthetic/table.csv")
    (root / files[-1]).write_text("case,value\nfirst,1.5\nsecond,2.5\n")
    return files


@pytest.fixture
def sides(tmp_path):
    """{'folder': (A, B), 'archive': (A, B)}: the same two synthetic result sets as folders and as archives."""
    out = {"folder": [], "archive": []}
    for side in "AB":
        root = tmp_path / side
        files = make_side(root, side)
        out["folder"].append(root)
        out["archive"].append(tmp_path / f"{side}.tar.gz")
        write_archive(out["archive"][-1], files, name=f"synthetic-{side}", config=CONFIG, root=root)
    return out


class AliveCounter:
    """Wraps rtgel.archive._load: counts the datasets it returned that are not yet released."""

    def __init__(self, monkeypatch):
        self.alive = self.most = self.loads = 0
        self._load = archive._load
        monkeypatch.setattr(archive, "_load", self)

    def __call__(self, name, data):
        ds = self._load(name, data)
        self.loads += 1
        self.alive += 1
        self.most = max(self.most, self.alive)
        weakref.finalize(ds, self._released)
        return ds

    def _released(self):
        self.alive -= 1


@pytest.mark.parametrize("kinds", [("folder", "folder"), ("archive", "archive"), ("archive", "folder")])
def test_compare_holds_at_most_one_dataset_per_side(sides, monkeypatch, kinds):
    """Seven datasets a side, each read once (the one-sided ones too) and at most two alive at once (one
    pair), none after: reading both sides whole first held all fourteen."""
    a, b = sides[kinds[0]][0], sides[kinds[1]][1]
    counter = AliveCounter(monkeypatch)
    rows, _, _ = compare(a, b)
    assert counter.loads == 2 * (len(SHARED) + 2)
    assert counter.most <= 2, f"{counter.most} datasets alive at once"
    assert counter.alive == 0  # nothing kept after the comparison
    assert {r.dataset for r in rows} == {f"synthetic/{n}.nc" for n in (*SHARED, "only_A", "only_B")} | {"synthetic/table.csv"}


@pytest.mark.parametrize("kind", ["folder", "archive"])
def test_report_is_that_of_both_sides_read_whole(sides, kind):
    """The rows, Markdown and CSV of compare (pair by pair) equal those of the result sets read whole
    (load_result_set, as compare read them before), and they show the known differences: 'same_*' agree,
    'scaled_*' differ by a relative SCALE / (1 + SCALE) (|a - b| / max(|a|, |b|) with b = a (1 + SCALE)),
    and each side's own dataset is reported on that side only."""
    a, b = sides[kind]
    rows, md, table = compare(a, b)
    whole_a, whole_b = load_result_set(a), load_result_set(b)
    tol = Tolerances()
    expected = compare_result_sets(whole_a, whole_b, tol)
    assert md == format_markdown(whole_a, whole_b, expected, tol)
    assert table == format_csv(expected)
    by = {(r.dataset, r.variable): r for r in rows}
    for name in SHARED:
        row = by[(f"synthetic/{name}.nc", "field")]
        if name.startswith("same"):
            assert row.status == "ok" and row.max_abs == 0.0  # identical files: exactly zero difference
        else:
            assert row.status == "values differ"
            assert row.max_rel == pytest.approx(SCALE / (1 + SCALE), rel=1e-9)
    assert by[("synthetic/only_A.nc", "*")].status == "only in A"
    assert by[("synthetic/only_B.nc", "*")].status == "only in B"
    assert by[("synthetic/table.csv", "value")].status == "ok"


def test_archive_read_out_of_its_order_gives_the_same_rows(sides, tmp_path):
    """An archive whose members are stored in reverse order (a valid archive: the manifest does not fix
    the order) is read member by member going backwards; its comparison with the sorted one agrees."""
    sorted_archive = sides["archive"][0]
    reverse = tmp_path / "reverse.tar.gz"
    with tarfile.open(sorted_archive, "r:gz") as tin, tarfile.open(reverse, "w:gz") as tout:
        members = tin.getmembers()
        for m in [members[0], *reversed(members[1:])]:  # manifest first, then the rest reversed
            tout.addfile(m, io.BytesIO(tin.extractfile(m).read()))
    assert archive.verify_archive(reverse).ok
    with archive.open_result_set(reverse) as rs:
        assert list(rs.datasets) == sorted(rs.datasets, reverse=True)
    rows, _, _ = compare(reverse, sorted_archive, Tolerances(rtol=0.0, atol=0.0))
    assert rows and all(r.status == "ok" for r in rows)
    assert len(rows) == len(compare(sorted_archive, sorted_archive)[0])


def test_unreadable_dataset_on_one_side_only_is_an_error(sides):
    """A dataset of A alone is still read: one that cannot be read is an error naming it, not 'only in A'."""
    a, b = sides["folder"]
    (a / "results/synthetic/only_A.nc").write_bytes(b"not netcdf")
    with pytest.raises(ArchiveError, match=r"only_A\.nc: cannot be read as a dataset"):
        compare(a, b)


def test_error_is_that_of_reading_a_whole_then_b(sides):
    """With a bad dataset on each side, the error names A's, as when A was read whole before B was
    opened, although B's bad dataset comes first in the comparison's (sorted) order."""
    a, b = sides["folder"]
    (a / "results/synthetic/scaled_4.nc").write_bytes(b"not netcdf")
    (b / "results/synthetic/same_0.nc").write_bytes(b"not netcdf")
    with pytest.raises(ArchiveError, match=r"A/results/synthetic/scaled_4\.nc: cannot be read"):
        compare(a, b)
    missing = a.parent / "missing"
    assert not missing.exists()
    with pytest.raises(ArchiveError, match=r"A/results/synthetic/scaled_4\.nc: cannot be read"):
        compare(a, missing)  # B not there at all: still A's dataset first, as A was read before B was opened


def test_oversized_dataset_is_refused_when_opened_pair_by_pair(sides, monkeypatch):
    """The bound per dataset (MAX_DATASET_BYTES, lowered here) holds for datasets read one at a time."""
    monkeypatch.setattr(archive, "MAX_DATASET_BYTES", 100)
    for kind in ("folder", "archive"):
        a, b = sides[kind]
        with pytest.raises(ArchiveError, match="more than the 100 a dataset is loaded with"):
            compare(a, b)


# ------------------------------------------------------------------ what a dataset decodes to (decompression bombs)

#: Values of each variable of the compressed datasets below: 8 MB as float64, a few kB with zlib.
N = 1_000_000


def zeros_netcdf(path, dtypes=("f8",), n=N):
    """A NetCDF4 file of zlib-compressed variables of `n` zeros (one per dtype, named v0, v1, ...) on a
    dimension without coordinate variable: a few kB on disk, n x 8 bytes a variable as compared."""
    import netCDF4

    path.parent.mkdir(parents=True, exist_ok=True)
    with netCDF4.Dataset(path, "w") as nc:
        nc.createDimension("n", n)
        for i, dtype in enumerate(dtypes):
            nc.createVariable(f"v{i}", dtype, ("n",), zlib=True, complevel=9)[:] = np.zeros(n, dtype)
    return path


@pytest.fixture
def bombs(tmp_path):
    """{'folder': (A, B), 'archive': (A, B)}: sides whose one dataset is zeros.nc, one float64 variable of N zeros."""
    out = {"folder": [], "archive": []}
    for side in "AB":
        zeros_netcdf(tmp_path / side / "results/bomb/zeros.nc")
        out["folder"].append(tmp_path / side)
        out["archive"].append(tmp_path / f"{side}.tar.gz")
        write_archive(out["archive"][-1], ["results/bomb/zeros.nc"], name=f"bomb-{side}", config=CONFIG, root=tmp_path / side)
    return out


@pytest.mark.parametrize("kind, where", [("folder", "A/results/bomb/zeros.nc"), ("archive", "A.tar.gz: member results/bomb/zeros.nc")])
def test_variable_decoding_over_the_bound_is_refused_by_name_before_it_is_read(bombs, monkeypatch, kind, where):
    """A variable whose values decode to more than MAX_DECODED_BYTES (lowered here to one byte under it; the
    file is a few kB) is refused from its header, naming the file or member, the variable and its size,
    before xarray reads a value (xarray made to fail if called): the bound on disk alone let 1.9 MB of
    compressed zeros decode to 2 GB."""
    assert bombs["folder"][0].joinpath("results/bomb/zeros.nc").stat().st_size < archive.MAX_DATASET_BYTES // 1000
    monkeypatch.setattr(archive, "MAX_DECODED_BYTES", 8 * N - 1)
    monkeypatch.setattr(xr, "open_dataset", lambda *a, **k: pytest.fail("values read before the size was checked"))
    with pytest.raises(ArchiveError) as refused:
        compare(*bombs[kind])
    message = str(refused.value)
    assert where in message and f"variable 'v0' ({N},) decodes to {8 * N} bytes" in message
    assert f"more than the {8 * N - 1} a dataset is decoded into" in message and "\n" not in message


@pytest.mark.parametrize("kind", ["folder", "archive"])
def test_variable_decoding_to_the_bound_is_still_compared(bombs, monkeypatch, kind):
    """Against over-refusal: a variable that decodes to exactly MAX_DECODED_BYTES (lowered here) is compared."""
    monkeypatch.setattr(archive, "MAX_DECODED_BYTES", 8 * N)
    rows, _, _ = compare(*bombs[kind])
    assert [(r.variable, r.status, r.compared) for r in rows] == [("v0", "ok", N)]


@pytest.mark.parametrize("dtype", ["f8", "f4", "i2", "i1", "u1"])
def test_every_value_counts_as_the_float64_it_is_compared_as(tmp_path, monkeypatch, dtype):
    """compare turns numbers into float64 (astype(float)): a variable of narrower integers or floats counts
    8 bytes a value, so N int8 values are refused under 8 N bytes and compared at 8 N."""
    path = zeros_netcdf(tmp_path / "results/zeros.nc", dtypes=(dtype,))
    monkeypatch.setattr(archive, "MAX_DECODED_BYTES", 8 * N - 1)
    with pytest.raises(ArchiveError, match=f"variable 'v0' \\({N},\\) decodes to {8 * N} bytes"):
        compare(tmp_path, tmp_path)
    monkeypatch.setattr(archive, "MAX_DECODED_BYTES", 8 * N)
    assert compare(path.parent, path.parent)[0][0].status == "ok"


def test_variables_decoding_over_the_bound_together_are_refused(tmp_path, monkeypatch):
    """The bound is per dataset, which is loaded whole: three variables each under it but over it together
    are refused, naming the largest and the total (a dataset of many just-small-enough variables is a bomb too)."""
    zeros_netcdf(tmp_path / "results/three.nc", dtypes=("f8", "f8", "f8"))
    monkeypatch.setattr(archive, "MAX_DECODED_BYTES", 3 * 8 * N - 1)
    with pytest.raises(ArchiveError, match=f"decodes to {8 * N} bytes, the dataset to {3 * 8 * N} in all: more than"):
        compare(tmp_path, tmp_path)
    monkeypatch.setattr(archive, "MAX_DECODED_BYTES", 3 * 8 * N)
    assert [r.status for r in compare(tmp_path, tmp_path)[0]] == ["ok"] * 3


def test_compare_cli_refuses_a_bomb_in_bounded_memory(tmp_path):
    """The issue's case at the default bound, as the command runs it (a child process, its peak memory from
    its own rusage): 40 M float64 values (320 MB decoded, over 256 MiB) exit 2 with one line naming the file
    and the variable, no traceback, and the child stays below what decoding one side would take. The values
    are never written, so the file holds no chunk (a few kB) and reads as 40 M fill values: the bomb costs
    the test nothing to make (and is kept small enough that code without the bound survives it)."""
    import netCDF4

    n = 40_000_000
    path = tmp_path / "A/results/bomb/zeros.nc"
    path.parent.mkdir(parents=True)
    with netCDF4.Dataset(path, "w") as nc:
        nc.createDimension("n", n)
        nc.createVariable("zeros", "f8", ("n",), zlib=True)
    assert path.stat().st_size < 100_000
    # The child's own peak from /proc/self/status (VmHWM, of the memory it has since its exec): its rusage
    # would count the test process's memory too, which a forked child holds until the exec.
    child = ("import atexit, runpy, sys\n"
             "atexit.register(lambda: open('peak', 'w').write(next(l for l in open('/proc/self/status') if l.startswith('VmHWM'))))\n"
             "sys.argv = ['rtgel', 'compare', 'A', 'A', '--config', '/dev/null']\n"
             "runpy.run_module('rtgel', run_name='__main__')\n")
    proc = subprocess.run([sys.executable, "-c", child], cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    message = proc.stderr
    assert proc.returncode == 2, message
    assert message.count("\n") == 1 and "Traceback" not in message
    assert f"A/results/bomb/zeros.nc: cannot be read as a dataset: variable 'zeros' ({n},) decodes to {8 * n} bytes" in message
    peak_kb = int((tmp_path / "peak").read_text().split()[1])  # "VmHWM:  149224 kB"
    assert peak_kb * 1024 < 320e6, f"peak {peak_kb / 1024:.0f} MiB"
