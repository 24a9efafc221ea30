"""Archive, verify and compare result sets.

An archive is a gzip-compressed tar file holding a run's datasets (NetCDF) and tables (CSV), the
resolved configuration (`config.yaml`) and a manifest (`manifest.json`) with the SHA-256 and size of
every other member, the rtgel version, the git commit of the code (and whether its tree was dirty),
and the versions of the numerical software and the platform. Identical results give a byte-identical
archive: members are sorted and carry fixed times, modes and owners, the gzip header has no time and
no file name, and nothing inside records when the archive was made.

Verification recomputes every checksum and checks the manifest against the members, so a modified,
truncated, removed or foreign member is named. Comparison lines up two result sets (archives or
results folders) dataset by dataset and variable by variable on their shared coordinates, and
reports the largest absolute and relative differences against tolerances.

Command line (`python -m rtgel verify|compare ...`): see `verify_main` and `compare_main`.
"""

from __future__ import annotations

import argparse
import csv
import gzip
import hashlib
import io
import json
import math
import platform
import subprocess
import sys
import tarfile
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

import numpy as np

from . import __version__
from .datasets import atomic_path, package_versions

#: Version tag of the archive layout, checked by `verify`.
ARCHIVE_FORMAT = "rtgel-archive/1"
MANIFEST = "manifest.json"
CONFIG = "config.yaml"
#: Folder inside the archive that mirrors the run's results/ folder.
RESULTS_PREFIX = "results"
#: Distributions whose versions the manifest records (python and platform are added).
MANIFEST_PACKAGES = ("ngsolve", "numpy", "scipy", "snakemake", "xarray", "netCDF4", "pandas", "matplotlib")
#: Suffixes of the files that count as datasets and tables.
DATASET_SUFFIXES = (".nc", ".csv")
#: Folders of results/ that hold no datasets: figures (and their plotted data), logs, archives, reports.
EXCLUDED_DIRS = ("figures", "logs", "archive", "compare", "report")
#: Time stamp of every member (1 January 2021, the paper's year), so archives do not depend on when
#: the files were written.
MEMBER_MTIME = 1609459200
#: Default tolerances of `compare`: |a - b| <= atol + rtol * max(|a|, |b|).
DEFAULT_RTOL = 1e-6
DEFAULT_ATOL = 1e-10

EXIT_OK, EXIT_DIFFERENT, EXIT_ERROR = 0, 1, 2


class ArchiveError(Exception):
    """An archive or result set that cannot be read or does not verify."""


# --------------------------------------------------------------------------------------------------
# what goes into an archive


def is_dataset_path(path) -> bool:
    """True for a dataset or table of a results folder, given its path relative to results/.

    Hidden files (the temporary files of an atomic write) and the folders in EXCLUDED_DIRS are not
    datasets.
    """
    parts = PurePosixPath(Path(path).as_posix()).parts
    if not parts or any(p.startswith(".") for p in parts):
        return False
    if parts[0] in EXCLUDED_DIRS:
        return False
    return parts[-1].endswith(DATASET_SUFFIXES)


def sha256_file(path, chunk=1 << 20) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(chunk), b""):
            h.update(block)
    return h.hexdigest()


def git_info(repo=None) -> dict:
    """The commit of the git tree holding `repo` (default: this package's source) and its dirty flag.

    Outside a git checkout (an installed package) both are null.
    """
    repo = Path(repo) if repo is not None else Path(__file__).resolve().parents[1]

    def git(*args):
        return subprocess.run(["git", "-C", str(repo), *args], capture_output=True, text=True, check=True).stdout

    try:
        commit = git("rev-parse", "HEAD").strip()
        dirty = bool(git("status", "--porcelain").strip())  # untracked files count: they may be code
    except (OSError, subprocess.CalledProcessError):
        return {"commit": None, "dirty": None}
    return {"commit": commit, "dirty": dirty}


def software_versions() -> dict[str, str]:
    """Python, the platform, rtgel and the packages of MANIFEST_PACKAGES ('not installed' if absent)."""
    return {"platform": platform.platform(), **package_versions(MANIFEST_PACKAGES)}


