"""A workflow run's claim on its working folder, and the removal of what a killed run left behind.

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
import os
from pathlib import Path

from .datasets import is_temporary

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
