"""Rule figure_error_budget: the tornado chart of the error budget of G per hair pattern (rtgel.error_budget)."""

from rtgel.datasets import read_dataset
from rtgel.joblog import job_log
from rtgel.plotting import error_budget, style

job_log(snakemake)

plotting = snakemake.params.plotting
data = error_budget.figure_data(read_dataset(snakemake.input.budget), plotting)
style.save(error_budget.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"], data.table, snakemake.output.data)
