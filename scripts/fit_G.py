"""Rule fit_G: alpha~ and G of one stretched pattern by maximum likelihood (Eq. 4), Eq. 3 and FEM surface.

fit.model (robust | exact) chooses the model whose variables carry the plain names (alpha_tilde_eq3, G_eq3, ...);
the other model is fitted too and recorded beside it (alpha_tilde_eq3_<model>, ...; rows with their `model`).

Joint fit of alpha~, mu, sigma with the initial drops when fit.initial (or the measurement's initial) is a
data set (the interval carries the initial fit's error); mu, sigma fixed at the paper's values when it is
'paper' (rtgel.fits.fit_options). The output's attribute fit_method says which.
"""

import pandas as pd

from rtgel.datasets import atomic_path, read_dataset, write_dataset
from rtgel.estimates import require_estimate
from rtgel.fits import MODELS, fit_options, fit_pattern, pattern_tables, process_numbers, select_beta
from rtgel.joblog import job_log
from rtgel.measurements import MIN_FIT_HEIGHTS, read_heights

job_log(snakemake)

p = snakemake.params
cfg = p.fit
name = snakemake.wildcards.dataset
lc, g, rho = process_numbers(p.experiment)
y = read_heights(snakemake.input.heights, lc_m=lc, min_count=MIN_FIT_HEIGHTS, **p.spec)
initial = read_dataset(snakemake.input.initial[0]) if snakemake.input.initial else None
beta, note = select_beta(read_dataset(snakemake.input.beta), cfg["beta_source"], cfg["beta_value"])
fem = read_dataset(snakemake.input.fem[0]) if snakemake.input.fem else None
options = dict(fit_options(cfg, read_dataset(snakemake.input.shapes), initial), fem=fem)
fit, *others = (fit_pattern(y, beta, lc, g, rho, model=m, **options) for m in [cfg["model"]] + [m for m in MODELS if m != cfg["model"]])
require_estimate(fit, snakemake.input.heights)  # no NaN alpha~ or G written as a result
ds, rows = pattern_tables(name, fit, note, truth=dict(p.truth), compare=others)
write_dataset(ds, snakemake.output.nc, rule="fit_G", params={"dataset": name, "experiment": dict(p.experiment), **cfg})
with atomic_path(snakemake.output.csv) as tmp:
    pd.DataFrame(rows).to_csv(tmp, index=False, float_format="%.8g")
