"""Rule figure_drop_to_hair: Fig. 1A analogue (side views of drops and hairs at true scale)."""

from rtgel.datasets import atomic_path, read_dataset
from rtgel.plotting import fig1_drop_to_hair, style

plotting = snakemake.params.plotting
ds = read_dataset(snakemake.input.drops)
fig = fig1_drop_to_hair.plot(ds, plotting)
style.save(fig, snakemake.output.pdf, snakemake.output.png, plotting["dpi"])
with atomic_path(snakemake.output.data) as tmp:
    fig1_drop_to_hair.figure_data(ds).to_csv(tmp, index=False, float_format="%.8g")
