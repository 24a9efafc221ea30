"""Archive, verify and load result sets.

An archive is a gzip-compressed tar file holding a run's datasets (NetCDF) and tables (CSV), the
resolved configuration (`config.yaml`) and a manifest (`manifest.json`) with the SHA-256 and size of
every other member, the rtgel version, the git commit of the code (and whether its tree was dirty),
and the versions of the numerical software and the platform. Identical results give a byte-identical
archive: members are sorted and carry fixed times, modes and owners, the gzip header has no time and
no file name, and nothing inside records when the archive was made.

Verification recomputes every checksum and checks the manifest against the members, so a modified,
truncated, removed or foreign member is named. A result set (an archive, verified first, or a
results folder) opens as its datasets' names, each read as an xarray Dataset when it is looked up
(one at a time: rtgel.compare compares two result sets pair by pair), or loads as all of them at once.
"""

from __future__ import annotations

import gzip
import hashlib
import io
import json
import math
import platform
import re
import subprocess
import tarfile
import zlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

import numpy as np

from . import __version__
from .datasets import atomic_path, package_versions
from .measurements import MeasurementError, require_regular_file
from .runs import sha256_file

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
#: Largest manifest read: a run's manifest is a few kB; a larger one is no manifest of this format, and
#: reading it whole (JSON needs it whole) would let an archive fill the memory.
MAX_MANIFEST_BYTES = 16 << 20
#: Deepest nesting of JSON arrays and objects in a manifest (the format has 3 levels).
MAX_MANIFEST_DEPTH = 8
#: Largest member `compare` loads as a dataset: each is read into memory whole (NetCDF from memory,
#: CSV by pandas), so this bounds the bytes read per member (what they decode to: MAX_DECODED_BYTES), and
#: `compare` holds one dataset per side at a time (DatasetReader). The workflow's largest dataset is ~1.3 MB.
MAX_DATASET_BYTES = 256 << 20
#: Largest a NetCDF dataset may decode to, from its header, before any value is read: a compressed
#: variable of zeros is a few MB on disk and GBs decoded (a decompression bomb), so MAX_DATASET_BYTES
#: alone does not bound the memory. The same 256 MiB, counted as `compare` holds the values (each at
#: least a float64, its astype(float)); the workflow's largest dataset decodes to a few MB.
MAX_DECODED_BYTES = 256 << 20
#: Longest file name (bytes) most file systems take, less the temporary suffix of an atomic write.
MAX_NAME_BYTES = 255 - 24
#: Time stamp of every member (1 January 2021, the paper's year), so archives do not depend on when
#: the files were written.
MEMBER_MTIME = 1609459200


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
    if len(Path(path).name.encode()) > MAX_NAME_BYTES:
        raise ArchiveError(f"{path}: the archive's file name is {len(Path(path).name.encode())} bytes long, over the "
                           f"{MAX_NAME_BYTES} a file system takes (with the temporary of the atomic write): choose a shorter archive.name")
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
#: The type of each manifest entry (git and files are checked further below).
_MANIFEST_TYPES = {"format": str, "name": str, "rtgel_version": str, "git": dict, "software": dict, "config": str, "files": dict}


def _type_name(value) -> str:
    return {dict: "an object", list: "an array", str: "a string", bool: "a boolean", type(None): "null"}.get(type(value), "a number")


def _check_manifest(manifest, problems: list[str]) -> dict | None:
    """The manifest's files entry when the manifest has the format's shape (every problem named otherwise)."""
    if not isinstance(manifest, dict):
        problems.append(f"{MANIFEST}: not a JSON object")
        return None
    missing = [k for k in _REQUIRED_MANIFEST_KEYS if k not in manifest]
    if missing:
        problems.append(f"{MANIFEST}: missing keys {missing}")
        return None
    wrong = [f"{k!r} is {_type_name(manifest[k])}, expected {_type_name(t())}" for k, t in _MANIFEST_TYPES.items()
             if not isinstance(manifest[k], t)]
    if wrong:
        problems.append(f"{MANIFEST}: wrong shape: " + "; ".join(wrong))
        return None
    if manifest["format"] != ARCHIVE_FORMAT:
        problems.append(f"{MANIFEST}: format {manifest['format']!r}, expected {ARCHIVE_FORMAT!r}")
    software = manifest["software"]
    absent = [k for k in ("python", "platform", "rtgel", *MANIFEST_PACKAGES) if not isinstance(software.get(k), str)]
    if absent:
        problems.append(f"{MANIFEST}: software versions missing (or not strings) for {absent}")
    git = manifest["git"]
    if "commit" not in git or "dirty" not in git:
        problems.append(f"{MANIFEST}: git must record 'commit' and 'dirty'")
    files = manifest["files"]
    if not all(_is_entry(v) for v in files.values()):
        problems.append(f"{MANIFEST}: 'files' must map each member to its sha256 (64 hex digits) and size (an integer >= 0)")
        return None
    if manifest["config"] not in files:
        problems.append(f"{MANIFEST}: the config {manifest['config']} has no checksum")
    return files


