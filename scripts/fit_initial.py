"""Rule fit_initial: maximum-likelihood log-normal of one drop set, cut at the stability limit (Fig. 4A)."""

import pandas as pd

from rtgel import stats
from rtgel.datasets import atomic_path, read_dataset, write_dataset
from rtgel.fits import initial_fit_dataset, process_numbers
from rtgel.joblog import job_log
from rtgel.measurements import MIN_FIT_HEIGHTS, read_heights

job_log(snakemake)

p = snakemake.params
name = snakemake.wildcards.dataset
lc = process_numbers(p.experiment)[0] if p.experiment else None
x = read_heights(snakemake.input.heights, lc_m=lc, min_count=MIN_FIT_HEIGHTS, **p.spec)
cut = float(read_dataset(snakemake.input.shapes).attrs["stability_limit_h0_over_lc"]) if p.cut else None
try:
    fits = stats.fit_initial(x, cut=cut), stats.fit_initial(x, cut=None)
except ValueError as exc:  # drops above the cut, or no spread: named by their file
    raise ValueError(f"{snakemake.input.heights}: {exc}") from None
ds, rows = initial_fit_dataset(name, x, *fits)
write_dataset(ds, snakemake.output.nc, rule="fit_initial", params={"dataset": name, "cut": cut, **p.spec})
with atomic_path(snakemake.output.csv) as tmp:
    pd.DataFrame(rows).to_csv(tmp, index=False, float_format="%.8g")
