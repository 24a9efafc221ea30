"""`python -m rtgel verify ARCHIVE...` and `python -m rtgel compare A B` (rtgel.archive, rtgel.compare).

verify exits 0 if every checksum and the manifest agree, 1 otherwise (naming each bad member).
compare exits 0 if A and B agree within tolerance, 1 if they differ, and 2 whenever it could not
compare them: a side missing, unreadable, not verifying or holding no dataset, a tolerance option
that is not a finite number >= 0, a tolerance config that cannot be read (named), a dataset that would
decode to more than rtgel.archive.MAX_DECODED_BYTES, or a report path (-o) that is empty or names a file
it reads (./config.yaml too, when it reads that one). Exit 1 thus always means a finished comparison
that found differences.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from ..archive import ArchiveError, read_paths, verify_archive
from ..compare import DEFAULT_ATOL, DEFAULT_RTOL, Tolerances, check_tolerance, compare
from ..datasets import atomic_path
from . import options
from .options import require_output_apart, require_output_file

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
    parser.add_argument("--rtol", type=options.relative_tolerance, help=f"relative tolerance in [0, 1) (default: config, else {DEFAULT_RTOL:g})")
    parser.add_argument("--atol", type=_tolerance, help=f"absolute tolerance (default: config, else {DEFAULT_ATOL:g})")
    parser.add_argument(
        "--config",
        help="config file whose archive.compare section gives the tolerances (default: ./config.yaml if present)",
    )
    parser.add_argument("--format", choices=("md", "csv"), default="md", help="report format (default md)")
    parser.add_argument("-o", "--output", help="write the report to this file instead of standard output")


def _tolerance(text: str) -> float:
    """An --atol value: argparse names the option and exits 2 if it is not a finite number >= 0."""
    try:
        return check_tolerance(text, "value")
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix("value: ")) from None


def _config_tolerances(path) -> dict | None:
    """The archive.compare section of the YAML file `path` (None if it has none); ValueError naming
    the file if it cannot be read as a YAML mapping."""
    import yaml

    from ..measurements import require_regular_file

    if Path(path) != Path(os.devnull):  # /dev/null (no tolerances) is empty at once; a FIFO would wait for a writer
        require_regular_file(path, "config file")
    try:
        with open(path) as f:
            cfg = yaml.safe_load(f)
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        raise ValueError(f"{path}: cannot read the tolerances (archive.compare) from it: {exc}") from None
    if cfg is None:
        return None
    if not isinstance(cfg, dict) or not isinstance(cfg.get("archive") or {}, dict):
        raise ValueError(f"{path}: not a config (a YAML mapping with an archive.compare section)")
    return (cfg.get("archive") or {}).get("compare")


def _require_named(path, option) -> None:
    """ValueError naming `option` when its path is empty: '' names no file, and taken as "not given" it
    would send the report to standard output (-o) or read ./config.yaml instead (--config)."""
    if path == "":
        raise ValueError(f"{option} '': an empty path names no file")


def _config_path(args) -> str | None:
    """The tolerance config compare reads: --config FILE, else ./config.yaml if present, else none."""
    if args.config is not None:
        _require_named(args.config, "--config")
        return args.config
    return "config.yaml" if Path("config.yaml").is_file() else None


def _check_output(args, config_path) -> None:
    """ValueError naming -o when the report path is empty, is or lies in a file or folder compare reads
    (A, B, each dataset of a results folder, the tolerance config, named by --config or found in the
    current folder), or cannot become a file: checked before a dataset is read or anything is written."""
    _require_named(args.output, "-o")
    inputs = [*read_paths(args.a), *read_paths(args.b), *([config_path] if config_path else [])]
    require_output_apart(args.output, "-o", inputs=inputs)
    require_output_file(args.output, "-o")


def _tolerances(args, config_path) -> Tolerances:
    """The tolerances: the config `config_path` (--config FILE, or ./config.yaml, _config_path), if any,
    overridden by --rtol/--atol."""
    if config_path is None:
        return Tolerances.from_config(None, rtol=args.rtol, atol=args.atol)
    try:
        section = _config_tolerances(config_path)
    except ValueError as exc:
        if args.config is not None:
            raise
        raise ValueError(f"{exc}\n(./config.yaml is read because it is in the current folder; --config FILE names another)") from None
    return Tolerances.from_config(section, rtol=args.rtol, atol=args.atol, source=f"{config_path}: archive.compare")


def run_compare(args) -> int:
    """Compare `args.a` with `args.b`: exit 0 if they agree within tolerance, 1 if not, 2 if they
    could not be compared (whatever the reason: exit 1 must only ever mean "they differ")."""
    try:
        config_path = _config_path(args)
        if args.output is not None:
            _check_output(args, config_path)
        tol = _tolerances(args, config_path)
        rows, md, table = compare(args.a, args.b, tol)
    except (ArchiveError, OSError, ValueError) as exc:
        print(f"error: cannot compare: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except Exception as exc:  # noqa: BLE001 - an unforeseen failure is still "could not compare", never "differ"
        print(f"error: cannot compare {args.a} with {args.b}: {type(exc).__name__}: {exc}", file=sys.stderr)
        return EXIT_ERROR
    report = md if args.format == "md" else table
    try:
        if args.output is not None:
            with atomic_path(args.output) as tmp:
                Path(tmp).write_text(report)
        else:
            sys.stdout.write(report)
    except OSError as exc:
        print(f"error: cannot write the report: {exc}", file=sys.stderr)
        return EXIT_ERROR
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
