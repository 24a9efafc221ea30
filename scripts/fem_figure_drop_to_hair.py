"""Rule fem_figure_drop_to_hair: FEM runs of the drops of Fig. 1A, stretched by one jump with G from a fit."""

import logging

from rtgel.datasets import read_dataset, write_dataset
from rtgel.fem import figure_drops
from rtgel.joblog import job_log

job_log(snakemake)
p = snakemake.params
fig = p.figure
fit = read_dataset(snakemake.input.fit)
G = float(fit[f"G_{fig['G_fit']}"])
ds = figure_drops.stretched_drops(p.experiment, G, fig["h0_over_lc"], fig["n_load"], p.fem, p.shapes, threads=snakemake.threads)
ds.attrs["G_source"] = f"{fig['G_fit']} fit of {fig['G_from']}"
for h0, msg, amax in zip(ds.h0_over_lc.values, ds.message.values, ds.max_alpha_reached.values):
    logging.info("h0/l_c = %.4f: max alpha %g; %s", h0, amax, msg)
write_dataset(ds, snakemake.output[0], rule=snakemake.rule, params={"figure": dict(fig), "experiment": dict(p.experiment), "fem": dict(p.fem)})
