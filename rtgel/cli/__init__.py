"""Command line of rtgel: `python -m rtgel <command> ...`, one argparse subcommand per module.

Every command-line parser of the package lives here: `fit-hairs` (rtgel.cli.fit), `verify` and
`compare` (rtgel.cli.archive), `fem-threshold` (rtgel.cli.fem), `fit-drops` and `predict`
(rtgel.cli.calibration). Each module defines ``register(subparsers)``, which adds its parsers
and sets ``func`` (called with the parsed arguments, returning the exit code).
"""

from __future__ import annotations

import argparse
import sys

import rtgel

from . import archive, calibration, fem, fit

COMMAND_MODULES = (archive, calibration, fit, fem)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m rtgel", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"rtgel {rtgel.__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for module in COMMAND_MODULES:
        module.register(sub)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (ValueError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
