"""Peak memory of `python -m rtgel compare` against the sizes of the datasets it compares.

Run: python benchmarks/bench_compare_memory.py [--datasets N] [--mib M] [--workdir DIR]. Builds two
synthetic results folders A and B of N NetCDF datasets of about M MiB each (default 20 of 20 MiB;
B differs from A in every other dataset, so the comparison finds differences and exits 1) and their
archives (rtgel.archive.write_archive), then runs `python -m rtgel compare A B` in a child process on
the folders and on the archives and prints the child's peak resident memory (its own rusage, from
os.wait4) beside the total size of the datasets and the size of the largest one, and the peak of a
child that only imports what compare imports (the floor), and the child's wall time. Reading one
dataset per side at a time keeps the peak above the floor by a multiple of the largest dataset (the
pair, the bytes of the one being decoded, the comparison's float temporaries of one variable), the
same for 5 datasets as for 20; reading every dataset first put it above the total.

The child imports rtgel as this process would (PYTHONPATH, else the installed package): run with
PYTHONPATH=<checkout> to measure that checkout's code. With --workdir the synthetic sets are kept
there and reused by the next run (default: a temporary folder, removed at the end).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr

from rtgel.archive import write_archive
from rtgel.datasets import write_dataset

MIB = 1 << 20
#: What the child imports before it reads anything: its floor of resident memory.
IMPORTS = "import netCDF4, pandas, xarray, rtgel.compare, rtgel.cli.archive"


def synthetic_dataset(index: int, mib: float, perturb: float) -> xr.Dataset:
    """A synthetic stand-in for a workflow dataset: a smooth float64 field (h, x) and an int8 flag, about `mib` MiB."""
    nh = 64
    nx = max(1, int(mib * MIB / (9 * nh)))  # 8 bytes of the field and 1 of the flag per point
    h = np.linspace(0.5, 2.0, nh)
    x = np.linspace(0.0, 1.0, nx)
    field = 1 + 0.3 * np.outer(h, x) ** (1 + 0.01 * index) * (1 + perturb)
    return xr.Dataset(
        {
            "field": (("h", "x"), field, {"units": "1", "long_name": "synthetic smooth field"}),
            "flag": (("h", "x"), (np.arange(nh * nx) % 3).astype(np.int8).reshape(nh, nx), {"units": "1", "long_name": "synthetic flag"}),
        },
        coords={
            "h": ("h", h, {"units": "1", "long_name": "synthetic coordinate h"}),
            "x": ("x", x, {"units": "1", "long_name": "synthetic coordinate x"}),
        },
        attrs={"title": f"synthetic benchmark dataset {index}"},
    )


def build(workdir: Path, count: int, mib: float) -> dict[str, Path]:
    """Folders A, B (results/synthetic/synthetic_NN.nc) and their archives, made once per (count, mib)."""
    tag = workdir / f"synthetic_{count}x{mib:g}MiB"
    sides = {"A folder": tag / "A", "B folder": tag / "B", "A archive": tag / "A.tar.gz", "B archive": tag / "B.tar.gz"}
    if all(p.exists() for p in sides.values()):
        return sides
    for side in "AB":
        root = sides[f"{side} folder"]
        files = []
        for i in range(count):
            perturb = 1e-3 if side == "B" and i % 2 else 0.0
            rel = Path("results/synthetic") / f"synthetic_{i:02d}.nc"
            write_dataset(synthetic_dataset(i, mib, perturb), root / rel, rule="synthetic_benchmark")
            files.append(rel)
        write_archive(sides[f"{side} archive"], files, name=f"synthetic-{side}", config={"synthetic": True}, root=root)
    return sides


def peak_rss(cmd, cwd, log) -> tuple[int, int, float]:
    """(exit code, peak resident memory in bytes, wall s) of one child process, from its own rusage."""
    start = time.perf_counter()
    with open(log, "w") as out:
        proc = subprocess.Popen(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    return proc.returncode, usage.ru_maxrss * 1024, time.perf_counter() - start  # Linux reports ru_maxrss in kilobytes


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--datasets", type=int, default=20, help="datasets per side (default 20)")
    parser.add_argument("--mib", type=float, default=20.0, help="size of each dataset in MiB (default 20)")
    parser.add_argument("--workdir", help="keep (and reuse) the synthetic sets here (default: a temporary folder)")
    args = parser.parse_args(argv)

    with tempfile.TemporaryDirectory(prefix="bench_compare_memory_") as tmp:
        workdir = Path(args.workdir).resolve() if args.workdir else Path(tmp)
        workdir.mkdir(parents=True, exist_ok=True)
        sides = build(workdir, args.datasets, args.mib)
        sizes = [p.stat().st_size for p in sorted((sides["A folder"] / "results").rglob("*.nc"))]
        sizes += [p.stat().st_size for p in sorted((sides["B folder"] / "results").rglob("*.nc"))]
        code = subprocess.run([sys.executable, "-c", "import rtgel; print(rtgel.__file__)"], capture_output=True, text=True).stdout.strip()
        print(f"rtgel of the child: {code}")
        print(f"datasets: {args.datasets} per side, largest {max(sizes) / MIB:.1f} MiB, "
              f"total {sum(sizes) / MIB:.1f} MiB (both sides), "
              f"archives {sides['A archive'].stat().st_size / MIB:.1f} + {sides['B archive'].stat().st_size / MIB:.1f} MiB")
        rc, floor, _ = peak_rss([sys.executable, "-c", IMPORTS], workdir, workdir / "imports.log")
        print(f"peak RSS of the imports alone: {floor / MIB:.0f} MiB")
        for kind in ("folder", "archive"):
            cmd = [sys.executable, "-m", "rtgel", "compare", str(sides[f"A {kind}"]), str(sides[f"B {kind}"]),
                   "--config", os.devnull, "-o", str(workdir / f"report_{kind}.md")]
            rc, peak, wall = peak_rss(cmd, workdir, workdir / f"compare_{kind}.log")
            if rc not in (0, 1):
                print((workdir / f"compare_{kind}.log").read_text()[-3000:], file=sys.stderr)
                raise SystemExit(f"compare of the {kind}s exited {rc}")
            print(f"compare {kind}s: exit {rc}, peak RSS {peak / MIB:.0f} MiB = imports + {(peak - floor) / MIB:.0f} MiB "
                  f"= {(peak - floor) / max(sizes):.1f} x the largest dataset, {(peak - floor) / sum(sizes):.2f} x the total; "
                  f"{wall:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
