"""Rule fem: lambda(alpha) of one seed drop by the axisymmetric neo-Hookean FEM (paper Figs. 2-3)."""

import logging

from rtgel.datasets import read_dataset, write_dataset
from rtgel.hyperelastic import alpha_grid, settings_from_config, select_shape, solve_drop

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(message)s", force=True)
cfg = snakemake.params.fem
key = snakemake.wildcards.key
r, z, h0, beta = select_shape(read_dataset(snakemake.input.shapes), key)
spec, newton, continuation = settings_from_config(cfg)
ds = solve_drop(
    r,
    z,
    alpha_grid(cfg["alpha_max"], cfg["alpha_step"]),
    cfg["save_alpha"],
    spec,
    newton,
    continuation,
    cfg["film_height"],
    cfg["cell_radius"],
    threads=snakemake.threads,
)
ds.attrs["shape_key"] = key
ds.attrs["beta"] = beta
logging.info(
    "%s: h0/l_c = %.6g, %s; max alpha reached %g, limit alpha %s, %d factorisations, %.2f s, %d elements",
    key, h0, ds.attrs["message"], float(ds.max_alpha_reached), float(ds.limit_alpha),
    int(ds.factorisations_total), float(ds.wall_time), int(ds.n_elements),
)
write_dataset(ds, snakemake.output[0], rule="fem", params={"fem": cfg, "key": key})
