"""Convergence of an FEM overlay's curves (configs/fem_reach.yaml by default): each drop solved with the
overlay merged over config.yaml (as `--configfile` merges it) and once more with one setting halved,
compared point by point (docs/physics.md#the-base-zone).

--variant thresholds: fem.adapt's j_threshold and mark_threshold halved in log (1.25 -> 1.118,
1.1 -> 1.049), with fem.adapt.max_dofs --variant-dofs (80000); --variant sizes: every element size
halved (rtgel.fem.cell.MeshSpec.refined(2), the base zone's too), adaptation as in the overlay.
Per drop: stop_reason, alpha_stop, final dofs, refinements and CPU of both, lambda at 12, 16, 20 and
the largest sigma_m of both, and over the alphas valid in both the largest relative change of lambda
and of the largest sigma_m (alpha > 0: at alpha = 0 sigma_m is zero to round-off). One thread. Not a
test: run it by hand (one to four minutes per drop and setting),

    python benchmarks/fem_overlay_convergence.py [--h0 0.75 1 2] [--variant thresholds|sizes]
                                                [--overlay configs/fem_reach.yaml] [--variant-dofs 80000]
"""

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import argparse  # noqa: E402
import copy  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import yaml  # noqa: E402
from snakemake.utils import update_config  # noqa: E402

from rtgel.config import solve_drop_settings  # noqa: E402
from rtgel.fem.curves import alpha_grid, solve_drop  # noqa: E402
from rtgel.pendant import pendant_drop, stability_limit  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
LAMBDA_AT = (12.0, 16.0, 20.0)


def overlay_fem(overlay: Path) -> dict:
    """config.yaml's `fem` with the overlay merged over it (snakemake.utils.update_config, --configfile's merge)."""
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    update_config(cfg, yaml.safe_load(overlay.read_text()))
    return cfg["fem"]


def curve(h0, fem, halve_sizes=False):
    """(dataset, CPU s) of one drop's curve to fem.alpha_max under these settings."""
    settings = solve_drop_settings(fem)
    if halve_sizes:
        settings["spec"] = settings["spec"].refined(2)
    drop = pendant_drop(h0) if h0 < stability_limit().h0 else pendant_drop(stability_limit().h0)
    t = time.process_time()
    ds = solve_drop(drop.r, drop.z, alpha_grid(fem["alpha_max"], fem["alpha_step"]), [], **settings)
    return ds, time.process_time() - t


def at(ds, name, alpha):
    """The variable at alpha on a valid point, NaN elsewhere."""
    if alpha not in ds.alpha.values or not int(ds.valid.sel(alpha=alpha)):
        return math.nan
    return float(ds[name].sel(alpha=alpha))


def largest_change(a, b, name, alpha_min=0.0):
    """Largest |b/a - 1| of a variable over the alphas valid in both curves (alpha > alpha_min)."""
    both = (a.valid.values == 1) & (b.valid.values == 1) & (a.alpha.values > alpha_min)
    if not both.any():
        return math.nan
    return float(np.max(np.abs(b[name].values[both] / a[name].values[both] - 1)))


def describe(ds, cpu) -> str:
    return (f"{ds.attrs['stop_reason']} {float(ds.alpha_stop):g}, {int(ds.n_dofs)} dofs, "
            f"{int(ds.n_refinements)} refinements, {cpu:.0f} s")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--h0", type=float, nargs="+", default=[0.75, 1.0, 2.0])
    ap.add_argument("--variant", choices=["thresholds", "sizes"], default="thresholds")
    ap.add_argument("--overlay", type=Path, default=ROOT / "configs" / "fem_reach.yaml")
    ap.add_argument("--variant-dofs", type=int, default=80000, help="fem.adapt.max_dofs of the thresholds variant")
    args = ap.parse_args()
    fem = overlay_fem(args.overlay)
    varied = copy.deepcopy(fem)
    if args.variant == "thresholds":
        adapt = varied.setdefault("adapt", {})
        adapt["j_threshold"] = math.sqrt(adapt.get("j_threshold", 1.25))
        adapt["mark_threshold"] = math.sqrt(adapt.get("mark_threshold", 1.1))
        adapt["max_dofs"] = args.variant_dofs
    print(f"overlay {args.overlay.name}; variant: {args.variant}"
          + (f" (j_threshold {varied['adapt']['j_threshold']:.4g}, mark_threshold {varied['adapt']['mark_threshold']:.4g}, "
             f"max_dofs {args.variant_dofs})" if args.variant == "thresholds" else " (every element size / 2)"))
    print("h0 | overlay: stop, dofs, refinements, CPU | variant: the same | lambda(12 / 16 / 20), overlay -> variant | "
          "largest sigma_m, overlay -> variant | largest |d lambda / lambda| | largest |d sigma_m / sigma_m| (alpha > 0)")
    for h0 in args.h0:
        a, cpu_a = curve(h0, fem)
        b, cpu_b = curve(h0, varied, halve_sizes=args.variant == "sizes")
        lam = " / ".join(f"{at(a, 'stretch', x):.6f} -> {at(b, 'stretch', x):.6f}" for x in LAMBDA_AT)
        sig = f"{float(a.sigma_m_max.where(a.valid == 1).max()):.2f} -> {float(b.sigma_m_max.where(b.valid == 1).max()):.2f}"
        print(f"{h0:g} | {describe(a, cpu_a)} | {describe(b, cpu_b)} | {lam} | {sig} | "
              f"{largest_change(a, b, 'stretch'):.1e} | {largest_change(a, b, 'sigma_m_max'):.1e}", flush=True)


if __name__ == "__main__":
    main()
