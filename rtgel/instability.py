"""The liquid Rayleigh-Taylor instability of the thin coating (step ii of the experiment).

A film of thickness delta0 and viscosity eta on the outside of a cylinder spinning at Omega1 feels
the centrifugal acceleration g = R Omega1^2 pointing away from the cylinder. In the lubrication
(thin-film) limit a perturbation of wavenumber k grows at the rate

    sigma(k) = delta0^3 k^2 (rho g - gamma k^2) / (3 eta),

maximal at k* = 1 / (sqrt(2) l_c), i.e. the pattern wavelength 2 pi sqrt(2) l_c (paper, main text),
with the growth time tau = 1 / sigma(k*) = 12 eta l_c^4 / (gamma delta0^3) (the paper's text prints
l_c^2, which is dimensionally wrong; see docs/physics.md#growth-time).

All functions take and return SI units.
"""

from __future__ import annotations

import math

import numpy as np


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
