"""Rule figure_shape_family: the drop-shape family (inset of Fig. 3); config plotting.shape_family."""

from rtgel.datasets import read_dataset
from rtgel.joblog import job_log
from rtgel.plotting import shape_family, style

job_log(snakemake)

plotting = snakemake.params.plotting
data = shape_family.figure_data(read_dataset(snakemake.input.shapes), plotting)
style.save(shape_family.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"], data.table, snakemake.output.data)
