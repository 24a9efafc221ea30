"""What each FEM point is worth and why a curve ends (rtgel.fem.validity; docs/physics.md#range-of-validity).

The references: the published threshold of a flat layer (Mora et al., PRL 2014) for the stability
bookkeeping and its bisection; the poker-chip geometry of the bonded film (the hydrostatic tension
of a thin bonded layer pulled off its base is largest at its centre) for where sigma_m peaks; mesh
refinement for alpha_cavitation and lambda; and the rules of the verdict on hand-made points.
"""

import math

import numpy as np
import pytest
from scipy.special import j0

from rtgel.fem import flat_layer
from rtgel.fem.cell import FILM_HEIGHT, MeshSpec
from rtgel.fem.continuation import ContinuationSettings, Curve, CurvePoint, continuation
from rtgel.fem.curves import alpha_grid, solve_drop
from rtgel.fem.neohooke import SIGMA_M_ROUNDOFF, NeoHookeanCell
from rtgel.fem.validity import STOP_REASONS, classify, first_crossing, valid_reach
from rtgel.pendant import pendant_drop

COARSE = MeshSpec(maxh_rel=0.3, maxh_max=0.4, refine_foot=0.5, refine_tip=0.5)


def _points(alphas, valid):
    return [CurvePoint(alpha=a, status=0, stretch=1.0 + a, valid=v) for a, v in zip(alphas, valid)]


def _curve(points, **kw):
    return Curve(h0=1.0, alphas=np.array([p.alpha for p in points]), points=points, **kw)


# -- the rules, on hand-made points ----------------------------------------------------------------

def test_first_crossing_is_interpolated_and_nan_when_never():
    """Reference: linear interpolation by hand; a series that stays below has no crossing."""
    assert first_crossing(np.array([0.0, 1.0, 2.0]), np.array([0.0, 2.0, 4.0]), 2.5) == (pytest.approx(1.25), 2)
    a, k = first_crossing(np.array([0.0, 1.0]), np.array([0.0, 1.0]), 2.5)
    assert math.isnan(a) and k == -1


def test_valid_reach_is_the_leading_run():
    """Reference: the definition; a valid point after an invalid one does not extend the reach."""
    assert valid_reach(_points([0, 1, 2, 3], [True, True, False, True])) == 1
    assert math.isnan(valid_reach(_points([0, 1], [False, True])))


@pytest.mark.parametrize("valid, all_solved, limit, unstable, at_limit, expected", [
    ([True] * 4, True, math.nan, math.nan, False, ("reached", 3)),
    ([True, True, False, False], False, math.nan, math.nan, False, ("resolution", 1)),
    ([True] * 4, False, 2.5, math.nan, True, ("limit_point", 2.5)),
    ([True] * 4, False, math.nan, 2.2, False, ("unstable", 2.2)),
    # an instability met only on under-resolved states is not trusted
    ([True, False, False, False], False, math.nan, 2.2, False, ("resolution", 0)),
    ([True] * 4, False, math.nan, math.nan, False, ("solver_failure", 3)),
])
def test_stop_reasons_follow_their_order(valid, all_solved, limit, unstable, at_limit, expected):
    """Reference: the rules of rtgel.fem.validity.classify, tried in the order STOP_REASONS."""
    points = _points([0.0, 1.0, 2.0, 3.0], valid)
    curve = _curve(points, limit_alpha=limit, alpha_unstable=unstable)
    curve.alpha_valid_max = valid_reach(points)
    reason, alpha = classify(curve, points, all_solved, at_limit)
    assert reason in STOP_REASONS and (reason, alpha) == (expected[0], pytest.approx(expected[1]))


# -- stability: the flat layer's published threshold -----------------------------------------------