def _plain(value):
    """Config values as plain YAML/JSON types (Snakemake hands over its own mapping classes)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def config_bytes(config) -> bytes:
    import yaml

    return yaml.safe_dump(_plain(config), sort_keys=True, default_flow_style=False, allow_unicode=True).encode()


def _tarinfo(name: str, size: int) -> tarfile.TarInfo:
    info = tarfile.TarInfo(name)
    info.size = size
    info.mtime = MEMBER_MTIME
    info.mode = 0o644
    info.uid = info.gid = 0
    info.uname = info.gname = ""
    info.type = tarfile.REGTYPE
    return info


def write_archive(path, files, *, name: str, config, root=".", repo=None) -> dict:
    """Write the archive `path` (.tar.gz) of `files` (paths under `root`), `config` and a manifest.

    Members are named by their path relative to `root` (so results/shapes/shapes.nc stays
    results/shapes/shapes.nc). Returns the manifest. Written atomically.
    """
    root = Path(root).resolve()
    members: dict[str, Path] = {}
    for f in files:
        f = Path(f)
        absolute = (f if f.is_absolute() else root / f).resolve()
        try:
            arcname = absolute.relative_to(root).as_posix()
        except ValueError:
            raise ArchiveError(f"{f}: not under the archive root {root}") from None
        if arcname in (MANIFEST, CONFIG):
            raise ArchiveError(f"{f}: the name {arcname} is reserved for the archive's own {arcname}")
        members[arcname] = absolute
    config_data = config_bytes(config)

    manifest = {
        "format": ARCHIVE_FORMAT,
        "name": name,
        "rtgel_version": __version__,
        "git": git_info(repo),
        "software": software_versions(),
        "config": CONFIG,
        "files": {
            CONFIG: {"sha256": hashlib.sha256(config_data).hexdigest(), "size": len(config_data)},
            **{arc: {"sha256": sha256_file(p), "size": p.stat().st_size} for arc, p in sorted(members.items())},
        },
    }
    manifest_data = (json.dumps(manifest, indent=2, sort_keys=True) + "\n").encode()

    with atomic_path(path) as tmp, open(tmp, "wb") as raw:
        # mtime=0 and an empty file name keep the gzip header free of when and where it was written
        with gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=0, compresslevel=9) as gz:
            with tarfile.open(fileobj=gz, mode="w", format=tarfile.PAX_FORMAT) as tar:
                tar.addfile(_tarinfo(MANIFEST, len(manifest_data)), io.BytesIO(manifest_data))
                tar.addfile(_tarinfo(CONFIG, len(config_data)), io.BytesIO(config_data))
                for arc, p in sorted(members.items()):
                    size = manifest["files"][arc]["size"]
                    with open(p, "rb") as f:
                        tar.addfile(_tarinfo(arc, size), f)
    return manifest


# --------------------------------------------------------------------------------------------------
# verification


@dataclass
class Verification:
    """The outcome of `verify_archive`: `problems` is empty for a good archive."""

    path: Path
    problems: list[str] = field(default_factory=list)
    manifest: dict | None = None
    members: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.problems

    def summary(self) -> str:
        if self.ok:
            git = self.manifest.get("git", {})
            dirty = " (dirty tree)" if git.get("dirty") else ""
            return (
                f"OK: {self.path}: {len(self.members)} members verified, rtgel {self.manifest['rtgel_version']}, "
                f"commit {git.get('commit')}{dirty}"
            )
        return f"FAILED: {self.path}:\n" + "\n".join(f"  - {p}" for p in self.problems)


_REQUIRED_MANIFEST_KEYS = ("format", "name", "rtgel_version", "git", "software", "config", "files")


def _check_manifest(manifest, problems: list[str]) -> dict | None:
    if not isinstance(manifest, dict):
        problems.append(f"{MANIFEST}: not a JSON object")
        return None
    missing = [k for k in _REQUIRED_MANIFEST_KEYS if k not in manifest]
    if missing:
        problems.append(f"{MANIFEST}: missing keys {missing}")
        return None
    if manifest["format"] != ARCHIVE_FORMAT:
        problems.append(f"{MANIFEST}: format {manifest['format']!r}, expected {ARCHIVE_FORMAT!r}")
    software = manifest["software"]
    absent = [k for k in ("python", "platform", "rtgel", *MANIFEST_PACKAGES) if k not in software]
    if absent:
        problems.append(f"{MANIFEST}: software versions missing for {absent}")
    git = manifest["git"]
    if not isinstance(git, dict) or "commit" not in git or "dirty" not in git:
        problems.append(f"{MANIFEST}: git must record 'commit' and 'dirty'")
    files = manifest["files"]
    if not isinstance(files, dict) or not all(
        isinstance(v, dict) and isinstance(v.get("sha256"), str) and isinstance(v.get("size"), int)
        for v in files.values()
    ):
        problems.append(f"{MANIFEST}: 'files' must map each member to its sha256 and size")
        return None
    if manifest["config"] not in files:
        problems.append(f"{MANIFEST}: the config {manifest['config']} has no checksum")
    return files


def _safe_member_name(name: str) -> bool:
    p = PurePosixPath(name)
    return not p.is_absolute() and ".." not in p.parts and name == p.as_posix()


def verify_archive(path) -> Verification:
    """Check an archive: its manifest, and every member's size and SHA-256 against it.

    Every problem names the member it concerns: a modified (checksum), truncated (size), missing
    or foreign (not in the manifest) member; an unreadable archive names the archive.
    """
    path = Path(path)
    result = Verification(path)
    problems = result.problems
    digests: dict[str, tuple[str, int]] = {}
    manifest_data = None
    try:
        with tarfile.open(path, mode="r:gz") as tar:
            for member in tar:
                name = member.name
                result.members.append(name)
                if not member.isfile():
                    problems.append(f"{name}: foreign member (not a regular file)")
                    continue
                if not _safe_member_name(name):
                    problems.append(f"{name}: unsafe member name")
                    continue
                if name in digests:
                    problems.append(f"{name}: appears more than once")
                    continue
                f = tar.extractfile(member)
                h, size = hashlib.sha256(), 0
                for block in iter(lambda: f.read(1 << 20), b""):
                    h.update(block)
                    size += len(block)
                    if name == MANIFEST:
                        manifest_data = (manifest_data or b"") + block
                digests[name] = (h.hexdigest(), size)
    except FileNotFoundError:
        problems.append(f"{path}: no such file")
        return result
    except (tarfile.TarError, OSError, EOFError, gzip.BadGzipFile, ValueError) as exc:
        problems.append(f"{path}: not a readable .tar.gz archive (corrupt or truncated): {exc}")
        return result

    if manifest_data is None:
        problems.append(f"{MANIFEST}: missing from the archive")
        return result
    try:
        manifest = json.loads(manifest_data)
    except ValueError as exc:
        problems.append(f"{MANIFEST}: not valid JSON ({exc})")
        return result
    files = _check_manifest(manifest, problems)
    if files is None:
        return result
    result.manifest = manifest

    for name, entry in sorted(files.items()):
        if name not in digests:
            problems.append(f"{name}: missing member (listed in the manifest)")
            continue
        digest, size = digests[name]
        if size != entry["size"]:
            kind = "truncated" if size < entry["size"] else "size differs"
            problems.append(f"{name}: {kind}: {size} bytes, manifest says {entry['size']}")
        elif digest != entry["sha256"]:
            problems.append(f"{name}: modified: SHA-256 {digest[:16]}... differs from the manifest's {entry['sha256'][:16]}...")
    for name in sorted(set(digests) - set(files) - {MANIFEST}):
        problems.append(f"{name}: foreign member (not in the manifest)")
    return result


# --------------------------------------------------------------------------------------------------
# loading result sets


@dataclass
class ResultSet:
    """The datasets of one run, keyed by their path relative to results/, e.g. 'shapes/shapes.nc'."""

    label: str
    datasets: dict  # key -> xarray.Dataset
    manifest: dict | None = None


def _csv_dataset(data: bytes):
    """A table as a Dataset: its first column of unique labels (e.g. experiment) becomes the coordinate."""
    import pandas as pd

    df = pd.read_csv(io.BytesIO(data))
    key = next(
        (c for c in df.columns if not pd.api.types.is_numeric_dtype(df[c]) and df[c].is_unique and df[c].notna().all()),
        None,
    )
    if key is not None:
        df = df.set_index(key)
    else:
        df.index.name = "row"
    return df.to_xarray()


def _nc_dataset(data: bytes, name: str):
    import netCDF4
    import xarray as xr

    nc = netCDF4.Dataset(name, mode="r", memory=data)
    with xr.open_dataset(xr.backends.NetCDF4DataStore(nc)) as ds:
        return ds.load()


def _load(name: str, data: bytes):
    return _nc_dataset(data, name) if name.endswith(".nc") else _csv_dataset(data)


def load_result_set(source) -> ResultSet:
    """The datasets of an archive (verified first) or of a results folder (or a folder holding results/)."""
    source = Path(source)
    if source.is_dir():
        root = source / RESULTS_PREFIX if (source / RESULTS_PREFIX).is_dir() else source
        datasets = {}
        for p in sorted(root.rglob("*")):
            rel = p.relative_to(root).as_posix()
            if p.is_file() and is_dataset_path(rel):
                try:
                    datasets[rel] = _load(rel, p.read_bytes())
                except Exception as exc:  # noqa: BLE001 - name the file, whatever the reader says
                    raise ArchiveError(f"{p}: cannot be read as a dataset: {exc}") from exc
        if not datasets:
            raise ArchiveError(f"{source}: no datasets (*.nc, *.csv) found under {root}")
        return ResultSet(str(source), datasets)
    if not source.exists():
        raise ArchiveError(f"{source}: no such archive or folder")
    check = verify_archive(source)
    if not check.ok:
        raise ArchiveError(check.summary())
    datasets = {}
    prefix = RESULTS_PREFIX + "/"
    with tarfile.open(source, mode="r:gz") as tar:
        for member in tar:
            if member.name.startswith(prefix) and is_dataset_path(member.name[len(prefix) :]):
                rel = member.name[len(prefix) :]
                try:
                    datasets[rel] = _load(rel, tar.extractfile(member).read())
                except Exception as exc:  # noqa: BLE001
                    raise ArchiveError(f"{source}: member {member.name} cannot be read as a dataset: {exc}") from exc
    return ResultSet(str(source), datasets, check.manifest)


# --------------------------------------------------------------------------------------------------
# comparison


@dataclass
class Tolerances:
    """|a - b| <= atol + rtol * max(|a|, |b|) passes; `variables` overrides per variable."""

    rtol: float = DEFAULT_RTOL
    atol: float = DEFAULT_ATOL
    variables: dict = field(default_factory=dict)

    @classmethod
    def from_config(cls, section: dict | None, rtol=None, atol=None) -> "Tolerances":
        """From a config's archive.compare section; `rtol`/`atol` (the command line) override it."""
        section = section or {}
        return cls(
            rtol=float(rtol if rtol is not None else section.get("rtol", DEFAULT_RTOL)),
            atol=float(atol if atol is not None else section.get("atol", DEFAULT_ATOL)),
            variables=dict(section.get("variables") or {}),
        )

    def for_variable(self, dataset: str, variable: str) -> tuple[float, float]:
        """Tolerances of one variable: an entry 'dataset:variable' wins over 'variable'."""
        entry = self.variables.get(f"{dataset}:{variable}", self.variables.get(variable, {}))
        return float(entry.get("rtol", self.rtol)), float(entry.get("atol", self.atol))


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
        return self.status == "ok"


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
    av, bv = np.asarray(a2.values), np.asarray(b2.values)
    numeric = all(np.issubdtype(v.dtype, np.number) or v.dtype == bool for v in (av, bv))
    if not numeric:
        import pandas as pd

        unequal = (av != bv) & ~(pd.isna(av) & pd.isna(bv))  # an empty cell on both sides agrees
        if unequal.any():
            row.status = "values differ" if row.status == "ok" else row.status
            row.note = "; ".join(filter(None, [row.note, f"{int(unequal.sum())} of {unequal.size} values unequal"]))
            row.at = _where(a2, np.argmax(unequal))
        return row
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
    return row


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


