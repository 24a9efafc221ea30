"""Direct FEM runs of drops between the family members, for the interpolation-error check.

Runs rtgel.fem.curves.solve_drop on rtgel.pendant.pendant_drop(h0) with the default mesh and solver
settings of config.yaml (fem section, rtgel.config.settings_from_config), single-threaded, for alpha up to 8
in steps of 0.125 (half the family's step, so every other alpha lies between its grid points), and appends
lambda(alpha) and status per h0 to tests/data/calibration/fem_direct.csv (which tests/test_calibration.py
checks the interpolated FEM surface against). Usage: python benchmarks/fem_direct_runs.py 0.875 1.625 1.25
"""

import sys
import time
from pathlib import Path

import yaml

from rtgel import pendant
from rtgel.config import settings_from_config
from rtgel.fem.curves import alpha_grid, solve_drop

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "tests/data/calibration/fem_direct.csv"
H0 = [float(v) for v in sys.argv[1:]] or [0.875, 1.625]
ALPHA_MAX = 8.0
#: half the family step: every other alpha lies between the family grid points (tests the alpha interpolation)
ALPHA_STEP = 0.125

cfg = yaml.safe_load(open(ROOT / "config.yaml"))
fem, shapes = cfg["fem"], cfg["shapes"]
spec, newton, cont = settings_from_config(fem)
alphas = alpha_grid(ALPHA_MAX, ALPHA_STEP)
rows = []
for h0 in H0:
    t0 = time.perf_counter()
    drop = pendant.pendant_drop(h0, n_points=shapes["n_profile_points"], rtol=shapes["rtol"])
    ds = solve_drop(drop.r, drop.z, alphas, [], spec, newton, cont, fem["film_height"], fem.get("cell_radius"), threads=1)
    print(f"h0/l_c = {h0}: {ds.attrs['message']}, {time.perf_counter() - t0:.1f} s", flush=True)
    for a, lam, st in zip(alphas, ds["stretch"].values, ds["status"].values):
        rows.append((h0, a, lam, int(st)))
with open(OUT, "a") as f:
    for r in rows:
        f.write(f"{r[0]:.6g},{r[1]:.6g},{r[2]:.12g},{r[3]}\n")
