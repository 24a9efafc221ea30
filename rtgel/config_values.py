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
  silently replaces the first. ``read_workflow_config`` reads config.yaml once, in place of the
  Snakefile's ``configfile:``, and refuses it; ``check_config_files`` reads the ``--configfile``
  files again for the same check.

Two more keep a config from exhausting the machine before anything else reads it:
``check_config_size`` refuses a config of more than MAX_CONFIG_VALUES values (a YAML alias bomb
expands to millions, and printing it took 19 MB), and every message quotes a value in at most
MAX_QUOTED characters (``quoted``).

Every error is a ValueError starting with ``config:`` and naming the key, as the cross-checks of
rtgel.config do.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import os
import reprlib
import stat
import sys
from functools import lru_cache
from pathlib import Path

import yaml

from .memo import installation_id, read_memo, write_memo

#: The schema config.yaml is validated against (the Snakefile's `validate`).
SCHEMA = Path(__file__).resolve().parents[1] / "workflow" / "schemas" / "config.schema.yaml"
#: Most values (numbers, strings, lists, mappings) a config may hold once YAML aliases are expanded:
#: the shipped one holds about 300.
MAX_CONFIG_VALUES = 100_000
#: Most characters of a value quoted in a message.
MAX_QUOTED = 200
#: Most candidates a message lists (the names a cross-reference may take, the duplicates found).
MAX_LISTED = 10
#: Largest config file read (bytes): config.yaml is some 20 kB, so 16 MiB holds any config, and a data or
#: sparse file named by mistake is refused before a parser holds it in memory.
MAX_CONFIG_BYTES = 16 * 2**20


def quoted(value) -> str:
    """repr(value), cut to MAX_QUOTED characters (a message stays short whatever the value)."""
    short = reprlib.Repr()
    short.maxstring = short.maxother = MAX_QUOTED
    text = short.repr(value)
    return text if len(text) <= MAX_QUOTED else text[: MAX_QUOTED - 3] + "..."


def listed(values, limit=MAX_LISTED) -> str:
    """The first `limit` of `values` as a list, each quoted, and how many more: a message naming the
    candidates of a cross-reference stays short however many there are (30000 melts gave 6 MB)."""
    values = list(values)
    shown = ", ".join(quoted(v) for v in values[:limit])
    more = f", ... {len(values) - limit} more" if len(values) > limit else ""
    return f"[{shown}{more}]"


def check_config_size(cfg, limit=MAX_CONFIG_VALUES) -> None:
    """ValueError if `cfg` holds more than `limit` values counted as printed (a list or mapping
    reached twice through YAML aliases counts twice); stops counting at the limit, so the time is
    bounded too."""
    stack, count = [(cfg, ())], 0
    while stack:
        node, path = stack.pop()
        count += 1
        if count > limit:
            raise ValueError(f"config: more than {limit} values (the shipped config holds about 300), the last "
                             f"counted at {key_path(path) or 'the top'}: YAML aliases (&, *) that expand without bound?")
        if isinstance(node, dict):
            stack.extend((v, path + (k,)) for k, v in node.items())
        elif isinstance(node, (list, tuple)):
            stack.extend((v, path + (i,)) for i, v in enumerate(node))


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
    elif isinstance(cfg, int) and not isinstance(cfg, bool) and abs(cfg) > sys.float_info.max:
        # every check and job computes with floats, where this integer overflows
        raise ValueError(f"config: {key_path(path)} must be a finite number, got an integer of about "
                         f"{int(abs(cfg).bit_length() * math.log10(2)) + 1} digits, beyond the largest float {sys.float_info.max:.4g}")


def _increasing(validator, value, instance, schema):
    """The schema keyword ``increasing: true``: an array of numbers, each larger than the one before."""
    from jsonschema import ValidationError

    if value and isinstance(instance, list) and any(not b > a for a, b in zip(instance, instance[1:])):
        yield ValidationError(f"must be increasing (low, high), got {quoted(instance)}")


