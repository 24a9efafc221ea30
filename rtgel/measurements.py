"""Users' height measurements: CSV files of drop or hair heights, read and validated.

A measurement file is a CSV with a header row and one column of heights (other columns are
ignored). The column is ``h_over_lc`` (heights already divided by the capillary length) or a height
with its unit in the name: ``h_mm``, ``h_um``, ``h_m``; or any column named in the config with its
unit declared (``unit: mm``). Lines starting with ``#`` are comments (the synthetic sets carry their
provenance there). Heights in a length unit are divided by l_c of the experiment.

Every problem stops with a ``MeasurementError`` naming the file and, where there is one, the row
(data rows are counted from 1, the file line is given too): a directory, FIFO or device, a file over
MAX_FILE_BYTES, a binary or non-UTF-8 file, more than MAX_ROWS data rows or MAX_LINES lines or a line
over MAX_LINE_CHARS (the file is read a line at a time and no further), an empty file, a missing,
repeated or (without a declared column) ambiguous height column, a row with more cells than the header
(a decimal comma: ``0,718``), an unknown unit or one the column's name contradicts (``unit: mm`` on
``h_over_lc``), a cell that is no plain decimal number (``1_2``, ``１２``, which float() reads), a
non-finite, negative, zero or vanishing height (below MIN_HEIGHT_OVER_LC), one beyond any hair (above
MAX_HEIGHT_OVER_LC), too few heights to fit; a FIFO or device given as the file (``require_regular_file``).
"""

from __future__ import annotations

import csv
import io
import math
import os
import re
import stat
from collections import Counter
from pathlib import Path

import numpy as np

from .ranges import spelled_as_number

#: Length units understood, as factors to metres; "lc" means already divided by l_c.
UNITS_TO_M = {"m": 1.0, "mm": 1e-3, "um": 1e-6, "µm": 1e-6}
DIMENSIONLESS = "lc"

#: Smallest height accepted, in l_c: a millionth of the capillary length (sub-nanometre) is no drop or hair
#: but a unit or typing error, and Eq. 3's inverse squares the height (1e-300 would underflow to 0).
MIN_HEIGHT_OVER_LC = 1e-6
#: Largest height accepted, in l_c: a billion capillary lengths (400 km at l_c = 0.4 mm) is no hair but a unit
#: or l_c error, and beyond it Eq. 3's inverse overflows (a 1e6 mm hair, 2.4e6 l_c, is an outlier to name, not refuse).
MAX_HEIGHT_OVER_LC = 1e9
#: Fewest heights a fit takes (a log-normal or an alpha~ with its interval from a single height is no fit).
MIN_FIT_HEIGHTS = 2

#: Column names recognised without a declared unit, and their units (a header with two of them needs a declared column).
KNOWN_COLUMNS = {"h_over_lc": DIMENSIONLESS, "h0_over_lc": DIMENSIONLESS, "h_mm": "mm", "h0_mm": "mm", "h_um": "um", "h_m": "m"}


class MeasurementError(ValueError):
    """A measurement file that cannot be used; the message names the file (and row)."""

    def __init__(self, path, message, row=None, line=None):
        self.path, self.row, self.line = str(path), row, line
        where = f"{path}"
        if row is not None:
            where += f", row {row}" + (f" (line {line})" if line is not None else "")
        super().__init__(f"{where}: {message}")


def check_unit(unit, path="<config>"):
    """The canonical unit name ('lc', 'm', 'mm', 'um'), or a MeasurementError naming the file."""
    u = str(unit).strip()
    if u in ("lc", "l_c", "over_lc", "1"):
        return DIMENSIONLESS
    if u in UNITS_TO_M:
        return "um" if u == "µm" else u
    raise MeasurementError(path, f"unknown unit {unit!r}; use one of: lc (h/l_c), " + ", ".join(sorted(set(UNITS_TO_M) - {"µm"})))


def _unit_from_column(column):
    if column in KNOWN_COLUMNS:
        return KNOWN_COLUMNS[column]
    for suffix in ("_over_lc", "_mm", "_um", "_m"):
        if column.endswith(suffix):
            return DIMENSIONLESS if suffix == "_over_lc" else suffix[1:]
    return None


