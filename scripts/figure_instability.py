"""Rule figure_instability: Fig. S2 analogue (wavelength and growth time against Omega1); config plotting.instability."""

from rtgel.datasets import read_dataset
from rtgel.joblog import job_log
from rtgel.plotting import instability, style

job_log(snakemake)

plotting = snakemake.params.plotting
data = instability.figure_data(read_dataset(snakemake.input.sweep), plotting)
style.save(instability.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"], data.table, snakemake.output.data)