def _is_entry(v) -> bool:
    """A manifest file entry: {"sha256": 64 hex digits, "size": integer >= 0} and nothing else."""
    if not (isinstance(v, dict) and set(v) == {"sha256", "size"}):
        return False
    digest, size = v["sha256"], v["size"]
    hex_digest = isinstance(digest, str) and len(digest) == 64 and all(c in "0123456789abcdef" for c in digest)
    return hex_digest and isinstance(size, int) and not isinstance(size, bool) and size >= 0


def _unique_keys(pairs):
    """object_pairs_hook of json.loads: an object naming a key twice is ambiguous (which entry counts?)."""
    keys = [k for k, _ in pairs]
    if len(set(keys)) != len(keys):
        twice = sorted({k for k in keys if keys.count(k) > 1})
        raise ValueError(f"the key {twice[0]!r} appears twice in one object")
    return dict(pairs)


_JSON_STRING = re.compile(rb'"[^"\\]*(?:\\.[^"\\]*)*"')  # unrolled: no backtracking state per character
_NOT_BRACKETS = bytes(c for c in range(256) if c not in b"[]{}")


def _nesting_depth(data: bytes) -> int:
    """The deepest nesting of arrays and objects in JSON text, outside strings (linear: strings removed by a
    regular expression, every byte but the brackets dropped, a cumulative sum of +1 / -1 over the rest)."""
    brackets = np.frombuffer(_JSON_STRING.sub(b"", data).translate(None, _NOT_BRACKETS), dtype=np.uint8)
    steps = np.where((brackets == ord("[")) | (brackets == ord("{")), 1, -1).astype(np.int32)
    return int(np.cumsum(steps).max(initial=0))


def parse_manifest(data: bytes, problems: list[str]):
    """The manifest's JSON (None with the problem named): bounded depth, no repeated key, valid UTF-8 JSON."""
    depth = _nesting_depth(data)
    if depth > MAX_MANIFEST_DEPTH:
        problems.append(f"{MANIFEST}: nested {depth} levels deep, more than the {MAX_MANIFEST_DEPTH} a manifest can have")
        return None
    try:
        return json.loads(data, object_pairs_hook=_unique_keys)
    except (ValueError, RecursionError) as exc:
        problems.append(f"{MANIFEST}: not valid JSON ({exc})")
        return None


def _safe_member_name(name: str) -> bool:
    p = PurePosixPath(name)
    return not p.is_absolute() and ".." not in p.parts and name == p.as_posix()


def _read_members(path, result: Verification) -> tuple[dict[str, tuple[str, int]], bytes | None]:
    """SHA-256 and size of every regular member with a safe name, and the manifest's bytes.

    Every member's name goes to `result.members`; one that is no regular file, has an unsafe name or
    appears twice goes to `result.problems`, and so does anything after the tar's end-of-archive blocks
    (a member hidden there is invisible to tar). Members are read in blocks: memory stays bounded.
    """
    problems = result.problems
    digests: dict[str, tuple[str, int]] = {}
    manifest_blocks = None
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
            if name == MANIFEST:
                if member.size > MAX_MANIFEST_BYTES:
                    problems.append(f"{MANIFEST}: {member.size} bytes, more than the {MAX_MANIFEST_BYTES} a manifest can have")
                    continue
                manifest_blocks = []
            f = tar.extractfile(member)
            h, size = hashlib.sha256(), 0
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)
                size += len(block)
                if name == MANIFEST:
                    manifest_blocks.append(block)  # joined once below: linear in the manifest's size
            digests[name] = (h.hexdigest(), size)
        _check_tar_end(tar, problems)
    return digests, None if manifest_blocks is None else b"".join(manifest_blocks)


