"""Rule figure_axisymmetry_check: the hexagonal unit cell against the axisymmetric one (3D check of Figs. 2-3); config plotting.axisymmetry_check."""

from rtgel.datasets import read_dataset
from rtgel.joblog import job_log
from rtgel.plotting import axisymmetry_check, style
from rtgel.plotting.common import write_table

job_log(snakemake)

plotting = snakemake.params.plotting
data = axisymmetry_check.figure_data(read_dataset(snakemake.input.check), plotting)
write_table(data.table, snakemake.output.data)
style.save(axisymmetry_check.plot(data, plotting), snakemake.output.pdf, snakemake.output.png, plotting["dpi"])