def _variables(ds) -> list[str]:
    """Data variables and the coordinates that are not indexes (those are compared by aligning)."""
    return sorted(list(ds.data_vars) + [c for c in ds.coords if c not in ds.indexes])


def compare_result_sets(a: ResultSet, b: ResultSet, tol: Tolerances) -> list[Row]:
    """One Row per variable of every dataset, and one per dataset or variable found on one side only."""
    rows = []
    for key in sorted(set(a.datasets) | set(b.datasets)):
        if key not in b.datasets:
            rows.append(Row(key, "*", "only in A"))
            continue
        if key not in a.datasets:
            rows.append(Row(key, "*", "only in B"))
            continue
        da, db = a.datasets[key], b.datasets[key]
        va, vb = _variables(da), _variables(db)
        for name in sorted(set(va) | set(vb)):
            if name not in vb:
                rows.append(Row(key, name, "only in A"))
            elif name not in va:
                rows.append(Row(key, name, "only in B"))
            else:
                rows.append(compare_variable(key, name, da[name], db[name], tol))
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
    verdict = "PASS: every variable agrees within tolerance" if not failed else f"FAIL: {len(failed)} of {len(rows)} rows differ"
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
    """Compare two archives or results folders: (rows, Markdown report, CSV table)."""
    tol = tol or Tolerances()
    ra, rb = load_result_set(a), load_result_set(b)
    rows = compare_result_sets(ra, rb, tol)
    return rows, format_markdown(ra, rb, rows, tol), format_csv(rows)


