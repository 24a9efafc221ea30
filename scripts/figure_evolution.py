"""Rule figure_evolution: Fig. 4F (the predicted hair distribution of Eq. 4 as alpha~ grows); config plotting.evolution."""

from rtgel.datasets import read_dataset
from rtgel.joblog import job_log
from rtgel.plotting import evolution, style

job_log(snakemake)

p = snakemake.params
initial = read_dataset(snakemake.input.initial)
data = evolution.figure_data(initial, read_dataset(snakemake.input.beta), p.beta_source, p.beta_value, p.plotting)
style.save(evolution.plot(data, p.plotting), snakemake.output.pdf, snakemake.output.png, p.plotting["dpi"], data.table, snakemake.output.data)