@lru_cache(maxsize=1)
def _strict_validator():
    """The schema's validator with integers that are ints (not 5.0, not true) and the `increasing` keyword."""
    from jsonschema import Draft202012Validator, validators

    checker = Draft202012Validator.TYPE_CHECKER.redefine(
        "integer", lambda _checker, x: isinstance(x, int) and not isinstance(x, bool)
    )
    strict = validators.extend(Draft202012Validator, {"increasing": _increasing}, type_checker=checker)
    return strict(yaml.load(SCHEMA.read_text(), Loader=_FAST_LOADER))  # noqa: S506 (a safe loader)


def _set_defaults(properties_keyword):
    """The `properties` keyword that first fills in each absent property's schema default (the
    recipe of jsonschema's FAQ, as Snakemake's `validate(..., set_default=True)`)."""

    def properties(validator, props, instance, schema):
        if isinstance(instance, dict):
            for name, sub in props.items():
                if isinstance(sub, dict) and "default" in sub:
                    instance.setdefault(name, copy.deepcopy(sub["default"]))
        yield from properties_keyword(validator, props, instance, schema)

    return properties


@lru_cache(maxsize=1)
def _defaults_validator():
    """The strict validator whose `properties` keyword fills in defaults."""
    from jsonschema import validators

    strict = _strict_validator()
    base = type(strict)
    return validators.extend(base, {"properties": _set_defaults(base.VALIDATORS["properties"])})(strict.schema)


def apply_schema(cfg, memo=None) -> None:
    """Validate `cfg` as check_values does, then fill in the schema's defaults (in place). What the
    Snakefile runs instead of Snakemake's `validate`, which parses the schema again with
    pure-Python YAML (a tenth of a no-op run's start-up) and quotes whole values in its messages.

    `memo`: a JSON file (rtgel.memo) remembering the last config this validator accepted and that
    config with its defaults. A start-up with the same config, schema, rtgel.config_values and
    jsonschema takes the remembered result without importing jsonschema (about 0.1 s of every no-op
    run, docs/design.md#start-up); anything else is validated in full. The filled config is
    validated strictly too, so the memo vouches for both.
    """
    check_config_size(cfg)
    check_finite(cfg)
    raw = _plain_json(cfg)
    remembered = _remembered(memo)
    if raw is not None and remembered.get("raw") == _digest(raw):
        filled = json.loads(remembered["config"])
        cfg.clear()
        cfg.update(filled)
        return
    check_schema_strictly(cfg)
    for _ in _defaults_validator().iter_errors(cfg):  # every error was refused above
        pass
    check_schema_strictly(cfg)  # a schema default that breaks the schema is refused too
    filled = _plain_json(cfg)
    if memo is not None and raw is not None and filled is not None:
        write_memo(memo, {"validator": _validator_id(), "raw": _digest(raw), "filled": _digest(filled),
                          "config": filled})


def _plain_json(cfg) -> str | None:
    """`cfg` as JSON text when JSON gives it back exactly (the same types, key order and repr, which
    Snakemake's params compare); None when it holds anything else (a date, a tuple, an OrderedDict
    from a JSON config file, a key that is not a string), which is then never remembered."""

    def plain(node):
        kind = type(node)
        if kind is dict:
            return all(type(k) is str and plain(v) for k, v in node.items())
        if kind is list:
            return all(plain(v) for v in node)
        return node is None or kind in (str, int, bool) or (kind is float and math.isfinite(node))

    return json.dumps(cfg) if plain(cfg) else None


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


@lru_cache(maxsize=1)
def _validator_id() -> str:
    """What decides the validator's answer: the schema, this module's checks and the jsonschema installed
    (computed once per process: a start-up asks three times)."""
    h = hashlib.sha256(SCHEMA.read_bytes())
    h.update(Path(__file__).read_bytes())
    h.update(installation_id("jsonschema").encode())
    return h.hexdigest()


def _remembered(memo) -> dict:
    """The memo of apply_schema when this validator wrote it and its config is whole, else {}."""
    remembered = read_memo(memo)
    if not remembered or remembered.get("validator") != _validator_id():
        return {}
    config = remembered.get("config")
    if not isinstance(config, str) or _digest(config) != remembered.get("filled") or not config.startswith("{"):
        return {}  # edited or damaged inside: its config is not the one it vouches for
    return remembered


