"""Time one lambda(alpha) curve of the FEM stage per mixed element (fem.element, rtgel.fem.neohooke).

One drop (default h0/l_c = 1), alpha from 0 to 12 in steps of 0.25 (49 output points), the
default mesh of config.yaml, one thread (NGSolve and BLAS), for Taylor-Hood and for
p2bubble_p1disc condensed (and, with --uncondensed, uncondensed; with --adapt, condensed with the
refinement of config.yaml fem.adapt, rtgel.fem.adapt). The curves go on past their last
valid point (stop_at_invalid off), so both elements solve the same alphas. Prints per element the
time of the curve (best of --repeat runs, wall and CPU), the share of it spent on validity and
stability tracking (rtgel.fem.validity), the dofs (total and factorised), Newton iterations and
factorisations per output point, the refinements and final dofs, the ratio to its own floor (one
Jacobian assembly plus one factorisation per output point, timed on the mesh each point was solved
on), the last valid alpha, and the ratio of its CPU time to Taylor-Hood's. Not a test: run it by hand,

    python benchmarks/bench_fem_curve.py [--h0 1.0] [--repeat 3] [--uncondensed] [--adapt] [--alpha-max 20]
"""

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import ngsolve as ng  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

from rtgel.config import axis_penalty_from_config, material_from_config, settings_from_config  # noqa: E402
from rtgel.fem.adapt import Refiner, adapt_from_config  # noqa: E402
from rtgel.fem.cell import CELL_RADIUS, build_cell  # noqa: E402
from rtgel.fem.continuation import continuation  # noqa: E402
from rtgel.fem.curves import alpha_grid  # noqa: E402
from rtgel.fem.neohooke import NeoHookeanCell  # noqa: E402
from rtgel.pendant import pendant_drop  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


class TimedRefiner(Refiner):
    """A Refiner that times one assembly + factorisation on each mesh before refining it (for the
    floor at each point's own dofs); that time is taken out of the curve's."""

    def __init__(self, settings):
        super().__init__(settings)
        self.factorisation_cpu = {}  # dofs -> CPU s of one assembly + factorisation
        self.excluded_cpu = 0.0

    def _refine_once(self, problem, *args):
        t = time.process_time()
        problem.factorise()
        self.factorisation_cpu[problem.fes.ndof] = time.process_time() - t
        self.excluded_cpu += self.factorisation_cpu[problem.fes.ndof]
        return super()._refine_once(problem, *args)


def time_curve(drop, alphas, cfg, element, condense, repeat, adapt=False):
    """The best of `repeat` runs (by CPU time) of one curve with this element, from meshing on."""
    spec, newton, cont = settings_from_config(cfg)
    cont = dataclasses.replace(cont, stop_at_invalid=False)
    best = None
    for _ in range(repeat):
        refiner = TimedRefiner(adapt_from_config(cfg)) if adapt else None
        w0, c0 = time.perf_counter(), time.process_time()
        with ng.TaskManager():
            cell = build_cell(drop.r, drop.z, cfg["film_height"], cfg.get("cell_radius", CELL_RADIUS), spec)
            # the job's law and axis penalty, by keyword (the penalty is not the law's positional slot)
            problem = NeoHookeanCell(cell, newton, element, condense, material=material_from_config(cfg),
                                     axis_penalty=axis_penalty_from_config(cfg))
            w1, c1 = time.perf_counter(), time.process_time()
            curve = continuation(problem, alphas, cont, refiner=refiner)
        w2, c2 = time.perf_counter(), time.process_time()
        excluded = refiner.excluded_cpu if refiner else 0.0
        run = dict(wall=w2 - w0 - excluded, cpu=c2 - c0 - excluded, setup_cpu=c1 - c0, curve=curve, problem=problem,
                   refiner=refiner)
        if best is None or run["cpu"] < best["cpu"]:
            best = run
    return best


def floor_times(problem, reps=10):
    """CPU time of one assembly + factorisation and of one residual, at the problem's final state."""
    with ng.TaskManager():
        t = time.process_time()
        for _ in range(reps):
            problem.factorise()
        t_fact = (time.process_time() - t) / reps
        t = time.process_time()
        for _ in range(reps):
            problem.residual()
        t_res = (time.process_time() - t) / reps
    return t_fact, t_res


