"""Rule figure_eq3_bias: G_fit/G_true of FEM-surface patterns fitted with Eq. 3 and with the FEM surface, and the intervals' coverage."""

from rtgel.datasets import read_dataset
from rtgel.joblog import job_log
from rtgel.plotting import eq3_bias, style

job_log(snakemake)

plotting = snakemake.params.plotting
data = eq3_bias.figure_data(read_dataset(snakemake.input.study), plotting)
style.save(eq3_bias.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"], data.table, snakemake.output.data)