# --------------------------------------------------------------------------------------------------
# command line


def add_verify_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("archives", nargs="+", metavar="ARCHIVE", help="an archive written by `snakemake archive`")


def run_verify(args) -> int:
    """Verify every archive of `args.archives`: exit 0 if all verify, 1 otherwise."""
    status = EXIT_OK
    for path in args.archives:
        check = verify_archive(path)
        print(check.summary(), file=sys.stdout if check.ok else sys.stderr)
        if not check.ok:
            status = EXIT_DIFFERENT
    return status


def add_compare_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("a", metavar="A", help="an archive (.tar.gz) or a results folder")
    parser.add_argument("b", metavar="B", help="an archive (.tar.gz) or a results folder")
    parser.add_argument("--rtol", type=float, help=f"relative tolerance (default: config, else {DEFAULT_RTOL:g})")
    parser.add_argument("--atol", type=float, help=f"absolute tolerance (default: config, else {DEFAULT_ATOL:g})")
    parser.add_argument(
        "--config",
        help="config file whose archive.compare section gives the tolerances (default: ./config.yaml if present)",
    )
    parser.add_argument("--format", choices=("md", "csv"), default="md", help="report format (default md)")
    parser.add_argument("-o", "--output", help="write the report to this file instead of standard output")


def _config_tolerances(path) -> dict | None:
    import yaml

    with open(path) as f:
        cfg = yaml.safe_load(f) or {}
    return (cfg.get("archive") or {}).get("compare")


