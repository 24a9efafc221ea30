"""Rule fit_beta: beta of Eq. 2 from the drop shapes (centroid) and from the FEM curves lambda(alpha)."""

import pandas as pd

from rtgel import stats
from rtgel.datasets import atomic_path, read_dataset, write_dataset
from rtgel.fits import beta_fits
from rtgel.joblog import job_log

job_log(snakemake)

cfg = snakemake.params.fit
if snakemake.input.initial:
    ini = read_dataset(snakemake.input.initial[0])
    mu, sigma = float(ini["mu"]), float(ini["sigma"])
else:
    mu, sigma = stats.PAPER_MU, stats.PAPER_SIGMA
fem = read_dataset(snakemake.input.fem[0]) if snakemake.input.fem else None
ds, rows = beta_fits(read_dataset(snakemake.input.shapes), mu, sigma, cfg["beta_reference_h0"], fem, cfg["fem_alpha_range"])
write_dataset(ds, snakemake.output.nc, rule="fit_beta", params=cfg)
with atomic_path(snakemake.output.csv) as tmp:
    pd.DataFrame(rows).to_csv(tmp, index=False, float_format="%.8g")
