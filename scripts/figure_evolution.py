"""Rule figure_evolution: Fig. 4F (the predicted hair distribution of Eq. 4 as alpha~ grows)."""

from rtgel.datasets import atomic_path, read_dataset
from rtgel.plotting import fig4f_evolution, style

p = snakemake.params
initial = read_dataset(snakemake.input.initial)
beta = read_dataset(snakemake.input.beta)
fig = fig4f_evolution.plot(initial, beta, p.beta_source, p.beta_value, p.plotting)
style.save(fig, snakemake.output.pdf, snakemake.output.png, p.plotting["dpi"])
with atomic_path(snakemake.output.data) as tmp:
    fig4f_evolution.figure_data(initial, beta, p.beta_source, p.beta_value, p.plotting).to_csv(tmp, index=False, float_format="%.8g")
