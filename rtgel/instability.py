"""The liquid Rayleigh-Taylor instability of the thin coating (step ii of the experiment).

A film of thickness delta0 and viscosity eta on the outside of a cylinder spinning at Omega1 feels
the centrifugal acceleration g = R Omega1^2 pointing away from the cylinder. In the lubrication
(thin-film) limit a perturbation of wavenumber k grows at the rate

    sigma(k) = delta0^3 k^2 (rho g - gamma k^2) / (3 eta),

maximal at k* = 1 / (sqrt(2) l_c), i.e. the pattern wavelength 2 pi sqrt(2) l_c (paper, main text),
with the growth time tau = 1 / sigma(k*) = 12 eta l_c^4 / (gamma delta0^3) (the paper's text prints
l_c^2, which is dimensionally wrong; see docs/physics.md#growth-time).

All functions take and return SI units. ``experiments_table`` and ``omega1_sweep`` gather these
numbers per experiment and over a range of Omega1 (the Fig. S2 analogue) for the `instability` rule.
"""

from __future__ import annotations

import math

import numpy as np

from . import params


def growth_rate(k_per_m, gamma_N_per_m, rho_kg_per_m3, g_m_per_s2, viscosity_Pa_s, thickness_m):
    """Thin-film growth rate sigma(k) (1/s) of a mode of wavenumber k (1/m)."""
    k = np.asarray(k_per_m, dtype=float)
    return thickness_m**3 * k**2 * (rho_kg_per_m3 * g_m_per_s2 - gamma_N_per_m * k**2) / (3.0 * viscosity_Pa_s)


def fastest_wavenumber(lc_m):
    """Wavenumber of the fastest-growing mode, k* = 1 / (sqrt(2) l_c) (1/m)."""
    return 1.0 / (math.sqrt(2.0) * np.asarray(lc_m, dtype=float))


def fastest_wavelength(lc_m):
    """Wavelength of the fastest-growing mode, 2 pi sqrt(2) l_c (m): the spacing of the drops."""
    return 2.0 * math.pi / fastest_wavenumber(lc_m)


def growth_time(lc_m, gamma_N_per_m, viscosity_Pa_s, thickness_m):
    """Growth time of the fastest mode, tau = 12 eta l_c^4 / (gamma delta0^3) (s)."""
    return 12.0 * viscosity_Pa_s * np.asarray(lc_m, dtype=float) ** 4 / (gamma_N_per_m * thickness_m**3)


def experiments_table(experiments, viscosity_Pa_s, thickness_m):
    """One row per experiment (its melt's properties merged in): l_c, wavelength and growth time (SI)."""
    import pandas as pd

    rows = []
    for name, exp in experiments.items():
        lc = params.Experiment.from_mapping(exp).lc_m
        rows.append(
            {
                "experiment": name,
                "melt": exp["melt"],
                "R_m": exp["R_m"],
                "omega1_rpm": exp["omega1_rpm"],
                "lc_m": lc,
                "wavelength_m": float(fastest_wavelength(lc)),
                "growth_time_s": float(growth_time(lc, exp["gamma_N_per_m"], viscosity_Pa_s, thickness_m)),
            }
        )
    return pd.DataFrame(rows)


def omega1_sweep(melts, radii_m, omega1_rpm, viscosity_Pa_s, thickness_m):
    """l_c, wavelength and growth time over melts x cylinder radii x Omega1 as an xarray Dataset (Fig. S2).

    `melts` maps a melt's name to its gamma_N_per_m and rho_kg_per_m3.
    """
    import xarray as xr

    names = list(melts)
    radii = np.asarray(radii_m, dtype=float)
    omega1 = np.asarray(omega1_rpm, dtype=float)
    lc = np.empty((len(names), len(radii), len(omega1)))
    tau = np.empty_like(lc)
    for i, melt in enumerate(names):
        gamma, rho = melts[melt]["gamma_N_per_m"], melts[melt]["rho_kg_per_m3"]
        for j, R in enumerate(radii):
            lc[i, j] = params.capillary_length(gamma, rho, R, omega1)
            tau[i, j] = growth_time(lc[i, j], gamma, viscosity_Pa_s, thickness_m)
    dims = ("melt", "R", "omega1")
    return xr.Dataset(
        {
            "lc": (dims, lc, {"units": "m", "long_name": "capillary length l_c"}),
            "wavelength": (dims, fastest_wavelength(lc), {"units": "m", "long_name": "fastest-growing wavelength 2 pi sqrt(2) l_c"}),
            "growth_time": (dims, tau, {"units": "s", "long_name": "growth time 12 eta l_c^4 / (gamma delta0^3)"}),
        },
        coords={
            # CF 1.8 section 6.1.1: labels are an auxiliary coordinate; a coordinate variable is numeric
            "melt_name": ("melt", names, {"units": "1", "long_name": "melt"}),
            "R": ("R", radii, {"units": "m", "long_name": "cylinder radius"}),
            "omega1": ("omega1", omega1, {"units": "rpm", "long_name": "rotation speed of the instability step"}),
        },
        attrs={"title": "Capillary length, fastest wavelength and growth time of the thin-film Rayleigh-Taylor instability (paper Fig. S2)",
               "source": "linear stability of a thin viscous coating (rtgel.instability)", "viscosity_Pa_s": viscosity_Pa_s, "coating_thickness_m": thickness_m},
    )
