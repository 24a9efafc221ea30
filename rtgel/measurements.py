"""Users' height measurements: CSV files of drop or hair heights, read and validated.

A measurement file is a CSV with a header row and one column of heights (other columns are
ignored). The column is ``h_over_lc`` (heights already divided by the capillary length) or a height
with its unit in the name: ``h_mm``, ``h_um``, ``h_m``; or any column named in the config with its
unit declared (``unit: mm``). Lines starting with ``#`` are comments (the synthetic sets carry their
provenance there). Heights in a length unit are divided by l_c of the experiment.

Every problem stops with a ``MeasurementError`` naming the file and, where there is one, the row
(data rows are counted from 1, the file line is given too): an empty file, a missing column, an
unknown unit, a non-numeric, non-finite, negative or zero height.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

#: Length units understood, as factors to metres; "lc" means already divided by l_c.
UNITS_TO_M = {"m": 1.0, "mm": 1e-3, "um": 1e-6, "µm": 1e-6}
DIMENSIONLESS = "lc"

#: Column names recognised without a declared unit, and their units (first match wins).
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


def read_heights(path, column=None, unit=None, lc_m=None):
    """Heights from a measurement CSV as h/l_c (numpy array), validated.

    column: the column to read (default: the first of KNOWN_COLUMNS present); unit: its unit if the
    name does not say (lc, m, mm, um); lc_m: the capillary length in metres, needed for length units.
    """
    path = Path(path)
    if not path.is_file():
        raise MeasurementError(path, "file not found")
    text = path.read_text(encoding="utf-8-sig")
    numbered = [(i + 1, ln) for i, ln in enumerate(text.splitlines()) if ln.strip() and not ln.lstrip().startswith("#")]
    if not numbered:
        raise MeasurementError(path, "empty file: no header and no heights")
    header_line, header_text = numbered[0]
    header = [h.strip() for h in next(csv.reader([header_text]))]
    if column is None:
        column = next((c for c in KNOWN_COLUMNS if c in header), None)
        if column is None:
            raise MeasurementError(
                path, f"missing column: expected one of {', '.join(KNOWN_COLUMNS)} (or declare column and unit), found {header}", row=None
            )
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
    values = np.empty(len(rows))
    for k, (line, ln) in enumerate(rows, start=1):
        cells = next(csv.reader([ln]))
        if idx >= len(cells):
            raise MeasurementError(path, f"no value in column {column!r}", row=k, line=line)
        cell = cells[idx].strip()
        try:
            v = float(cell)
        except ValueError:
            raise MeasurementError(path, f"non-numeric height {cell!r} in column {column!r}", row=k, line=line) from None
        if not np.isfinite(v):
            raise MeasurementError(path, f"non-finite height {cell!r} in column {column!r}", row=k, line=line)
        if v <= 0:
            raise MeasurementError(path, f"height must be positive, got {cell!r} in column {column!r}", row=k, line=line)
        values[k - 1] = v
    if unit == DIMENSIONLESS:
        return values
    return values * UNITS_TO_M[unit] / float(lc_m)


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