def report(name, run, n, repeat, reference_cpu):
    curve, problem = run["curve"], run["problem"]
    q = problem.validity()
    t_fact, t_res = floor_times(problem)
    per_mesh = dict(run["refiner"].factorisation_cpu) if run["refiner"] else {}
    per_mesh[problem.fes.ndof] = t_fact
    dofs = curve.array("dofs")
    floor = sum(per_mesh.get(int(d), t_fact) for d in dofs)  # unsolved points (-1) at the final mesh's cost
    status = curve.array("status")
    print(f"-- {name}: {problem.element_description}")
    print(f"mesh: {problem.cell.mesh.ne} triangles, {problem.fes.ndof} dofs, {sum(problem.freedofs)} factorised, one thread")
    print(f"curve: {run['cpu']:.2f} s CPU ({run['wall']:.2f} s wall), of which mesh+setup {run['setup_cpu']:.2f} s CPU  [best of {repeat}]")
    print(f"tracking (validity every point, inertia every 4th): {curve.tracking_cpu_s:.2f} s CPU, "
          f"{100 * curve.tracking_cpu_s / run['cpu']:.1f}% of the curve (target <= 30%)")
    print(f"converged points: {int(np.sum(status == 0))}/{n}; {curve.message}")
    print(f"verdict: {curve.stop_reason} at alpha = {curve.alpha_stop:g}; valid to alpha = {curve.alpha_valid_max:g}; "
          f"cavitation at alpha = {curve.alpha_cavitation:.3f}")
    print(f"continuation steps {curve.steps} (failed {curve.failed_steps}, tip-controlled {curve.tip_steps}); "
          f"{curve.factorisations} factorisations")
    print(f"Newton iterations per output point: {np.mean(curve.array('newton_iterations')[1:]):.2f} "
          f"(all steps: {curve.residual_evaluations / n:.2f} residuals, {curve.factorisations / n:.2f} factorisations per point)")
    print(f"one assembly + factorisation: {1e3 * t_fact:.1f} ms CPU; one residual: {1e3 * t_res:.1f} ms CPU")
    refinements = run["refiner"].count if run["refiner"] else 0
    print(f"refinements: {refinements}; final mesh {problem.cell.mesh.ne} triangles, {problem.fes.ndof} dofs")
    print(f"floor (one assembly + one factorisation per output point, on its own mesh): {floor:.2f} s; "
          f"ratio curve/floor = {run['cpu'] / floor:.2f}")
    print(f"at alpha = {curve.alphas[-1]:g}: pointwise J in [{q['J_min']:.4g}, {q['J_max']:.4g}], element-mean J in "
          f"[{q['J_mean_min']:.6g}, {q['J_mean_max']:.6g}], max sigma_m {q['sigma_m_max']:.4g} G")
    print(f"CPU time against Taylor-Hood: x{run['cpu'] / reference_cpu:.2f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--h0", type=float, default=1.0)
    ap.add_argument("--alpha-max", type=float, default=12.0)
    ap.add_argument("--alpha-step", type=float, default=0.25)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--uncondensed", action="store_true", help="also time p2bubble_p1disc without condensation")
    ap.add_argument("--adapt", action="store_true", help="also time p2bubble_p1disc condensed with fem.adapt")
    args = ap.parse_args()
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())["fem"]
    ng.SetNumThreads(1)
    drop = pendant_drop(args.h0)
    alphas = alpha_grid(args.alpha_max, args.alpha_step)
    n = len(alphas)
    variants = [("taylor_hood", "taylor_hood", False, False), ("p2bubble_p1disc condensed", "p2bubble_p1disc", True, False)]
    if args.uncondensed:
        variants.append(("p2bubble_p1disc uncondensed", "p2bubble_p1disc", False, False))
    if args.adapt:
        variants.append(("p2bubble_p1disc condensed, adaptive refinement (fem.adapt)", "p2bubble_p1disc", True, True))
    print(f"drop h0/l_c = {args.h0}, alpha 0..{args.alpha_max} step {args.alpha_step}: {n} output points")
    runs = [(name, time_curve(drop, alphas, cfg, element, condense, args.repeat, adapt))
            for name, element, condense, adapt in variants]
    for name, run in runs:
        report(name, run, n, args.repeat, runs[0][1]["cpu"])
    th, p2b = runs[0][1]["curve"].array("stretch"), runs[1][1]["curve"].array("stretch")
    both = (alphas <= 6) & np.isfinite(th) & np.isfinite(p2b)
    print(f"lambda, p2bubble_p1disc against Taylor-Hood, alpha <= 6: max |ratio - 1| = {np.max(np.abs(p2b[both] / th[both] - 1)):.2e}")


if __name__ == "__main__":
    main()
