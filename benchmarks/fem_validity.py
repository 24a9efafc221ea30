"""The FEM family's verdict per drop on two meshes and both elements (docs/physics.md#range-of-validity).

For every drop of results/shapes/shapes.nc (make it with `snakemake results/shapes/shapes.nc`), the
mesh of config.yaml and its uniform refinement (element sizes / 2, MeshSpec.refined), and each mixed
element (taylor_hood; p2bubble_p1disc condensed), one curve alpha = 0 .. --alpha-max with tracking,
going on past the last valid point (stop_at_invalid off) so that lambda at alpha = 8 and 12 can be
compared between meshes. Prints one row per run: alpha_cavitation, alpha_unstable, stop_reason,
alpha_stop, lambda(8), lambda(12), max sigma_m at alpha = 8, the elements and the CPU time; then per
drop and element the relative lambda difference between the meshes at alpha = 8 and 12 and whether
alpha_stop agrees within 5%. Rows also go to --out as JSON lines. Not a test: run it by hand,

    OPENBLAS_NUM_THREADS=1 python benchmarks/fem_validity.py [--keys h0.5 h1] [--elements p2bubble_p1disc]
"""

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import yaml  # noqa: E402

from rtgel.config import settings_from_config, shape_keys  # noqa: E402
from rtgel.datasets import read_dataset  # noqa: E402
from rtgel.fem.curves import alpha_grid, solve_drop  # noqa: E402
from rtgel.pendant import select_shape  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def run(shapes, key, element, factor, cfg, alpha_max):
    spec, newton, cont = settings_from_config(cfg)
    cont = dataclasses.replace(cont, stop_at_invalid=False)
    r, z, h0, _ = select_shape(shapes, key)
    t = time.process_time()
    ds = solve_drop(r, z, alpha_grid(alpha_max, cfg["alpha_step"]), [], spec.refined(factor), newton, cont,
                    cfg["film_height"], element=element)
    cpu = time.process_time() - t

    def at(name, a):
        return float(ds[name].sel(alpha=a)) if a <= alpha_max else math.nan

    return dict(key=key, h0=float(h0), element=element, mesh="default" if factor == 1 else f"sizes/{factor:g}",
                n_elements=int(ds.n_elements), cpu_s=round(cpu, 2), stop_reason=ds.attrs["stop_reason"],
                alpha_stop=float(ds.alpha_stop), alpha_cavitation=float(ds.alpha_cavitation),
                alpha_unstable=float(ds.alpha_unstable), lambda_8=at("stretch", 8.0), lambda_12=at("stretch", 12.0),
                sigma_m_8=at("sigma_m_max", 8.0), message=ds.attrs["message"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--keys", nargs="+", default=None, help="shape keys (default: the configured family)")
    ap.add_argument("--elements", nargs="+", default=["taylor_hood", "p2bubble_p1disc"])
    ap.add_argument("--alpha-max", type=float, default=13.0)
    ap.add_argument("--out", default="fem_validity.jsonl")
    args = ap.parse_args()
    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg = config["fem"]
    shapes = read_dataset(ROOT / "results/shapes/shapes.nc")
    keys = args.keys or shape_keys(config["shapes"])
    print("| h0/l_c | element | mesh | triangles | alpha_cav | alpha_unstable | stop_reason | alpha_stop | "
          "lambda(8) | lambda(12) | sigma_m(8)/G | CPU s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    rows = []
    with open(args.out, "w") as out:
        for key in keys:
            for element in args.elements:
                for factor in (1.0, 2.0):
                    row = run(shapes, key, element, factor, cfg, args.alpha_max)
                    rows.append(row)
                    out.write(json.dumps(row) + "\n")
                    out.flush()
                    print(f"| {row['h0']:.4g} | {element} | {row['mesh']} | {row['n_elements']} | {row['alpha_cavitation']:.3f} | "
                          f"{row['alpha_unstable']:.3f} | {row['stop_reason']} | {row['alpha_stop']:.4g} | {row['lambda_8']:.5f} | "
                          f"{row['lambda_12']:.5f} | {row['sigma_m_8']:.3g} | {row['cpu_s']:.1f} |", flush=True)
    print("\n| h0/l_c | element | lambda(8) refined/default - 1 | lambda(12) | alpha_stop within 5% |")
    print("|---|---|---|---|---|")
    for key in keys:
        for element in args.elements:
            d, f = [r for r in rows if r["key"] == key and r["element"] == element]
            agree = abs(f["alpha_stop"] / d["alpha_stop"] - 1) <= 0.05
            print(f"| {d['h0']:.4g} | {element} | {f['lambda_8'] / d['lambda_8'] - 1:+.2e} | {f['lambda_12'] / d['lambda_12'] - 1:+.2e} | "
                  f"{'yes' if agree else 'no'} ({d['stop_reason']} / {f['stop_reason']}) |")


if __name__ == "__main__":
    main()
