"""The workflow on a real one-node SLURM cluster through snakemake-executor-plugin-slurm.

A session fixture installs Debian's SLURM packages if needed and starts munged, slurmctld and
slurmd on 127.0.0.1 (tests/slurm/cluster.sh), then stops them by PID at the end. Needs root and
apt (or the packages already installed); skipped with the reason otherwise, or when
RTGEL_SKIP_SLURM=1. The jobs run on this machine, so they see the same files and virtualenv.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import xarray as xr
import yaml

from conftest import ROOT, SNAKEFILE, run_snakemake

pytestmark = [pytest.mark.workflow, pytest.mark.slow]

CLUSTER = ROOT / "tests" / "slurm" / "cluster.sh"
PROFILE = ROOT / "profiles" / "slurm"
NODE_MEM_MB = 2000  # RealMemory of the test node; SLURM refuses a job asking for more
TEST_MEM_CAP_MB = 1500
TEST_CPU_CAP = 2
TIMEOUT_S = 1800


def _why_no_cluster() -> str | None:
    if os.environ.get("RTGEL_SKIP_SLURM") == "1":
        return "RTGEL_SKIP_SLURM=1"
    if not sys.platform.startswith("linux"):
        return "the test cluster needs Linux"
    if os.geteuid() != 0:
        return "starting the test SLURM cluster needs root (daemons and /etc/slurm/slurm.conf)"
    have = all(shutil.which(p) for p in ("slurmctld", "slurmd", "munged", "sbatch"))
    if not have and not shutil.which("apt-get"):
        return "SLURM is not installed and apt-get is not available to install it"
    return None


def _sh(*args: str, timeout: float = 600) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", str(CLUSTER), *args], capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="session")
def slurm_cluster(tmp_path_factory):
    """A running one-node cluster for the session; stopped (by PID) afterwards."""
    reason = _why_no_cluster()
    if reason:
        pytest.skip(reason)
    if Path("/etc/slurm/slurm.conf").exists() and shutil.which("sinfo"):
        try:
            answering = subprocess.run(["sinfo"], capture_output=True, timeout=15).returncode == 0
        except subprocess.TimeoutExpired:
            answering = False
        if answering:
            pytest.skip("a SLURM controller is already answering here; not starting a second one next to it")
    inst = _sh("install")
    if inst.returncode != 0:
        pytest.skip(f"could not install the SLURM packages:\n{inst.stderr[-2000:]}")
    state = tmp_path_factory.mktemp("slurm_cluster")
    start = _sh("start", str(state), timeout=120)
    try:
        if start.returncode != 0:
            logs = "".join(
                f"\n--- {p.name}\n{p.read_text()[-1500:]}" for p in sorted(state.glob("*.log"))
            )
            pytest.fail(f"the test cluster did not start:\n{start.stderr}{logs}")
        yield state
    finally:
        _sh("stop", str(state), timeout=60)


def _capped_resource_args() -> list[str]:
    """The profile's per-rule requests, capped to fit the test node (CLI values replace the profile's)."""
    with open(PROFILE / "config.yaml") as f:
        prof = yaml.safe_load(f)
    args: list[str] = []
    res = []
    for rule, values in (prof.get("set-resources") or {}).items():
        for key, value in values.items():
            if key == "mem_mb":
                value = min(int(value), TEST_MEM_CAP_MB)
            elif key == "cpus_per_task":
                value = min(int(value), TEST_CPU_CAP)
            res.append(f"{rule}:{key}={value}")
    if res:
        args += ["--set-resources", *res]
    threads = [f"{rule}={min(int(n), TEST_CPU_CAP)}" for rule, n in (prof.get("set-threads") or {}).items()]
    if threads:
        args += ["--set-threads", *threads]
    default = dict(prof.get("default-resources") or {})
    default["mem_mb"] = min(int(default.get("mem_mb", 1000)), TEST_MEM_CAP_MB)
    args += ["--default-resources", *(f"{k}={v}" for k, v in default.items())]
    return args


def _run_on_slurm(workdir: Path, config: dict, *targets: str) -> subprocess.CompletedProcess:
    workdir.mkdir(parents=True, exist_ok=True)
    cfg_path = workdir / "config.yaml"
    with open(cfg_path, "w") as f:
        yaml.safe_dump(config, f, sort_keys=False)
    cmd = [
        sys.executable, "-m", "snakemake",
        *targets,  # before the options below, whose lists would swallow them
        "-s", str(SNAKEFILE), "-d", str(workdir), "--configfile", str(cfg_path),
        "--workflow-profile", str(PROFILE),
        # no slurmdbd here: sacct would never report a finished job
        "--slurm-status-command", "squeue",
        "--slurm-init-seconds-before-status-checks", "2",
        "--slurm-keep-successful-logs",
        "--latency-wait", "5",
        *_capped_resource_args(),
    ]  # fmt: skip
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT_S)
    if proc.returncode != 0:
        raise AssertionError(f"snakemake on SLURM failed ({proc.returncode}):\n{proc.stdout[-4000:]}\n{proc.stderr[-6000:]}")
    return proc


def _scontrol(jobid: str) -> dict[str, str]:
    out = subprocess.run(["scontrol", "-o", "show", "job", jobid], capture_output=True, text=True, check=True).stdout
    return dict(re.findall(r"(\w[\w/:]*)=(\S*)", out))


def _datasets(results: Path) -> list[Path]:
    return sorted(p.relative_to(results) for p in results.rglob("*.nc"))


def test_workflow_on_slurm_equals_local_run(slurm_cluster, tmp_path, tiny):
    """Every rule job goes through sbatch and completes; the datasets equal a local run's."""
    slurm_dir, local_dir = tmp_path / "slurm", tmp_path / "local"
    proc = _run_on_slurm(slurm_dir, tiny, "all")
    log = proc.stdout + proc.stderr

    # Each remote job was submitted to SLURM, ran there and completed, as the rule it claims to be.
    submitted = re.findall(r"has been submitted with SLURM jobid (\d+) \(log: (\S+)\)", log)
    assert submitted, f"no job went through SLURM:\n{log[-3000:]}"
    ran_rules = set()
    for jobid, logfile in submitted:
        info = _scontrol(jobid)
        assert info.get("JobState") == "COMPLETED", (jobid, info)
        rule = info["Comment"].removeprefix("rule_").split("_wildcards_")[0]
        assert Path(logfile).is_file() and f"rule_{rule}" in Path(logfile).parts, (logfile, rule)
        assert Path(info["WorkDir"]) == slurm_dir
        assert int(info["MinMemoryNode"].rstrip("M")) <= NODE_MEM_MB
        ran_rules.add(rule)
    remote_jobs = re.findall(r"^rule (\w+):$", log, re.M)  # local rules print "localrule"
    assert len(submitted) == len(remote_jobs) and ran_rules == set(remote_jobs), (ran_rules, remote_jobs)
    assert {"shapes", "instability"} | ({"fem"} if "fem" in tiny else set()) <= ran_rules, ran_rules
    assert (slurm_dir / ".snakemake" / "slurm_logs").is_dir()

    # The same config run locally gives the same data.
    run_snakemake(local_dir, tiny, "all")
    local = _datasets(local_dir / "results")
    assert local and _datasets(slurm_dir / "results") == local
    for rel in local:
        with xr.open_dataset(local_dir / "results" / rel) as a, xr.open_dataset(slurm_dir / "results" / rel) as b:
            assert set(a.data_vars) == set(b.data_vars), rel
            # the run's own timings (wall_time, cpu_time in s) differ between any two runs
            timings = [v for v in a.data_vars if v.endswith("_time") and a[v].attrs.get("units") == "s"]
            a, b = a.drop_vars(timings), b.drop_vars(timings)
            # same code on the same machine; the tolerance only admits thread-order rounding in FEM sums
            xr.testing.assert_allclose(a, b, rtol=1e-9, atol=0)
    for rel in sorted(p.relative_to(local_dir / "results") for p in (local_dir / "results").rglob("*.csv")):
        a, b = (pd.read_csv(d / "results" / rel) for d in (local_dir, slurm_dir))
        timings = [c for c in a.columns if c in ("wall_time", "cpu_time", "wall_time_s", "cpu_time_s")]
        pd.testing.assert_frame_equal(a.drop(columns=timings), b.drop(columns=timings), rtol=1e-9, obj=str(rel))
