"""Rule figure_lambda_alpha: stretch against dimensionless gravity for the drop family (Fig. 3)."""

from rtgel.datasets import atomic_path, read_dataset
from rtgel.plotting import lambda_alpha, style

fem = read_dataset(snakemake.input.fem)
shapes = read_dataset(snakemake.input.shapes)
measured = lambda_alpha.read_measured(snakemake.input.measured[0]) if snakemake.input.measured else None
fig = lambda_alpha.plot(fem, snakemake.params.plotting, shapes, measured)
style.save(fig, snakemake.output.pdf, snakemake.output.png, snakemake.params.plotting["dpi"])
with atomic_path(snakemake.output.data) as tmp:
    lambda_alpha.figure_data(fem).to_csv(tmp, index=False, float_format="%.8g")