#: Largest measurement file read (bytes): 256 MiB. The file's size bounds no memory by itself (the rows and
#: lines below do): it is the one check made by stat, before the file is opened.
MAX_FILE_BYTES = 256 * 2**20
#: Most data rows of a measurement file: a million, far more hairs than the photographs of a pattern give,
#: and the most heights a synthetic set may have (rtgel.config_limits.MAX_HEIGHTS). Measured (Python 3.11,
#: one core): read_heights of 10^6 rows `1.5` 2.7 s and 73 MB peak RSS (the interpreter with numpy: 26 MB;
#: the earlier whole-file reader: 7.8 s, 208 MB); read_drops of 10^6 rows `d<k>,600,0.4,0.5` 7.7 s, 466 MB
#: (with rtgel.calibration imported: 145 MB); a 32 MB file of 8e6 rows refused after 2.7 s at 65 MB (before:
#: read in 38 s at 1.5 GB); fit-hairs on 10^6 hairs 13 s, 445 MB. Reading stops at the row after the limit.
MAX_ROWS = 10**6
#: Most lines read, comments and blank lines included: skipping them is no faster than reading rows (10^7
#: empty lines took 6.5 s, so the 2.7e8 of a MAX_FILE_BYTES file would take minutes); twice MAX_ROWS leaves
#: room for a comment or a blank line per row.
MAX_LINES = 2 * MAX_ROWS
#: Longest line read (characters), the header included: a line is held whole while it is split into cells,
#: so without a limit one line of a file (a file without line breaks) would be read whole. A megabyte is
#: some 50 000 columns.
MAX_LINE_CHARS = 2**20
#: Bytes at a file's start searched for NUL before its lines: a binary file (an image, UTF-16 text) is
#: named as one, not as text whose first byte does not decode.
_SNIFF_BYTES = 2**16
#: A byte that is not UTF-8, as the `surrogateescape` decoding leaves it (U+DC80 to U+DCFF).
_UNDECODED = re.compile("[\udc80-\udcff]")

#: What a path that is no regular file is, by its stat mode (stat.S_ISDIR ...).
_NOT_REGULAR = {stat.S_ISDIR: "a directory", stat.S_ISFIFO: "a FIFO (named pipe)", stat.S_ISCHR: "a character device",
                stat.S_ISBLK: "a block device", stat.S_ISSOCK: "a socket"}


