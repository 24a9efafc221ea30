"""Rule figure_stretching: Fig. 2B-C (FEM shapes after each speed step; steady height against Omega)."""

from rtgel.datasets import atomic_path, read_dataset
from rtgel.plotting import fig2_stretching, style

plotting = snakemake.params.plotting
ds = read_dataset(snakemake.input.drops)
measured = fig2_stretching.read_measured(snakemake.input.measured[0]) if snakemake.input.measured else None
fig = fig2_stretching.plot(ds, plotting, measured)
style.save(fig, snakemake.output.pdf, snakemake.output.png, plotting["dpi"])
with atomic_path(snakemake.output.data) as tmp:
    fig2_stretching.figure_data(ds, plotting).to_csv(tmp, index=False, float_format="%.8g")
