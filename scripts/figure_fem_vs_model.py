"""Rule figure_fem_vs_model: one hair set fitted with Eq. 3 and with the FEM stretch surface; config plotting.fem_vs_model."""

from rtgel.datasets import read_dataset
from rtgel.joblog import job_log
from rtgel.plotting import fem_vs_model, style

job_log(snakemake)

plotting = snakemake.params.plotting
data = fem_vs_model.figure_data(read_dataset(snakemake.input.fit), plotting)
style.save(fem_vs_model.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"], data.table, snakemake.output.data)
