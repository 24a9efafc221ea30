"""Liquid Rayleigh-Taylor instability of the coating (paper, main text; docs/physics.md#growth-time)."""

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from rtgel import instability, params

VPS8 = dict(gamma_N_per_m=0.021, rho_kg_per_m3=1070.0)


@pytest.mark.parametrize("omega1_rpm", [200.0, 400.0, 900.0])
def test_fastest_mode_against_numerical_maximisation(omega1_rpm):
    """Independent reference: a direct numerical maximisation of sigma(k).

    The fastest wavelength is 2 pi sqrt(2) l_c and the growth time 1/sigma_max is 12 eta l_c^4 / (gamma delta0^3).
    """
    R, eta, delta0 = 0.0636, 1.0, 1e-3
    lc = params.capillary_length(VPS8["gamma_N_per_m"], VPS8["rho_kg_per_m3"], R, omega1_rpm)
    g = params.centrifugal_acceleration(R, omega1_rpm)

    def minus_sigma(k):
        return -instability.growth_rate(k, VPS8["gamma_N_per_m"], VPS8["rho_kg_per_m3"], g, eta, delta0)

    res = minimize_scalar(minus_sigma, bounds=(0.01 / lc, 10.0 / lc), method="bounded", options={"xatol": 1e-10 / lc})
    assert res.x == pytest.approx(instability.fastest_wavenumber(lc), rel=1e-6)
    assert 2 * np.pi / res.x == pytest.approx(instability.fastest_wavelength(lc), rel=1e-6)
    assert 1.0 / -res.fun == pytest.approx(instability.growth_time(lc, VPS8["gamma_N_per_m"], eta, delta0), rel=1e-9)


def test_growth_time_equals_its_second_form():
    """docs/physics.md#growth-time: tau = 12 eta l_c^4 / (gamma delta0^3) = 12 eta gamma / (delta0^3 (rho g)^2)."""
    R, omega1, eta, delta0 = 0.0381, 600.0, 2.0, 5e-4
    g = params.centrifugal_acceleration(R, omega1)
    lc = params.capillary_length(VPS8["gamma_N_per_m"], VPS8["rho_kg_per_m3"], R, omega1)
    expected = 12 * eta * VPS8["gamma_N_per_m"] / (delta0**3 * (VPS8["rho_kg_per_m3"] * g) ** 2)
    assert instability.growth_time(lc, VPS8["gamma_N_per_m"], eta, delta0) == pytest.approx(expected, rel=1e-12)


def test_stable_long_waves_and_short_waves():
    """sigma vanishes at k = 1/l_c (capillary cut-off) and is negative beyond it."""
    R, omega1 = 0.0636, 400.0
    g = params.centrifugal_acceleration(R, omega1)
    lc = params.capillary_length(VPS8["gamma_N_per_m"], VPS8["rho_kg_per_m3"], R, omega1)
    args = (VPS8["gamma_N_per_m"], VPS8["rho_kg_per_m3"], g, 1.0, 1e-3)
    assert instability.growth_rate(1.0 / lc, *args) == pytest.approx(0.0, abs=1e-12)
    assert instability.growth_rate(1.5 / lc, *args) < 0 < instability.growth_rate(0.5 / lc, *args)
