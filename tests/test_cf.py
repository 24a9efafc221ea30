"""Every NetCDF file of a (tiny) workflow run passes the IOOS compliance checker's CF-1.8 test.

The datasets' conventions are in rtgel/datasets.py (docs/design.md#conventions). The checker runs
in-process over all files (one load of its plugins instead of one process per file).
"""

from __future__ import annotations

import pytest

from conftest import run_snakemake
from rtgel.datasets import CONVENTIONS

pytestmark = [pytest.mark.workflow, pytest.mark.slow]

CHECK = "cf:" + CONVENTIONS.removeprefix("CF-")


def cf_findings(suite, path) -> dict[str, list[str]]:
    """The checker's failed high and medium priority results of one file: {"high": [...], "medium": [...]}.

    Exceptions inside the checker itself (it cannot test the monotonicity of a text coordinate such
    as the instability's `melt`) are its own limits, not findings, as on its command line.
    """
    ds = suite.load_dataset(str(path))
    try:
        groups, _ = suite.run_all(ds, [CHECK], skip_checks=[])[CHECK]
    finally:
        ds.close()
    findings = {"high": [], "medium": []}
    for result in groups:
        level = {3: "high", 2: "medium"}.get(result.weight)
        if level and result.value[1] and result.value[0] < result.value[1]:
            findings[level].append(f"{result.name}: " + "; ".join(result.msgs))
    return findings


def test_every_dataset_of_a_run_passes_the_cf_checker(tmp_path, tiny):
    runner = pytest.importorskip("compliance_checker.runner")
    suite = runner.CheckSuite()
    suite.load_all_available_checkers()
    run_snakemake(tmp_path, tiny, "all")
    files = sorted((tmp_path / "results").rglob("*.nc"))
    stages = {p.relative_to(tmp_path / "results").parts[0] for p in files}
    assert {"shapes", "fem", "fits", "synthetic"} <= stages, stages
    failures = []
    for path in files:
        for level, msgs in cf_findings(suite, path).items():
            failures += [f"{path.relative_to(tmp_path)} [{level}] {m}" for m in msgs]
    assert not failures, "CF findings:\n" + "\n".join(failures)
