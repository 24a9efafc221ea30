"""Time one lambda(alpha) curve of the FEM stage (issue 3's performance target).

One drop (default h0/l_c = 1), alpha from 0 to 12 in steps of 0.25 (49 output points), the
default mesh of config.yaml, one thread (NGSolve and BLAS). Prints the time of the curve
(best of --repeat runs, wall and CPU), Newton iterations and factorisations per output point,
and the ratio to the floor: one Jacobian assembly plus one factorisation per output point, timed
on the same mesh. Not a test: run it by hand,

    python benchmarks/bench_fem_curve.py [--h0 1.0] [--repeat 3]
"""

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import argparse  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import ngsolve as ng  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

from rtgel.config import settings_from_config  # noqa: E402
from rtgel.fem.cell import build_cell  # noqa: E402
from rtgel.fem.continuation import continuation  # noqa: E402
from rtgel.fem.curves import alpha_grid  # noqa: E402
from rtgel.fem.neohooke import NeoHookeanCell  # noqa: E402
from rtgel.pendant import pendant_drop  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--h0", type=float, default=1.0)
    ap.add_argument("--alpha-max", type=float, default=12.0)
    ap.add_argument("--alpha-step", type=float, default=0.25)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())["fem"]
    spec, newton, cont = settings_from_config(cfg)
    ng.SetNumThreads(1)
    drop = pendant_drop(args.h0)
    alphas = alpha_grid(args.alpha_max, args.alpha_step)

    best = None
    for _ in range(args.repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        with ng.TaskManager():
            cell = build_cell(drop.r, drop.z, cfg["film_height"], cfg.get("cell_radius"), spec)
            problem = NeoHookeanCell(cell, newton)
            w1, c1 = time.perf_counter(), time.process_time()
            curve = continuation(problem, alphas, cont)
        w2, c2 = time.perf_counter(), time.process_time()
        run = dict(wall=w2 - w0, cpu=c2 - c0, setup_wall=w1 - w0, setup_cpu=c1 - c0, curve=curve, problem=problem)
        if best is None or run["cpu"] < best["cpu"]:
            best = run

    curve, problem = best["curve"], best["problem"]
    n = len(alphas)
    # the floor: one assembly + one factorisation per output point, timed at the final state
    reps = 10
    with ng.TaskManager():
        t = time.process_time()
        for _ in range(reps):
            problem.factorise()
        t_fact = (time.process_time() - t) / reps
        t = time.process_time()
        for _ in range(reps):
            problem.residual()
        t_res = (time.process_time() - t) / reps
    floor = n * t_fact
    status = curve.array("status")
    print(f"drop h0/l_c = {args.h0}, alpha 0..{args.alpha_max} step {args.alpha_step}: {n} output points")
    print(f"mesh: {problem.cell.mesh.ne} triangles, {problem.fes.ndof} dofs (P{spec.order}/P{spec.order - 1}), one thread")
    print(f"curve: {best['cpu']:.2f} s CPU ({best['wall']:.2f} s wall), of which mesh+setup {best['setup_cpu']:.2f} s CPU  [best of {args.repeat}]")
    print(f"converged points: {int(np.sum(status == 0))}/{n}; {curve.message}")
    print(f"continuation steps {curve.steps} (failed {curve.failed_steps}, tip-controlled {curve.tip_steps})")
    print(f"Newton iterations per output point: {np.mean(curve.array('newton_iterations')[1:]):.2f} "
          f"(all steps: {curve.residual_evaluations / n:.2f} residuals, {curve.factorisations / n:.2f} factorisations per point)")
    print(f"one assembly + factorisation: {1e3 * t_fact:.1f} ms CPU; one residual: {1e3 * t_res:.1f} ms CPU")
    print(f"floor (one assembly + one factorisation per output point): {floor:.2f} s; ratio curve/floor = {best['cpu'] / floor:.2f}")
    print(f"target <= 3 s per curve on one core: {'met' if best['cpu'] <= 3.0 else 'missed'} (CPU time)")


if __name__ == "__main__":
    main()
