"""Compare two result sets (archives or results folders) dataset by dataset, variable by variable.

Each variable is compared on the coordinates both sides share (float coordinates rounded to 12
significant digits, so grids built differently still meet); the report gives the largest absolute
and relative differences against tolerances, as a Markdown report or a CSV table. Changes of a
variable's metadata (units, long_name, comment, fill and flag values, the reason for missing values,
its ancillary and auxiliary coordinate variables, stored type: e.g. a length in "l_c" now in "1" with
the scale in a comment) get a row of their own, marked "metadata differs": informational, so the verdict
and the exit code still say whether the values agree.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field

import numpy as np

from .archive import ResultSet, open_result_set
from .ranges import RELATIVE_TOLERANCE

#: Default tolerances of `compare`: |a - b| <= atol + rtol * max(|a|, |b|).
DEFAULT_RTOL = 1e-6
DEFAULT_ATOL = 1e-10



def check_tolerance(value, name: str) -> float:
    """`value` as a tolerance: a finite number >= 0 (ValueError naming `name` otherwise).

    A negative tolerance would fail identical values, an infinite or NaN one pass anything.
    """
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: a tolerance must be a number, got {value!r}") from None
    if isinstance(value, bool) or not math.isfinite(number) or number < 0:
        raise ValueError(f"{name}: a tolerance must be a finite number >= 0, got {value!r}")
    return number


def check_relative_tolerance(value, name: str) -> float:
    """`value` as a relative tolerance: a tolerance below 1 (rtgel.ranges.RELATIVE_TOLERANCE; ValueError naming `name`)."""
    number = check_tolerance(value, name)
    problem = RELATIVE_TOLERANCE.problem(number, shown=repr(value))
    if problem is not None:
        raise ValueError(f"{name}: a relative tolerance {problem}")
    return number


@dataclass
class Tolerances:
    """|a - b| <= atol + rtol * max(|a|, |b|) passes; `variables` overrides per variable.

    Every tolerance is checked finite and >= 0 on construction (ValueError naming it).
    """

    rtol: float = DEFAULT_RTOL
    atol: float = DEFAULT_ATOL
    variables: dict = field(default_factory=dict)
    #: Where the tolerances come from, named in errors (e.g. "config.yaml: archive.compare").
    source: str = "archive.compare"

    def __post_init__(self):
        self.rtol = check_relative_tolerance(self.rtol, f"{self.source}.rtol")
        self.atol = check_tolerance(self.atol, f"{self.source}.atol")
        if not isinstance(self.variables, dict):
            raise ValueError(f"{self.source}.variables: must map variable names to {{rtol, atol}}, got {self.variables!r}")
        checked = {}
        for name, entry in self.variables.items():
            where = f"{self.source}.variables.{name}"
            if not isinstance(entry, dict) or not entry or set(entry) - {"rtol", "atol"}:
                raise ValueError(f"{where}: must be a mapping of rtol and/or atol, got {entry!r}")
            checked[str(name)] = {key: (check_relative_tolerance if key == "rtol" else check_tolerance)(v, f"{where}.{key}")
                                  for key, v in entry.items()}
        self.variables = checked

    @classmethod
    def from_config(cls, section: dict | None, rtol=None, atol=None, source="archive.compare") -> "Tolerances":
        """From a config's archive.compare section; `rtol`/`atol` (the command line) override it."""
        section = section or {}
        if not isinstance(section, dict):
            raise ValueError(f"{source}: must be a mapping of rtol, atol and variables, got {section!r}")
        return cls(
            rtol=rtol if rtol is not None else section.get("rtol", DEFAULT_RTOL),
            atol=atol if atol is not None else section.get("atol", DEFAULT_ATOL),
            variables=section.get("variables") or {},
            source=source,
        )

    def for_variable(self, dataset: str, variable: str) -> tuple[float, float]:
        """Tolerances of one variable: an entry 'dataset:variable' wins over 'variable'."""
        entry = self.variables.get(f"{dataset}:{variable}", self.variables.get(variable, {}))
        return entry.get("rtol", self.rtol), entry.get("atol", self.atol)


