"""Rule figure_lambda_alpha: stretch against dimensionless gravity for the drop family (Fig. 3); config plotting.lambda_alpha."""

from rtgel.datasets import read_dataset
from rtgel.joblog import job_log
from rtgel.plotting import lambda_alpha, style

job_log(snakemake)

plotting = snakemake.params.plotting
measured = lambda_alpha.read_measured(snakemake.input.measured[0]) if snakemake.input.measured else None
drop_fits = [read_dataset(f) for f in snakemake.input.drop_fits]
data = lambda_alpha.figure_data(read_dataset(snakemake.input.fem), read_dataset(snakemake.input.shapes), measured, plotting, drop_fits)
style.save(lambda_alpha.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"], data.table, snakemake.output.data)
