"""Rule eq3_bias: FEM-surface hair patterns fitted with Eq. 3 and with the FEM surface (rtgel.eq3_bias)."""

from rtgel.datasets import read_dataset, write_dataset
from rtgel.eq3_bias import BiasStudy, eq3_bias, study_options
from rtgel.joblog import job_log

job_log(snakemake)

p = snakemake.params
options = study_options(p.synthetic, p.fit, read_dataset(snakemake.input.shapes), read_dataset(snakemake.input.beta))
ds = eq3_bias(read_dataset(snakemake.input.fem), BiasStudy.from_config(p.study), **options)
write_dataset(ds, snakemake.output[0], rule="eq3_bias", params={"eq3_bias": dict(p.study), "synthetic": dict(p.synthetic), "fit": dict(p.fit)})