@dataclass
class Row:
    """One line of a comparison: a variable of a dataset, or a dataset present on one side only."""

    dataset: str
    variable: str
    status: str  # "ok" or what differs
    compared: int = 0
    max_abs: float = math.nan
    max_rel: float = math.nan
    at: str = ""
    rtol: float = math.nan
    atol: float = math.nan
    note: str = ""

    @property
    def ok(self) -> bool:
        return self.status == "ok" or self.status in INFORMATIONAL


#: Statuses reported but not counted as a difference: the values are compared by the other rows.
INFORMATIONAL = ("metadata differs",)

#: Variable attributes whose changes are reported (what a value means, how it is marked missing, where it lies).
METADATA_ATTRS = ("units", "long_name", "comment", "_FillValue", "flag_values", "flag_meanings", "missing_reason",
                  "ancillary_variables", "coordinates")

FIELDS = ("dataset", "variable", "status", "compared", "max_abs", "max_rel", "at", "rtol", "atol", "note")


def _round_coords(da):
    """Float index coordinates rounded to 12 significant digits, so grids built differently still meet."""
    for dim in da.dims:
        if dim in da.indexes and np.issubdtype(da[dim].dtype, np.floating):
            values = np.array([float(f"{v:.12g}") for v in da[dim].values])
            da = da.assign_coords({dim: values})
    return da


def compare_variable(dataset: str, name: str, a, b, tol: Tolerances) -> Row:
    """Compare one variable of two datasets on the coordinates they share (inner join)."""
    import xarray as xr

    rtol, atol = tol.for_variable(dataset, name)
    row = Row(dataset, name, "ok", rtol=rtol, atol=atol)
    if set(a.dims) != set(b.dims):
        row.status, row.note = "dims differ", f"A{tuple(a.dims)} B{tuple(b.dims)}"
        return row
    b = b.transpose(*a.dims)
    unindexed = [d for d in a.dims if d not in a.indexes or d not in b.indexes]
    sized = [f"{d}: {a.sizes[d]}/{b.sizes[d]}" for d in unindexed if a.sizes[d] != b.sizes[d]]
    if sized:
        row.status, row.note = "shape differs", "; ".join(sized)
        return row
    a, b = _round_coords(a), _round_coords(b)
    try:
        a2, b2 = xr.align(a, b, join="inner")
    except ValueError as exc:
        row.status, row.note = "not alignable", str(exc)
        return row
    notes = [
        f"{d}: {a2.sizes[d]} shared of {a.sizes[d]}/{b.sizes[d]}"
        for d in a.dims
        if a2.sizes[d] != a.sizes[d] or a2.sizes[d] != b.sizes[d]
    ]
    if notes:
        row.status = "coords differ"
        row.note = "; ".join(notes)
    row.compared = int(a2.size)
    if row.compared == 0:
        return row
    _compare_values(row, a2, b2, rtol, atol)
    return row


