"""Users' measurement CSVs: reading, unit conversion, and each kind of bad file stopping with a named error."""

import re

import pytest

from rtgel import measurements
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


# ------------------------------------------------------------------ limits: no file exhausts the machine


def test_rows_up_to_the_limit_are_read_and_the_next_is_refused_unread(tmp_path, monkeypatch):
    """The row limit (MAX_ROWS, lowered here to 5): a file of exactly the limit is read, comments and blank lines
    not counted; one row more is refused naming the file and the limit, before the rows after it are read
    (a bad cell and an undecodable byte there are never reached)."""
    monkeypatch.setattr(measurements, "MAX_ROWS", 5)
    ok = _write(tmp_path, "# c\nh_over_lc\n" + "1.5\n\n# c\n" * 5, "ok.csv")
    assert read_heights(ok).size == 5
    over = tmp_path / "over.csv"
    over.write_bytes(b"h_over_lc\n" + b"1.5\n" * 6 + b"abc\n\xff\n")
    with pytest.raises(MeasurementError) as exc:
        read_heights(over)
    msg = str(exc.value)
    assert msg.startswith(f"{over}: more than 5 data rows") and "\n" not in msg


def test_lines_beyond_the_limit_are_refused_even_if_blank_or_comments(tmp_path, monkeypatch):
    """MAX_LINES (lowered to 10) bounds the time of a file of empty or comment lines, which hold no row."""
    monkeypatch.setattr(measurements, "MAX_LINES", 10)
    assert read_heights(_write(tmp_path, "h_over_lc\n1.0\n" + "\n" * 7 + "2.0\n")).size == 2
    for filler in ("\n", "# comment\n"):
        with pytest.raises(MeasurementError, match="more than 10 lines"):
            read_heights(_write(tmp_path, "h_over_lc\n1.0\n" + filler * 9 + "2.0\n"))


def test_a_line_longer_than_the_limit_is_refused_by_its_number(tmp_path, monkeypatch):
    """MAX_LINE_CHARS (lowered to 20) bounds the memory of one line: a line of the limit is read, one character
    more is refused naming the line, whether it is the header, a data row or the last line without a newline."""
    monkeypatch.setattr(measurements, "MAX_LINE_CHARS", 20)
    assert read_heights(_write(tmp_path, "h_over_lc," + "x" * 10 + "\n1.0\n")).size == 1  # header of 20 characters
    for text, line in [("h_over_lc," + "x" * 11 + "\n1.0\n", 1), ("h_over_lc,x\n1.0," + "y" * 17 + "\n", 2),
                       ("h_over_lc,x\n1.0\n2.0," + "y" * 17, 3)]:
        with pytest.raises(MeasurementError, match=f"line {line} is longer than 20 characters"):
            read_heights(_write(tmp_path, text))


@pytest.mark.slow
def test_a_file_at_the_real_row_limit_is_read_and_one_row_more_refused(tmp_path):
    """The real MAX_ROWS: a million heights are read (in seconds, see the constant's comment), a million and one refused."""
    p = _write(tmp_path, "h_over_lc\n" + "1.5\n" * measurements.MAX_ROWS)
    assert read_heights(p).size == measurements.MAX_ROWS
    with open(p, "a") as f:
        f.write("1.5\n")
    with pytest.raises(MeasurementError, match=f"more than {measurements.MAX_ROWS} data rows"):
        read_heights(p)


def test_line_numbers_follow_every_line_ending_and_the_byte_order_mark(tmp_path):
    """The file is read one line at a time: with \\n, \\r\\n or \\r endings and a BOM, the row and line named are
    those of the text (row 2 on line 4 here), and a bad byte past the first block is named by its line."""
    for newline in ("\n", "\r\n", "\r"):
        p = tmp_path / "e.csv"
        p.write_bytes(newline.join(["\ufeff# c", "h_mm", "0.7", "abc", ""]).encode("utf-8"))
        with pytest.raises(MeasurementError, match=r"row 2 \(line 4\): non-numeric height 'abc'"):
            read_heights(p, lc_m=4e-4)
    late = tmp_path / "late.csv"
    late.write_bytes(b"h_mm\n" + b"0.7\n" * 30000 + b"H\xf6he\n")
    with pytest.raises(MeasurementError, match="not UTF-8 text: byte 0xf6 on line 30002"):
        read_heights(late, lc_m=4e-4)
    late.write_bytes(b"h_mm\n" + b"0.7\n" * 30000 + b"\x00\n")
    with pytest.raises(MeasurementError, match="binary file"):
        read_heights(late, lc_m=4e-4)


# ------------------------------------------------------------------ a cell is a plain decimal number

