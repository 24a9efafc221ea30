"""Start-up cost of the workflow: a no-op `snakemake figures` beside Snakemake's own (target <= 1.5 s).

Run: python benchmarks/bench_startup.py [--workdir DIR] [--repeat N]. Prints, as the median and best
of N runs, the wall and CPU seconds (user + system of the child process) of

- a no-op `snakemake figures` of this workflow in DIR (a finished run of the tests' tiny config: made
  there first when DIR has none, which takes a few minutes; default .bench_startup/);
- a no-op run of a one-rule Snakefile: Snakemake's own start-up, parse and DAG, without rtgel;

and, measured inside one process, what the Snakefile adds at parse time: importing the rtgel modules
it imports, re-reading the config file (duplicate keys), the schema checks and the cross-checks
(docs/design.md#start-up). The wall time depends on what else runs on the machine; the CPU times and
the ratio to Snakemake's own are the figures to compare across machines.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET_S = 1.5
TRIVIAL_SNAKEFILE = 'rule all:\n    input: "done.txt"\n\n\nrule done:\n    output: "done.txt"\n    shell: "touch {output}"\n'


def child_run(cmd, cwd):
    """(wall s, CPU s) of one child process (its user + system time from the OS)."""
    before = os.times()
    t = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - t
    after = os.times()
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(map(str, cmd))} failed:\n{proc.stderr[-3000:]}")
    if "Nothing to be done" not in proc.stdout + proc.stderr:
        raise SystemExit(f"not a no-op run in {cwd}:\n{proc.stderr[-3000:]}")
    return wall, (after.children_user - before.children_user) + (after.children_system - before.children_system)


def snakemake_cmd(workdir, *args):
    return [sys.executable, "-m", "snakemake", "--cores", "1", "-d", str(workdir), *args]


def tiny_run(workdir: Path):
    """A finished `figures` run of the tests' tiny config in `workdir` (made once)."""
    sys.path.insert(0, str(ROOT / "tests"))
    import yaml
    from conftest import tiny_config

    workdir.mkdir(parents=True, exist_ok=True)
    cfg = workdir / "config.yaml"
    if not cfg.exists():
        cfg.write_text(yaml.safe_dump(tiny_config(), sort_keys=False))
    args = ["figures", "-s", str(ROOT / "Snakefile"), "--configfile", str(cfg)]  # the target first: --configfile takes a list
    dry = subprocess.run(snakemake_cmd(workdir, *args, "-n"), capture_output=True, text=True)
    if "Nothing to be done" not in dry.stdout + dry.stderr:
        print(f"making the tiny run in {workdir} (a few minutes)...", flush=True)
        run = subprocess.run(snakemake_cmd(workdir, *args), capture_output=True, text=True)
        if run.returncode != 0:
            raise SystemExit(f"the tiny run failed:\n{run.stderr[-3000:]}")
    return args


def parse_parts(config_path: Path, colour_memo: Path):
    """CPU seconds of what the Snakefile does before Snakemake builds the DAG, in this process (numpy
    and pandas imported first: Snakemake imports them itself)."""
    import numpy  # noqa: F401
    import pandas  # noqa: F401
    import yaml

    parts = {}
    t = time.process_time()
    import rtgel.archive  # noqa: F401  (what workflow/rules/common.smk imports)
    import rtgel.config
    import rtgel.config_values
    import rtgel.runs  # noqa: F401

    parts["import rtgel modules"] = time.process_time() - t
    cfg = yaml.safe_load(config_path.read_text())
    for name, step in [("config file re-read", lambda: rtgel.config_values.check_config_files([config_path])),
                       ("schema checks + defaults", lambda: rtgel.config_values.apply_schema(cfg)),
                       ("cross-checks and job sizes", lambda: rtgel.config.check_config(cfg, colour_memo=colour_memo))]:
        t = time.process_time()
        step()
        parts[name] = time.process_time() - t
    return parts


def summary(label, runs):
    walls, cpus = [w for w, _ in runs], [c for _, c in runs]
    print(f"{label}: wall median {statistics.median(walls):.2f} s (best {min(walls):.2f}), "
          f"CPU median {statistics.median(cpus):.2f} s (best {min(cpus):.2f})")
    return statistics.median(walls), statistics.median(cpus)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workdir", type=Path, default=ROOT / ".bench_startup")
    parser.add_argument("--repeat", type=int, default=5)
    opts = parser.parse_args()
    args = tiny_run(opts.workdir.resolve())
    with tempfile.TemporaryDirectory() as trivial:
        Path(trivial, "Snakefile").write_text(TRIVIAL_SNAKEFILE)
        own_args = ["-s", str(Path(trivial, "Snakefile"))]
        subprocess.run(snakemake_cmd(trivial, *own_args), check=True, capture_output=True)
        own = [child_run(snakemake_cmd(trivial, *own_args), trivial) for _ in range(opts.repeat)]
    ours = [child_run(snakemake_cmd(opts.workdir, *args), ROOT) for _ in range(opts.repeat)]
    print(f"{opts.repeat} runs each (load average {os.getloadavg()[0]:.1f}):")
    own_wall, own_cpu = summary("Snakemake's own (one-rule Snakefile, no-op)", own)
    wall, cpu = summary("no-op `snakemake figures`", ours)
    print(f"  ratio to Snakemake's own: wall {wall / own_wall:.2f}, CPU {cpu / own_cpu:.2f}; target <= {TARGET_S} s wall "
          f"on an idle machine: {'met' if wall <= TARGET_S else 'not met here'}")
    print("parse-time parts of the Snakefile (CPU s, one process):")
    for name, seconds in parse_parts(opts.workdir / "config.yaml", opts.workdir / ".snakemake/rtgel-colours.json").items():
        print(f"  {name}: {seconds:.3f}")


if __name__ == "__main__":
    main()
