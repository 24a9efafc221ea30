"""Rule figure_drop_to_hair: Fig. 1A analogue (side views of drops and hairs at true scale); config plotting.drop_to_hair."""

from rtgel.datasets import read_dataset
from rtgel.plotting import drop_to_hair, style
from rtgel.plotting.common import write_table

plotting = snakemake.params.plotting
data = drop_to_hair.figure_data(read_dataset(snakemake.input.drops), plotting)
write_table(data.table, snakemake.output.data)
style.save(drop_to_hair.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"])
