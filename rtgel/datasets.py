"""Datasets: NetCDF writing and reading with units, long names and provenance.

Conventions (docs/design.md#conventions): the files follow CF-1.8 (they pass `compliance-checker
--test=cf:1.8` without high or medium findings, tests/test_cf.py). `units` (UDUNITS strings; "1" for
dimensionless numbers, whose scale such as the capillary length l_c a `comment` names) and `long_name`
on every variable and coordinate; the builder gives a global `title`; the writer adds `history`
(the rule and the command that remakes the file), `source`, `references` (the paper), the generating
rule, a hash of the parameters it was given and the versions of the packages involved. No timestamps
anywhere, so identical inputs give identical files. Integers are stored as the 32-bit (or smaller)
types CF-1.8 allows, integer attributes as int32, coordinates without `_FillValue`, and text as
character arrays (dimension `<name>_strlen`, UTF-8), so that every file converts to the classic
model (`nccopy -k classic`) and the NCAS checker (`cfchecks`, which takes no variable-length strings)
reads it. An integer array padded or marked with a sentinel declares it as `_FillValue` (other
clients mask it); `read_dataset` gives the stored integers back, sentinel included, so that rtgel's
own readers keep integer arrays. A NaN that stands for "no result" says why: through
`ancillary_variables` (a status flag with `flag_meanings`) or in words in the attribute
`missing_reason` (MISSING_REASON). Files are written atomically: to a temporary
name in the same folder, then renamed, so an interrupted job never leaves a file that looks complete;
the temporary is removed on any error, and created with the permissions the umask gives.
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
import re
import secrets
from importlib import metadata
from pathlib import Path

import numpy as np

from . import __version__

# xarray (with pandas) is imported where a dataset is read: the Snakefile imports this module at
# start-up for its file names and atomic writes only, which must stay quick (docs/design.md#start-up).

#: Packages whose versions go into every dataset's attributes.
PROVENANCE_PACKAGES = ("numpy", "scipy", "xarray", "netCDF4", "ngsolve", "pandas", "matplotlib", "snakemake")


def package_versions(packages=PROVENANCE_PACKAGES) -> dict[str, str]:
    """Installed versions of the given distributions ('not installed' where absent)."""
    versions = {"python": platform.python_version(), "rtgel": __version__}
    for name in packages:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def _jsonable(value):
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in sorted(value.items(), key=lambda kv: str(kv[0]))}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value


def params_hash(params) -> str:
    """SHA-256 (first 16 hex digits) of a parameter mapping, independent of key order."""
    text = json.dumps(_jsonable(params), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


#: The paper the workflow reproduces, the `references` of every dataset.
REFERENCES = (
    "Jambon-Puillet, Royer Piechaud & Brun, Elastic amplification of the Rayleigh-Taylor instability "
    "in solidifying melts, PNAS 118(10), e2020701118 (2021), doi:10.1073/pnas.2020701118"
)

#: The CF version the files declare and pass.
CONVENTIONS = "CF-1.8"


def provenance_attrs(rule: str, params=None, path=None, source=None) -> dict[str, str]:
    """Global attributes recording what made a dataset: the rule, its parameters and the software.

    `history` names the rule and the command that remakes the file at `path` (no timestamp, so reruns
    stay byte-identical); `source` is rtgel followed by what computed the numbers, if given.
    """
    target = f"snakemake {path}" if path is not None else "snakemake"
    rtgel = f"rtgel {__version__}"
    if source and source.startswith(rtgel):  # the source of a dataset read back and written again
        source = source[len(rtgel) :].lstrip(": ")
    attrs = {
        "history": f"{rtgel}, Snakemake rule {rule}: `{target}`",
        "source": rtgel + (f": {source}" if source else ""),
        "references": REFERENCES,
        "generating_rule": rule,
        "rtgel_version": __version__,
        "software_versions": json.dumps(package_versions(), sort_keys=True),
        "Conventions": CONVENTIONS,
    }
    if params is not None:
        attrs["parameters"] = json.dumps(_jsonable(params), sort_keys=True)
        attrs["parameters_sha256"] = params_hash(params)
    return attrs


def check_metadata(ds: xr.Dataset) -> None:
    """Raise ValueError if a variable or coordinate lacks `units` or `long_name`, or the dataset a `title`."""
    missing = [
        f"{name}: {attr}"
        for name in list(ds.data_vars) + list(ds.coords)
        for attr in ("units", "long_name")
        if attr not in ds[name].attrs
    ]
    if not str(ds.attrs.get("title", "")).strip():
        missing.append("global attribute title")
    if missing:
        raise ValueError("dataset variables without CF metadata: " + ", ".join(missing))


#: Suffix of the temporary a file is written under before its rename: `.<name>.<random>.part`,
#: hidden beside the file so that no glob, archive or rule takes it for a result (rtgel.runs
#: removes those a killed run left behind).
TEMPORARY_SUFFIX = ".part"


#: An atomic write's temporary: `.<name>.<8 random characters>.part` (the characters of mkstemp's
#: names too, which earlier versions used).
_TEMPORARY_NAME = re.compile(r"\..+\.[A-Za-z0-9_]{8}" + re.escape(TEMPORARY_SUFFIX))


def is_temporary(path) -> bool:
    """True for the name of an atomic write's temporary (`.<name>.<random>.part`)."""
    return _TEMPORARY_NAME.fullmatch(Path(path).name) is not None


