"""Process and material parameters: the capillary length, the acceleration jump and alpha.

Everything here is in SI units; it is the one place where dimensional quantities enter the
library. The dimensionless numbers it returns are what the rest of rtgel works with.

Paper: l_c = sqrt(gamma / (rho R Omega1^2)) (main text), g_eff = R (Omega2^2 - Omega1^2)
(Methods), alpha = rho g_eff h0 / G (Eq. 1) and alpha~ = rho g_eff l_c / G (Fig. 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def rpm_to_rad_per_s(rpm):
    """Convert a rotation speed from revolutions per minute to rad/s."""
    return np.asarray(rpm, dtype=float) * (2.0 * math.pi / 60.0)


def _positive(name, value):
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{name} must be positive and finite, got {value!r}")
    return arr


def centrifugal_acceleration(R_m, omega_rpm):
    """Centrifugal acceleration R Omega^2 at the cylinder surface, in m/s^2."""
    R = _positive("R_m", R_m)
    omega = rpm_to_rad_per_s(omega_rpm)
    return R * omega**2


def capillary_length(gamma_N_per_m, rho_kg_per_m3, R_m, omega1_rpm):
    """Generalised capillary length l_c = sqrt(gamma / (rho R Omega1^2)), in m."""
    gamma = _positive("gamma_N_per_m", gamma_N_per_m)
    rho = _positive("rho_kg_per_m3", rho_kg_per_m3)
    g1 = centrifugal_acceleration(R_m, _positive("omega1_rpm", omega1_rpm))
    return np.sqrt(gamma / (rho * g1))


def acceleration_jump(R_m, omega1_rpm, omega2_rpm):
    """g_eff = R (Omega2^2 - Omega1^2), the body force per unit mass applied to the gelled drop (m/s^2).

    A speed-down (Omega2 < Omega1) would compress the drop, which the paper does not study.
    """
    if np.any(np.asarray(omega2_rpm, float) <= np.asarray(omega1_rpm, float)):
        raise ValueError(
            f"omega2_rpm ({omega2_rpm}) must exceed omega1_rpm ({omega1_rpm}): "
            "the hairs form on a speed-up"
        )
    return centrifugal_acceleration(R_m, omega2_rpm) - centrifugal_acceleration(R_m, omega1_rpm)


def alpha(rho_kg_per_m3, g_eff_m_per_s2, h0_m, G_Pa):
    """Dimensionless acceleration of one drop, alpha = rho g_eff h0 / G (paper Eq. 1)."""
    return (
        _positive("rho_kg_per_m3", rho_kg_per_m3)
        * _positive("g_eff_m_per_s2", g_eff_m_per_s2)
        * _positive("h0_m", h0_m)
        / _positive("G_Pa", G_Pa)
    )


def alpha_tilde(rho_kg_per_m3, g_eff_m_per_s2, lc_m, G_Pa):
    """Global parameter of one experiment, alpha~ = rho g_eff l_c / G (paper, Fig. 4); alpha = alpha~ h0/l_c."""
    return alpha(rho_kg_per_m3, g_eff_m_per_s2, lc_m, G_Pa)


def shear_modulus_from_alpha_tilde(rho_kg_per_m3, g_eff_m_per_s2, lc_m, alpha_tilde_value):
    """Invert alpha~ = rho g_eff l_c / G for G (Pa)."""
    return alpha(rho_kg_per_m3, g_eff_m_per_s2, lc_m, alpha_tilde_value)


def omega2_for_alpha_tilde(gamma_N_per_m, rho_kg_per_m3, R_m, omega1_rpm, G_Pa, alpha_tilde_value):
    """The second speed (rpm) at which an experiment reaches a given alpha~ for a given G."""
    lc = capillary_length(gamma_N_per_m, rho_kg_per_m3, R_m, omega1_rpm)
    g_eff = _positive("alpha_tilde", alpha_tilde_value) * _positive("G_Pa", G_Pa) / (rho_kg_per_m3 * lc)
    omega1 = rpm_to_rad_per_s(omega1_rpm)
    omega2 = np.sqrt(omega1**2 + g_eff / _positive("R_m", R_m))
    return omega2 * 60.0 / (2.0 * math.pi)


@dataclass(frozen=True)
class Experiment:
    """One spin-coating experiment: melt properties, cylinder radius and the two speeds (SI, rpm)."""

    gamma_N_per_m: float
    rho_kg_per_m3: float
    R_m: float
    omega1_rpm: float
    omega2_rpm: float | None = None

    @classmethod
    def from_mapping(cls, exp) -> "Experiment":
        """From a config experiment with its melt's properties merged in (other keys, e.g. melt, ignored)."""
        return cls(exp["gamma_N_per_m"], exp["rho_kg_per_m3"], exp["R_m"], exp["omega1_rpm"], exp.get("omega2_rpm"))

    @property
    def lc_m(self) -> float:
        """Capillary length l_c (m)."""
        return float(capillary_length(self.gamma_N_per_m, self.rho_kg_per_m3, self.R_m, self.omega1_rpm))

    @property
    def g_eff_m_per_s2(self) -> float:
        """Acceleration jump g_eff (m/s^2); needs omega2_rpm."""
        if self.omega2_rpm is None:
            raise ValueError("this experiment has no omega2_rpm, so no acceleration jump")
        return float(acceleration_jump(self.R_m, self.omega1_rpm, self.omega2_rpm))

    def alpha_tilde(self, G_Pa: float) -> float:
        """alpha~ = rho g_eff l_c / G for a shear modulus G (Pa)."""
        return float(alpha_tilde(self.rho_kg_per_m3, self.g_eff_m_per_s2, self.lc_m, G_Pa))

    def shear_modulus(self, alpha_tilde_value: float) -> float:
        """G (Pa) that gives this experiment the dimensionless acceleration alpha~."""
        return float(
            shear_modulus_from_alpha_tilde(self.rho_kg_per_m3, self.g_eff_m_per_s2, self.lc_m, alpha_tilde_value)
        )
