"""Rule fit_G_drops: G of one declared stretched-drop file against the FEM surface (rtgel.calibration, Figs. 2C, 3)."""

import warnings

import pandas as pd

from rtgel import calibration
from rtgel.datasets import atomic_path, write_dataset
from rtgel.joblog import job_log
from rtgel.params import Experiment

log = job_log(snakemake)

p = snakemake.params
name = snakemake.wildcards.stretched
exp = p.drops["experiment"]
lc, rho = Experiment.from_mapping(exp).lc_m, float(exp["rho_kg_per_m3"])
drops = calibration.read_drops(snakemake.input.drops, lc_m=lc, rel_err=p.drops["rel_err"])
g_eff = calibration.row_g_eff(drops, exp["R_m"], exp["omega1_rpm"], exp.get("omega2_rpm"))
with warnings.catch_warnings():
    warnings.simplefilter("always")  # every warning of the fit reaches the log (job_log captures them), repeats too
    fit = calibration.fit_drops(drops, calibration.FemSurface.from_file(snakemake.input.fem), lc, rho, g_eff, level=p.level)
log.info("%s: G = %.6g Pa [%.6g, %.6g], %d of %d rows", name, fit.G_Pa, fit.G_low_Pa, fit.G_high_Pa, fit.n_used, drops.h0.size)
ds = calibration.drop_fit_dataset(name, drops, fit, lc, rho, g_eff)
write_dataset(ds, snakemake.output.nc, rule="fit_G_drops", params={"dataset": name, **p.drops, "level": p.level})
with atomic_path(snakemake.output.csv) as tmp:
    pd.DataFrame(calibration.summary_rows(name, fit)).to_csv(tmp, index=False, float_format="%.8g")
