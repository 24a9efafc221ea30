"""Rule fem: lambda(alpha) of one seed drop by the axisymmetric FEM, in the law of fem.material (paper Figs. 2-3)."""

import logging
import time

from rtgel.datasets import read_dataset, write_dataset
from rtgel.config import solve_drop_settings
from rtgel.fem.curves import alpha_grid, solve_drop
from rtgel.joblog import job_log
from rtgel.pendant import select_shape

job_log(snakemake)
cfg = snakemake.params.fem
key = snakemake.wildcards.key
r, z, h0, beta = select_shape(read_dataset(snakemake.input.shapes), key)
wall0, cpu0 = time.perf_counter(), time.process_time()
ds = solve_drop(r, z, alpha_grid(cfg["alpha_max"], cfg["alpha_step"]), cfg["save_alpha"], threads=snakemake.threads,
                **solve_drop_settings(cfg))
wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
ds.attrs["shape_key"] = key
ds.attrs["beta"] = beta
if "variant" in snakemake.wildcards.keys():  # rule sensitivity_fem
    ds.attrs["sensitivity_variant"] = snakemake.wildcards.variant
logging.info(
    "%s: h0/l_c = %.6g, %s; %s at alpha %.4g, max alpha reached %g, limit alpha %s, %d factorisations, "
    "%d elements and %d dofs after %d refinements; %.2f s wall, %.2f s CPU",
    key, h0, ds.attrs["message"], ds.attrs["stop_reason"], float(ds.alpha_stop), float(ds.max_alpha_reached),
    float(ds.limit_alpha), int(ds.factorisations_total), int(ds.n_elements), int(ds.n_dofs), int(ds.n_refinements),
    wall, cpu,
)
write_dataset(ds, snakemake.output[0], rule=snakemake.rule, params={"fem": cfg, "key": key})
