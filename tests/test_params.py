"""Process parameters: l_c, g_eff, alpha and alpha~ (paper Eq. 1, Methods)."""

import math

import pytest

from rtgel import params


def test_capillary_length_of_the_paper_experiment():
    """Hand calculation: VPS-8 at 400 rpm on R = 63.6 mm, l_c = sqrt(gamma / (rho R Omega1^2)) = 0.419 mm."""
    omega = 400 * 2 * math.pi / 60
    expected = math.sqrt(0.021 / (1070 * 0.0636 * omega**2))
    assert params.capillary_length(0.021, 1070, 0.0636, 400) == pytest.approx(expected, rel=1e-12)
    assert expected == pytest.approx(4.19e-4, rel=1e-2)


def test_alpha_tilde_and_shear_modulus_are_inverse():
    """alpha~ = rho g_eff l_c / G, and G recovered from alpha~; alpha = alpha~ h0 / l_c."""
    exp = params.Experiment(0.021, 1070.0, 0.0636, 400.0, 1000.0)
    a = exp.alpha_tilde(41.5)
    assert exp.shear_modulus(a) == pytest.approx(41.5, rel=1e-12)
    h0 = 1.7 * exp.lc_m
    assert params.alpha(1070.0, exp.g_eff_m_per_s2, h0, 41.5) == pytest.approx(1.7 * a, rel=1e-12)


def test_omega2_for_alpha_tilde_round_trips():
    """The speed that gives alpha~ = 6.36 at G = 24.7 Pa gives back that alpha~."""
    w2 = params.omega2_for_alpha_tilde(0.021, 1070.0, 0.0636, 400.0, 24.7, 6.36)
    exp = params.Experiment(0.021, 1070.0, 0.0636, 400.0, float(w2))
    assert exp.alpha_tilde(24.7) == pytest.approx(6.36, rel=1e-12)


@pytest.mark.parametrize(
    "call",
    [
        lambda: params.capillary_length(0.021, -1.0, 0.0636, 400),
        lambda: params.capillary_length(0.021, 1070, 0.0, 400),
        lambda: params.acceleration_jump(0.0636, 400, 300),
        lambda: params.alpha(1070, 100, 1e-3, 0.0),
    ],
)
def test_bad_values_are_errors(call):
    with pytest.raises(ValueError):
        call()
