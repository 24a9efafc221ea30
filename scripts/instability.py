"""Rule instability: l_c, wavelength and growth time per experiment, and the Fig. S2 sweep over Omega1."""

import numpy as np
import pandas as pd
import xarray as xr

from rtgel import instability, params
from rtgel.datasets import atomic_path, write_dataset

p = snakemake.params
eta = p.instability["viscosity_Pa_s"]
delta0 = p.instability["coating_thickness_m"]

rows = []
for name, exp in p.experiments.items():
    lc = params.Experiment.from_mapping(exp).lc_m
    rows.append(
        {
            "experiment": name,
            "melt": exp["melt"],
            "R_m": exp["R_m"],
            "omega1_rpm": exp["omega1_rpm"],
            "lc_m": lc,
            "wavelength_m": float(instability.fastest_wavelength(lc)),
            "growth_time_s": float(instability.growth_time(lc, exp["gamma_N_per_m"], eta, delta0)),
        }
    )
with atomic_path(snakemake.output.table) as tmp:
    pd.DataFrame(rows).to_csv(tmp, index=False, float_format="%.10g")

lo, hi = p.instability["omega1_rpm_range"]
omega1 = np.linspace(lo, hi, p.instability["n_omega1"])
melts = list(p.melts)
radii = np.asarray(p.cylinders_R_m, dtype=float)
lc = np.empty((len(melts), len(radii), len(omega1)))
tau = np.empty_like(lc)
for i, melt in enumerate(melts):
    gamma, rho = p.melts[melt]["gamma_N_per_m"], p.melts[melt]["rho_kg_per_m3"]
    for j, R in enumerate(radii):
        lc[i, j] = params.capillary_length(gamma, rho, R, omega1)
        tau[i, j] = instability.growth_time(lc[i, j], gamma, eta, delta0)
ds = xr.Dataset(
    {
        "lc": (("melt", "R", "omega1"), lc, {"units": "m", "long_name": "capillary length l_c"}),
        "wavelength": (
            ("melt", "R", "omega1"),
            instability.fastest_wavelength(lc),
            {"units": "m", "long_name": "fastest-growing wavelength 2 pi sqrt(2) l_c"},
        ),
        "growth_time": (
            ("melt", "R", "omega1"),
            tau,
            {"units": "s", "long_name": "growth time 12 eta l_c^4 / (gamma delta0^3)"},
        ),
    },
    coords={
        "melt": ("melt", melts, {"units": "1", "long_name": "melt"}),
        "R": ("R", radii, {"units": "m", "long_name": "cylinder radius"}),
        "omega1": ("omega1", omega1, {"units": "rpm", "long_name": "rotation speed of the instability step"}),
    },
    attrs={"title": "Capillary length, fastest wavelength and growth time of the thin-film Rayleigh-Taylor instability (paper Fig. S2)",
           "source": "linear stability of a thin viscous coating (rtgel.instability)", "viscosity_Pa_s": eta, "coating_thickness_m": delta0},
)
write_dataset(ds, snakemake.output.sweep, rule="instability", params=dict(p.instability, melts=p.melts, cylinders_R_m=list(radii)))
