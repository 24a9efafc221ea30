"""Rule fem3d_axisymmetry: lambda_hex(alpha) of the hexagonal cell against lambda_axi(alpha) (3D check of Figs. 2-3)."""

import logging
import time

import numpy as np

from rtgel.config import fem3d_check_settings
from rtgel.datasets import write_dataset
from rtgel.fem.curves import alpha_grid
from rtgel.fem3d.check import check_dataset
from rtgel.joblog import job_log
from rtgel.pendant import pendant_drop

job_log(snakemake)
cfg, shapes = snakemake.params.fem3d, snakemake.params.shapes
import ngsolve  # noqa: E402  (after the log is set up: the job's threads)

ngsolve.SetNumThreads(int(snakemake.threads))
drops = []
for h0 in cfg["h0_over_lc"]:
    drop = pendant_drop(h0, shapes["n_profile_points"], shapes["rtol"])
    drops.append((float(h0), drop.r, drop.z))
wall0, cpu0 = time.perf_counter(), time.process_time()
ds = check_dataset(drops, alpha_grid(cfg["alpha_max"], cfg["alpha_step"]), **fem3d_check_settings(cfg))
write_dataset(ds, snakemake.output[0], rule="fem3d_axisymmetry", params={"fem3d": cfg, "shapes": shapes})
worst = np.nanmax(np.abs(ds.relative_difference.values))
logging.info("fem3d (%s): largest |lambda_hex / lambda_axi - 1| = %.3g; %.1f s wall, %.1f s CPU",
             ds.attrs["material_law"], worst, time.perf_counter() - wall0, time.process_time() - cpu0)