#: Cells Python's float() reads but a CSV number is not: digit groups, digits of other scripts.
NOT_PLAIN = ["1_2", "1_000", "0.7_1", "1e5_0", "١٢", "１２", "߁", "0.\u0667", "\u0967.5"]


@pytest.mark.parametrize("cell", NOT_PLAIN)
def test_cells_float_reads_but_no_csv_writes_are_refused(tmp_path, cell):
    """Before: '1_2' was read as 12 mm, '١٢' as 12. Each cell of the class that float() accepts (checked here)
    but that is no plain decimal is refused by file, row and column, as non-numeric with the hint."""
    assert float(cell) > 0  # of the class: float() reads it
    p = _write(tmp_path, f"h_mm\n0.7\n{cell}\n")
    with pytest.raises(MeasurementError, match="digits 0-9") as exc:
        read_heights(p, lc_m=4e-4)
    assert exc.value.row == 2 and f"non-numeric height {cell!r} in column 'h_mm'" in str(exc.value)


@pytest.mark.parametrize("cell", ["nan", "NaN", "-nan", "inf", "+Inf", "-infinity", "Infinity", "1e999"])
def test_words_and_numbers_float_reads_as_non_finite_are_refused_as_such(tmp_path, cell):
    """Every spelling float() reads as NaN or infinity, and a number beyond the floats, is named non-finite."""
    with pytest.raises(MeasurementError, match=re.escape(f"row 1 (line 2): non-finite height {cell!r}")):
        read_heights(_write(tmp_path, f"h_over_lc\n{cell}\n"))


def test_every_way_a_program_writes_a_float_is_read_exactly(tmp_path):
    """Principle check against over-refusal: repr, %g, %e, %f, integers, a sign, a bare point, upper-case E,
    spaces around a cell (quoted or not) are read back as float() reads them."""
    values = [0.7183, 1.0, 123.456, 2.5e-5, 3e5, 1 / 3]
    cells = [c for v in values for c in (repr(v), f"{v:g}", f"{v:e}", f"{v:.6f}", f"{v:E}", f"+{v}")]
    cells += ["1", "2.", ".5", "007", " 1.5", '" 2.5 "', "1.5 "]
    p = _write(tmp_path, "h_over_lc\n" + "\n".join(cells) + "\n")
    assert list(read_heights(p)) == [float(c.strip('"')) for c in cells]


# ------------------------------------------------------------------ a declared unit the column's name contradicts

COLUMN_UNITS = {"h_over_lc": "lc", "h0_over_lc": "lc", "h_mm": "mm", "h0_mm": "mm", "h_um": "um", "h_m": "m", "h_err_mm": "mm"}


@pytest.mark.parametrize("column", list(COLUMN_UNITS))
@pytest.mark.parametrize("unit", ["lc", "m", "mm", "um"])
def test_a_declared_unit_must_agree_with_the_unit_the_column_states(tmp_path, column, unit):
    """Before: unit mm on h_over_lc read heights in l_c as mm. For every column whose name states a unit and
    every unit: the same unit is read as without one; another is refused naming the column and both units."""
    p = _write(tmp_path, f"{column}\n0.5\n")
    if unit == COLUMN_UNITS[column]:
        assert list(read_heights(p, column=column, unit=unit, lc_m=4e-4)) == list(read_heights(p, column=column, lc_m=4e-4))
        return
    with pytest.raises(MeasurementError) as exc:
        read_heights(p, column=column, unit=unit, lc_m=4e-4)
    msg = str(exc.value)
    assert str(p) in msg and f"column {column!r} states its unit, {COLUMN_UNITS[column]}," in msg and f"declared is {unit!r}" in msg


def test_unit_aliases_and_the_default_column_are_checked_the_same_way(tmp_path):
    """The aliases (µm for um, l_c for lc) agree with their column; a unit declared without a column is checked
    against the column found (h_over_lc), and a column without a unit in its name takes the declared one."""
    assert read_heights(_write(tmp_path, "h_um\n400\n"), unit="µm", lc_m=4e-4)[0] == pytest.approx(1.0)
    assert read_heights(_write(tmp_path, "h_over_lc\n0.5\n"), unit="l_c")[0] == 0.5  # exact: the decimal text 0.5 parsed, in l_c already (no factor)
    with pytest.raises(MeasurementError, match="column 'h_over_lc' states its unit, lc,"):
        read_heights(_write(tmp_path, "h_over_lc\n0.5\n"), unit="mm", lc_m=4e-4)
    assert read_heights(_write(tmp_path, "height\n0.4\n"), column="height", unit="mm", lc_m=4e-4)[0] == pytest.approx(1.0)