def run_compare(args) -> int:
    """Compare `args.a` with `args.b`: exit 0 if they agree within tolerance, 1 if not, 2 on errors."""
    try:
        config_path = args.config or ("config.yaml" if Path("config.yaml").is_file() else None)
        section = _config_tolerances(config_path) if config_path else None
        tol = Tolerances.from_config(section, rtol=args.rtol, atol=args.atol)
        rows, md, table = compare(args.a, args.b, tol)
    except (ArchiveError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    report = md if args.format == "md" else table
    if args.output:
        with atomic_path(args.output) as tmp:
            Path(tmp).write_text(report)
    else:
        sys.stdout.write(report)
    return EXIT_OK if all(r.ok for r in rows) else EXIT_DIFFERENT


VERIFY_HELP = "check an archive's checksums and manifest"
COMPARE_HELP = "compare two result sets (archives or results folders) variable by variable"


def verify_main(argv=None) -> int:
    """`python -m rtgel verify ARCHIVE...` without the rest of the command line."""
    parser = argparse.ArgumentParser(prog="python -m rtgel verify", description=VERIFY_HELP)
    add_verify_arguments(parser)
    return run_verify(parser.parse_args(argv))


def compare_main(argv=None) -> int:
    """`python -m rtgel compare A B` without the rest of the command line."""
    parser = argparse.ArgumentParser(prog="python -m rtgel compare", description=COMPARE_HELP)
    add_compare_arguments(parser)
    return run_compare(parser.parse_args(argv))
