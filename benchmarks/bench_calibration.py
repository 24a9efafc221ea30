"""Timings of fit-drops (200 drops, with the interval) and predict, once the FEM dataset exists.

The drop files are made here from the FEM surface itself (Fig. 2 conditions, G = 224 Pa, 3% noise, seed 7):
200 drops with h0/l_c uniform in [0.5, 2.1], at one speed step (1200 rpm: 200 rows) and at the six steps of
Fig. 2C (600-1600 rpm: 1200 rows). Each command runs in-process through its argparse entry (file reading,
dataset reading and the fit or prediction included, the Python start-up and imports not); the best of
REPEATS runs is printed as wall time and CPU time (on a shared machine the CPU time is the steadier one).
Usage: python benchmarks/bench_calibration.py [FEM.nc] (default results/fem/lambda_alpha.nc, else the test copy
of a default run's family, tests/data/calibration/lambda_alpha_default.nc).
"""

from __future__ import annotations

import contextlib
import io
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from rtgel import calibration, params
from rtgel.cli import main

ROOT = Path(__file__).resolve().parents[1]
_WORKFLOW_FEM = ROOT / "results/fem/lambda_alpha.nc"
FEM = sys.argv[1] if len(sys.argv) > 1 else str(_WORKFLOW_FEM if _WORKFLOW_FEM.is_file() else ROOT / "tests/data/calibration/lambda_alpha_default.nc")
REPEATS = 5
LIMIT_S = 0.5


def drop_file(path, steps, n=200, seed=7):
    exp = params.Experiment(0.021, 1030.0, 0.0636, 400.0)
    surface = calibration.FemSurface.from_file(FEM)
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.5, 2.1, n)
    with open(path, "w") as f:
        f.write("# SYNTHETIC benchmark drops (FEM surface, G = 224 Pa, 3% noise)\ndrop,omega2_rpm,h0_over_lc,h_over_lc\n")
        for i, xi in enumerate(x):
            x_obs = xi * (1 + 0.03 * rng.standard_normal())
            for w in steps:
                a = exp.rho_kg_per_m3 * float(params.acceleration_jump(exp.R_m, exp.omega1_rpm, w)) * exp.lc_m * xi / 224.0
                y = xi * float(surface.stretch(np.array([xi]), np.array([a]))[0])
                f.write(f"d{i},{w:g},{x_obs:.6f},{y * (1 + 0.03 * rng.standard_normal()):.6f}\n")


def best_time(argv):
    wall, cpu = [], []
    for _ in range(REPEATS):
        w0, c0 = time.perf_counter(), time.process_time()
        with contextlib.redirect_stdout(io.StringIO()) as out, contextlib.redirect_stderr(io.StringIO()):
            code = main(argv)
        wall.append(time.perf_counter() - w0)
        cpu.append(time.process_time() - c0)
        if code != 0:
            raise RuntimeError(f"{argv} failed")
    return min(wall), min(cpu), out.getvalue()


def report(name, argv):
    wall, cpu, out = best_time(argv)
    verdict = "ok" if cpu <= LIMIT_S else "OVER"
    print(f"{name}: wall {wall:.3f} s, CPU {cpu:.3f} s (limit {LIMIT_S} s: {verdict})")
    return out


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        one, six = Path(tmp) / "one_step.csv", Path(tmp) / "six_steps.csv"
        drop_file(one, [1200.0])
        drop_file(six, [600.0, 800.0, 1000.0, 1200.0, 1400.0, 1600.0])
        common = ["--rho", "1030", "--fem", FEM, "--json"]
        report("fit-drops, 200 drops x 1 step (200 rows)", ["fit-drops", str(one), *common])
        report("fit-drops, 200 drops x 6 steps (1200 rows)", ["fit-drops", str(six), *common])
    report("predict, forward (Fig. 1: VPS-8, G = 42.96 Pa)", ["predict", "--G", "42.96", "--omega2", "1000", "--fem", FEM, "--json"])
    report("predict, inverse (median hair 0.8 mm)", ["predict", "--G", "42.96", "--target-median-h-mm", "0.8", "--fem", FEM, "--json"])
