"""Cost of the 3D check (rtgel.fem3d): the hexagon and circle wedges' lambda(alpha) curves of one drop.

For each outer boundary: dofs, tetrahedra, meshing time, the curve's wall and CPU time, Newton
iterations (residual evaluations), factorisations, the time of one Jacobian assembly plus UMFPACK
factorisation on that mesh, the time per Newton iteration, and lambda at every requested alpha
(so that two runs at different --refine give the mesh check). Threads: --threads (NGSolve), BLAS 1.
Not a test: run it by hand,

    python benchmarks/bench_fem3d.py [--h0 1.0] [--alpha-max 8] [--refine 1.0] [--threads 1] [--outer hexagon circle]
"""

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import argparse  # noqa: E402
import time  # noqa: E402

import ngsolve as ng  # noqa: E402
import numpy as np  # noqa: E402

from rtgel.fem.continuation import continuation  # noqa: E402
from rtgel.fem3d.model import WedgeCell  # noqa: E402
from rtgel.fem3d.wedge import WedgeSpec, build_wedge  # noqa: E402
from rtgel.pendant import pendant_drop  # noqa: E402


def run(drop, outer, alphas, spec):
    """One curve from meshing on; returns the printed summary's numbers."""
    t0, c0 = time.perf_counter(), time.process_time()
    problem = WedgeCell(build_wedge(drop.r, drop.z, outer, spec=spec))
    mesh_s = time.perf_counter() - t0
    t1, c1 = time.perf_counter(), time.process_time()
    with ng.TaskManager():
        curve = continuation(problem, alphas)
    wall, cpu = time.perf_counter() - t1, time.process_time() - c1
    t2 = time.perf_counter()
    problem.factorise()  # one assembly + factorisation at the last state, for the per-step floor
    factor_s = time.perf_counter() - t2
    return dict(
        outer=outer, dofs=problem.fes.ndof, tets=problem.cell.mesh.ne, mesh_s=mesh_s, wall=wall, cpu=cpu,
        total_wall=time.perf_counter() - t0 - factor_s, total_cpu=time.process_time() - c0,
        newton=curve.residual_evaluations, factorisations=curve.factorisations, factor_s=factor_s,
        stretch=curve.array("stretch"), message=curve.message,
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--h0", type=float, default=1.0)
    ap.add_argument("--alpha-max", type=float, default=8.0)
    ap.add_argument("--alpha-step", type=float, default=1.0)
    ap.add_argument("--refine", type=float, default=1.0, help="divide every element size of the default WedgeSpec by this")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--outer", nargs="+", default=["hexagon", "circle"])
    args = ap.parse_args()
    ng.SetNumThreads(args.threads)
    drop = pendant_drop(args.h0, 201)
    alphas = np.round(np.arange(0.0, args.alpha_max + 1e-9, args.alpha_step), 12)
    spec = WedgeSpec().refined(args.refine)
    print(f"h0/l_c = {args.h0}, alpha 0..{args.alpha_max} step {args.alpha_step}, refine {args.refine}, {args.threads} thread(s)")
    results = [run(drop, outer, alphas, spec) for outer in args.outer]
    for r in results:
        print(f"{r['outer']}: {r['dofs']} dofs, {r['tets']} tets, meshing {r['mesh_s']:.1f} s; curve {r['wall']:.1f} s wall, "
              f"{r['cpu']:.1f} s CPU; {r['newton']} Newton iterations ({r['wall'] / r['newton']:.2f} s wall each), "
              f"{r['factorisations']} factorisations, one assembly + factorisation {r['factor_s']:.1f} s; {r['message']}")
        print("  lambda: " + " ".join(f"{a:g}:{s:.6f}" for a, s in zip(alphas, r["stretch"])))
    if len(results) == 2:
        ratio = results[0]["stretch"] / results[1]["stretch"] - 1
        print(f"{results[0]['outer']} / {results[1]['outer']} - 1: " + " ".join(f"{a:g}:{d:.2e}" for a, d in zip(alphas, ratio)))
    print(f"both curves: {sum(r['total_wall'] for r in results):.1f} s wall, {sum(r['total_cpu'] for r in results):.1f} s CPU")


if __name__ == "__main__":
    main()
