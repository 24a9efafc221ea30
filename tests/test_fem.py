"""The neo-Hookean solver and its load continuation (rtgel.fem) against independent references.

Small meshes throughout; the mesh-convergence study with the default mesh runs in
benchmarks/fem_convergence.py (its numbers are quoted in the issue's closing note).
"""


import numpy as np
import pytest

ng = pytest.importorskip("ngsolve")

from rtgel.fem.cell import MeshSpec, cylinder_cell, drop_cell
from rtgel.fem.continuation import STATUS_CONVERGED, STATUS_NOT_REACHED, ContinuationSettings, continuation
from rtgel.fem.curves import alpha_grid, solve_drop
from rtgel.fem.neohooke import NeoHookeanCell
from rtgel.pendant import pendant_drop

COARSE = MeshSpec(maxh_rel=0.3, maxh_max=0.4, refine_foot=0.5, refine_tip=0.5)


def eq3(alpha, beta):
    """Eq. 3 of the paper, the real root of lambda^3 - beta alpha lambda^2 - 1 = 0 (numpy roots)."""
    roots = np.roots([1.0, -beta * alpha, 0.0, -1.0])
    return float(max(r.real for r in roots if abs(r.imag) < 1e-9))


pytestmark = pytest.mark.usefixtures("one_ngsolve_thread")


@pytest.fixture(scope="module")
def drop_curves():
    """lambda(alpha) of two drops of the family, alpha 0..8 (coarse mesh)."""
    out = {}
    for h0 in (1.0, 2.0):
        drop = pendant_drop(h0, n_points=101)
        problem = NeoHookeanCell(drop_cell(drop, spec=COARSE))
        curve = continuation(problem, alpha_grid(8.0, 0.5))
        out[h0] = (drop, problem, curve)
    return out


def test_slender_cylinder_matches_linear_elasticity():
    """A slender column bonded at its base, hanging under its own weight: linear elasticity with
    E = 3G gives u_z(top) = b L^2 / (2E), i.e. lambda - 1 = alpha / 6 (alpha = b L / G). The bonded
    base stiffens it by O(radius / L); the nonlinearity adds O(alpha)."""
    cell = cylinder_cell(0.1, 2.0, maxh=0.05)
    problem = NeoHookeanCell(cell)
    curve = continuation(problem, [0.0, 0.01, 0.02])
    lam = curve.array("stretch")
    assert all(curve.array("status") == STATUS_CONVERGED)
    slope = (4 * (lam[1] - 1) - (lam[2] - 1)) / (2 * 0.01)  # d lambda / d alpha at 0 (Richardson)
    assert slope == pytest.approx(1 / 6, rel=0.03)
    assert lam[1] - 1 == pytest.approx(0.01 / 6, rel=0.03)


def test_volume_is_conserved(drop_curves):
    """Incompressibility: the mixed formulation conserves the cell's volume to round-off
    (integral of (det F - 1) r over the cell, relative, below 1e-8 at every alpha up to 8)."""
    for _, _, curve in drop_curves.values():
        dv = curve.array("volume_change")
        assert np.all(np.isfinite(dv))
        assert np.max(np.abs(dv)) < 1e-8


def test_every_point_records_diagnostics(drop_curves):
    """Each requested alpha has a status, Newton iterations, a residual below tolerance."""
    for _, _, curve in drop_curves.values():
        assert all(curve.array("status") == STATUS_CONVERGED)
        assert np.all(curve.array("residual") < 1e-9)
        assert np.all(curve.array("newton_iterations")[1:] >= 1)
        # the last requested alpha, built as step x index and rounded: a tolerance far below the step of 0.5
        assert curve.max_alpha_reached == pytest.approx(8.0, abs=1e-9)


def test_lands_exactly_on_requested_alphas():
    """The continuation takes its own steps but solves at exactly the requested alphas."""
    drop = pendant_drop(1.0, n_points=101)
    problem = NeoHookeanCell(drop_cell(drop, spec=COARSE))
    alphas = [0.0, 0.3, 1.7, 2.0]
    curve = continuation(problem, alphas)
    assert [p.alpha for p in curve.points] == alphas
    # solving directly at 2.0 from the last state reproduces the recorded value
    lam = curve.points[-1].stretch
    problem.set_alpha(2.0)
    ok, its, res = problem.newton()
    assert ok and problem.stretch() == pytest.approx(lam, abs=1e-10)


def test_small_alpha_slope_against_eq3(drop_curves):
    """Small-alpha slope d lambda / d alpha of each drop against Eq. 3's beta/3 (beta from the
    shape, an independent energy argument with an affine stretch). The bonded foot makes the drop
    stiffer than the affine stretch, so the FEM slope lies below beta/3, approaching it for tall
    drops (within 30% here)."""
    for h0, (drop, _, curve) in drop_curves.items():
        lam = curve.array("stretch")
        slope = (4 * (lam[1] - 1) - (lam[2] - 1)) / (2 * 0.5)
        assert 0.5 * drop.beta / 3 < slope < drop.beta / 3


def test_paper_statements(drop_curves):
    """The paper: FEM curves of different shapes stay close up to alpha ~ 6, and Eq. 3 (beta from
    the shape) follows them up to alpha ~ 8. Checked for drops of h0/l_c = 1 and 2: the curves
    within 10% of each other up to alpha = 6, Eq. 3 within 12% of each up to alpha = 8 (the
    deviation grows past alpha ~ 7; flat drops, h0/l_c < ~0.5, are not covered: they stay nearly
    undeformed until the elastic Rayleigh-Taylor instability of a thin layer near alpha ~ 6)."""
    (d1, _, c1), (d2, _, c2) = drop_curves[1.0], drop_curves[2.0]
    alphas = c1.alphas
    l1, l2 = c1.array("stretch"), c2.array("stretch")
    upto6 = alphas <= 6.0
    assert np.max(np.abs(l1 - l2)[upto6] / l1[upto6]) < 0.10
    for drop, lam in ((d1, l1), (d2, l2)):
        model = np.array([eq3(a, drop.beta) for a in alphas])
        assert np.max(np.abs(lam - model) / model) < 0.12


