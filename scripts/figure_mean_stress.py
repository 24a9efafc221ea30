"""Rule figure_mean_stress: the largest mean stress against alpha per drop, with 5G/2 and the paper's alpha ~ 8; config plotting.mean_stress."""

from rtgel.datasets import read_dataset
from rtgel.joblog import job_log
from rtgel.plotting import mean_stress, style

job_log(snakemake)

plotting = snakemake.params.plotting
data = mean_stress.figure_data(read_dataset(snakemake.input.fem), plotting)
style.save(mean_stress.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"], data.table, snakemake.output.data)
