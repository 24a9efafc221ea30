"""Rule figure_stretching: Fig. 2B-C (FEM shapes after each speed step; steady height against Omega); config plotting.stretching."""

from rtgel.datasets import read_dataset
from rtgel.joblog import job_log
from rtgel.plotting import stretching, style

job_log(snakemake)

plotting = snakemake.params.plotting
measured = stretching.read_measured(snakemake.input.measured[0]) if snakemake.input.measured else None
data = stretching.figure_data(read_dataset(snakemake.input.drops), measured, plotting)
style.save(stretching.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"], data.table, snakemake.output.data)