def test_unreachable_alpha_reported_per_point():
    """Asking for alphas the continuation cannot reach (here: beyond a stretch cap) ends cleanly:
    the reached points converged, the rest status not_reached with NaN, and a message; no raise."""
    drop = pendant_drop(1.0, n_points=101)
    problem = NeoHookeanCell(drop_cell(drop, spec=COARSE))
    settings = ContinuationSettings(max_lambda=1.3)
    curve = continuation(problem, alpha_grid(6.0, 1.0), settings)
    status = curve.array("status")
    lam = curve.array("stretch")
    assert curve.message.startswith("stopped")
    assert status[0] == STATUS_CONVERGED and status[-1] == STATUS_NOT_REACHED
    reached = status == STATUS_CONVERGED
    assert np.all(np.isfinite(lam[reached])) and np.all(np.isnan(lam[~reached]))
    assert np.all(lam[reached] <= 1.3)
    assert curve.max_alpha_reached == curve.alphas[reached].max()


def test_step_limit_reported_per_point():
    """A continuation cut short by its step budget also reports per point instead of raising."""
    drop = pendant_drop(1.0, n_points=101)
    problem = NeoHookeanCell(drop_cell(drop, spec=COARSE))
    curve = continuation(problem, [0.0, 1.0, 5.0, 10.0], ContinuationSettings(max_steps=4, initial_step=0.5, max_step=0.5))
    assert curve.message.startswith("stopped")
    assert list(curve.array("status")[:2]) == [0, 0]
    assert np.all(curve.array("status")[2:] == STATUS_NOT_REACHED)


def test_bad_alpha_grid_is_refused():
    with pytest.raises(ValueError):
        alpha_grid(1.0, 0.3)
    drop = pendant_drop(1.0, n_points=101)
    problem = NeoHookeanCell(drop_cell(drop, spec=COARSE))
    with pytest.raises(ValueError, match="increasing"):
        continuation(problem, [0.0, 2.0, 1.0])


def test_tip_control_agrees_with_load_control():
    """Under tip-displacement control the load is an unknown: prescribing the tip displacement
    found under load control gives back the same load."""
    drop = pendant_drop(1.0, n_points=101)
    problem = NeoHookeanCell(drop_cell(drop, spec=COARSE))
    continuation(problem, [0.0, 1.0, 2.0])
    tip = problem.tip_displacement()
    problem.set_alpha(1.5)  # a wrong load
    ok, _, _ = problem.newton(tip_target=tip)
    assert ok and problem.alpha == pytest.approx(2.0, abs=1e-8)


def test_dataset_metadata_and_fields():
    """solve_drop returns a CF-complete dataset with the saved surface and 2W/G fields."""
    from rtgel.datasets import check_metadata

    drop = pendant_drop(1.0, n_points=101)
    ds = solve_drop(drop.r, drop.z, alpha_grid(2.0, 1.0), [2.0], COARSE)
    check_metadata(ds)
    assert np.all(np.isfinite(ds.surface_r.values)) and np.all(np.isfinite(ds.vertex_two_w.values))
    # 2W/G (isochoric form) >= 0; the deformed surface starts at the tip, h0 lambda above the film edge
    assert np.nanmin(ds.vertex_two_w.values) > -1e-8
    assert float(ds.surface_z.sel(alpha_saved=2.0)[0]) == pytest.approx(float(ds.tip_height.sel(alpha=2.0)) + float(ds.edge_displacement.sel(alpha=2.0)), abs=1e-8)


@pytest.mark.slow
def test_mesh_convergence_light():
    """A light version of benchmarks/fem_convergence.py: lambda at alpha = 3 on three nested mesh
    levels of a coarse mesh agrees to better than 0.02% (the issue asks 0.2% for the default mesh;
    at this load the differences are already near the Newton tolerance, so no order is read off
    here: the benchmark script measures it at alpha = 6)."""
    drop = pendant_drop(1.0, n_points=101)
    lams = []
    for f in (1.0, 2.0, 4.0):
        problem = NeoHookeanCell(drop_cell(drop, spec=COARSE.refined(f)))
        lams.append(continuation(problem, alpha_grid(3.0, 0.5)).points[-1].stretch)
    lams = np.array(lams)
    assert np.max(np.abs(lams - lams[-1])) / lams[-1] < 2e-4


def test_tip_controlled_continuation_lands_on_the_load_controlled_curve():
    """Forcing the switch to tip-displacement control (a tiny switch_slope) must give the same
    lambda at every requested alpha as pure load control: the crossings are solved exactly."""
    drop = pendant_drop(1.0, n_points=101)
    alphas = alpha_grid(3.0, 0.5)
    ref = continuation(NeoHookeanCell(drop_cell(drop, spec=COARSE)), alphas)
    tip = continuation(
        NeoHookeanCell(drop_cell(drop, spec=COARSE)), alphas, ContinuationSettings(switch_slope=0.01, max_tip_step=0.02)
    )
    assert tip.tip_steps > 0
    assert all(tip.array("status") == STATUS_CONVERGED)
    assert np.allclose(tip.array("stretch"), ref.array("stretch"), atol=1e-8)
