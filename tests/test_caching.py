"""Caching and reproducibility of the workflow, on the tiny config in temporary folders.

After a full run nothing is planned; a config change plans exactly the rules whose params hold the
changed value and what follows from their outputs; two clean runs give byte-identical datasets and
archives; a job killed while writing leaves nothing that looks complete, and the next run recovers.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tarfile
import sys
import textwrap
from concurrent.futures import ThreadPoolExecutor

import pytest
import yaml

from conftest import run_snakemake, tiny_config
from rtgel.archive import ResultSet, is_dataset_path, verify_archive
from rtgel.compare import Tolerances, compare_result_sets
from rtgel.datasets import read_dataset

pytestmark = [pytest.mark.workflow, pytest.mark.slow]

#: What a full run builds: every figure and dataset, and the archive.
TARGETS = ("all", "archive")
#: Rules that only gather their inputs (no job of their own).
AGGREGATES = {"all", "figures"}


def planned(proc: subprocess.CompletedProcess) -> dict[str, int]:
    """The job counts per rule of a `snakemake -n` run, from its 'Job stats' table ({} if none)."""
    text = proc.stdout + proc.stderr
    if "Nothing to be done" in text:
        return {}
    table = re.search(r"Job stats:\njob\s+count\n[- ]+\n(.*?)\ntotal\s+\d+", text, re.S)
    assert table, f"no job stats in the dry-run output:\n{text[-3000:]}"
    return {name: int(n) for name, n in (line.split() for line in table.group(1).splitlines())}


def dry_run(workdir, config, *targets: str) -> dict[str, int]:
    return planned(run_snakemake(workdir, config, "-n", *(targets or TARGETS)))


@pytest.fixture(scope="module")
def clean_runs(tmp_path_factory):
    """Two clean runs of the tiny config, side by side (they share the cores where the DAG is serial).

    The first is a full run (figures, datasets, archive) that the tests below start from; the second
    makes the datasets and the archive only, to be compared byte for byte with the first.
    """
    first, second = tmp_path_factory.mktemp("full"), tmp_path_factory.mktemp("again")
    with ThreadPoolExecutor(2) as pool:
        jobs = [pool.submit(run_snakemake, first, tiny_config(), *TARGETS), pool.submit(run_snakemake, second, tiny_config(), "archive")]
        for job in jobs:
            job.result()
    return first, second


@pytest.fixture(scope="module")
def full_run(clean_runs):
    return clean_runs[0]


def result_files(workdir) -> dict[str, bytes]:
    """Every output of a run but its logs, by path under results/."""
    res = workdir / "results"
    return {
        p.relative_to(res).as_posix(): p.read_bytes()
        for p in sorted(res.rglob("*"))
        if p.is_file() and p.relative_to(res).parts[0] != "logs"
    }


def test_full_run_then_nothing_planned(full_run):
    assert dry_run(full_run, tiny_config()) == {}


def test_drop_order_and_thread_counts_plan_nothing_whatever_the_target(full_run):
    """Principle 5 for every target of a full run, the archive's among them (before: reordering
    shapes.h0_over_lc or a thread count reran the archive, whose params held the config as written)."""
    cfg = tiny_config()
    cfg["shapes"]["h0_over_lc"] = cfg["shapes"]["h0_over_lc"][::-1]
    cfg["fem"]["threads"] = cfg["fem3d"]["threads"] = 2
    assert dry_run(full_run, cfg) == {}


def test_plotting_change_plans_only_figures(full_run):
    cfg = tiny_config()
    cfg["plotting"]["dpi"] += 10
    jobs = dry_run(full_run, cfg)
    figures = {r for r in jobs if r.startswith("figure_")}
    assert figures, jobs
    assert set(jobs) - AGGREGATES == figures, f"a plotting change planned more than figures: {jobs}"


def test_instability_change_plans_instability_not_shapes(full_run):
    cfg = tiny_config()
    cfg["instability"]["viscosity_Pa_s"] *= 2
    jobs = dry_run(full_run, cfg)
    assert "instability" in jobs and "archive" in jobs
    assert "shapes" not in jobs and not any(r.startswith("fem") for r in jobs), jobs


def test_fem_change_plans_fem_and_what_follows_not_shapes(full_run):
    """A finer FEM mesh: every FEM job, the collection, the fits that read it and the archive."""
    cfg = tiny_config()
    cfg["fem"]["mesh"]["maxh_rel"] *= 0.9
    jobs = dry_run(full_run, cfg)
    n_drops = len(cfg["shapes"]["h0_over_lc"]) + cfg["shapes"]["include_stability_limit"]
    assert jobs.get("fem") == n_drops and jobs.get("fem_collect") == 1, jobs
    assert {"fit_beta", "fit_summary", "archive"} <= set(jobs), jobs
    assert not {"shapes", "instability", "synthetic_data", "fit_initial"} & set(jobs), jobs


def test_material_change_plans_every_fem_job_not_shapes(full_run):
    """Another elastic law (fem.material): every FEM job, the family's collection and the figures'
    FEM runs, which take the law too; not the shapes."""
    cfg = tiny_config()
    cfg["fem"]["material"] = {"law": "gent", "J_m": 20.0}
    jobs = dry_run(full_run, cfg)
    n_drops = len(cfg["shapes"]["h0_over_lc"]) + cfg["shapes"]["include_stability_limit"]
    assert jobs.get("fem") == n_drops and jobs.get("fem_collect") == 1, jobs
    assert {"fem_figure_drop_to_hair", "fem_figure_stretching"} <= set(jobs), jobs
    assert not {"shapes", "instability", "synthetic_data", "fit_initial"} & set(jobs), jobs


def explain(a, b, paths) -> str:
    """Which variables of the NetCDF files `paths` differ between the runs in `a` and `b`."""
    sets = [ResultSet(str(d), {k: read_dataset(d / "results" / k) for k in paths if k.endswith(".nc")}) for d in (a, b)]
    rows = compare_result_sets(*sets, Tolerances(rtol=0.0, atol=0.0))
    return "variables that differ: " + ", ".join(f"{r.dataset}:{r.variable}" for r in rows if not r.ok)


def test_two_clean_runs_give_identical_datasets_and_archives(clean_runs):
    full_run, again = clean_runs
    first, second = result_files(full_run), result_files(again)
    datasets = [k for k in first if is_dataset_path(k)]
    archives = [k for k in first if k.startswith("archive/")]
    assert sorted(datasets + archives) == sorted(second)
    assert "shapes/shapes.nc" in datasets and archives
    differ = [k for k in datasets + archives if first[k] != second[k]]
    assert not differ, f"not byte-identical between two clean runs: {differ}; {explain(full_run, again, differ)}"
    for k in archives:
        assert verify_archive(again / "results" / k).ok


def test_snakemake_archive_verifies_and_compare_reference_reports(full_run, tmp_path):
    """`snakemake archive` holds every dataset of the run; compare_reference compares it with a reference."""
    cfg = tiny_config()
    name = cfg["archive"]["name"]
    path = full_run / f"results/archive/{name}.tar.gz"
    check = verify_archive(path)
    assert check.ok, check.problems
    res = full_run / "results"
    datasets = sorted(
        p.relative_to(full_run).as_posix() for p in res.rglob("*") if p.is_file() and is_dataset_path(p.relative_to(res))
    )
    assert "results/shapes/shapes.nc" in datasets and "results/fits/summary.csv" in datasets
    assert sorted(set(check.members) - {"manifest.json", "config.yaml"}) == datasets
    with tarfile.open(path, "r:gz") as tar:
        archived = yaml.safe_load(tar.extractfile("config.yaml"))
    # the config as the jobs take it: no plotting, the drops sorted, no thread counts
    assert archived == {k: ({kk: vv for kk, vv in v.items() if kk != "threads"} if k in ("fem", "fem3d") else v)
                        for k, v in cfg.items() if k != "plotting"}

    refused = run_snakemake(full_run, cfg, "-n", "compare_reference", check=False)
    assert refused.returncode != 0 and "archive.reference is null" in refused.stdout + refused.stderr

    # on a copy (times kept), with the run's own archive as the reference: they agree
    work = tmp_path / "work"
    shutil.copytree(full_run, work, symlinks=True)
    shutil.copy(path, work / "reference.tar.gz")
    cfg["archive"]["reference"] = "reference.tar.gz"
    run_snakemake(work, cfg, "compare_reference")
    report = (work / f"results/compare/{name}_vs_reference.md").read_text()
    assert "PASS" in report and "| shapes/shapes.nc | beta | ok |" in report
    table = (work / f"results/compare/{name}_vs_reference.csv").read_text()
    assert table.startswith("dataset,variable,status")
    assert (work / f"results/archive/{name}.tar.gz").read_bytes() != path.read_bytes()  # it records the reference
    # every job's log is whole, the archive's and compare_reference's among them (principle 7: before, both
    # scripts reopened their log after job_log and wrote over its first lines)
    logs = sorted((work / "results/logs").rglob("*.log"))
    assert {"archive.log", "compare_reference.log"} <= {p.name for p in logs}
    broken = [p.name for p in logs
              if not ((text := p.read_text()).startswith("rule ") and "\ndone: " in text and "\x00" not in text)]
    assert broken == []
    assert "agree within tolerance" in (work / "results/logs/compare_reference.log").read_text()


KILLED_WRITE = textwrap.dedent(
    """
    import os, signal, sys
    import numpy as np, xarray as xr
    from rtgel.datasets import write_dataset

    real = xr.Dataset.to_netcdf

    def dying(self, path, *args, **kwargs):
        real(self, path, *args, **kwargs)   # the whole file is on disk, under its temporary name
        os.kill(os.getpid(), signal.SIGKILL)  # and the job dies before the rename

    xr.Dataset.to_netcdf = dying
    ds = xr.Dataset({"z": ("x", np.arange(3.0), {"units": "1", "long_name": "z"})},
                    coords={"x": ("x", np.arange(3), {"units": "1", "long_name": "x"})}, attrs={"title": "z"})
    write_dataset(ds, sys.argv[1], rule="shapes")
    """
)


def test_job_killed_mid_write_leaves_nothing_complete_and_next_run_recovers(tmp_path):
    tiny = tiny_config()
    target = tmp_path / "results/shapes/shapes.nc"
    proc = subprocess.run([sys.executable, "-c", KILLED_WRITE, str(target)], capture_output=True)
    assert proc.returncode == -9  # SIGKILL
    assert not target.exists()
    leftovers = list(target.parent.iterdir())
    assert leftovers and all(p.name.startswith(".shapes.nc.") and p.suffix == ".part" for p in leftovers)
    assert not any(is_dataset_path(p.relative_to(tmp_path / "results")) for p in leftovers)
    rerun = run_snakemake(tmp_path, tiny, "results/shapes/shapes.nc")
    assert planned(rerun) == {"shapes": 1}
    assert read_dataset(target).attrs["generating_rule"] == "shapes"
    assert sorted(p.name for p in target.parent.iterdir()) == ["shapes.nc"]  # the killed write's temporary is gone


def test_atomic_write_that_raises_leaves_nothing(tmp_path):
    from rtgel.datasets import atomic_path

    target = tmp_path / "out/table.csv"
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            tmp.write_text("half a table")
            raise RuntimeError("job failed mid-write")
    assert list(target.parent.iterdir()) == []
