"""Rule fem_figure_stretching: FEM runs of the drops of Fig. 2B-C, stretched by successive speed steps."""

import logging

from rtgel.datasets import write_dataset
from rtgel.fem import figure_drops
from rtgel.joblog import job_log

job_log(snakemake)
p = snakemake.params
fig = p.figure
ds = figure_drops.stepped_drops(
    p.experiment, fig["G_Pa"], fig["omega_steps_rpm"], fig["h0_over_lc"], fig["n_omega"], p.fem, p.shapes, threads=snakemake.threads
)
for h0, msg, amax in zip(ds.h0_over_lc.values, ds.message.values, ds.max_alpha_reached.values):
    logging.info("h0/l_c = %.4f: max alpha %g; %s", h0, amax, msg)
write_dataset(ds, snakemake.output[0], rule=snakemake.rule, params={"figure": dict(fig), "experiment": dict(p.experiment), "fem": dict(p.fem)})
