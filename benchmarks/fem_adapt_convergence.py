"""The default family with adaptive refinement (rtgel.fem.adapt) on two settings, against adaptation off.

Per drop (rtgel.pendant.pendant_drop(h0), the FEM settings of config.yaml, alpha to fem.alpha_max):
stop_reason and alpha_stop off and on, the final dofs and refinements, lambda at alpha = 12, 16, 20
on valid points for the default fem.adapt and for a second setting (--second, JSON overrides of
fem.adapt; default: the thresholds lowered to 1.15 / 1.05), their relative difference and that of
the largest sigma_m there; and against adaptation off, whether the points before the first
refinement are identical and how far lambda moves after it up to the old alpha_stop. CPU per curve.
One thread. Not a test: run it by hand (minutes; docs/physics.md#adaptive-refinement),

    python benchmarks/fem_adapt_convergence.py [--h0 0.5 1.0 2.0] [--second '{"max_dofs": 30000}']
"""

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import yaml  # noqa: E402

from rtgel.config import solve_drop_settings  # noqa: E402
from rtgel.fem.adapt import adapt_from_config  # noqa: E402
from rtgel.fem.curves import alpha_grid, solve_drop  # noqa: E402
from rtgel.pendant import pendant_drop  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CHECKED = (12.0, 16.0, 20.0)


def run(h0, cfg, adapt):
    """One drop's curve dataset with these refinement settings, and its CPU time."""
    drop = pendant_drop(h0)
    t = time.process_time()
    ds = solve_drop(drop.r, drop.z, alpha_grid(cfg["alpha_max"], cfg["alpha_step"]), [],
                    **{**solve_drop_settings(cfg), "adapt": adapt})
    return ds, time.process_time() - t


def at(ds, name, alpha):
    """The variable at alpha on a valid point, NaN elsewhere."""
    if alpha not in ds.alpha.values or not int(ds.valid.sel(alpha=alpha)):
        return float("nan")
    return float(ds[name].sel(alpha=alpha))


def largest_difference(pairs) -> float:
    """max |b / a - 1| over the pairs where both are valid (NaN if none)."""
    d = [abs(b / a - 1) for a, b in pairs if np.isfinite(a) and np.isfinite(b)]
    return max(d) if d else float("nan")


def against_off(on, off):
    """(points before the first refinement identical, max |lambda_on / lambda_off - 1| after it up to
    the old alpha_stop on points valid in both)."""
    both = (on.valid.values == 1) & (off.valid.values == 1) & (on.alpha.values <= float(off.alpha_stop))
    before = both & (on.mesh_refinements.values == 0)
    after = both & (on.mesh_refinements.values > 0)
    same = np.array_equal(on.stretch.values[before], off.stretch.values[before])
    moved = np.abs(on.stretch.values[after] / off.stretch.values[after] - 1)
    return same, float(moved.max()) if moved.size else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--h0", type=float, nargs="+", default=[0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.1])
    ap.add_argument("--second", default='{"j_threshold": 1.15, "mark_threshold": 1.05}',
                    help="JSON overrides of fem.adapt for the second setting")
    args = ap.parse_args()
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())["fem"]
    default = adapt_from_config(cfg)
    second = dataclasses.replace(default, **json.loads(args.second))
    off = dataclasses.replace(default, enabled=False)
    print(f"default fem.adapt: {default}\nsecond: {second}")
    print("h0 | off: stop, alpha_stop | on: stop, alpha_stop, dofs, refinements, CPU | second: alpha_stop, dofs, CPU | "
          "lambda on/second at " + ", ".join(f"{a:g}" for a in CHECKED) + " | max rel. diff lambda, sigma_m | "
          "before first refinement identical, lambda moved after it")
    for h0 in args.h0:
        (ds_off, _), (ds_on, cpu_on), (ds_2, cpu_2) = run(h0, cfg, off), run(h0, cfg, default), run(h0, cfg, second)
        lam = [(at(ds_on, "stretch", a), at(ds_2, "stretch", a)) for a in CHECKED]
        sig = [(at(ds_on, "sigma_m_max", a), at(ds_2, "sigma_m_max", a)) for a in CHECKED]
        d_lam, d_sig = largest_difference(lam), largest_difference(sig)
        same, moved = against_off(ds_on, ds_off)
        print(f"{h0:g} | {ds_off.attrs['stop_reason']} {float(ds_off.alpha_stop):.4g} | {ds_on.attrs['stop_reason']} "
              f"{float(ds_on.alpha_stop):.4g}, {int(ds_on.n_dofs)}, {int(ds_on.n_refinements)}, {cpu_on:.1f} s | "
              f"{float(ds_2.alpha_stop):.4g}, {int(ds_2.n_dofs)}, {cpu_2:.1f} s | "
              + ", ".join(f"{a:.6g}/{b:.6g}" for a, b in lam)
              + f" | {d_lam:.2e}, {d_sig:.2e} | {same}, {moved:.2e}", flush=True)


if __name__ == "__main__":
    main()
