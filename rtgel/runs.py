"""A workflow run's claim on its working folder, the removal of what a killed run left behind, and
what keeps results no older than their data (checksums of data files, damaged files of the workflow
found, removed and remade by the run), and what a run stopped by a signal says about its jobs.

An interrupted job leaves nothing that looks finished: its files are written under temporary names
(rtgel.datasets.atomic_path) and Snakemake reruns a job whose outputs it had marked incomplete
(`rerun-incomplete` in profiles/default and profiles/slurm). A run killed outright (SIGKILL, a
lost machine) leaves two more things: its locks in .snakemake/locks, with which every later run
stops ("Directory cannot be locked"), and the hidden temporaries of the writes it was making
(`.<name>.<random>.part`). Both may be removed only if the run that made them is gone, i.e. if no
other run of the workflow is alive in the folder. Every run therefore holds a shared lock (flock)
on RUN_LOCK for its whole life; the run that can take it exclusively when it starts is alone,
removes the leftovers, and then holds a shared lock like the others. The operating system drops
the lock of a process however it ends, so a killed run never blocks the next one. Where the file
system cannot lock (flock fails), nothing is removed and Snakemake's own message applies.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
import re
from pathlib import Path

from .datasets import atomic_path, is_temporary

#: The file whose shared lock every running workflow in the folder holds.
RUN_LOCK = Path(".snakemake") / "rtgel-run.lock"
#: Snakemake's own locks: one pair of files per running workflow.
SNAKEMAKE_LOCKS = Path(".snakemake") / "locks"

#: The open lock file of this process's claim (kept open: closing it would drop the lock).
_claim = None


def claim_workdir(results="results", workdir=".") -> list[Path]:
    """Hold this run's claim on `workdir` for the life of the process; if no other run holds one,
    first remove the Snakemake locks and the temporaries under `results` a killed run left.

    Returns the paths removed (relative to `workdir`). Call once, from the Snakefile of the main
    Snakemake process (not from the jobs a cluster runs, which belong to the main process's run).
    """
    global _claim
    workdir = Path(workdir)
    if _claim is not None:
        return []
    try:
        (workdir / RUN_LOCK).parent.mkdir(parents=True, exist_ok=True)
        lock = open(workdir / RUN_LOCK, "a")
    except OSError:
        return []
    removed = []
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:  # another run is alive: its locks and temporaries are in use
        pass
    except OSError:  # a file system without locks: whether a run is alive cannot be known
        lock.close()
        return []
    else:
        removed = _remove_leftovers(workdir, Path(results))
    fcntl.flock(lock, fcntl.LOCK_SH)  # waits for a run that holds it exclusively while cleaning
    _claim = lock
    return removed


def _remove_leftovers(workdir: Path, results: Path) -> list[Path]:
    """Snakemake's locks and rtgel's temporaries under `results`, left by runs that are gone."""
    removed = []
    locks = workdir / SNAKEMAKE_LOCKS
    stale = sorted(locks.iterdir()) if locks.is_dir() else []
    for root, _, files in os.walk(workdir / results):
        stale += sorted(Path(root) / name for name in files if is_temporary(name))
    for path in stale:
        path.unlink(missing_ok=True)
        removed.append(path.relative_to(workdir))
    return removed


# --------------------------------------------------------------------------------------------------
# results never older than their data


def file_checksums(paths) -> dict[str, str]:
    """{path: sha256 of its content} of data files, each checked to be a regular file first
    (rtgel.measurements.require_regular_file: no FIFO or device is opened). Given to a job as a
    params entry, so that Snakemake reruns the job when a file's content changes, whatever its
    modification time (rerun-triggers: params; docs/design.md#freshness)."""
    from .measurements import MAX_FILE_BYTES, require_regular_file

    sums = {}
    for path in paths:
        require_regular_file(path, "data file", MAX_FILE_BYTES)
        sums[str(path)] = sha256_file(path)
    return sums


def sha256_file(path, chunk=1 << 20) -> str:
    """The SHA-256 of a file's content, read in chunks (the data files' checksums, the archive's manifest)."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(chunk), b""):
            h.update(block)
    return h.hexdigest()


#: The signature that opens an HDF5 file (the NetCDF-4 files of rtgel.datasets).
HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"


def dataset_damage(path) -> str | None:
    """Why the NetCDF file `path` is damaged, or None: not HDF5 at all, or shorter than the end of
    file its superblock records (a truncated copy). Reads the first 48 bytes only. A file in the
    classic NetCDF format (CDF...) is not checked."""
    path = Path(path)
    with open(path, "rb") as f:
        head = f.read(48)
    if head.startswith(b"CDF"):
        return None
    if not head.startswith(HDF5_SIGNATURE) or len(head) < 16:
        return "not a NetCDF-4 (HDF5) file"
    version = head[8]
    # superblock v0/v1: sizes at bytes 13-14, end-of-file address after base and free-space addresses
    # from byte 24 (v1: 28); v2/v3: size of offsets at byte 9, end-of-file address after base and
    # superblock-extension addresses from byte 12 (HDF5 file format specification, section II.A)
    size_of_offsets = head[9] if version >= 2 else head[13]
    start = {0: 24, 1: 28}.get(version, 12)
    field = head[start + 2 * size_of_offsets : start + 3 * size_of_offsets]
    if size_of_offsets not in (4, 8) or len(field) < size_of_offsets:
        return "not a NetCDF-4 (HDF5) file"
    end = int.from_bytes(field, "little")
    size = path.stat().st_size
    return f"truncated: {size} of its {end} bytes" if size < end else None


#: How much of a table's head and tail table_damage reads (a row is far shorter).
TABLE_PROBE_BYTES = 1 << 16
#: A tar file is a whole number of these blocks (POSIX.1), which its gzip trailer's size shows.
TAR_BLOCK = 512


def table_damage(path) -> str | None:
    """Why the CSV table `path` is damaged, or None: empty, cut inside a row (every table the workflow
    writes ends with a newline, pandas' to_csv), or its last row has another number of fields than
    its header. Reads its first and last TABLE_PROBE_BYTES only, so a cut that falls exactly at the
    end of a row goes unseen."""
    path = Path(path)
    size = path.stat().st_size
    if size == 0:
        return "empty"
    with open(path, "rb") as f:
        head = f.read(TABLE_PROBE_BYTES)
        f.seek(max(0, size - TABLE_PROBE_BYTES))
        tail = f.read()
    if not tail.endswith(b"\n"):
        return "truncated: its last row has no end of line"
    header, last = head.split(b"\n", 1)[0], tail[:-1].rsplit(b"\n", 1)[-1]
    if b'"' in header + last:  # a quoted field may hold commas or line breaks: no count from one line
        return None
    fields, wanted = last.count(b",") + 1, header.count(b",") + 1
    return f"truncated: its last row has {fields} of its {wanted} fields" if fields != wanted else None


def archive_damage(path) -> str | None:
    """Why the gzip-compressed tar archive `path` is damaged, or None: not gzip, or its last four bytes
    (the gzip trailer's uncompressed size, RFC 1952) are no whole number of tar blocks, as in a
    truncated copy, which ends inside the compressed data. Reads 2 bytes and 4: a truncated copy
    passes by chance once in TAR_BLOCK."""
    path = Path(path)
    with open(path, "rb") as f:
        if f.read(2) != b"\x1f\x8b":
            return "not a gzip file"
        f.seek(0, os.SEEK_END)
        if f.tell() < 18:  # a gzip header and trailer alone take 18 bytes
            return "truncated: shorter than a gzip stream"
        f.seek(-4, os.SEEK_END)
        size = int.from_bytes(f.read(4), "little")
    return f"truncated: its gzip trailer gives {size} bytes, no whole number of tar blocks" if size % TAR_BLOCK else None


#: The damage check of each kind of file under results/ that a later rule reads back.
DAMAGE_CHECKS = {".nc": dataset_damage, ".csv": table_damage, ".tar.gz": archive_damage}


def file_damage(path) -> str | None:
    """Why the intermediate `path` is damaged (the check of its kind in DAMAGE_CHECKS), or None; None
    for a kind no rule reads back (figures, logs)."""
    name = Path(path).name
    check = next((c for suffix, c in DAMAGE_CHECKS.items() if name.endswith(suffix)), None)
    return check(path) if check is not None else None


#: The size each job wrote of each of its outputs (record_sizes), one small file per output: a copy
#: cut short where its format cannot tell (a table cut at a line end) is found against it.
SIZE_RECORDS = Path(".snakemake") / "rtgel-sizes"


def _size_record(path, workdir=".") -> Path:
    relative = Path(f"{path}.size")
    if relative.is_absolute():  # an output outside the working folder: its record still inside it
        relative = relative.relative_to(relative.anchor)
    return Path(workdir) / SIZE_RECORDS / relative


def record_sizes(outputs, workdir=".") -> None:
    """Record the size of each of a finished job's `outputs` (paths relative to `workdir`), each written
    atomically (rtgel.datasets.atomic_path), so that a record is whole or absent (size_damage reads them)."""
    for path in map(str, outputs):
        full = Path(workdir) / path
        if full.is_file():
            with atomic_path(_size_record(path, workdir)) as tmp:
                Path(tmp).write_text(f"{full.stat().st_size}\n")


def size_damage(path, workdir=".") -> str | None:
    """Why the output `path` is damaged by its size: it differs from the size its job wrote
    (record_sizes), or None (the same size, or no record: a file of a run before the records)."""
    try:
        written = int(_size_record(path, workdir).read_text())
    except (OSError, ValueError):
        return None
    size = (Path(workdir) / path).stat().st_size
    if size != written:
        return f"{'truncated' if size < written else 'grown'}: {size} of the {written} bytes its job wrote"
    return None


def damaged_files(products, workdir=".") -> list[tuple[str, str]]:
    """(path, reason) of each damaged file among `products`, the files the workflow makes (paths
    relative to `workdir`), sorted by path; one that does not exist or is no regular file is not judged.
    Only the workflow's own files are judged: a file of the user's under results/ is left alone. The
    check of its kind comes first (file_damage), then its size against the one its job wrote
    (size_damage), which finds what the format cannot: a table cut at a line end."""
    damaged = []
    for path in sorted(set(map(str, products))):
        full = Path(workdir) / path
        if full.is_file():
            reason = file_damage(full) or size_damage(path, workdir)
            if reason is not None:
                damaged.append((path, reason))
    return damaged


def remove_damaged_files(products, workdir=".", dry_run=False) -> list[tuple[str, str]]:
    """Remove the damaged files among `products` (damaged_files: NetCDF datasets, CSV tables,
    archives), unless `dry_run`; returns each with the reason. The workflow writes every file
    atomically (rtgel.datasets), so a damaged one is no write in progress but a copy or disk gone
    wrong, and no job can use it. Snakemake does not remake a missing intermediate whose consumers
    are up to date: the run must also be told to make it (files_to_remake, force_remake)."""
    damaged = damaged_files(products, workdir)
    if not dry_run:
        for path, _ in damaged:
            (Path(workdir) / path).unlink(missing_ok=True)
    return damaged


#: The damaged files removed and not yet made again (a run stopped or failed before their jobs ran).
REMAKE_RECORD = Path(".snakemake") / "rtgel-remake.json"


def files_to_remake(removed, products, workdir=".", dry_run=False) -> list[str]:
    """The files this run must make: those just `removed` and those an earlier run removed that are
    still missing, among `products` (a file the config no longer makes is dropped). Kept in
    REMAKE_RECORD until they exist again, so that a run stopped or failed before their jobs ran leaves
    them to the next one (a missing file is no damage the next start-up could see). `dry_run` leaves
    the record as it is."""
    workdir = Path(workdir)
    record = workdir / REMAKE_RECORD
    try:
        earlier = json.loads(record.read_text())
    except (OSError, ValueError):  # none yet, or unreadable: only this run's removals are known
        earlier = []
    products = set(map(str, products))
    earlier = [p for p in earlier if isinstance(p, str) and p in products and not (workdir / p).exists()]
    remake = sorted(set(earlier) | {str(p) for p in removed if str(p) in products})
    if not dry_run and (remake or record.exists()):
        with atomic_path(record) as tmp:
            Path(tmp).write_text(json.dumps(remake))
    return remake


def run_dag_settings():
    """The DAG settings of the Snakemake run whose Snakefile is being read, or None when none will be
    built (--lint, --list-rules, a Snakefile read outside Snakemake's API).

    Snakemake 9 reads the Snakefile inside snakemake.api.DAGApi.__post_init__, before it gives the
    workflow that DAGApi's settings (DAGApi.__post_init__ assigns workflow.dag_settings after the
    read): the DAGApi is found on the call stack. Its `forcerun` is the command line's -R."""
    import inspect

    from snakemake.api import DAGApi

    frame = inspect.currentframe()
    while frame is not None:
        owner = frame.f_locals.get("self")
        if isinstance(owner, DAGApi):
            return owner.dag_settings
        frame = frame.f_back
    return None


def force_remake(settings, paths) -> None:
    """Make the run remake `paths` whatever its targets, and rerun what reads them: Snakemake's
    --forcerun, added to the run's DAG `settings` (run_dag_settings). A forced file is a target of the
    run too, and every job of the run that reads it reruns (its input is made again); without this, a
    missing intermediate whose consumers are up to date is left missing ("Nothing to be done")."""
    if paths:
        settings.forcerun = frozenset(settings.forcerun) | frozenset(map(str, paths))


# --------------------------------------------------------------------------------------------------
# a run stopped by a signal


#: What Snakemake logs once it has been asked to stop (SIGTERM, SIGINT) and waits for its running jobs.
GRACEFUL_STOP = "Will exit after finishing currently running jobs"


def stop_note(log_text: str) -> str | None:
    """What to add to Snakemake's "At least one job did not complete successfully" when the run was
    only stopped (its log: a graceful stop and no "Error in rule"): no job failed, and how much of
    the plan was done. None when a job did fail or the run was not stopped.

    Snakemake 9 ends every run stopped by SIGTERM or SIGINT that way, even when every job it started
    finished and wrote its outputs (its scheduler reports the stop as a failure)."""
    if GRACEFUL_STOP not in log_text or "Error in rule" in log_text:
        return None
    steps = re.findall(r"^(\d+) of (\d+) steps", log_text, flags=re.MULTILINE)
    done, total = map(int, steps[-1]) if steps else (0, None)
    if total is not None and done == total:
        extent = f"every planned job finished ({done} of {total} steps): the results are complete"
    else:
        extent = f"{done} of {total or '?'} steps were done, the rest not started; `snakemake` again makes them"
    return (f"rtgel: no job failed. Snakemake was asked to stop (SIGTERM or Ctrl-C) and waited for its running "
            f"jobs; {extent}. Its 'did not complete successfully' means the run was stopped, not that a job failed.")
