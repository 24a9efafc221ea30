"""Users' measurement CSVs: reading, unit conversion, and each kind of bad file stopping with a named error."""

import pytest

from rtgel.measurements import MeasurementError, read_heights, write_heights


def _write(tmp_path, text, name="m.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_reads_h_over_lc_and_h_mm(tmp_path):
    """Reference: hand conversion h/l_c = h_mm * 1e-3 / l_c; comments and extra columns are ignored."""
    p = _write(tmp_path, "# a comment\nh_over_lc,other\n1.0,x\n2.5,y\n")
    assert list(read_heights(p)) == [1.0, 2.5]
    p = _write(tmp_path, "h_mm\n0.419\n0.838\n")
    assert list(read_heights(p, lc_m=0.419e-3)) == pytest.approx([1.0, 2.0])
    p = _write(tmp_path, "height\n419\n")
    assert list(read_heights(p, column="height", unit="um", lc_m=0.419e-3)) == pytest.approx([1.0])


def test_write_then_read_round_trips(tmp_path):
    """Reference: the values written."""
    write_heights(tmp_path / "w.csv", [0.5, 1.25], comments=["SYNTHETIC"])
    assert list(read_heights(tmp_path / "w.csv")) == [0.5, 1.25]


@pytest.mark.parametrize(
    "text, kwargs, match, row",
    [
        ("", {}, "empty file", None),
        ("# only a comment\n", {}, "empty file", None),
        ("h_over_lc\n", {}, "empty file: a header", None),
        ("h_over_lc\n1.0\nabc\n", {}, "non-numeric height 'abc'", 2),
        ("h_over_lc\n1.0\n\n2.0\nnan\n", {}, "non-finite", 3),
        ("h_over_lc\n1.0\n-0.5\n", {}, "must be positive", 2),
        ("h_over_lc\n0\n", {}, "must be positive", 1),
        ("height,x\n1.0,2\n", {}, "missing column", None),
        ("h_over_lc\n1.0\n", {"column": "h_mm"}, "missing column 'h_mm'", None),
        ("height\n1.0\n", {"column": "height", "unit": "furlong"}, "unknown unit 'furlong'", None),
        ("height\n1.0\n", {"column": "height"}, "does not say its unit", None),
        ("h_mm\n1.0\n", {}, "need the capillary length", None),
    ],
)
def test_bad_files_name_file_and_row(tmp_path, text, kwargs, match, row):
    """Reference: the error contract of docs/design.md#errors (file and row named) for each kind of bad file."""
    p = _write(tmp_path, text, "bad.csv")
    with pytest.raises(MeasurementError, match=match) as exc:
        read_heights(p, **kwargs)
    assert str(p) in str(exc.value)
    assert exc.value.row == row
    if row is not None:
        assert f"row {row}" in str(exc.value)


def test_missing_file(tmp_path):
    """Reference: a path that does not exist."""
    with pytest.raises(MeasurementError, match="file not found"):
        read_heights(tmp_path / "nope.csv")
