"""Start-up cost of the workflow: a no-op `snakemake figures` beside Snakemake's own (target <= 1.5 s).

Run: python benchmarks/bench_startup.py [--workdir DIR] [--repeat N] [--instructions]. Prints, as the
median and best of N interleaved runs, the wall and CPU seconds (user + system of the child process) of

- a no-op `snakemake figures` of this workflow in DIR (a finished run of the tests' tiny config: made
  there first when DIR has none, which takes a few minutes; default .bench_startup/);
- a no-op run of a one-rule Snakefile: Snakemake's own start-up, parse and DAG, without rtgel;

and, measured inside one process, what the Snakefile adds at parse time: importing the rtgel modules
it imports, reading the config file (beside Snakemake's reader, which it replaces), the schema checks
and the cross-checks (docs/design.md#start-up). The wall time depends on what else runs on the
machine; the CPU times and the ratio to Snakemake's own are the figures to compare across machines.

With --instructions it also counts the instructions each of the two no-ops executes (valgrind
--tool=callgrind, one run each, about a minute or two: valgrind runs Python some 50 times slower),
which, unlike the times, do not depend on the machine's load, and the wall time their ratio predicts
on the idle machine the target was set on (TARGET_OWN_S times the ratio).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET_S = 1.5
#: Snakemake's own one-rule no-op on the idle machine the target was set on (wall s): the ratio the
#: target stands for on a loaded or another machine is TARGET_S / TARGET_OWN_S.
TARGET_OWN_S = 1.34
TRIVIAL_SNAKEFILE = 'rule all:\n    input: "done.txt"\n\n\nrule done:\n    output: "done.txt"\n    shell: "touch {output}"\n'


#: The children's environment: as a user's shell has it, without PYTHONDONTWRITEBYTECODE (set on some
#: development machines), which would make every start-up compile rtgel's modules again (no
#: __pycache__ for an editable install) and measure that rather than the start-up.
CHILD_ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def child_run(cmd, cwd):
    """(wall s, CPU s) of one child process (its user + system time from the OS)."""
    before = os.times()
    t = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=CHILD_ENV)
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
    # no --configfile: the Snakefile reads the working folder's config.yaml, once, as a
    # user's run reads theirs (--configfile would have Snakemake read and merge it a second time)
    args = ["figures", "-s", str(ROOT / "Snakefile")]
    dry = subprocess.run(snakemake_cmd(workdir, *args, "-n"), capture_output=True, text=True, env=CHILD_ENV)  # also compiles rtgel once
    if "Nothing to be done" not in dry.stdout + dry.stderr:
        print(f"making the tiny run in {workdir} (a few minutes)...", flush=True)
        run = subprocess.run(snakemake_cmd(workdir, *args), capture_output=True, text=True)
        if run.returncode != 0:
            raise SystemExit(f"the tiny run failed:\n{run.stderr[-3000:]}")
    return args


def parse_parts(config_path: Path, memo_dir: Path):
    """CPU seconds of what the Snakefile does before Snakemake builds the DAG, in this process (numpy
    and pandas imported first: Snakemake imports them itself). The schema check is timed twice: in
    full (a new config, or the first start-up) and as a no-op run takes it, from its memo."""
    import copy

    import numpy  # noqa: F401
    import pandas  # noqa: F401
    from snakemake.common.configfile import load_configfile

    parts = {}
    t = time.process_time()
    import rtgel.config  # (what the Snakefile and workflow/rules/common.smk import)
    import rtgel.config_values
    import rtgel.runs  # noqa: F401

    parts["import rtgel modules"] = time.process_time() - t
    t = time.process_time()
    raw = rtgel.config_values.read_config_file(config_path)
    parts["config file read (libyaml, keys written twice refused)"] = time.process_time() - t
    cfg, remembered = copy.deepcopy(raw), copy.deepcopy(raw)
    schema_memo = memo_dir / "bench-schema.json"
    schema_memo.unlink(missing_ok=True)
    for name, step in [("config file read by Snakemake's reader (yte), as `configfile:` read it",
                        lambda: load_configfile(config_path)),
                       ("schema checks + defaults, in full (imports jsonschema)",
                        lambda: rtgel.config_values.apply_schema(cfg, memo=schema_memo)),
                       ("schema checks + defaults, remembered (a no-op run)",
                        lambda: rtgel.config_values.apply_schema(remembered, memo=schema_memo)),
                       ("cross-checks and job sizes", lambda: rtgel.config.check_config(
                           remembered, colour_memo=memo_dir / "rtgel-colours.json", schema_memo=schema_memo))]:
        t = time.process_time()
        step()
        parts[name] = time.process_time() - t
    schema_memo.unlink(missing_ok=True)
    return parts


def instructions(cmds_and_folders) -> list[int]:
    """The instructions each command executes, counted by valgrind's callgrind (the commands run side
    by side: the counts do not depend on the load). Each must be a no-op run, as child_run checks."""
    if shutil.which("valgrind") is None:
        raise SystemExit("--instructions needs valgrind (Debian: apt-get install valgrind)")
    with tempfile.TemporaryDirectory() as out:
        procs = []
        for k, (cmd, cwd) in enumerate(cmds_and_folders):
            counts = Path(out, f"callgrind.{k}")
            full = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={counts}", *map(str, cmd)]
            procs.append((subprocess.Popen(full, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                           env=CHILD_ENV), counts, cmd))
        totals = []
        for proc, counts, cmd in procs:
            stdout, stderr = proc.communicate()
            if proc.returncode != 0 or "Nothing to be done" not in stdout + stderr:
                raise SystemExit(f"{' '.join(map(str, cmd))} under valgrind: not a no-op run:\n{stderr[-3000:]}")
            match = re.search(r"^summary: (\d+)$", counts.read_text(), flags=re.MULTILINE)
            totals.append(int(match.group(1)))
        return totals


def summary(label, runs):
    walls, cpus = [w for w, _ in runs], [c for _, c in runs]
    print(f"{label}: wall median {statistics.median(walls):.2f} s (best {min(walls):.2f}), "
          f"CPU median {statistics.median(cpus):.2f} s (best {min(cpus):.2f})")
    return statistics.median(walls), statistics.median(cpus)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workdir", type=Path, default=ROOT / ".bench_startup")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--instructions", action="store_true",
                        help="also count both no-ops' instructions with valgrind's callgrind (a minute or two)")
    opts = parser.parse_args()
    args = tiny_run(opts.workdir.resolve())
    with tempfile.TemporaryDirectory() as trivial:
        Path(trivial, "Snakefile").write_text(TRIVIAL_SNAKEFILE)
        own_args = ["-s", str(Path(trivial, "Snakefile"))]
        subprocess.run(snakemake_cmd(trivial, *own_args), check=True, capture_output=True, env=CHILD_ENV)
        own, ours = [], []
        for _ in range(opts.repeat):  # interleaved, so that a change of the machine's load hits both
            own.append(child_run(snakemake_cmd(trivial, *own_args), trivial))
            ours.append(child_run(snakemake_cmd(opts.workdir, *args), ROOT))
        if opts.instructions:
            own_ir, ours_ir = instructions([(snakemake_cmd(trivial, *own_args), trivial),
                                            (snakemake_cmd(opts.workdir, *args), ROOT)])
    print(f"{opts.repeat} runs each (load average {os.getloadavg()[0]:.1f}):")
    if "PYTHONDONTWRITEBYTECODE" in os.environ:
        print("  (PYTHONDONTWRITEBYTECODE is set here; the runs leave it out, as a user's shell does)")
    own_wall, own_cpu = summary("Snakemake's own (one-rule Snakefile, no-op)", own)
    wall, cpu = summary("no-op `snakemake figures`", ours)
    print(f"  target <= {TARGET_S} s wall on an idle machine: {wall:.2f} s here, {'met' if wall <= TARGET_S else 'not met here'}")
    print(f"  ratio to Snakemake's own: wall {wall / own_wall:.2f}, CPU {cpu / own_cpu:.2f}; the target's ratio on the "
          f"machine it was set on (Snakemake's own no-op {TARGET_OWN_S} s): <= {TARGET_S / TARGET_OWN_S:.2f}")
    if opts.instructions:
        ratio = ours_ir / own_ir
        print(f"instructions (callgrind): Snakemake's own {own_ir / 1e9:.3f}e9, no-op `snakemake figures` {ours_ir / 1e9:.3f}e9, "
              f"ratio {ratio:.3f}; on the idle machine the target was set on that predicts {TARGET_OWN_S * ratio:.2f} s "
              f"(target <= {TARGET_S} s: a ratio <= {TARGET_S / TARGET_OWN_S:.3f})")
    print("parse-time parts of the Snakefile (CPU s, one process):")
    for name, seconds in parse_parts(opts.workdir / "config.yaml", opts.workdir / ".snakemake").items():
        print(f"  {name}: {seconds:.3f}")


if __name__ == "__main__":
    main()
