"""Seed drops: Young-Laplace pendant drops hanging from the film (paper Eq. 5)."""

import numpy as np
import pytest
from scipy import integrate, special

from rtgel import pendant

J11 = special.jn_zeros(1, 1)[0]  # first zero of J1: where a flat drop's slope vanishes again


def _curvature_sum(drop):
    """Sum of the principal curvatures of the output profile, by finite differences of the points alone."""
    s, r, y = drop.s, drop.r, drop.h0 - drop.z
    dr, dy = np.gradient(r, s, edge_order=2), np.gradient(y, s, edge_order=2)
    phi = np.arctan2(dy, dr)
    return np.gradient(phi, s, edge_order=2) + np.sin(phi) / np.where(r > 0, r, np.nan)


@pytest.mark.parametrize("h0", [0.5, 1.0, 2.0])
def test_profile_satisfies_young_laplace(h0):
    """Independent check: the Young-Laplace balance computed from the output points alone.

    The Laplace pressure equals the hydrostatic one: the curvature sum must be a linear function of
    the height with slope exactly 1 (in units of l_c), whatever the drop.
    """
    drop = pendant.pendant_drop(h0, n_points=4001)
    kappa = _curvature_sum(drop)
    keep = (drop.r > 0.05) & (np.arange(len(drop.s)) > 2) & (np.arange(len(drop.s)) < len(drop.s) - 3)
    slope, intercept = np.polyfit(drop.z[keep], kappa[keep], 1)
    residual = kappa[keep] - (slope * drop.z[keep] + intercept)
    assert slope == pytest.approx(1.0, abs=1e-4)
    assert intercept == pytest.approx(drop.kappa0 - drop.h0, abs=1e-4)
    assert np.max(np.abs(residual)) < 1e-4


def test_small_amplitude_limit_is_the_bessel_bump():
    """Analytic limit: a flat drop is the linearised profile z/h0 = (J0(r) - J0(j11)) / (1 - J0(j11)).

    The foot lies at the first zero j11 of J1, and the volume and centroid follow from that profile.
    """
    h0 = 1e-3
    drop = pendant.pendant_drop(h0, n_points=401)
    shape = (special.j0(drop.r) - special.j0(J11)) / (1.0 - special.j0(J11))
    assert drop.r_foot == pytest.approx(J11, rel=1e-3)
    assert np.max(np.abs(drop.z / h0 - shape)) < 2e-3

    def bump(r):
        return (special.j0(r) - special.j0(J11)) / (1.0 - special.j0(J11))

    volume = integrate.quad(lambda r: 2 * np.pi * r * bump(r), 0, J11)[0]
    moment = integrate.quad(lambda r: np.pi * r * bump(r) ** 2, 0, J11)[0]
    assert drop.volume / h0 == pytest.approx(volume, rel=2e-3)
    assert drop.beta == pytest.approx(moment / volume, rel=2e-3)


def test_volume_maximum_is_the_stability_limit():
    """Paper: drops grow up to h0 = 2.15 l_c before dripping; beyond the fold the volume falls while h0 grows."""
    limit = pendant.stability_limit()
    assert limit.h0 == pytest.approx(2.15, abs=0.01)
    h_below, v_below = pendant.height_and_volume(0.95 * limit.kappa0)
    h_above, v_above = pendant.height_and_volume(1.05 * limit.kappa0)
    assert h_below < limit.h0 < h_above
    assert v_below < limit.volume and v_above < limit.volume


def test_beta_near_paper_value():
    """Paper, Eq. 2: beta = 0.29, computed from the initial drop shape (here near h0 = l_c)."""
    for h0 in (0.8, 1.0, 1.2):
        assert pendant.pendant_drop(h0).beta == pytest.approx(0.29, abs=0.005)


@pytest.mark.parametrize("h0", [0.5, 1.0, 2.0])
def test_integration_from_the_foot_agrees(h0):
    """The paper's own route: Eq. 5 integrated once from the foot, theta' - cos(theta)/r = C - z.

    Started from the foot radius and C of the apex route, it must retrace the same profile (compared
    at equal arc length from the foot, stopping short of the singular tip).
    """
    drop = pendant.pendant_drop(h0, n_points=401)
    s_end = 0.95 * drop.arc_length
    s, r, z, theta = pendant.integrate_from_foot(drop.r_foot, drop.film_pressure_constant, s_end)
    s_from_tip = drop.arc_length - s
    assert np.max(np.abs(r - np.interp(s_from_tip, drop.s, drop.r))) < 1e-3
    assert np.max(np.abs(z - np.interp(s_from_tip, drop.s, drop.z))) < 1e-3
    # and the end condition of Eq. 5 is approached: height h0 at the tip
    assert z[-1] == pytest.approx(np.interp(drop.arc_length - s_end, drop.s, drop.z), abs=1e-6)


def test_two_tolerances_agree():
    """Convergence of the ODE solution: a loose and a tight tolerance give the same drop."""
    loose = pendant.pendant_drop(1.5, rtol=1e-7)
    tight = pendant.pendant_drop(1.5, rtol=1e-11)
    for attr in ("kappa0", "volume", "r_foot", "z_centroid"):
        assert getattr(loose, attr) == pytest.approx(getattr(tight, attr), rel=1e-6)


@pytest.mark.parametrize("h0", [0.0, -1.0, 2.2, float("nan")])
def test_outside_the_stable_branch_is_an_error(h0):
    with pytest.raises(ValueError, match="h0"):
        pendant.pendant_drop(h0)


def test_family_dataset_has_metadata():
    """The dataset carries units and long names on everything, and the stability limit."""
    drops = pendant.family([0.5, 1.0], n_points=21)
    ds = pendant.family_dataset(drops, pendant.stability_limit())
    for name in list(ds.data_vars) + list(ds.coords):
        assert "units" in ds[name].attrs and "long_name" in ds[name].attrs, name
    assert ds.attrs["stability_limit_h0_over_lc"] == pytest.approx(2.15, abs=0.01)
    assert ds.r.sel(h0_over_lc=1.0, method="nearest")[0] == 0.0  # exact by construction: the apex, the ODE's initial r = 0
    assert float(ds.z.isel(h0_over_lc=1, point=-1)) == pytest.approx(0.0, abs=1e-9)
