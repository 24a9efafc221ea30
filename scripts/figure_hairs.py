"""Rule figure_hairs: Fig. 4A-D (histograms of h0/l_c and h/l_c, log-normal fit, fitted model); config plotting.hairs."""

from rtgel.datasets import read_dataset
from rtgel.joblog import job_log
from rtgel.plotting import hairs, style

job_log(snakemake)

plotting = snakemake.params.plotting
initial = read_dataset(snakemake.input.initial)
data = hairs.figure_data(initial, [read_dataset(p) for p in snakemake.input.hairs], plotting)
style.save(hairs.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"], data.table, snakemake.output.data)
