"""Files of individual stretched drops (paper Fig. 2C: one drop photographed at each speed step), read and checked.

One row per drop and speed step: the initial height h0 and the steady height h, in l_c (``h0_over_lc,
h_over_lc``) or a length unit (``h0_mm,h_mm``, ``_um``, ``_m``); optional ``drop`` (an id shared by a drop's
rows), ``omega2_rpm`` (the step's speed in rpm, within rtgel.ranges.SPEED), ``h0_err_<unit>`` and
``h_err_<unit>`` (absolute sds). The cells are read by rtgel.measurements (height_reader, number_reader), so a
bad file stops with the same MeasurementError naming the file and row as the hair files (data/README.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..measurements import MeasurementError, height_reader, number_reader, read_columns, require_count, table
from ..ranges import RELATIVE_ERROR, SPEED

#: Relative measurement error of h0 and h when the file gives no error columns: a height read off a side
#: photograph to about 1 pixel in 30-100 (drops of 0.3-1 mm at ~10 um/pixel) is 1-3% of the value.
DEFAULT_REL_ERR = 0.03
#: (initial height, stretched height) column pairs recognised, first match wins; units by name as read_heights.
HEIGHT_PAIRS = [("h0_over_lc", "h_over_lc"), ("h0_mm", "h_mm"), ("h0_um", "h_um"), ("h0_m", "h_m")]
#: Longest drop id (characters): the ids are held as a numpy string array, every row as wide as the longest
#: id, so at MAX_ROWS rows 40 characters are 160 MB, and a megabyte-long id in one row would be 4 TB.
MAX_DROP_ID_CHARS = 40


@dataclass
class Drops:
    """Rows of a drop file in l_c units: one drop at one speed step per row (rows numbered from 1)."""

    path: str
    drop: np.ndarray
    h0: np.ndarray
    h: np.ndarray
    h0_err: np.ndarray
    h_err: np.ndarray
    omega2_rpm: np.ndarray | None
    #: rows with h < h0 (a speed-up cannot shorten a drop: a measurement error or a mislabelled row)
    shortened_rows: list = field(default_factory=list)


def _drop_id(path, cell, k, line):
    """The `drop` cell of a row as its id ("row <k>" when empty or missing), or a MeasurementError naming file
    and row for one longer than MAX_DROP_ID_CHARS."""
    text = cell or f"row {k}"
    if len(text) > MAX_DROP_ID_CHARS:
        raise MeasurementError(path, f"drop id of {len(text)} characters, more than the {MAX_DROP_ID_CHARS} an id may have",
                               row=k, line=line)
    return text


def height_columns(path, header):
    """The (h0, h) column pair of a drop file's header; a MeasurementError naming the file without one."""
    pair = next((p for p in HEIGHT_PAIRS if p[0] in header and p[1] in header), None)
    if pair is None:
        expected = ", ".join("/".join(p) for p in HEIGHT_PAIRS)
        raise MeasurementError(path, f"missing columns: expected one of {expected}, found {header}")
    return pair


def _check_distinct_rows(path, ids, omega2):
    """A MeasurementError naming both rows where one drop is listed twice at the same speed step."""
    seen = {}
    # keys of Python strs and floats (tolist), smaller than numpy scalars: at MAX_ROWS rows 30 MB less
    for k, key in enumerate(zip(ids.tolist(), [None] * ids.size if omega2 is None else omega2.tolist()), start=1):
        if key in seen:
            at = "" if key[1] is None else f" at omega2_rpm {key[1]:g}"
            raise MeasurementError(path, f"drop {str(key[0])!r}{at} is also in row {seen[key]}: one row per drop and speed step", row=k)
        seen[key] = k


def _readers(path, header, lc_m):
    """{name: (column, read)} for rtgel.measurements.read_columns: h0 and h, and of the optional columns
    (h0_err, h_err, omega2, drop) those the header has; a MeasurementError naming the file for a missing
    height column or a unit the column's name does not say."""
    h0, h = height_columns(path, header)
    readers = {"h0": height_reader(path, header, h0, lc_m=lc_m), "h": height_reader(path, header, h, lc_m=lc_m)}
    for name in ("h0_err", "h_err"):
        col = next((c for c in header if c.startswith(name + "_")), None)
        if col:
            readers[name] = height_reader(path, header, col, lc_m=lc_m)
    if "omega2_rpm" in header:
        # a speed in the range the command line's --omega2 takes (rtgel.ranges.SPEED), not a height
        readers["omega2"] = number_reader(path, header, "omega2_rpm", "speed", SPEED)
    if "drop" in header:
        readers["drop"] = ("drop", lambda cell, k, line: _drop_id(path, cell, k, line))
    return readers


def read_drops(path, lc_m=None, rel_err=DEFAULT_REL_ERR) -> Drops:
    """A drop file in l_c units (see the module docstring), read in one pass; without error columns, sd =
    rel_err x value.

    lc_m: the capillary length, needed for heights in a length unit. Errors (missing column, non-numeric or
    non-positive cell, a speed out of range) are rtgel.measurements.MeasurementError naming the file and row.
    """
    problem = RELATIVE_ERROR.problem(rel_err)
    if problem is not None:
        raise MeasurementError(path, f"the relative error rel_err {problem}")
    header, rows = table(path)
    readers = _readers(path, header, lc_m)
    columns = dict(zip(readers, map(np.array, read_columns(path, header, rows, list(readers.values())))))
    h0, h = columns["h0"], columns["h"]
    require_count(path, header, h0.size)
    h0_err, h_err = columns.get("h0_err", rel_err * h0), columns.get("h_err", rel_err * h)
    omega2 = columns.get("omega2")
    ids = columns["drop"] if "drop" in columns else np.array([f"row {k}" for k in range(1, h0.size + 1)])
    _check_distinct_rows(path, ids, omega2)
    drops = Drops(str(path), ids, h0, h, h0_err, h_err, omega2)
    drops.shortened_rows = [int(k) + 1 for k in np.flatnonzero(h < h0)]
    return drops
