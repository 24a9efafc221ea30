"""Command line of rtgel: `python -m rtgel <command> ...`, one argparse subcommand per module.

Subcommands live in modules named ``rtgel.cli_<name>.py``, each defining ``register(subparsers)``
that adds its parser and sets ``func`` (called with the parsed arguments, returning an exit code).
They are discovered here, so adding a command (e.g. ``verify``, ``compare``) needs no edit to this file.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

import rtgel


def command_modules():
    """The ``rtgel.cli_*`` modules, in name order."""
    names = sorted(m.name for m in pkgutil.iter_modules(rtgel.__path__) if m.name.startswith("cli_"))
    return [importlib.import_module(f"rtgel.{n}") for n in names]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m rtgel", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"rtgel {rtgel.__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for mod in command_modules():
        mod.register(sub)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (ValueError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