def atomic_path(path):
    """A context manager yielding a temporary path beside `path`, renamed onto it on success."""
    return _AtomicPaths([Path(path)], single=True)


def atomic_paths(*paths):
    """A context manager yielding one temporary path per file of `paths`; on success all are renamed
    onto their files, one after the other, only once every one was written (so a job with several
    outputs, a figure's PDF, PNG and table, commits them together)."""
    return _AtomicPaths([Path(p) for p in paths], single=False)


def _create_temporary(path: Path) -> Path:
    """An empty temporary beside `path` with the permissions the umask gives a new file (as open()
    does; mkstemp's 0600 would hide results from the group on a shared machine)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    while True:
        tmp = path.with_name(f".{path.name}.{secrets.token_hex(4)}{TEMPORARY_SUFFIX}")
        try:
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
            return tmp
        except FileExistsError:  # another write of the same file chose the same name: draw again
            continue


class _AtomicPaths:
    """Temporaries that become `paths` on success and are removed on any error or interruption
    (KeyboardInterrupt included); a killed process leaves them for rtgel.runs to remove."""

    def __init__(self, paths: list[Path], single: bool):
        self.paths, self.single, self.temporaries = paths, single, []

    def __enter__(self):
        try:
            for path in self.paths:
                self.temporaries.append(_create_temporary(path))
        except BaseException:
            self._remove()
            raise
        return self.temporaries[0] if self.single else tuple(self.temporaries)

    def __exit__(self, exc_type, exc, tb):
        if exc_type is not None:
            self._remove()
            return False
        try:
            for tmp, path in zip(self.temporaries, self.paths):
                os.replace(tmp, path)
        except BaseException:
            self._remove()
            raise
        return False

    def _remove(self) -> None:
        for tmp in self.temporaries:
            tmp.unlink(missing_ok=True)


#: Integer types CF-1.8 allows (section 2.2: byte, short, int); other integers are stored as int32.
CF_INTEGERS = (np.dtype(np.int8), np.dtype(np.int16), np.dtype(np.int32))
CF_INTEGER = np.dtype(np.int32)

#: The attribute that says in words why a variable holds NaN where it has no result.
MISSING_REASON = "missing_reason"

#: Attributes whose values CF requires in the type of their variable (flag values, fill, ranges).
TYPED_ATTRS = ("flag_values", "flag_masks", "valid_min", "valid_max", "valid_range", "missing_value", "_FillValue")


def _int32(value):
    """An integer attribute as int32 (CF-1.8 has no 64-bit type; xarray writes Python ints as int64); one
    beyond int32 as a double where that holds it exactly (below 2^53), else as its decimal text."""
    info = np.iinfo(CF_INTEGER)
    arr = np.asarray(value)
    if arr.size and (arr.min() < info.min or arr.max() > info.max):
        if np.all(np.abs(arr.astype(object)) < 2**53):
            return arr.astype(np.float64) if arr.ndim else np.float64(arr)
        return " ".join(str(int(v)) for v in arr.ravel())
    return arr.astype(CF_INTEGER) if arr.ndim else CF_INTEGER.type(arr)


def _cf_attrs(attrs: dict, dtype=None) -> dict:
    """Attributes as CF-1.8 types: integers as int32 (booleans as int8), and the typed attributes of a
    variable (TYPED_ATTRS) in the variable's own stored type."""
    out = {}
    for key, value in attrs.items():
        arr = np.asarray(value) if isinstance(value, (int, np.integer, np.ndarray, list, tuple)) else None
        if dtype is not None and key in TYPED_ATTRS and arr is not None:
            value = arr.astype(dtype) if arr.ndim else dtype.type(arr)
        elif isinstance(value, (bool, np.bool_)):
            value = np.int8(value)
        elif arr is not None and arr.dtype.kind in "iu":
            value = _int32(arr)
        out[key] = value
    return out


