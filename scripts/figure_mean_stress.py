"""Rule figure_mean_stress: the largest mean stress against alpha per drop, with 5G/2 and the paper's alpha ~ 8; config plotting.mean_stress."""

from rtgel.datasets import read_dataset
from rtgel.plotting import mean_stress, style
from rtgel.plotting.common import write_table

plotting = snakemake.params.plotting
data = mean_stress.figure_data(read_dataset(snakemake.input.fem), plotting)
write_table(data.table, snakemake.output.data)
style.save(mean_stress.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"])
