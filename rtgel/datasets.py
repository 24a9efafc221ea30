"""Datasets: NetCDF writing and reading with units, long names and provenance.

Conventions (docs/design.md#conventions): CF-style `units` and `long_name` on every variable and coordinate; global
attributes name the generating rule, a hash of the parameters it was given and the versions of the
packages involved; no timestamps anywhere, so identical inputs give identical files. Files are
written atomically: to a temporary name in the same folder, then renamed, so an interrupted job
never leaves a file that looks complete.
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
import tempfile
from importlib import metadata
from pathlib import Path

import numpy as np
import xarray as xr

from . import __version__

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


def provenance_attrs(rule: str, params=None) -> dict[str, str]:
    """Global attributes recording what made a dataset: the rule, its parameters and the software."""
    attrs = {
        "generating_rule": rule,
        "rtgel_version": __version__,
        "software_versions": json.dumps(package_versions(), sort_keys=True),
        "Conventions": "CF-1.8",
    }
    if params is not None:
        attrs["parameters"] = json.dumps(_jsonable(params), sort_keys=True)
        attrs["parameters_sha256"] = params_hash(params)
    return attrs


def check_metadata(ds: xr.Dataset) -> None:
    """Raise ValueError if a variable or coordinate lacks `units` or `long_name`."""
    missing = [
        f"{name}: {attr}"
        for name in list(ds.data_vars) + list(ds.coords)
        for attr in ("units", "long_name")
        if attr not in ds[name].attrs
    ]
    if missing:
        raise ValueError("dataset variables without CF metadata: " + ", ".join(missing))


def atomic_path(path):
    """A context manager yielding a temporary path beside `path`, renamed onto it on success."""
    return _AtomicPath(Path(path))


class _AtomicPath:
    def __init__(self, path: Path):
        self.path = path

    def __enter__(self) -> Path:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{self.path.name}.", suffix=".part", dir=self.path.parent)
        os.close(fd)
        self.tmp = Path(tmp)
        return self.tmp

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None:
            os.replace(self.tmp, self.path)
        else:
            self.tmp.unlink(missing_ok=True)
        return False


def write_dataset(ds: xr.Dataset, path, rule: str, params=None) -> None:
    """Write `ds` to NetCDF atomically, after checking its metadata and adding provenance."""
    check_metadata(ds)
    ds = ds.copy()
    ds.attrs.update(provenance_attrs(rule, params))
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4")


def read_dataset(path) -> xr.Dataset:
    """Open a NetCDF dataset fully into memory (so the file is closed again at once)."""
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()
