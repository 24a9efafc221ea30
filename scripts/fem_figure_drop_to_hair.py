"""Rules fem_figure_drop_to_hair and fem_figure_stretching: FEM runs of the drops of Figs. 1A and 2B-C."""

import logging

from rtgel import figure_drops
from rtgel.datasets import read_dataset, write_dataset

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(message)s", force=True)
p = snakemake.params
fig = p.figure
if snakemake.rule == "fem_figure_drop_to_hair":
    fit = read_dataset(snakemake.input.fit)
    G = float(fit[f"G_{fig['G_fit']}"])
    ds = figure_drops.stretched_drops(p.experiment, G, fig["h0_over_lc"], fig["n_load"], p.fem, p.shapes, threads=snakemake.threads)
    ds.attrs["G_source"] = f"{fig['G_fit']} fit of {fig['G_from']}"
else:
    ds = figure_drops.stepped_drops(
        p.experiment, fig["G_Pa"], fig["omega_steps_rpm"], fig["h0_over_lc"], fig["n_omega"], p.fem, p.shapes, threads=snakemake.threads
    )
for h0, msg, amax in zip(ds.h0_over_lc.values, ds.message.values, ds.max_alpha_reached.values):
    logging.info("h0/l_c = %.4f: max alpha %g; %s", h0, amax, msg)
write_dataset(ds, snakemake.output[0], rule=snakemake.rule, params={"figure": dict(fig), "experiment": dict(p.experiment), "fem": dict(p.fem)})
