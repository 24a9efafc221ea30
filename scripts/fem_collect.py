"""Rules fem_collect and sensitivity_collect: the family's lambda(alpha) and diagnostics in one dataset (paper Fig. 3)."""

import logging

from rtgel.datasets import read_dataset, write_dataset
from rtgel.fem.curves import collect_curves
from rtgel.joblog import job_log

job_log(snakemake)
ds = collect_curves([read_dataset(p) for p in snakemake.input.curves], read_dataset(snakemake.input.shapes))
if "variant" in snakemake.wildcards.keys():  # rule sensitivity_collect: which settings made it
    ds.attrs["sensitivity_variant"] = snakemake.wildcards.variant
for h, msg, amax in zip(ds.h0_over_lc.values, ds.message.values, ds.max_alpha_reached.values):
    logging.info("h0/l_c = %.4f: max alpha %g; %s", h, amax, msg)
write_dataset(ds, snakemake.output[0], rule=snakemake.rule, params=snakemake.params.fem)