def require_regular_file(path, what="file", max_bytes=None) -> Path:
    """`path` as a Path if it names a regular file (links followed) of at most `max_bytes` bytes (None: any
    size); a MeasurementError naming it otherwise: missing, a directory, a FIFO, socket or device, or too
    large. Checked by stat, without opening: a FIFO would make a reader wait forever for a writer, and a
    device (/dev/zero) read without end. `what` says what the file was to be ("CSV file", "archive")."""
    path = Path(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise MeasurementError(path, f"{what} not found") from None
    except OSError as exc:
        raise MeasurementError(path, f"cannot read the {what}: {exc.strerror or exc}") from None
    for test, kind in _NOT_REGULAR.items():
        if test(st.st_mode):
            raise MeasurementError(path, f"is {kind}, not a regular file: the {what} must be one")
    if max_bytes is not None and st.st_size > max_bytes:
        raise MeasurementError(path, f"is {st.st_size} bytes, more than the {max_bytes} a {what} may have")
    return path


def _binary(path):
    """The error of a file with NUL bytes (no text file has them: an image, UTF-16 text)."""
    return MeasurementError(path, "binary file (it contains NUL bytes), not a CSV text file")


def _check_line(path, number, line):
    """A MeasurementError naming the file if the line read is too long, binary or not UTF-8."""
    if len(line) > MAX_LINE_CHARS and not line.endswith("\n"):
        raise MeasurementError(path, f"line {number} is longer than {MAX_LINE_CHARS} characters: no CSV of heights has such lines")
    if "\x00" in line:
        raise _binary(path)
    undecoded = _UNDECODED.search(line)
    if undecoded:
        raise MeasurementError(path, f"not UTF-8 text: byte 0x{ord(undecoded.group()) - 0xDC00:02x} on line {number}; save the "
                                     "file as UTF-8 (e.g. a spreadsheet's 'CSV UTF-8')")


def text_lines(path):
    """(line number, text) of each line of a measurement file, read one at a time (a generator: memory is one
    line of at most MAX_LINE_CHARS); a MeasurementError naming the file if it is missing, not a regular file
    of at most MAX_FILE_BYTES (require_regular_file), binary, or not UTF-8 (a byte-order mark is skipped)."""
    path = require_regular_file(path, "CSV file", MAX_FILE_BYTES)
    with open(path, "rb") as raw:
        if b"\x00" in raw.read(_SNIFF_BYTES):
            raise _binary(path)
        raw.seek(0)
        # undecodable bytes are kept as surrogates, so that _check_line can name the byte and its line
        text = io.TextIOWrapper(raw, encoding="utf-8-sig", errors="surrogateescape")
        for number, line in enumerate(iter(lambda: text.readline(MAX_LINE_CHARS + 1), ""), start=1):
            if number > MAX_LINES:
                raise MeasurementError(path, f"more than {MAX_LINES} lines (comments and blank lines included), the most a measurement file may have")
            _check_line(path, number, line)
            yield number, line.rstrip("\n")


def data_lines(path):
    """(line number, text) of the header and data lines, read one at a time: blank lines and `#` comments left out."""
    return ((i, ln) for i, ln in text_lines(path) if ln.strip() and not ln.lstrip().startswith("#"))


def _header(path, header_text):
    header = [h.strip() for h in next(csv.reader([header_text]))]
    repeated = sorted(h for h, n in Counter(header).items() if h and n > 1)  # not header.count: quadratic in the columns
    if repeated:
        raise MeasurementError(path, f"column {repeated[0]!r} appears more than once in the header {header}: which one holds the heights?")
    return header


def table(path):
    """The header of a measurement file and its data rows, read one at a time: (header cells, a generator of
    (row, line number, cells) with rows counted from 1). A MeasurementError naming the file for an empty file,
    and while reading, at the row past MAX_ROWS (the rest is not read) or a row with more cells than the header."""
    lines = data_lines(path)
    first = next(lines, None)
    if first is None:
        raise MeasurementError(path, "empty file: no header and no heights")
    header = _header(path, first[1])
    return header, _rows(path, lines, len(header))


def _rows(path, lines, width):
    """(row, line number, cells) of each data line after the header, checked as table() says."""
    for k, (line, text) in enumerate(lines, start=1):
        if k > MAX_ROWS:
            raise MeasurementError(path, f"more than {MAX_ROWS} data rows, the most a measurement file may have")
        # without a quote a row's cells are its text between commas (csv's default dialect); a csv reader
        # made per row costs about 1 us, as much as reading the line
        cells = next(csv.reader([text])) if '"' in text else text.split(",")
        if len(cells) > width:
            raise MeasurementError(path, f"{len(cells)} cells in a row under a header of {width}: a decimal comma "
                                         "(0,718)? Write decimals with a point", row=k, line=line)
        yield k, line, cells


def read_columns(path, header, rows, readers):
    """The values of each (column, read) of `readers` in the rows of table(path), read in one pass: a list
    per reader of read(cell, row, line number), the cell stripped, None where a row has no cell there."""
    where = [header.index(column) for column, _ in readers]
    values = [[] for _ in readers]
    for k, line, cells in rows:
        for i, (_, read), out in zip(where, readers, values):
            out.append(read(cells[i].strip() if i < len(cells) else None, k, line))
    return values


def _default_column(path, header):
    """The one recognised height column of the header; ambiguous or missing: a MeasurementError."""
    found = [c for c in KNOWN_COLUMNS if c in header]
    if not found:
        raise MeasurementError(path, f"missing column: expected one of {', '.join(KNOWN_COLUMNS)} (or declare column and unit), found {header}")
    if len(found) > 1:
        raise MeasurementError(path, f"several height columns {found}: declare which one to read (column, or --column)")
    return found[0]


def _column_unit(path, column, declared):
    """The unit of `column`: the one declared, else the one its name states. A MeasurementError when neither
    says one, or when they differ (unit mm declared for h_over_lc would read heights in l_c as mm)."""
    own = _unit_from_column(column)
    if declared is None:
        if own is None:
            raise MeasurementError(path, f"column {column!r} does not say its unit: declare unit (lc, m, mm, um)")
        return own
    unit = check_unit(declared, path)
    if own is not None and unit != own:
        raise MeasurementError(path, f"column {column!r} states its unit, {own}, but the unit declared is {declared!r}: "
                                     f"declare {own} or no unit, or read another column")
    return unit


def _number(path, cell, column, k, line, what):
    """One cell (stripped; None: the row has none) as a finite float, or a MeasurementError naming file, row
    and column; `what` the cell holds ("height"). A cell is a plain decimal number, not anything float()
    reads (rtgel.ranges.spelled_as_number)."""
    if cell is None:
        raise MeasurementError(path, f"no value in column {column!r}", row=k, line=line)
    if spelled_as_number(cell):
        v = float(cell)
        if math.isfinite(v):
            return v
        # nan, inf, or a number beyond the floats (1e999 reads as inf)
        raise MeasurementError(path, f"non-finite {what} {cell!r} in column {column!r}", row=k, line=line)
    if "," in cell:
        hint = "; write decimals with a point (0.718, not 0,718)"
    elif _read_by_float(cell):
        hint = "; write a plain decimal number: digits 0-9, a point, an exponent (no '_', no other digits)"
    else:
        hint = ""
    raise MeasurementError(path, f"non-numeric {what} {cell!r} in column {column!r}{hint}", row=k, line=line)


def _read_by_float(cell):
    """Whether Python's float() reads the cell: a hint that it was meant as a number."""
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _height(path, cell, column, k, line, factor, lc_m):
    """One cell as a height in l_c (a length in metres per unit `factor`, None: already in l_c), or a
    MeasurementError naming file and row: not a plain number, not positive, vanishing or beyond any hair."""
    v = _number(path, cell, column, k, line, "height")
    if v <= 0:
        raise MeasurementError(path, f"height must be positive, got {cell!r} in column {column!r}", row=k, line=line)
    h = v if factor is None else v * factor / lc_m
    if not h <= MAX_HEIGHT_OVER_LC:
        raise MeasurementError(path, f"height {v:g} ({h:.3g} l_c) in column {column!r} is above {MAX_HEIGHT_OVER_LC:g} l_c: "
                                     "no hair is that long; are the unit and l_c right?", row=k, line=line)
    if h < MIN_HEIGHT_OVER_LC:
        raise MeasurementError(path, f"height {v:g} ({h:.3g} l_c) in column {column!r} is below {MIN_HEIGHT_OVER_LC:g} l_c: "
                                     "no drop or hair is that small; is the unit right?", row=k, line=line)
    return h


def height_reader(path, header, column=None, unit=None, lc_m=None):
    """(column, read) for read_columns: the column of heights (declared, else the one of KNOWN_COLUMNS in the
    header) and read(cell, row, line), its height in l_c (_height). A MeasurementError naming the file for a
    missing column, a unit not stated or contradicted (_column_unit), or a length unit without lc_m."""
    if column is None:
        column = _default_column(path, header)
    elif column not in header:
        raise MeasurementError(path, f"missing column {column!r}; the header has {header}")
    unit = _column_unit(path, column, unit)
    if unit != DIMENSIONLESS and lc_m is None:
        raise MeasurementError(path, f"heights in {unit} need the capillary length l_c of the experiment")
    factor, lc = (None, None) if unit == DIMENSIONLESS else (UNITS_TO_M[unit], float(lc_m))
    return column, lambda cell, k, line: _height(path, cell, column, k, line, factor, lc)


def number_reader(path, header, column, what, allowed):
    """(column, read) for read_columns: read(cell, row, line) is the cell as a plain decimal number in
    `allowed` (an rtgel.ranges.Range: the one the command line's option for the same value takes), `what`
    the numbers are ("speed"); a bad cell or a missing column: a MeasurementError naming file (row, column)."""
    if column not in header:
        raise MeasurementError(path, f"missing column {column!r}; the header has {header}")

    def read(cell, k, line):
        v = _number(path, cell, column, k, line, what)
        problem = allowed.problem(v, shown=cell)
        if problem is not None:
            raise MeasurementError(path, f"{what} in column {column!r} {problem}", row=k, line=line)
        return v

    return column, read


def require_count(path, header, n, min_count=1):
    """A MeasurementError naming the file when it has no heights (a header only) or fewer than min_count."""
    if not n:
        raise MeasurementError(path, f"empty file: a header ({','.join(header)!r}) but no heights")
    if n < min_count:
        raise MeasurementError(path, f"{n} height{'s' * (n != 1)}: a fit needs at least {min_count}")


def read_heights(path, column=None, unit=None, lc_m=None, min_count=1):
    """Heights from a measurement CSV as h/l_c (numpy array), validated.

    column: the column to read (default: the one of KNOWN_COLUMNS present); unit: its unit if the
    name does not say (lc, m, mm, um; one the name contradicts is refused); lc_m: the capillary length in
    metres, needed for length units; min_count: fewest heights accepted (a fit's MIN_FIT_HEIGHTS).
    """
    path = Path(path)
    header, rows = table(path)
    (h,) = read_columns(path, header, rows, [height_reader(path, header, column, unit, lc_m)])
    require_count(path, header, len(h), min_count)
    return np.array(h)


def write_heights(path, h_over_lc, comments=(), column="h_over_lc"):
    """Write heights as a measurement CSV (atomically), with `#` comment lines first."""
    from .datasets import atomic_path

    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="") as f:
            for c in comments:
                f.write(f"# {c}\n")
            f.write(f"{column}\n")
            for v in np.asarray(h_over_lc, dtype=float):
                f.write(f"{v:.10g}\n")
