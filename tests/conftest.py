"""Shared fixtures: running the workflow on a tiny configuration in a temporary folder."""

from __future__ import annotations

import copy
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SNAKEFILE = ROOT / "Snakefile"


def load_config() -> dict:
    """The shipped config.yaml."""
    with open(ROOT / "config.yaml") as f:
        return yaml.safe_load(f)


def overlaid_config(overlay: Path) -> dict:
    """The shipped config.yaml with an overlay (configs/*.yaml) merged over it, as `--configfile` merges
    it (snakemake.utils.update_config)."""
    from snakemake.utils import update_config

    cfg = load_config()
    update_config(cfg, yaml.safe_load(Path(overlay).read_text()))
    return cfg


def tiny_config() -> dict:
    """The shipped config cut down so that the whole workflow runs in seconds.

    Stages that need more than this shrink their own sections in TINY_OVERRIDES below.
    """
    cfg = copy.deepcopy(load_config())
    cfg["shapes"]["h0_over_lc"] = [0.5, 1.0]
    cfg["shapes"]["include_stability_limit"] = False
    cfg["shapes"]["n_profile_points"] = 41
    cfg["instability"]["n_omega1"] = 5
    cfg["plotting"]["dpi"] = 60
    if "fem" in cfg:  # a coarse mesh and a short alpha range: a few seconds per drop
        cfg["fem"]["mesh"].update(maxh_rel=0.3, maxh_max=0.4, refine_foot=0.5, refine_tip=0.5)
        cfg["fem"].update(alpha_max=2.0, alpha_step=0.5, save_alpha=[2.0])
        cfg["fit"]["fem_alpha_range"] = [0.0, 2.0]
    if "eq3_bias" in cfg:  # two small patterns below the tiny FEM surface's end (alpha~ ~ 0.9)
        cfg["eq3_bias"].update(n=[100], alpha_tilde_min=0.3, n_alpha_tilde=2, seeds=1)
    if "sensitivity" in cfg:  # one variant of one drop: one more tiny FEM job
        cfg["sensitivity"].update(h0_over_lc=[1.0], variants=[{"name": "gent_20", "fem": {"material": {"law": "gent", "J_m": 20.0}}}])
    if "fem3d" in cfg:  # one drop, one step, a coarse wedge: seconds
        cfg["fem3d"].update(h0_over_lc=[1.0], alpha_max=1.0, alpha_step=1.0)
        cfg["fem3d"]["mesh"] = dict(h_drop_rel=0.3, h_min=0.1, h_max=0.4, h_film=0.6)
    return cfg


def run_snakemake(workdir: Path, config: dict, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    """Run Snakemake on `config` with `workdir` as working folder; returns the finished process."""
    workdir.mkdir(parents=True, exist_ok=True)
    cfg_path = workdir / "config.yaml"
    with open(cfg_path, "w") as f:
        yaml.safe_dump(config, f, sort_keys=False)
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(SNAKEFILE),
        "-d",
        str(workdir),
        "--configfile",
        str(cfg_path),
        "--cores",
        "2",
        *args,
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake failed ({proc.returncode}):\n{proc.stdout[-4000:]}\n{proc.stderr[-4000:]}")
    return proc


@pytest.fixture
def tiny():
    """A fresh copy of the tiny configuration."""
    return tiny_config()


@pytest.fixture(scope="module")
def one_ngsolve_thread():
    """NGSolve's task manager on one thread for a module's solves, as the FEM jobs run by default
    (fem.threads: 1); the FEM test modules ask for it with pytest.mark.usefixtures."""
    import ngsolve as ng

    ng.SetNumThreads(1)