def _compare_values(row: Row, a2, b2, rtol: float, atol: float) -> None:
    """Fill `row` with the differences of two aligned variables: unequal entries of text, the largest
    absolute and relative differences of numbers and the count beyond tolerance."""
    av, bv = np.asarray(a2.values), np.asarray(b2.values)
    numeric = all(np.issubdtype(v.dtype, np.number) or v.dtype == bool for v in (av, bv))
    if not numeric:
        import pandas as pd

        unequal = (av != bv) & ~(pd.isna(av) & pd.isna(bv))  # an empty cell on both sides agrees
        if unequal.any():
            row.status = "values differ" if row.status == "ok" else row.status
            row.note = "; ".join(filter(None, [row.note, f"{int(unequal.sum())} of {unequal.size} values unequal"]))
            row.at = _where(a2, np.argmax(unequal))
        return
    av, bv = av.astype(float), bv.astype(float)
    # NaN or the same infinity on both sides agrees; a non-finite value on one side only does not
    same = (np.isnan(av) & np.isnan(bv)) | (np.isinf(av) & (av == bv))
    one_nan = ~same & ~(np.isfinite(av) & np.isfinite(bv))
    finite = ~same & ~one_nan
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        diff = np.where(finite, np.abs(av - bv), 0.0)
        scale = np.where(finite, np.maximum(np.abs(av), np.abs(bv)), 0.0)
        rel = np.where(scale > 0, diff / np.where(scale > 0, scale, 1.0), 0.0)
    row.max_abs = float(diff.max())
    row.max_rel = float(rel.max())
    row.at = _where(a2, int(np.argmax(diff))) if row.max_abs > 0 else ""
    with np.errstate(over="ignore", invalid="ignore"):
        bad = (diff > atol + rtol * scale) | one_nan
    if bad.any():
        if row.status == "ok":
            row.status = "values differ"
        extra = f"{int(bad.sum())} of {bad.size} values beyond tolerance"
        if one_nan.any():
            extra += f", {int(one_nan.sum())} NaN or infinite on one side only"
        row.note = "; ".join(filter(None, [row.note, extra]))


def _where(da, flat_index: int) -> str:
    """The coordinates of a flat position, e.g. 'h0_over_lc=1, alpha=0.3'."""
    if da.ndim == 0:
        return ""
    idx = np.unravel_index(flat_index, da.shape)
    parts = []
    for dim, i in zip(da.dims, idx):
        value = da[dim].values[i] if dim in da.coords else i
        parts.append(f"{dim}={value:.6g}" if isinstance(value, (float, np.floating)) else f"{dim}={value}")
    return ", ".join(parts)


def _same_attr(x, y) -> bool:
    """Two attribute values are the same (arrays such as flag_values element by element, in value and type)."""
    if x is None or y is None or isinstance(x, str) or isinstance(y, str):
        return x is y or (type(x) is type(y) and x == y)
    x, y = np.asarray(x), np.asarray(y)
    return x.dtype == y.dtype and x.shape == y.shape and bool(np.all((x == y) | (x != x) & (y != y)))


def compare_metadata(dataset: str, name: str, a, b) -> Row | None:
    """A "metadata differs" row if units, long_name, comment or the stored type of a variable changed."""
    changes = [
        f"{attr}: {a.attrs.get(attr, '(none)')!r} -> {b.attrs.get(attr, '(none)')!r}"
        for attr in METADATA_ATTRS
        if not _same_attr(a.attrs.get(attr), b.attrs.get(attr))
    ]
    if a.dtype != b.dtype:
        changes.append(f"dtype: {a.dtype} -> {b.dtype}")
    return Row(dataset, name, "metadata differs", note="; ".join(changes)) if changes else None


def _variables(ds) -> list[str]:
    """Data variables and the coordinates that are not indexes (those are compared by aligning)."""
    return sorted(list(ds.data_vars) + [c for c in ds.coords if c not in ds.indexes])


def compare_result_sets(a: ResultSet, b: ResultSet, tol: Tolerances) -> list[Row]:
    """One Row per variable of every dataset, and one per dataset or variable found on one side only.

    The datasets are looked up one pair at a time and let go once compared: with result sets from
    rtgel.archive.open_result_set, memory holds at most one dataset per side. A dataset found on one
    side only is read too (and dropped): one that cannot be read is an error, not a row.
    """
    rows = []
    for key in sorted(set(a.datasets) | set(b.datasets)):
        if key not in b.datasets:
            a.datasets[key]  # noqa: B018 - read and dropped
            rows.append(Row(key, "*", "only in A"))
            continue
        if key not in a.datasets:
            b.datasets[key]  # noqa: B018 - read and dropped
            rows.append(Row(key, "*", "only in B"))
            continue
        rows.extend(_compare_datasets(key, a.datasets[key], b.datasets[key], tol))
    return rows


