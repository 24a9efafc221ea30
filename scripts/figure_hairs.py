"""Rule figure_hairs: Fig. 4A-D (histograms of h0/l_c and h/l_c, log-normal fit, fitted model)."""

from rtgel.datasets import atomic_path, read_dataset
from rtgel.plotting import fig4_hairs, style

plotting = snakemake.params.plotting
initial = read_dataset(snakemake.input.initial)
hairs = [read_dataset(p) for p in snakemake.input.hairs]
fig = fig4_hairs.plot(initial, hairs, plotting)
style.save(fig, snakemake.output.pdf, snakemake.output.png, plotting["dpi"])
with atomic_path(snakemake.output.data) as tmp:
    fig4_hairs.figure_data(initial, hairs, plotting).to_csv(tmp, index=False, float_format="%.8g")