@pytest.mark.slow
def test_continuation_finds_the_flat_layer_threshold_and_its_mode():
    """Reference: Mora et al. 2014, alpha* = 6.2229 at kH = 2.12 (mode J0(k1 r)). The ordinary
    continuation with tracking checks the inertia every 4th point, finds the first unstable one,
    bisects to 0.01 and stops there: alpha_unstable within 1% (coarse mesh), stop_reason unstable,
    and the saved mode's surface u_z follows J0(k1 r)."""
    X = 2.12
    problem, _ = flat_layer.flat_layer_problem(X, maxh=0.25)
    settings = ContinuationSettings(initial_step=0.5, max_step=0.5)
    curve = continuation(problem, alpha_grid(8.0, 0.5), settings)
    assert curve.stop_reason == "unstable" and curve.alpha_unstable_method == "bisection"
    assert curve.alpha_unstable == pytest.approx(flat_layer.alpha_formula(X)[0], rel=0.01)
    assert curve.alpha_stop == curve.alpha_unstable and curve.message.startswith("stopped: the equilibrium lost stability")
    r, z, _ = problem.mesh_arrays()
    top = np.isclose(z, 1.0)
    mode_z = curve.unstable_mode[top, 1]
    shape = j0(X * r[top])  # k1 = X / H with H = 1
    assert abs(np.corrcoef(mode_z, shape)[0, 1]) > 0.99


# -- validity, cavitation and the stop on a real drop ----------------------------------------------

@pytest.fixture(scope="module")
def drop_runs():
    """h0 = l_c, p2bubble_p1disc, alpha 0..3 on a coarse mesh and on it refined x2."""
    drop = pendant_drop(1.0, n_points=101)
    runs = {}
    for name, spec in (("coarse", COARSE), ("refined", COARSE.refined(2.0))):
        runs[name] = solve_drop(drop.r, drop.z, alpha_grid(3.0, 0.25), [], spec, element="p2bubble_p1disc")
    return runs


@pytest.mark.slow
def test_mean_stress_peaks_at_the_root_like_a_poker_chip(drop_runs):
    """Reference: the poker-chip geometry. The film bonded to the cylinder and pulled by the whole
    drop is a thin bonded layer under tension, whose hydrostatic tension is largest at its centre
    on the bonded face: max sigma_m sits on the base (z = -film) near the axis, and grows with alpha."""
    ds = drop_runs["coarse"]
    at = ds.sel(alpha=3.0)
    assert float(at.sigma_m_z) == pytest.approx(-FILM_HEIGHT, abs=0.01) and float(at.sigma_m_r) < 0.15
    assert np.all(np.diff(ds.sigma_m_max.values[1:]) > 0)


@pytest.mark.slow
def test_alpha_cavitation_is_mesh_converged(drop_runs):
    """Reference: mesh refinement. The first crossing of 5G/2 by max sigma_m (Ball 1982) moves by
    less than 2% when every element size is halved, and sits at the root in both."""
    a = {k: float(v.alpha_cavitation) for k, v in drop_runs.items()}
    assert 1.5 < a["coarse"] < 3.0
    assert a["refined"] == pytest.approx(a["coarse"], rel=0.02)
    for ds in drop_runs.values():
        assert float(ds.cavitation_z) == pytest.approx(-FILM_HEIGHT, abs=0.01)


@pytest.mark.slow
def test_points_are_valid_while_det_F_stays_in_range(drop_runs):
    """Reference: the element's constraint and the rule. Up to alpha = 3 every sampled det F of
    p2bubble_p1disc lies within [1/2, 2] and each element's mean is 1, so every point is valid, the
    tangent is stable where checked, and the curve is reached."""
    ds = drop_runs["coarse"]
    assert np.all(ds.valid.values == 1) and ds.attrs["stop_reason"] == "reached"
    assert np.all((ds.J_min.values > 0.5) & (ds.J_max.values < 2.0))
    np.testing.assert_allclose(ds.J_mean_min.values, 1.0, atol=1e-8)
    checked = ds.negative_eigenvalues.values[ds.negative_eigenvalues.values >= 0]
    assert len(checked) >= 3 and np.all(checked == 0)
    assert np.all(np.isnan(ds.unstable_mode_r.values)) and math.isnan(float(ds.alpha_unstable))


