"""Checks of every value of the workflow's configuration that JSON Schema lets through.

config.yaml is validated against workflow/schemas/config.schema.yaml by Snakemake first; three things
pass that validation and would reach the jobs:

- NaN and infinity: every comparison with NaN is false, so ``.nan`` passes ``exclusiveMinimum`` and
  ``maximum``, and ``.inf`` passes every lower bound. ``check_finite`` walks the whole config (typed
  by the schema or not) and names the first non-finite number by its dotted key.
- integers written as floats: the validator Snakemake uses (jsonschema, draft 2020-12) counts 5.0 as
  an ``integer``, which the jobs then use as a count or index. ``check_schema_strictly`` validates
  again with integers that are Python ints, and with the schema's ``increasing`` keyword (an
  annotation the standard validator ignores) for ordered pairs such as bounds and ranges.
- a key written twice: YAML keeps the last of two equal keys, so a duplicated experiment or section
  silently replaces the first. ``check_config_files`` reads each config file again and refuses it.

Every error is a ValueError starting with ``config:`` and naming the key, as the cross-checks of
rtgel.config do.
"""

from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path

import yaml

#: The schema config.yaml is validated against (the Snakefile's `validate`).
SCHEMA = Path(__file__).resolve().parents[1] / "workflow" / "schemas" / "config.schema.yaml"


def key_path(parts) -> str:
    """A dotted key with list indices in brackets: ('shapes', 'h0_over_lc', 1) -> shapes.h0_over_lc[1]."""
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


def check_finite(cfg, path=()) -> None:
    """ValueError naming the first number of `cfg` (nested dicts and lists) that is NaN or infinite."""
    if isinstance(cfg, dict):
        for k, v in cfg.items():
            check_finite(v, path + (k,))
    elif isinstance(cfg, (list, tuple)):
        for i, v in enumerate(cfg):
            check_finite(v, path + (i,))
    elif isinstance(cfg, float) and not math.isfinite(cfg):
        raise ValueError(f"config: {key_path(path)} must be a finite number, got {cfg}")


def _increasing(validator, value, instance, schema):
    """The schema keyword ``increasing: true``: an array of numbers, each larger than the one before."""
    from jsonschema import ValidationError

    if value and isinstance(instance, list) and any(not b > a for a, b in zip(instance, instance[1:])):
        yield ValidationError(f"must be increasing (low, high), got {instance}")


@lru_cache(maxsize=1)
def _strict_validator():
    """The schema's validator with integers that are ints (not 5.0, not true) and the `increasing` keyword."""
    from jsonschema import Draft202012Validator, validators

    checker = Draft202012Validator.TYPE_CHECKER.redefine(
        "integer", lambda _checker, x: isinstance(x, int) and not isinstance(x, bool)
    )
    strict = validators.extend(Draft202012Validator, {"increasing": _increasing}, type_checker=checker)
    return strict(yaml.safe_load(SCHEMA.read_text()))


def check_schema_strictly(cfg) -> None:
    """ValueError naming the first key that breaks the schema read strictly (integers, ordered pairs)."""
    error = next(iter(sorted(_strict_validator().iter_errors(cfg), key=lambda e: list(map(str, e.absolute_path)))), None)
    if error is None:
        return
    where = key_path(error.absolute_path)
    if error.validator == "type" and isinstance(error.instance, float):
        raise ValueError(f"config: {where} must be an integer, got {error.instance} (write it without a decimal point)")
    raise ValueError(f"config: {where}: {error.message}")


class _UniqueKeyLoader(yaml.SafeLoader):
    """A YAML loader that refuses a mapping with the same key twice (PyYAML keeps the last)."""


def _construct_unique_mapping(loader, node, deep=False):
    seen = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise ValueError(
                f"{loader.name}, line {key_node.start_mark.line + 1}: config: key {key!r} appears twice in one "
                f"mapping (first on line {seen[key] + 1}); YAML would keep only the last"
            )
        seen[key] = key_node.start_mark.line
    return loader.construct_mapping(node, deep=deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_unique_mapping)


def check_config_files(paths) -> None:
    """ValueError naming file, line and key where a config file has a key twice in one mapping."""
    for path in paths:
        with open(path, encoding="utf-8") as f:
            yaml.load(f, Loader=_UniqueKeyLoader)  # noqa: S506 (a SafeLoader subclass)


def check_values(cfg) -> None:
    """Every value of the validated config: finite numbers, then the schema read strictly."""
    check_finite(cfg)
    check_schema_strictly(cfg)