def check_schema_strictly(cfg) -> None:
    """ValueError naming the first key that breaks the schema read strictly (integers, ordered pairs)."""
    _refuse_first(_strict_validator(), cfg, ())


@lru_cache(maxsize=None)
def _section_validator(section: str):
    """The strict validator of one top-level section of the schema (with the schema's $defs), its
    required keys left out: it checks some keys of a section."""
    strict = _strict_validator()
    schema = {k: v for k, v in strict.schema["properties"][section].items() if k != "required"}
    return type(strict)({"$defs": strict.schema["$defs"], **schema})


def check_section_strictly(section: str, value, where=None) -> None:
    """ValueError naming the first key of `value`, some keys of the top-level `section`, that breaks
    the section's schema read strictly: for values the config builds (a sensitivity variant's
    overrides of `fem` merged into it), named from `where` (a key path; default the section), without
    validating the whole config again (56 ms)."""
    _refuse_first(_section_validator(section), value, tuple(where or (section,)))


def check_sections_strictly(checks, memo=None) -> None:
    """check_section_strictly for each (section, value, where) of `checks`. `memo`: a JSON file
    (rtgel.memo) remembering the last set of checks that passed with this validator, so that an
    unchanged set (a no-op start-up) skips jsonschema; anything else is checked in full."""
    key = None
    if memo is not None:
        text = _plain_json({"checks": [[section, value, list(where)] for section, value, where in checks]})
        if text is not None:
            key = _digest(text)
            remembered = read_memo(memo)
            if remembered.get("validator") == _validator_id() and remembered.get("checks") == key:
                return
    for section, value, where in checks:
        check_section_strictly(section, value, where)
    if key is not None:
        write_memo(memo, {"validator": _validator_id(), "checks": key})


