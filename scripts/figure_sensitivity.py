"""Rule figure_sensitivity: lambda(alpha) of one drop under every sensitivity variant, against the default."""

from rtgel.datasets import read_dataset
from rtgel.joblog import job_log
from rtgel.plotting import sensitivity, style

job_log(snakemake)

plotting = snakemake.params.plotting
variants = {name: read_dataset(path) for name, path in zip(snakemake.params.variants, snakemake.input.variants)}
data = sensitivity.figure_data(read_dataset(snakemake.input.fem), variants, plotting)
style.save(sensitivity.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"], data.table, snakemake.output.data)
