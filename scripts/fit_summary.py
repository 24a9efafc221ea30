"""Rule fit_summary: every fitted number (initial log-normal, beta, alpha~ and G, G of stretched drops) in one table."""

import pandas as pd

from rtgel.datasets import atomic_path
from rtgel.joblog import job_log

job_log(snakemake)

tables = [pd.read_csv(f) for f in [*snakemake.input.initial, snakemake.input.beta, *snakemake.input.hairs, *snakemake.input.drops]]
with atomic_path(snakemake.output[0]) as tmp:
    pd.concat(tables, ignore_index=True).to_csv(tmp, index=False, float_format="%.8g")
