"""Rule figure_fem_vs_model: one hair set fitted with Eq. 3 and with the FEM stretch surface."""

from rtgel.datasets import atomic_path, read_dataset
from rtgel.plotting import fem_vs_model, style

plotting = snakemake.params.plotting
ds = read_dataset(snakemake.input.fit)
fig = fem_vs_model.plot(ds, plotting)
style.save(fig, snakemake.output.pdf, snakemake.output.png, plotting["dpi"])
with atomic_path(snakemake.output.data) as tmp:
    fem_vs_model.figure_data(ds, plotting).to_csv(tmp, index=False, float_format="%.8g")
