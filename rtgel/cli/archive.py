"""`python -m rtgel verify ARCHIVE` and `python -m rtgel compare A B`: see rtgel.archive.

verify exits 0 if every checksum and the manifest agree, 1 otherwise (naming each bad member).
compare exits 0 if A and B agree within tolerance, 1 if they differ, 2 if one cannot be read.
"""

from __future__ import annotations

from . import archive


def register(subparsers):
    p = subparsers.add_parser("verify", help=archive.VERIFY_HELP, description=archive.VERIFY_HELP)
    archive.add_verify_arguments(p)
    p.set_defaults(func=archive.run_verify)
    p = subparsers.add_parser("compare", help=archive.COMPARE_HELP, description=archive.COMPARE_HELP)
    archive.add_compare_arguments(p)
    p.set_defaults(func=archive.run_compare)
