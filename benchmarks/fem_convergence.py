"""Mesh convergence of the FEM stretch: lambda at alpha = 6 on three mesh levels (issue 3).

For each drop, the default mesh of config.yaml and two uniform refinements (element sizes / 2, / 4;
MeshSpec.refined) are solved from alpha = 0 to 6; the observed order p = log2(d1 / d2) from the
successive differences, the Richardson-extrapolated value lambda_inf = l3 + (l3 - l2) / (2^p - 1)
and each level's relative error to it are printed. Target: the default mesh within 0.2%.

    python benchmarks/fem_convergence.py [--h0 0.5 1.0 2.15] [--alpha 6]
"""

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import ngsolve as ng  # noqa: E402
import yaml  # noqa: E402

from rtgel.config import settings_from_config  # noqa: E402
from rtgel.fem.cell import build_cell  # noqa: E402
from rtgel.fem.continuation import continuation  # noqa: E402
from rtgel.fem.curves import alpha_grid  # noqa: E402
from rtgel.fem.neohooke import NeoHookeanCell  # noqa: E402
from rtgel.pendant import pendant_drop  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def stretch_at(drop, alpha, spec, newton, cont, cfg):
    cell = build_cell(drop.r, drop.z, cfg["film_height"], cfg.get("cell_radius"), spec)
    problem = NeoHookeanCell(cell, newton)
    curve = continuation(problem, alpha_grid(alpha, cfg["alpha_step"]), cont)
    p = curve.points[-1]
    return p.stretch, p.status, cell.mesh.ne, problem.fes.ndof


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--h0", type=float, nargs="+", default=[0.5, 1.0, 2.15])
    ap.add_argument("--alpha", type=float, default=6.0)
    ap.add_argument("--factors", type=float, nargs=3, default=[1.0, 2.0, 4.0])
    args = ap.parse_args()
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())["fem"]
    spec, newton, cont = settings_from_config(cfg)
    ng.SetNumThreads(1)
    print(f"lambda at alpha = {args.alpha}; mesh levels: default sizes / {args.factors}")
    for h0 in args.h0:
        drop = pendant_drop(min(h0, 2.1528148))
        rows = []
        for f in args.factors:
            t = time.process_time()
            lam, status, ne, ndof = stretch_at(drop, args.alpha, spec.refined(f), newton, cont, cfg)
            rows.append((f, lam, status, ne, ndof, time.process_time() - t))
        (f1, l1, *_), (f2, l2, *_), (f3, l3, *_) = rows
        ratio = f2 / f1
        d1, d2 = l1 - l2, l2 - l3
        p = math.log(abs(d1 / d2)) / math.log(ratio) if d2 != 0 and d1 / d2 > 0 else float("nan")
        lam_inf = l3 + (l3 - l2) / (ratio**p - 1) if math.isfinite(p) else float("nan")
        print(f"h0/l_c = {drop.h0:.4g}: observed order p = {p:.2f}, extrapolated lambda = {lam_inf:.6f}")
        for f, lam, status, ne, ndof, cpu in rows:
            err = abs(lam - lam_inf) / lam_inf
            print(f"   sizes/{f:g}: {ne:6d} triangles {ndof:7d} dofs  lambda = {lam:.6f} (status {status})  "
                  f"error {100 * err:.3f}%  [{cpu:.1f} s CPU]")


if __name__ == "__main__":
    main()
