"""Rule instability: l_c, wavelength and growth time per experiment, and the Fig. S2 sweep over Omega1."""

import numpy as np

from rtgel import instability
from rtgel.datasets import atomic_path, write_dataset
from rtgel.joblog import job_log

job_log(snakemake)

p = snakemake.params
eta = p.instability["viscosity_Pa_s"]
delta0 = p.instability["coating_thickness_m"]

with atomic_path(snakemake.output.table) as tmp:
    instability.experiments_table(p.experiments, eta, delta0).to_csv(tmp, index=False, float_format="%.10g")

lo, hi = p.instability["omega1_rpm_range"]
omega1 = np.linspace(lo, hi, p.instability["n_omega1"])
radii = list(np.asarray(p.cylinders_R_m, dtype=float))
ds = instability.omega1_sweep(p.melts, radii, omega1, eta, delta0)
write_dataset(ds, snakemake.output.sweep, rule="instability", params=dict(p.instability, melts=p.melts, cylinders_R_m=radii))
