"""Measure what each rule's job really uses, to set profiles/slurm/config.yaml.

Runs the workflow once (local, in a temporary folder, on config.yaml or --configfile), then reruns
each rule's jobs one at a time (`snakemake -f <output>`, one core) while sampling the whole process
tree every 20 ms: wall time, CPU time, and the peak of the summed RSS (what a SLURM memory cgroup
counts: the job's Snakemake process plus the rule's script). Prints one line per job and the
largest figures per rule.

    python benchmarks/rule_resources.py [--configfile FILE] [--rules shapes fem ...] [--threads N]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAGE = os.sysconf("SC_PAGE_SIZE")
TICK = os.sysconf("SC_CLK_TCK")


def _children() -> dict[int, list[int]]:
    kids = defaultdict(list)
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
                kids[ppid].append(int(d))
            except (OSError, IndexError, ValueError):
                pass
    return kids


def _tree(pid: int) -> list[int]:
    kids, out, todo = _children(), [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        todo += kids.get(p, [])
    return out


def _rss_bytes(pid: int) -> int:
    try:
        with open(f"/proc/{pid}/statm") as f:
            return int(f.read().split()[1]) * PAGE
    except OSError:
        return 0


def measure(cmd: list[str]) -> dict:
    """Wall time, CPU time (children included) and peak summed RSS of cmd's process tree."""
    t0 = time.perf_counter()
    before = os.times()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    peak = 0
    while proc.poll() is None:
        peak = max(peak, sum(_rss_bytes(p) for p in _tree(proc.pid)))
        time.sleep(0.02)
    err = proc.stderr.read()
    wall = time.perf_counter() - t0
    after = os.times()
    cpu = (after.children_user - before.children_user) + (after.children_system - before.children_system)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{err[-3000:]}")
    return {"wall_s": wall, "cpu_s": cpu, "peak_rss_mb": peak / 2**20}


def snakemake(workdir: Path, configfile: Path, *args: str) -> list[str]:
    return [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-d", str(workdir),
            "--configfile", str(configfile), *args]  # fmt: skip


def jobs_by_rule(workdir: Path, configfile: Path) -> dict[str, list[str]]:
    """rule -> the first output of each of its jobs, from a forced dry run of `all`."""
    out = subprocess.run(snakemake(workdir, configfile, "-n", "-F", "--quiet", "all", "--summary"),
                         capture_output=True, text=True, check=True).stdout  # fmt: skip
    by_rule = defaultdict(list)
    for line in out.splitlines():
        cols = line.split("\t")
        if len(cols) > 2 and cols[0] != "output_file" and cols[2] not in ("-", ""):
            by_rule[cols[2]].append(cols[0])
    return by_rule


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--configfile", type=Path, default=ROOT / "config.yaml")
    ap.add_argument("--rules", nargs="*", help="only these rules")
    ap.add_argument("--threads", type=int, default=1, help="cores for the measured jobs")
    ap.add_argument("--max-jobs-per-rule", type=int, default=3)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="rtgel-resources-") as tmp:
        work = Path(tmp)
        cfg = args.configfile.resolve()
        t = measure(snakemake(work, cfg, "--cores", "2", "all"))
        print(f"full run on 2 cores: {t['wall_s']:.1f} s")
        rules = jobs_by_rule(work, cfg)
        print(f"{'rule':28s} {'output':44s} {'wall s':>8s} {'cpu s':>8s} {'peak MB':>8s}")
        worst = {}
        for rule, outputs in sorted(rules.items()):
            if args.rules and rule not in args.rules:
                continue
            for target in outputs[: args.max_jobs_per_rule]:
                m = measure(snakemake(work, cfg, "--cores", str(args.threads), "-f", target))
                print(f"{rule:28s} {target[-44:]:44s} {m['wall_s']:8.1f} {m['cpu_s']:8.1f} {m['peak_rss_mb']:8.0f}")
                w = worst.setdefault(rule, dict(m))
                for k in m:
                    w[k] = max(w[k], m[k])
        base = measure(snakemake(work, cfg, "--cores", "1", "-n", "all"))
        print(f"\nSnakemake alone (a dry run): {base['wall_s']:.1f} s, {base['peak_rss_mb']:.0f} MB")
        print("largest per rule:")
        for rule, w in worst.items():
            print(f"  {rule:28s} wall {w['wall_s']:7.1f} s  cpu {w['cpu_s']:7.1f} s  peak {w['peak_rss_mb']:6.0f} MB")


if __name__ == "__main__":
    main()
