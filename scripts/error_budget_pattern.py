"""Rule error_budget_pattern: the error budget of one hair pattern's G (rtgel.error_budget), as CSV rows.

G is refitted as the fit_G rule fits it (rtgel.fits.fit_options, fit.model), with each sensitivity variant's
FEM surface against the default's on the same drops, the other beta against the configured one, and Eq. 3
against the FEM surface; beside them the reference fit's statistical interval.
"""

import pandas as pd

from rtgel.datasets import atomic_path, read_dataset
from rtgel.error_budget import PatternBudget
from rtgel.fits import fit_options, process_numbers
from rtgel.joblog import job_log
from rtgel.measurements import MIN_FIT_HEIGHTS, read_heights

job_log(snakemake)

p = snakemake.params
cfg = p.fit
lc, g, rho = process_numbers(p.experiment)
y = read_heights(snakemake.input.heights, lc_m=lc, min_count=MIN_FIT_HEIGHTS, **p.spec)
initial = read_dataset(snakemake.input.initial[0]) if snakemake.input.initial else None
options = dict(fit_options(cfg, read_dataset(snakemake.input.shapes), initial), model=cfg["model"])
fem = read_dataset(snakemake.input.fem[0]) if snakemake.input.fem else None
budget = PatternBudget(snakemake.wildcards.dataset, y, lc, g, rho, options, read_dataset(snakemake.input.beta),
                       cfg["beta_source"], cfg["beta_value"], fem)
variants = [(name, source, read_dataset(path)) for (name, source), path in zip(p.variants, snakemake.input.variants)]
rows = [e.row() for e in budget.entries(variants, p.h0_over_lc)]
with atomic_path(snakemake.output[0]) as tmp:
    pd.DataFrame(rows).to_csv(tmp, index=False, float_format="%.8g")