@pytest.mark.slow
def test_a_curve_stops_at_its_first_invalid_point():
    """Reference: the rule j_factor. With a strict j_factor = 1.02 the coarse h0 = l_c drop leaves
    [1/1.02, 1.02] within alpha <= 6: the continuation stops at the first invalid point, says
    resolution, alpha_stop is the last valid alpha, and nothing beyond is reported as solved."""
    drop = pendant_drop(1.0, n_points=101)
    settings = ContinuationSettings(j_factor=1.02)
    ds = solve_drop(drop.r, drop.z, alpha_grid(6.0, 0.25), [], COARSE, settings=settings, element="p2bubble_p1disc")
    valid, status = ds.valid.values, ds.status.values
    first_invalid = int(np.argmin(valid))
    assert 0 < first_invalid < len(valid) - 1 and ds.attrs["stop_reason"] == "resolution"
    assert float(ds.alpha_stop) == float(ds.alpha[first_invalid - 1])
    assert np.all(status[first_invalid + 1:] == 1) and "no longer resolves" in ds.attrs["message"]
    j = ds.isel(alpha=first_invalid)
    assert float(j.J_min) < 1 / 1.02 or float(j.J_max) > 1.02


def test_the_problem_reports_the_stress_free_state_exactly():
    """Reference: the reference state. At alpha = 0 Newton reaches u = 0 with p = G, so det F = 1
    everywhere and the mean stress tr(b)/3 - p vanishes. To round-off: Newton gets there from
    (u, p) = 0 in one solve, whose error on u is about cond(K) eps |p| (an LU without iterative
    refinement: 2e-12 in det F on this mesh with SuperLU), so det F is held to 1e-10. A mean stress
    that is zero to round-off has no place (NaN); at alpha = 0.25 it is far above round-off, and has."""
    from rtgel.fem.cell import drop_cell

    problem = NeoHookeanCell(drop_cell(pendant_drop(1.0, n_points=101), spec=COARSE), element="p2bubble_p1disc")
    problem.set_alpha(0.0)
    assert problem.newton()[0]
    v = problem.validity()
    assert v["J_min"] == pytest.approx(1.0, abs=1e-10) and v["J_max"] == pytest.approx(1.0, abs=1e-10)
    assert abs(v["sigma_m_max"]) < 1e-9
    # zero to round-off has no place (its argmax would be the solver's last bits)
    assert np.isnan(v["sigma_m_r"]) and np.isnan(v["sigma_m_z"])
    problem.set_alpha(0.25)
    assert problem.newton()[0]
    v = problem.validity()
    assert v["sigma_m_max"] > 1e3 * SIGMA_M_ROUNDOFF and np.isfinite(v["sigma_m_r"]) and np.isfinite(v["sigma_m_z"])


def test_fem_surface_uses_each_curve_up_to_its_first_unusable_point():
    """Reference: the rule of rtgel.stats.fem_stretch_table. Points not valid, not converged or past
    a limit point are left out, and so is everything after the first such point of a curve."""
    import xarray as xr

    from rtgel.stats import fem_stretch_table

    alpha = np.arange(5.0)
    stretch = np.array([[1.0, 1.1, 1.2, 1.3, 1.4], [1.0, 1.2, 1.4, 1.6, 1.8]])
    status = np.array([[0, 0, 0, 0, 0], [0, 0, 2, 0, 0]])
    valid = np.array([[1, 1, 0, 1, 1], [1, 1, 1, 1, 1]])
    dims = ("h0_over_lc", "alpha")
    ds = xr.Dataset({"stretch": (dims, stretch), "status": (dims, status), "valid": (dims, valid)},
                    coords={"h0_over_lc": [0.5, 1.0], "alpha": alpha})
    _, _, lam = fem_stretch_table(ds)
    np.testing.assert_array_equal(np.isfinite(lam), [[1, 1, 0, 0, 0], [1, 1, 0, 0, 0]])
    _, _, old = fem_stretch_table(ds.drop_vars("valid"))  # before validity tracking: converged points
    np.testing.assert_array_equal(np.isfinite(old), [[1, 1, 1, 1, 1], [1, 1, 0, 0, 0]])
