"""Rule figure_instability: Fig. S2 analogue (wavelength and growth time against Omega1)."""

from rtgel.datasets import atomic_path, read_dataset
from rtgel.plotting import instability, style

sweep = read_dataset(snakemake.input.sweep)
fig = instability.plot(sweep, snakemake.params.plotting)
style.save(fig, snakemake.output.pdf, snakemake.output.png, snakemake.params.plotting["dpi"])
with atomic_path(snakemake.output.data) as tmp:
    instability.figure_data(sweep).to_csv(tmp, index=False, float_format="%.8g")
