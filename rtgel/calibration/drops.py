"""Files of individual stretched drops (paper Fig. 2C: one drop photographed at each speed step), read and checked.

One row per drop and speed step: the initial height h0 and the steady height h, in l_c (``h0_over_lc,
h_over_lc``) or a length unit (``h0_mm,h_mm``, ``_um``, ``_m``); optional ``drop`` (an id shared by a drop's
rows), ``omega2_rpm`` (the step's speed), ``h0_err_<unit>`` and ``h_err_<unit>`` (absolute sds). The cells
are read by rtgel.measurements.read_heights, so a bad file stops with the same MeasurementError naming the
file and row as the hair files (data/README.md).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field

import numpy as np

from ..measurements import MeasurementError, data_lines, read_heights
from ..ranges import RELATIVE_ERROR

#: Relative measurement error of h0 and h when the file gives no error columns: a height read off a side
#: photograph to about 1 pixel in 30-100 (drops of 0.3-1 mm at ~10 um/pixel) is 1-3% of the value.
DEFAULT_REL_ERR = 0.03
#: (initial height, stretched height) column pairs recognised, first match wins; units by name as read_heights.
HEIGHT_PAIRS = [("h0_over_lc", "h_over_lc"), ("h0_mm", "h_mm"), ("h0_um", "h_um"), ("h0_m", "h_m")]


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


def _header_and_ids(path):
    """The header cells, and the text of the optional `drop` column per data row (None without one)."""
    rows = list(csv.reader(ln for _, ln in data_lines(path)))
    if not rows:
        raise MeasurementError(path, "empty file: no header and no heights")
    header = [c.strip() for c in rows[0]]
    if "drop" not in header:
        return header, None
    idx = header.index("drop")
    return header, np.array([(r[idx].strip() if idx < len(r) else "") or f"row {k}" for k, r in enumerate(rows[1:], start=1)])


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
    for k, key in enumerate(zip(ids, [None] * ids.size if omega2 is None else omega2), start=1):
        if key in seen:
            at = "" if key[1] is None else f" at omega2_rpm {key[1]:g}"
            raise MeasurementError(path, f"drop {str(key[0])!r}{at} is also in row {seen[key]}: one row per drop and speed step", row=k)
        seen[key] = k


def read_drops(path, lc_m=None, rel_err=DEFAULT_REL_ERR) -> Drops:
    """A drop file in l_c units (see the module docstring); without error columns, sd = rel_err x value.

    lc_m: the capillary length, needed for heights in a length unit. Errors (missing column, non-numeric or
    non-positive cell) are rtgel.measurements.MeasurementError naming the file and row.
    """
    problem = RELATIVE_ERROR.problem(rel_err)
    if problem is not None:
        raise MeasurementError(path, f"the relative error rel_err {problem}")
    header, ids = _header_and_ids(path)
    h0, h = (read_heights(path, column=c, lc_m=lc_m) for c in height_columns(path, header))
    errs = []
    for name, values in (("h0_err", h0), ("h_err", h)):
        col = next((c for c in header if c.startswith(name + "_")), None)
        errs.append(read_heights(path, column=col, lc_m=lc_m) if col else rel_err * values)
    omega2 = read_heights(path, column="omega2_rpm", unit="lc") if "omega2_rpm" in header else None
    ids = ids if ids is not None else np.array([f"row {k}" for k in range(1, h0.size + 1)])
    _check_distinct_rows(path, ids, omega2)
    drops = Drops(str(path), ids, h0, h, errs[0], errs[1], omega2)
    drops.shortened_rows = [int(k) + 1 for k in np.flatnonzero(h < h0)]
    return drops