def _check_tar_end(tar: tarfile.TarFile, problems: list[str]) -> None:
    """After the last member tar has only zero blocks (end-of-archive and record padding): anything else
    there (a member appended after the end, stray bytes) is data `verify` could not check."""
    stream = tar.fileobj
    stream.seek(tar.offset)
    at = tar.offset
    for block in iter(lambda: stream.read(1 << 20), b""):
        if block.count(0) != len(block):
            first = next(i for i, b in enumerate(block) if b)
            problems.append(f"data after the tar's end-of-archive blocks (at byte {at + first} of the tar): "
                            "a member or bytes hidden from tar")
            return
        at += len(block)


def _check_gzip_stream(path, problems: list[str]) -> None:
    """The file is one gzip stream and nothing else: bytes or a second gzip stream after the first
    (which gzip readers silently join or skip) are named. Decompressed in bounded blocks, then dropped."""
    d = zlib.decompressobj(wbits=16 + zlib.MAX_WBITS)
    offset = 0
    with open(path, "rb") as raw:
        for chunk in iter(lambda: raw.read(1 << 20), b""):
            if d.eof:
                trailing = chunk
            else:
                data = chunk
                while data and not d.eof:
                    d.decompress(data, 1 << 20)  # at most 1 MiB out per call; the rest waits in unconsumed_tail
                    data = d.unconsumed_tail
                trailing = d.unused_data if d.eof else b""
            if trailing:
                problems.append(f"bytes after the end of the gzip stream (from byte {offset + len(chunk) - len(trailing)} "
                                "of the file): data `verify` could not check")
                return
            offset += len(chunk)


def _check_members(files: dict, digests: dict[str, tuple[str, int]], problems: list[str]) -> None:
    """Every member against its manifest entry: missing, truncated, modified or foreign."""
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


def verify_archive(path) -> Verification:
    """Check an archive: its manifest, and every member's size and SHA-256 against it.

    Every problem names the member it concerns: a modified (checksum), truncated (size), missing
    or foreign (not in the manifest) member; an unreadable archive names the archive.
    """
    path = Path(path)
    result = Verification(path)
    problems = result.problems
    try:
        require_regular_file(path, "archive")
    except MeasurementError as exc:
        problems.append(str(exc) if "not found" not in str(exc) else f"{path}: no such file")
        return result
    try:
        _check_gzip_stream(path, problems)
        if problems:
            return result
        digests, manifest_data = _read_members(path, result)
    except (tarfile.TarError, OSError, EOFError, gzip.BadGzipFile, ValueError, zlib.error) as exc:
        problems.append(f"{path}: not a readable .tar.gz archive (corrupt or truncated): {exc}")
        return result

    if manifest_data is None:
        if MANIFEST not in result.members:
            problems.append(f"{MANIFEST}: missing from the archive")
        return result
    manifest = parse_manifest(manifest_data, problems)
    if manifest is None:
        return result
    files = _check_manifest(manifest, problems)
    if files is None:
        return result
    result.manifest = manifest
    _check_members(files, digests, problems)
    return result


# --------------------------------------------------------------------------------------------------
# loading result sets


@dataclass
class ResultSet:
    """The datasets of one run, keyed by their path relative to results/, e.g. 'shapes/shapes.nc'.

    `datasets` maps each key to its xarray Dataset: a dict of loaded datasets (load_result_set), or the
    DatasetReader of open_result_set, which reads a dataset from its file or archive member at each
    lookup and keeps none. A ResultSet is a context manager: leaving it closes an open archive.
    """

    label: str
    datasets: Mapping  # key -> xarray.Dataset
    manifest: dict | None = None

    def close(self) -> None:
        if isinstance(self.datasets, DatasetReader):
            self.datasets.close()

    def __enter__(self) -> "ResultSet":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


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

    from .datasets import stored_integers

    nc = netCDF4.Dataset(name, mode="r", memory=data)
    try:
        _check_decoded_size(nc)
    except ArchiveError:
        nc.close()
        raise
    # as rtgel.datasets.read_dataset reads it: the stored values (an integer sentinel is a value, and its
    # declaration as _FillValue is metadata), the variables a `coordinates` attribute names as variables
    with xr.open_dataset(xr.backends.NetCDF4DataStore(nc), decode_coords=False) as ds:
        return stored_integers(ds.load())


