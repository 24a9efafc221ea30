"""`python -m rtgel verify ARCHIVE...` and `python -m rtgel compare A B` (rtgel.archive, rtgel.compare).

verify exits 0 if every checksum and the manifest agree, 1 otherwise (naming each bad member).
compare exits 0 if A and B agree within tolerance, 1 if they differ, 2 if one cannot be read.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..archive import ArchiveError, verify_archive
from ..compare import DEFAULT_ATOL, DEFAULT_RTOL, Tolerances, compare
from ..datasets import atomic_path

EXIT_OK, EXIT_DIFFERENT, EXIT_ERROR = 0, 1, 2
VERIFY_HELP = "check an archive's checksums and manifest"
COMPARE_HELP = "compare two result sets (archives or results folders) variable by variable"


def register(subparsers):
    p = subparsers.add_parser("verify", help=VERIFY_HELP, description=VERIFY_HELP)
    add_verify_arguments(p)
    p.set_defaults(func=run_verify)
    p = subparsers.add_parser("compare", help=COMPARE_HELP, description=COMPARE_HELP)
    add_compare_arguments(p)
    p.set_defaults(func=run_compare)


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
