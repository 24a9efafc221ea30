"""Rule figure_fem_vs_model: the hair sets of plotting.fem_vs_model.datasets, one panel each, fitted with Eq. 3 and with the FEM stretch surface."""

from rtgel.datasets import read_dataset
from rtgel.joblog import job_log
from rtgel.plotting import fem_vs_model, style

job_log(snakemake)

plotting = snakemake.params.plotting
data = fem_vs_model.figure_data([read_dataset(p) for p in snakemake.input.fits], plotting)
style.save(fem_vs_model.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"], data.table, snakemake.output.data)
