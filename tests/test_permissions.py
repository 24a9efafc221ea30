"""Files are created with the permissions the umask gives, as open() would create them.

Every dataset, table, figure, archive and report is written through rtgel.datasets.atomic_path(s),
whose temporary used to come from mkstemp (always 0600, whatever the umask): on a shared machine
the group could not read a run's results. The reference is what the operating system itself gives a
file created under the same umask (0666 & ~umask).
"""

import os
import stat
import subprocess
import sys
import textwrap

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from rtgel import archive
from rtgel.datasets import atomic_path, atomic_paths, write_dataset

UMASKS = (0o022, 0o002, 0o077)


@pytest.fixture(params=UMASKS, ids=lambda u: f"umask{u:03o}")
def umask(request):
    old = os.umask(request.param)
    yield request.param
    os.umask(old)


def mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


def plain_file_mode(folder) -> int:
    """The mode the operating system gives a file opened for writing under the current umask."""
    probe = folder / "plain.txt"
    probe.write_text("x")
    return mode(probe)


def tiny_dataset():
    return xr.Dataset(
        {"z": ("x", np.arange(3.0), {"units": "1", "long_name": "z"})},
        coords={"x": ("x", np.arange(3), {"units": "1", "long_name": "x"})},
        attrs={"title": "z"},
    )


def test_umask_case_dataset_table_and_archive_get_umask_permissions(tmp_path, umask):
    """Probe of the issue's case: a NetCDF dataset, a CSV written through atomic_path and an archive
    of both get 0666 & ~umask (0644 under 022, 0664 under 002, 0600 under 077), like a plain file."""
    expected = plain_file_mode(tmp_path)
    assert expected == 0o666 & ~umask
    res = tmp_path / "results"
    write_dataset(tiny_dataset(), res / "shapes/shapes.nc", rule="shapes")
    with atomic_path(res / "fits/summary.csv") as tmp:
        pd.DataFrame({"a": [1.0]}).to_csv(tmp, index=False)
    written = [res / "shapes/shapes.nc", res / "fits/summary.csv"]
    out = tmp_path / "archive.tar.gz"
    archive.write_archive(out, written, name="t", config={}, root=tmp_path)
    for path in [*written, out]:
        assert mode(path) == expected, (path, oct(mode(path)), oct(expected))


def test_umask_case_figure_pdf_png_and_table_get_umask_permissions(tmp_path, umask):
    """Probe: a figure's PDF, PNG and data table (rtgel.plotting.style.save) follow the umask too."""
    from rtgel.plotting import style

    expected = plain_file_mode(tmp_path)
    fig, ax = style.figure({"column_width_in": 3.4, "dpi": 50})
    ax.plot([0, 1], [0, 1])
    paths = [tmp_path / "fig/f.pdf", tmp_path / "fig/f.png", tmp_path / "fig/f.csv"]
    style.save(fig, paths[0], paths[1], 50, pd.DataFrame({"x": [0, 1]}), paths[2])
    assert [oct(mode(p)) for p in paths] == [oct(expected)] * 3
    assert sorted(p.name for p in (tmp_path / "fig").iterdir()) == ["f.csv", "f.pdf", "f.png"]


def test_umask_case_command_line_report_follows_the_umask_of_the_shell(tmp_path):
    """Probe: `python -m rtgel compare A B -o report.md` started from a shell with umask 002 writes
    a group-writable report (0664), as a shell redirection would."""
    write_dataset(tiny_dataset(), tmp_path / "a/results/d.nc", rule="shapes")
    script = textwrap.dedent(
        f"""
        import os, sys
        os.umask(0o002)
        from rtgel.cli import main
        sys.exit(main(["compare", {str(tmp_path / "a")!r}, {str(tmp_path / "a")!r}, "-o", {str(tmp_path / "r.md")!r}]))
        """
    )
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert mode(tmp_path / "r.md") == 0o664


def test_principle_files_get_the_permissions_the_umask_gives(tmp_path, umask):
    """Principle: whatever writes through atomic_path(s), the result's mode is that of a plain new
    file, and no temporary is left beside it."""
    expected = plain_file_mode(tmp_path)
    targets = [tmp_path / "out/a.bin", tmp_path / "out/b.bin"]
    with atomic_paths(*targets) as temporaries:
        for tmp in temporaries:
            tmp.write_bytes(b"data")
    assert [mode(p) for p in targets] == [expected, expected]
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["a.bin", "b.bin"]