def _decoded_bytes(variable) -> int:
    """The bytes a NetCDF variable's values take once read and compared, from its header alone: its
    shape times its item size, at least 8: compare holds numbers as float64, and a text value as a
    pointer (its characters lie in HDF5's heap, which no filter compresses: within MAX_DATASET_BYTES)."""
    return math.prod(variable.shape) * max(getattr(variable.dtype, "itemsize", 0), 8)


def _check_decoded_size(nc) -> None:
    """ArchiveError naming the largest variable when the variables xarray reads (the root group's)
    decode to more than MAX_DECODED_BYTES together: checked before a value is decompressed."""
    sizes = {name: _decoded_bytes(v) for name, v in nc.variables.items()}
    total = sum(sizes.values())
    if total > MAX_DECODED_BYTES:
        largest = max(sizes, key=sizes.get)
        raise ArchiveError(f"variable {largest!r} {nc.variables[largest].shape} decodes to {sizes[largest]} bytes, the dataset "
                           f"to {total} in all: more than the {MAX_DECODED_BYTES} a dataset is decoded into "
                           "(rtgel.archive.MAX_DECODED_BYTES)")


def _load(name: str, data: bytes):
    return _nc_dataset(data, name) if name.endswith(".nc") else _csv_dataset(data)


def _check_dataset_size(where, size: int) -> None:
    """ArchiveError naming `where` for a dataset over MAX_DATASET_BYTES (each is loaded whole into memory)."""
    if size > MAX_DATASET_BYTES:
        raise ArchiveError(f"{where}: {size} bytes, more than the {MAX_DATASET_BYTES} a dataset is loaded with "
                           "(rtgel.archive.MAX_DATASET_BYTES): no dataset of this workflow is that large")


class DatasetReader(Mapping):
    """The datasets of a results folder or an archive by key, in the order of the folder's listing or
    the archive's members, each read from its source when it is looked up and kept by no one but the
    caller: memory holds the datasets the caller holds, and `compare` holds one per side.

    A lookup checks the dataset's size (its file's, or its member's header) against MAX_DATASET_BYTES,
    reads its bytes, checks what a NetCDF decodes to (its header) against MAX_DECODED_BYTES, decodes them
    and drops them; every error names the file or member (ArchiveError).
    """

    def __init__(self, keys):
        self._keys = list(keys)
        self._known = set(self._keys)

    def __iter__(self):
        return iter(self._keys)

    def __len__(self) -> int:
        return len(self._keys)

    def __contains__(self, key) -> bool:
        return key in self._known

    def __getitem__(self, key):
        if key not in self._known:
            raise KeyError(key)
        self._check_size(key)
        try:
            # the bytes live until _load returns: the decoded Dataset holds its own arrays
            return _load(key, self._bytes(key))
        except Exception as exc:  # noqa: BLE001 - name the file, whatever the reader says
            raise ArchiveError(f"{self._unreadable(key)}: {exc}") from exc

    def check_readable(self) -> None:
        """Read every dataset in order, one at a time, and drop it: the first that cannot be read raises."""
        for key in self._keys:
            self[key]

    def close(self) -> None:
        """Release what reading holds open (an archive's stream); nothing for a folder."""

    def _check_size(self, key) -> None:
        raise NotImplementedError

    def _bytes(self, key) -> bytes:
        raise NotImplementedError

    def _unreadable(self, key) -> str:
        raise NotImplementedError


class _FolderDatasets(DatasetReader):
    """The datasets of a results folder: `files` maps each key to its path."""

    def __init__(self, files: dict[str, Path]):
        super().__init__(files)
        self._files = files

    def _check_size(self, key) -> None:
        _check_dataset_size(self._files[key], self._files[key].stat().st_size)

    def _bytes(self, key) -> bytes:
        return self._files[key].read_bytes()

    def _unreadable(self, key) -> str:
        return f"{self._files[key]}: cannot be read as a dataset"


