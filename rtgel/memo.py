"""JSON memos of start-up checks: what a check accepted, remembered in the working folder's
.snakemake/ so that the next start-up with the same inputs skips the expensive part
(docs/design.md#start-up).

A memo is a cache, never a source of truth: one that is absent, unreadable or of the wrong shape
reads as empty (the check then runs in full and writes it again), and one that cannot be written
(a read-only folder) is left unwritten. Every entry is keyed by what decides the check's answer,
including the installed package that gave it (`installation_id`), so a memo written by another
version is never used.
"""

from __future__ import annotations

import json
import os


def read_memo(path) -> dict:
    """The JSON object stored at `path`; {} when there is none, or it is damaged or not an object."""
    if path is None:
        return {}
    try:
        with open(path, encoding="utf-8") as f:
            memo = json.load(f)
    except (OSError, ValueError):  # absent, unreadable, truncated or not JSON: a miss
        return {}
    return memo if isinstance(memo, dict) else {}


def write_memo(path, memo: dict) -> None:
    """Store `memo` at `path` atomically (a concurrent start-up reads the old memo or the new one,
    never half of one); nothing at all where the folder cannot be written."""
    tmp = f"{path}.{os.getpid()}.tmp"
    try:
        os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump(memo, f)
        os.replace(tmp, path)
    except OSError:  # the next start-up checks in full again
        try:
            os.unlink(tmp)
        except OSError:
            pass


def installation_id(package: str) -> str:
    """Which `package` is installed (its package file and that file's time stamp), found without
    importing it."""
    import importlib.util

    origin = importlib.util.find_spec(package).origin
    return f"{origin}@{os.stat(origin).st_mtime_ns}"
