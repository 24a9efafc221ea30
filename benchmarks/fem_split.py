"""Does splitting one drop's alpha grid over several FEM jobs pay? Prints the figures behind the choice.

Load continuation in alpha is sequential: a range [a, b] either restarts from the previous range's
end state (then the ranges run one after the other: no gain, only job overheads) or restarts from
the stress-free drop (then each job redoes the continuation from 0 to a). So splitting can only
shorten the longest job if the cost is dominated by the requested output points rather than by the
path from 0 to alpha_max. This script measures, per drop and mesh:

* T(N): one curve over [0, alpha_max] with N requested alphas, N = 6 ... 161;
* t(alpha): time to reach alpha along one curve (cost of the continuation up to a range start);
* k-way split restarted from scratch: the longest job (range k: 0 -> alpha_max with only its
  own points) against the single job, i.e. the best makespan with unlimited nodes;
* 1 vs 2 threads (ngsolve TaskManager) on the refined mesh.

    python benchmarks/fem_split.py [--h0 0.5 1 2] [--alpha-max 10] [--refine 1 2]
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def problem(h0, refine=1.0):
    from rtgel import pendant
    from rtgel.fem import cell, neohooke

    t = time.perf_counter()
    spec = cell.MeshSpec().refined(refine) if refine != 1 else cell.MeshSpec()
    pb = neohooke.NeoHookeanCell(cell.drop_cell(pendant.pendant_drop(h0), spec=spec))
    return pb, time.perf_counter() - t


def curve(h0, alphas, refine=1.0, threads=1):
    """(setup s, continuation s, curve, {alpha: elapsed s})."""
    import ngsolve

    from rtgel.fem.continuation import continuation

    ngsolve.SetNumThreads(threads)
    with ngsolve.TaskManager():
        pb, setup = problem(h0, refine)
        marks = {}
        t0 = time.perf_counter()
        c = continuation(
            pb, alphas, save_alphas=alphas, on_save=lambda p, a: marks.__setitem__(a, time.perf_counter() - t0)
        )
    return setup, c.wall_time_s, c, marks, pb.fes.ndof


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--h0", type=float, nargs="*", default=[0.5, 1.0, 2.0])
    ap.add_argument("--alpha-max", type=float, default=10.0)
    ap.add_argument("--refine", type=float, nargs="*", default=[1.0, 2.0])
    ap.add_argument("--points", type=int, nargs="*", default=[6, 11, 21, 41, 81, 161])
    args = ap.parse_args()
    A = args.alpha_max

    for refine in args.refine:
        for h0 in args.h0:
            rows = []
            for n in args.points:
                setup, wall, c, marks, ndof = curve(h0, np.linspace(0, A, n), refine)
                rows.append((n, wall, c.steps, c.factorisations, c.max_alpha_reached))
            print(f"\nh0 = {h0} l_c, mesh refine x{refine:g} ({ndof} dofs), setup {setup:.2f} s; curve over [0, {A:g}]:")
            print(f"  {'N points':>8s} {'wall s':>8s} {'steps':>6s} {'factor.':>7s} {'alpha reached':>13s}")
            for n, wall, steps, f, amax in rows:
                print(f"  {n:8d} {wall:8.2f} {steps:6d} {f:7d} {amax:13.3g}")
            n_ref = 81 if 81 in args.points else args.points[-1]
            alphas = np.linspace(0, A, n_ref)
            _, wall, c, marks, _ = curve(h0, alphas, refine)
            ts = ", ".join(f"{a:g}: {marks[a]:.2f}" for a in alphas[:: max(1, n_ref // 5)] if a in marks)
            print(f"  t(alpha) with {n_ref} points (s): {ts}")
            for k in (2, 4):
                edges = np.linspace(0, A, k + 1)
                longest = 0.0
                for lo, hi in zip(edges[:-1], edges[1:]):
                    part = alphas[(alphas >= lo) & (alphas <= hi)]
                    _, w, _, _, _ = curve(h0, part, refine)
                    longest = max(longest, w)
                print(f"  {k}-way split restarted from scratch: longest job {longest:.2f} s vs one job {wall:.2f} s"
                      f" (makespan ratio {longest / wall:.2f})")  # fmt: skip
    h0, refine = args.h0[len(args.h0) // 2], max(args.refine)
    alphas = np.linspace(0, A, 41)
    w1 = curve(h0, alphas, refine, threads=1)[1]
    w2 = curve(h0, alphas, refine, threads=2)[1]
    print(f"\nthreads (h0 = {h0}, refine x{refine:g}, 41 points): 1 thread {w1:.2f} s, 2 threads {w2:.2f} s"
          f" (speed-up {w1 / w2:.2f})")  # fmt: skip


if __name__ == "__main__":
    main()
