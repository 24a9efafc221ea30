"""Rule error_budget: every hair pattern's budget (rule error_budget_pattern) in one table and one dataset."""

import pandas as pd

from rtgel.datasets import atomic_path, write_dataset
from rtgel.error_budget import budget_dataset
from rtgel.joblog import job_log

job_log(snakemake)

table = pd.concat([pd.read_csv(path, keep_default_na=False, na_values=[""]) for path in snakemake.input], ignore_index=True)
write_dataset(budget_dataset(table), snakemake.output.nc, rule="error_budget")
with atomic_path(snakemake.output.csv) as tmp:
    table.to_csv(tmp, index=False, float_format="%.8g")