def _stored_dtype(var) -> np.dtype:
    """The type a variable is stored as: an integer wider than CF allows becomes int32."""
    if np.issubdtype(var.dtype, np.integer) and var.dtype not in CF_INTEGERS:
        return CF_INTEGER
    return var.dtype


def cf_encoding(ds: xr.Dataset) -> dict[str, dict]:
    """NetCDF encoding that keeps the values and meets CF-1.8: 64-bit and unsigned integers stored as
    int32 (ValueError if a value does not fit), text as UTF-8 character arrays along `<name>_strlen`,
    no `_FillValue` on coordinate variables (CF 2.5.1)."""
    encoding = {}
    info = np.iinfo(CF_INTEGER)
    for name, var in ds.variables.items():
        enc = {}
        if _stored_dtype(var) != var.dtype:
            if var.size and (var.values.min() < info.min or var.values.max() > info.max):
                raise ValueError(f"{name}: integer values beyond int32, which CF-1.8 does not allow wider")
            enc["dtype"] = CF_INTEGER
        if var.dtype.kind in "OUS":
            enc["dtype"], enc["char_dim_name"] = "S1", f"{name}_strlen"
        if name in ds.dims:
            enc["_FillValue"] = None
        if enc:
            encoding[name] = enc
    return encoding


def cf_typed(ds: xr.Dataset) -> xr.Dataset:
    """A copy of `ds` whose global and variable attributes have CF-1.8 types (see _cf_attrs)."""
    ds = ds.copy()
    ds.attrs = _cf_attrs(ds.attrs)
    for var in ds.variables.values():
        var.attrs = _cf_attrs(var.attrs, _stored_dtype(var))
    return ds


def write_dataset(ds: xr.Dataset, path, rule: str, params=None) -> None:
    """Write `ds` to NetCDF atomically, after checking its metadata and adding provenance.

    The builder's `source` attribute (what computed the numbers, e.g. the FEM) follows "rtgel <version>: ".
    """
    check_metadata(ds)
    ds = cf_typed(ds)
    ds.attrs.update(provenance_attrs(rule, params, path, ds.attrs.get("source")))
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=cf_encoding(ds))


def stored_integers(ds: xr.Dataset) -> xr.Dataset:
    """Integer variables that xarray masked to float through their `_FillValue`, back as the stored
    integers (sentinel included) with `_FillValue` among their attributes, where a builder puts it, so
    that a dataset made from them declares it again."""
    for name, var in list(ds.variables.items()):
        dtype, fill = var.encoding.get("dtype"), var.encoding.get("_FillValue")
        if dtype is not None and np.issubdtype(dtype, np.integer) and fill is not None and var.dtype.kind == "f":
            restored = var.fillna(fill).astype(dtype)
            restored.attrs = {**var.attrs, "_FillValue": fill}
            restored.encoding = {k: v for k, v in var.encoding.items() if k != "_FillValue"}
            ds[name] = restored
    return ds


def read_dataset(path) -> xr.Dataset:
    """Open a NetCDF dataset fully into memory (so the file is closed again at once).

    Integer arrays come back as stored, their fill value included (stored_integers), and a variable's
    `coordinates` attribute stays an attribute (the variables it names stay data variables).
    """
    import xarray as xr

    with xr.open_dataset(path, engine="netcdf4", decode_coords=False) as ds:
        return stored_integers(ds.load())
