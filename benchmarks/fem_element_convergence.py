"""Mesh convergence of lambda(alpha) for the two locally incompressible elements (p3bubble_p2disc
against p2bubble_p1disc): lambda at alpha = 4 and 8 on uniformly refined meshes, no adaptation.

Per element (its own mesh order: 2 for p2bubble_p1disc, 3 for p3bubble_p2disc) and per level
(config.yaml's fem.mesh with every element size divided by 1, 2, 4: MeshSpec.refined), the drop
h0 (default l_c) is followed from alpha = 0 to the largest --alpha with the config's other FEM
settings, fem.adapt off; printed: triangles, dofs, solver CPU (one thread), lambda at each --alpha
and its relative difference to the finest p2bubble_p1disc value. Not a test: run it by hand,

    python benchmarks/fem_element_convergence.py [--h0 1.0] [--alpha 4 8] [--levels 1 2 4]
"""

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import argparse  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import yaml  # noqa: E402

from rtgel.config import solve_drop_settings  # noqa: E402
from rtgel.fem.curves import alpha_grid, solve_drop  # noqa: E402
from rtgel.fem.neohooke import BUBBLE_ELEMENTS  # noqa: E402
from rtgel.pendant import pendant_drop  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--h0", type=float, default=1.0)
    ap.add_argument("--alpha", type=float, nargs="+", default=[4.0, 8.0])
    ap.add_argument("--levels", type=float, nargs="+", default=[1.0, 2.0, 4.0])
    ap.add_argument("--elements", nargs="+", default=list(BUBBLE_ELEMENTS))
    args = ap.parse_args()
    base = yaml.safe_load((ROOT / "config.yaml").read_text())["fem"]
    drop = pendant_drop(args.h0)
    print("element | level | triangles | dofs | solver CPU | " + " | ".join(f"lambda({a:g})" for a in args.alpha))
    results = {}
    for element in args.elements:
        cfg = {**base, "element": element, "mesh": {**base["mesh"], "order": BUBBLE_ELEMENTS[element][0]}}
        settings = solve_drop_settings(cfg, adapt=False)
        for level in args.levels:
            spec = settings["spec"].refined(level)
            t = time.process_time()
            ds = solve_drop(drop.r, drop.z, alpha_grid(max(args.alpha), cfg["alpha_step"]), [],
                            **{**settings, "spec": spec})
            cpu = time.process_time() - t
            lam = [float(ds.stretch.sel(alpha=a)) if int(ds.valid.sel(alpha=a)) else float("nan") for a in args.alpha]
            results[element, level] = lam
            print(f"{element} | {level:g} | {int(ds.n_elements)} | {int(ds.n_dofs)} | {cpu:.0f} s | "
                  + " | ".join(f"{x:.7f}" for x in lam), flush=True)
    ref = results.get(("p2bubble_p1disc", max(args.levels)))
    if ref:
        print(f"relative to p2bubble_p1disc at level {max(args.levels):g}:")
        for (element, level), lam in results.items():
            print(f"{element} | {level:g} | " + " | ".join(f"{(x - r) / r:+.2e}" for x, r in zip(lam, ref)))


if __name__ == "__main__":
    main()
