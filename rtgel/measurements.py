"""Users' height measurements: CSV files of drop or hair heights, read and validated.

A measurement file is a CSV with a header row and one column of heights (other columns are
ignored). The column is ``h_over_lc`` (heights already divided by the capillary length) or a height
with its unit in the name: ``h_mm``, ``h_um``, ``h_m``; or any column named in the config with its
unit declared (``unit: mm``). Lines starting with ``#`` are comments (the synthetic sets carry their
provenance there). Heights in a length unit are divided by l_c of the experiment.

Every problem stops with a ``MeasurementError`` naming the file and, where there is one, the row
(data rows are counted from 1, the file line is given too): a directory, FIFO or device, a file over
MAX_FILE_BYTES, a binary or non-UTF-8 file, an empty file, a missing, repeated or (without a declared column) ambiguous height column, a
row with more cells than the header (a decimal comma: ``0,718``), an unknown unit, a non-numeric,
non-finite, negative, zero or vanishing height (below MIN_HEIGHT_OVER_LC), one beyond any hair (above
MAX_HEIGHT_OVER_LC), too few heights to fit; a FIFO or device given as the file (``require_regular_file``).
"""

from __future__ import annotations

import csv
import os
import stat
from pathlib import Path

import numpy as np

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


#: Largest measurement file read (bytes): 256 MiB, some ten million heights.
MAX_FILE_BYTES = 256 * 2**20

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


def read_text(path) -> str:
    """The text of a measurement file (UTF-8, with or without a byte-order mark); a MeasurementError naming
    the file if it is missing, not a regular file of at most MAX_FILE_BYTES (require_regular_file), binary
    or in another encoding."""
    path = require_regular_file(path, "CSV file", MAX_FILE_BYTES)
    data = path.read_bytes()
    if b"\x00" in data:
        raise MeasurementError(path, "binary file (it contains NUL bytes), not a CSV text file")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise MeasurementError(path, f"not UTF-8 text: byte 0x{data[exc.start]:02x} on line {line}; save the file as UTF-8 "
                                     "(e.g. a spreadsheet's 'CSV UTF-8')") from None


def data_lines(path):
    """(line number, text) of the header and data lines: blank lines and `#` comments left out."""
    text = read_text(path)
    return [(i + 1, ln) for i, ln in enumerate(text.splitlines()) if ln.strip() and not ln.lstrip().startswith("#")]


def _header(path, header_text):
    header = [h.strip() for h in next(csv.reader([header_text]))]
    repeated = sorted({h for h in header if h and header.count(h) > 1})
    if repeated:
        raise MeasurementError(path, f"column {repeated[0]!r} appears more than once in the header {header}: which one holds the heights?")
    return header


def _default_column(path, header):
    """The one recognised height column of the header; ambiguous or missing: a MeasurementError."""
    found = [c for c in KNOWN_COLUMNS if c in header]
    if not found:
        raise MeasurementError(path, f"missing column: expected one of {', '.join(KNOWN_COLUMNS)} (or declare column and unit), found {header}")
    if len(found) > 1:
        raise MeasurementError(path, f"several height columns {found}: declare which one to read (column, or --column)")
    return found[0]


def _height(path, cell, column, k, line):
    """One cell as a height, or a MeasurementError naming file and row."""
    try:
        v = float(cell)
    except ValueError:
        hint = "; write decimals with a point (0.718, not 0,718)" if "," in cell else ""
        raise MeasurementError(path, f"non-numeric height {cell!r} in column {column!r}{hint}", row=k, line=line) from None
    if not np.isfinite(v):
        raise MeasurementError(path, f"non-finite height {cell!r} in column {column!r}", row=k, line=line)
    if v <= 0:
        raise MeasurementError(path, f"height must be positive, got {cell!r} in column {column!r}", row=k, line=line)
    return v


def read_heights(path, column=None, unit=None, lc_m=None, min_count=1):
    """Heights from a measurement CSV as h/l_c (numpy array), validated.

    column: the column to read (default: the one of KNOWN_COLUMNS present); unit: its unit if the
    name does not say (lc, m, mm, um); lc_m: the capillary length in metres, needed for length units;
    min_count: fewest heights accepted (a fit's MIN_FIT_HEIGHTS).
    """
    path = Path(path)
    numbered = data_lines(path)
    if not numbered:
        raise MeasurementError(path, "empty file: no header and no heights")
    header_line, header_text = numbered[0]
    header = _header(path, header_text)
    if column is None:
        column = _default_column(path, header)
    elif column not in header:
        raise MeasurementError(path, f"missing column {column!r}; the header has {header}")
    idx = header.index(column)
    if unit is None:
        unit = _unit_from_column(column)
        if unit is None:
            raise MeasurementError(path, f"column {column!r} does not say its unit: declare unit (lc, m, mm, um)")
    unit = check_unit(unit, path)
    if unit != DIMENSIONLESS and lc_m is None:
        raise MeasurementError(path, f"heights in {unit} need the capillary length l_c of the experiment")
    rows = numbered[1:]
    if not rows:
        raise MeasurementError(path, f"empty file: a header ({header_text.strip()!r}) but no heights")
    if len(rows) < min_count:
        raise MeasurementError(path, f"{len(rows)} height{'s' * (len(rows) != 1)}: a fit needs at least {min_count}")
    values = np.empty(len(rows))
    for k, (line, ln) in enumerate(rows, start=1):
        cells = next(csv.reader([ln]))
        if len(cells) > len(header):
            raise MeasurementError(path, f"{len(cells)} cells in a row under a header of {len(header)}: a decimal comma "
                                         "(0,718)? Write decimals with a point", row=k, line=line)
        if idx >= len(cells):
            raise MeasurementError(path, f"no value in column {column!r}", row=k, line=line)
        values[k - 1] = _height(path, cells[idx].strip(), column, k, line)
    h = values if unit == DIMENSIONLESS else values * UNITS_TO_M[unit] / float(lc_m)
    huge = np.flatnonzero(~(h <= MAX_HEIGHT_OVER_LC))
    if huge.size:
        k = int(huge[0])
        raise MeasurementError(path, f"height {values[k]:g} ({h[k]:.3g} l_c) in column {column!r} is above "
                                     f"{MAX_HEIGHT_OVER_LC:g} l_c: no hair is that long; are the unit and l_c right?",
                               row=k + 1, line=rows[k][0])
    tiny = np.flatnonzero(h < MIN_HEIGHT_OVER_LC)
    if tiny.size:
        k = int(tiny[0])
        raise MeasurementError(path, f"height {values[k]:g} ({h[k]:.3g} l_c) in column {column!r} is below "
                                     f"{MIN_HEIGHT_OVER_LC:g} l_c: no drop or hair is that small; is the unit right?",
                               row=k + 1, line=rows[k][0])
    return h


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
