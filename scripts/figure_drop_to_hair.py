"""Rule figure_drop_to_hair: Fig. 1A analogue (side views of drops and hairs at true scale); config plotting.drop_to_hair."""

from rtgel.datasets import read_dataset
from rtgel.joblog import job_log
from rtgel.plotting import drop_to_hair, style

job_log(snakemake)

plotting = snakemake.params.plotting
data = drop_to_hair.figure_data(read_dataset(snakemake.input.drops), plotting)
style.save(drop_to_hair.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"], data.table, snakemake.output.data)