def _compare_datasets(key: str, da, db, tol: Tolerances) -> list[Row]:
    """The rows of one pair of datasets (the rows keep no reference to them)."""
    rows = []
    va, vb = _variables(da), _variables(db)
    for name in sorted(set(va) | set(vb)):
        if name not in vb:
            rows.append(Row(key, name, "only in A"))
        elif name not in va:
            rows.append(Row(key, name, "only in B"))
        else:
            rows.append(compare_variable(key, name, da[name], db[name], tol))
    for name in sorted(set(da.variables) & set(db.variables)):  # index coordinates too
        meta = compare_metadata(key, name, da[name], db[name])
        if meta is not None:
            rows.append(meta)
    return rows


def _fmt(x) -> str:
    if isinstance(x, float):
        return "" if math.isnan(x) else f"{x:.3g}"
    return str(x)


def format_csv(rows: list[Row]) -> str:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(FIELDS)
    for r in rows:
        writer.writerow([repr(v) if isinstance(v, float) and not math.isnan(v) else _fmt(v) for v in (getattr(r, f) for f in FIELDS)])
    return out.getvalue()


def _provenance(rs: ResultSet) -> str:
    m = rs.manifest
    if not m:
        return "results folder"
    sw, git = m["software"], m["git"]
    dirty = ", dirty" if git.get("dirty") else ""
    return (
        f"archive {m['name']!r}, rtgel {m['rtgel_version']}, commit {str(git.get('commit'))[:12]}{dirty}, "
        f"ngsolve {sw.get('ngsolve')}, numpy {sw.get('numpy')}, Python {sw.get('python')}, {sw.get('platform')}"
    )


def format_markdown(a: ResultSet, b: ResultSet, rows: list[Row], tol: Tolerances) -> str:
    failed = [r for r in rows if not r.ok]
    info = [r for r in rows if r.status in INFORMATIONAL]
    verdict = "PASS: every variable agrees within tolerance" if not failed else f"FAIL: {len(failed)} of {len(rows)} rows differ"
    if info:
        verdict += f"; {len(info)} variables with changed metadata (units, long_name, comment or type; informational)"
    lines = [
        "# Comparison of result sets",
        "",
        f"- A: `{a.label}` ({_provenance(a)})",
        f"- B: `{b.label}` ({_provenance(b)})",
        f"- tolerance: |a - b| <= atol + rtol max(|a|, |b|), rtol = {tol.rtol:g}, atol = {tol.atol:g}"
        + (f", overrides for {sorted(tol.variables)}" if tol.variables else ""),
        f"- {verdict}",
        "",
        "| " + " | ".join(FIELDS) + " |",
        "|" + "|".join("---" for _ in FIELDS) + "|",
    ]
    for r in rows:
        cells = [_fmt(getattr(r, f)).replace("|", "\\|") for f in FIELDS]
        if not r.ok:
            cells[2] = f"**{cells[2]}**"
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def compare(a, b, tol: Tolerances | None = None) -> tuple[list[Row], str, str]:
    """Compare two archives or results folders: (rows, Markdown report, CSV table).

    The datasets are read one pair at a time (open_result_set, compare_result_sets). When the comparison
    fails, the error is the one reading A whole and then B whole gives: the first dataset of A (in its
    folder's or archive's order) that cannot be read, else B's verification, else B's first, else the
    failure itself; so the message does not depend on which pair was being compared.
    """
    tol = tol or Tolerances()
    with open_result_set(a) as ra:
        try:
            rb = open_result_set(b)
        except Exception:
            ra.datasets.check_readable()
            raise
        with rb:
            try:
                rows = compare_result_sets(ra, rb, tol)
            except Exception:
                ra.datasets.check_readable()
                rb.datasets.check_readable()
                raise
        return rows, format_markdown(ra, rb, rows, tol), format_csv(rows)