class _ArchiveDatasets(DatasetReader):
    """The dataset members of a verified archive (`names`: results/<key>, in the archive's order).

    The archive stays open between lookups and is read forward, member by member: looking the
    datasets up in the archive's order (which is sorted, as write_archive writes it) decompresses it
    once. A member behind the current position is found again through its recorded header (the gzip
    stream is read again from its start).
    """

    def __init__(self, path: Path, names: list[str]):
        prefix = RESULTS_PREFIX + "/"
        super().__init__(name[len(prefix) :] for name in names)
        self._path = path
        self._names = {name[len(prefix) :]: name for name in names}
        self._tar: tarfile.TarFile | None = None
        self._headers: dict[str, tarfile.TarInfo] = {}  # the members passed so far, by name

    def _member(self, name: str) -> tarfile.TarInfo:
        if self._tar is None:
            self._tar = tarfile.open(self._path, mode="r:gz")
        while name not in self._headers:
            member = self._tar.next()
            if member is None:
                raise ArchiveError(f"{self._path}: member {name} is no longer in the archive (changed since it was verified)")
            self._headers[member.name] = member
        return self._headers[name]

    def _check_size(self, key) -> None:
        name = self._names[key]
        _check_dataset_size(f"{self._path}: member {name}", self._member(name).size)

    def _bytes(self, key) -> bytes:
        return self._tar.extractfile(self._member(self._names[key])).read()

    def _unreadable(self, key) -> str:
        return f"{self._path}: member {self._names[key]} cannot be read as a dataset"

    def close(self) -> None:
        if self._tar is not None:
            self._tar.close()
            self._tar = None
            self._headers = {}


def _results_root(source: Path) -> Path:
    """The folder whose datasets a results folder `source` holds: its results/ if it has one, else itself."""
    return source / RESULTS_PREFIX if (source / RESULTS_PREFIX).is_dir() else source


def _folder_files(source: Path) -> dict[str, Path]:
    """The datasets of a results folder by key (path relative to _results_root), in sorted order."""
    root = _results_root(source)
    files = {}
    for p in sorted(root.rglob("*")):
        rel = p.relative_to(root).as_posix()
        if p.is_file() and is_dataset_path(rel):
            files[rel] = p
    return files


def read_paths(source) -> list[Path]:
    """The files reading the result set `source` opens: the archive, or the folder and each of its
    datasets (one may be a link to a file elsewhere), so that an output can be kept off all of them."""
    source = Path(source)
    return [source, *_folder_files(source).values()] if source.is_dir() else [source]


def open_result_set(source) -> ResultSet:
    """An archive (verified first) or a results folder (or a folder holding results/) as a ResultSet whose
    datasets are read one at a time, at each lookup (DatasetReader); close it (or use it in `with`)."""
    source = Path(source)
    if source.is_dir():
        files = _folder_files(source)
        if not files:
            raise ArchiveError(f"{source}: no datasets (*.nc, *.csv) found under {_results_root(source)}")
        return ResultSet(str(source), _FolderDatasets(files))
    if not source.exists():
        raise ArchiveError(f"{source}: no such archive or folder")
    try:
        require_regular_file(source, "archive or results folder")
    except MeasurementError as exc:
        raise ArchiveError(str(exc)) from None
    check = verify_archive(source)
    if not check.ok:
        raise ArchiveError(check.summary())
    prefix = RESULTS_PREFIX + "/"
    names = [name for name in check.members if name.startswith(prefix) and is_dataset_path(name[len(prefix) :])]
    if not names:
        raise ArchiveError(f"{source}: no datasets (*.nc, *.csv) under {prefix} in the archive")
    return ResultSet(str(source), _ArchiveDatasets(source, names), check.manifest)


def load_result_set(source) -> ResultSet:
    """The datasets of an archive (verified first) or of a results folder, all read into memory (a dict,
    in the folder's or archive's order); open_result_set reads them one at a time instead."""
    with open_result_set(source) as opened:
        return ResultSet(opened.label, {key: opened.datasets[key] for key in opened.datasets}, opened.manifest)
