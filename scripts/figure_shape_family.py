"""Rule figure_shape_family: the drop-shape family (inset of Fig. 3)."""

from rtgel.datasets import atomic_path, read_dataset
from rtgel.plotting import shape_family, style

shapes = read_dataset(snakemake.input.shapes)
fig = shape_family.plot(shapes, snakemake.params.plotting)
style.save(fig, snakemake.output.pdf, snakemake.output.png, snakemake.params.plotting["dpi"])
with atomic_path(snakemake.output.data) as tmp:
    shape_family.figure_data(shapes).to_csv(tmp, index=False, float_format="%.8g")