def _refuse_first(validator, instance, prefix) -> None:
    """ValueError for the first error of `validator` on `instance`, named by its key path after `prefix`."""
    error = next(iter(sorted(validator.iter_errors(instance), key=lambda e: list(map(str, e.absolute_path)))), None)
    if error is None:
        return
    where = key_path(prefix + tuple(error.absolute_path)) or "the top level"
    if error.validator == "type" and isinstance(error.instance, float):
        raise ValueError(f"config: {where} must be an integer, got {error.instance} (write it without a decimal point)")
    if error.validator in ("pattern", "maxLength", "minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        # jsonschema's own message quotes the whole value; the schema's description says what is wanted
        rule = f"{error.validator} {quoted(error.validator_value)}"
        wanted = f"{rule}: {error.schema['description']}" if "description" in error.schema else rule
        if "propertyNames" in error.schema_path:  # the path is the mapping's; the instance one of its keys
            raise ValueError(f"config: {where}: the key {quoted(error.instance)} is refused ({wanted})")
        raise ValueError(f"config: {where} = {quoted(error.instance)} is refused ({wanted})")
    if error.validator == "oneOf" and "description" in error.schema:  # e.g. null or a number in a range
        raise ValueError(f"config: {where} = {quoted(error.instance)} is refused ({error.schema['description']})")
    raise ValueError(f"config: {where}: {_bounded(error.message)}")


def bounded_words(message: str) -> str:
    """`message` with every word longer than MAX_QUOTED characters cut to it (a value quoted whole, e.g. a
    colour or a name a cross-check did not find), so that the message stays short whatever the value and
    keeps its key and its explanation."""
    words = message.split(" ")
    if all(len(w) <= MAX_QUOTED for w in words):
        return message
    return " ".join(w if len(w) <= MAX_QUOTED else f"{w[: MAX_QUOTED - 3]}... ({len(w)} characters)" for w in words)


def _bounded(message: str) -> str:
    """A validator's message cut to a few hundred characters (it may quote a huge value whole)."""
    return message if len(message) <= 2 * MAX_QUOTED else message[: 2 * MAX_QUOTED] + f"... ({len(message)} characters)"


#: libyaml's safe loader where PyYAML was built with it (ten times faster: these files are read at
#: every start-up), the pure-Python one otherwise.
_FAST_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _UniqueKeyLoader(_FAST_LOADER):
    """A YAML loader that refuses a mapping with the same key twice (PyYAML keeps the last)."""


def _construct_unique_mapping(loader, node, deep=False):
    seen = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise ValueError(
                f"{key_node.start_mark.name}, line {key_node.start_mark.line + 1}: config: key {key!r} appears twice in one "
                f"mapping (first on line {seen[key] + 1}); YAML would keep only the last"
            )
        seen[key] = key_node.start_mark.line
    return loader.construct_mapping(node, deep=deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_unique_mapping)


def read_config_file(path):
    """The content of a YAML config file, read with libyaml (where PyYAML has it); ValueError naming
    file, line and key where it has a key twice in one mapping, and naming the file where it is no regular
    file (a FIFO would block the reader, a device never end) or larger than MAX_CONFIG_BYTES."""
    st = os.stat(path)
    if not stat.S_ISREG(st.st_mode):
        raise ValueError(f"config: {path} is not a regular file")
    if st.st_size > MAX_CONFIG_BYTES:
        raise ValueError(f"config: {path} is {st.st_size} bytes, more than the {MAX_CONFIG_BYTES} a config file may have")
    with open(path, encoding="utf-8") as f:
        return yaml.load(f, Loader=_UniqueKeyLoader)  # noqa: S506 (a safe loader's subclass)


def check_config_files(paths) -> None:
    """ValueError naming file, line and key where a config file has a key twice in one mapping."""
    for path in paths:
        read_config_file(path)


def read_workflow_config(workflow, path) -> None:
    """What the Snakefile's `configfile: path` did, with the file parsed once: by libyaml, refusing a
    key written twice (read_config_file), where Snakemake parses it with pure-Python YAML (yte) and
    the duplicate-key check parsed it a second time (about 0.1e9 instructions of every start-up,
    docs/design.md#start-up).

    The config is made as Snakemake 9's Workflow.configfile makes it: the file is listed in
    `workflow.configfiles` and merged into the config (snakemake.utils.update_config), then the
    command line's values (--configfile files, --config) are merged over it again, or replace it
    (--replace-workflow-config); a missing file is an error unless --configfile gave the config. Not
    done: Snakemake's path variables from a `pathvars` key, which the schema refuses. Files given with
    --configfile are Snakemake's to read; check_config_files checks them for keys written twice."""
    from snakemake.utils import update_config

    if workflow.modifier.skip_configfile:  # a module given its config by the including workflow
        return
    settings = workflow.config_settings
    if os.path.exists(path):
        content = read_config_file(path)
        if not isinstance(content, dict):  # as Snakemake's reader refuses it
            raise ValueError(f"config: {path} must hold a mapping of keys at its top level, got {quoted(content)}")
        workflow.configfiles.append(path)
        update_config(workflow.config, content)
        if not settings.overwrite_config:
            return
        if settings.replace_workflow_config:
            workflow.globals["config"] = {}
    elif not workflow.overwrite_configfiles:
        from snakemake.exceptions import WorkflowError

        raise WorkflowError(f"Workflow defines configfile {path} but it is not present or accessible "
                            f"(full checked path: {os.path.abspath(path)}).")
    update_config(workflow.config, settings.overwrite_config)


def check_values(cfg, memo=None) -> None:
    """Every value of the config: its size, finite numbers, then the schema read strictly (run before
    Snakemake's own validation, whose messages quote the whole offending value). `memo`: that of
    apply_schema; a config it remembers accepting (before or after its defaults) skips the schema."""
    check_config_size(cfg)
    check_finite(cfg)
    text = _plain_json(cfg) if memo is not None else None
    if text is not None and _digest(text) in {_remembered(memo).get(k) for k in ("raw", "filled")}:
        return
    check_schema_strictly(cfg)
