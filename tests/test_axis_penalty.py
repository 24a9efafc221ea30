"""The consistent penalty on det F - 1 near the axis (rtgel.fem.neohooke.AxisPenalty;
docs/physics.md#axis-penalty).

The references: an exactly isochoric affine state (det F = 1 everywhere, so a consistent penalty
adds nothing to the residual); the path from alpha = 0 on the same refined mesh (Newton from the
transferred state must land on the same equilibrium, which it does not without the penalty); and a
uniformly refined mesh (the penalty moves lambda by less than the coarse mesh's own error).
"""

import numpy as np
import pytest

from rtgel.config import axis_penalty_from_config
from rtgel.fem.adapt import AdaptSettings
from rtgel.fem.cell import MeshSpec, cylinder_cell
from rtgel.fem.curves import solve_drop
from rtgel.fem.neohooke import AxisPenalty, NeoHookeanCell
from rtgel.pendant import pendant_drop

COARSE = MeshSpec(maxh_rel=0.3, maxh_max=0.4, refine_foot=0.5, refine_tip=0.5)
PENALTY = AxisPenalty(strength=1.0, width=0.2)


def _residuals(field):
    """The residual vectors of the plain and the penalised problem at the same state `field`
    (u_r, u_z as CoefficientFunctions of x = r, y = z) on one cylinder mesh, and their scale."""
    cell = cylinder_cell(radius=0.5, height=1.0, maxh=0.15)
    out = []
    for penalty in (AxisPenalty(), PENALTY):
        problem = NeoHookeanCell(cell, element="p2bubble_p1disc", condense=False, axis_penalty=penalty)
        problem.u.Set(field)
        problem.residual()
        out.append(problem.res.FV().NumPy().copy())
    return out[0], out[1]


def test_penalty_adds_nothing_where_det_F_is_one():
    """Reference: consistency. On the affine isochoric stretch u_z = (s - 1) z, u_r = (s^-1/2 - 1) r,
    which P2 holds exactly, det F = 1 at every point, so the penalty's derivative
    k w (det F - 1) d(det F) vanishes and the residual is the plain one (to round-off: the same
    quadrature sums with a zero term added)."""
    import ngsolve as ng

    s = 1.7
    plain, penalised = _residuals(ng.CF(((s ** -0.5 - 1) * ng.x, (s - 1) * ng.y)))
    assert np.max(np.abs(plain)) > 1e-2  # the state is loaded: the comparison is not of two zeros
    np.testing.assert_allclose(penalised, plain, rtol=0, atol=1e-12 * np.max(np.abs(plain)))


def test_penalty_acts_where_det_F_departs_and_only_near_the_axis():
    """Reference: the penalty's own form. A uniform axial stretch without lateral contraction has
    det F = 1.2 everywhere: the residuals then differ, and only in dofs of elements that reach
    r < width (w = 0 beyond it)."""
    import ngsolve as ng

    plain, penalised = _residuals(ng.CF((0, 0.2 * ng.y)))
    differs = np.abs(penalised - plain) > 1e-10
    assert differs.any()
    cell = cylinder_cell(radius=0.5, height=1.0, maxh=0.15)
    problem = NeoHookeanCell(cell, element="p2bubble_p1disc", condense=False)
    near = np.zeros(problem.fes.ndof, bool)
    for el in cell.mesh.Elements(ng.VOL):
        if min(v.point[0] for v in (cell.mesh[v] for v in el.vertices)) < PENALTY.width:
            near[[d for d in problem.fes.GetDofNrs(el) if d >= 0]] = True
    assert not differs[~near].any()


@pytest.fixture(scope="module")
def refined_runs():
    """h0 = l_c on the coarse mesh to alpha = 6, refining early (at a low threshold): Newton from
    the transferred state and the path from alpha = 0, with and without the penalty; and the run
    with adaptation off, with the penalty."""
    drop = pendant_drop(1.0)
    alphas = np.arange(0.0, 6.01, 1.0)
    runs = {}
    for name, penalty in (("plain", AxisPenalty()), ("penalty", PENALTY)):
        for resolve in ("transfer", "retrace"):
            adapt = AdaptSettings(j_threshold=1.06, mark_threshold=1.03, max_dofs=8000, resolve=resolve)
            runs[name, resolve] = solve_drop(drop.r, drop.z, alphas, spec=COARSE, element="p2bubble_p1disc",
                                             adapt=adapt, axis_penalty=penalty)
    runs["penalty", "off"] = solve_drop(drop.r, drop.z, alphas, spec=COARSE, element="p2bubble_p1disc",
                                        axis_penalty=PENALTY)
    return runs


def test_transfer_lands_on_the_path_from_zero_with_the_penalty(refined_runs):
    """Reference: the path from alpha = 0 on the same refined mesh, an independent route to the
    refined mesh's equilibrium. With the penalty, Newton from the transferred state finds the same
    state (lambda to 1e-7, above Newton's tolerance, the sampled det F range to 1e-4) and every point
    stays valid. Without it, the transferred state folds on the axis (det F far from 1) and the curve
    stops short: the failure the penalty removes (docs/physics.md#adaptive-refinement)."""
    transfer, retrace = refined_runs["penalty", "transfer"], refined_runs["penalty", "retrace"]
    assert int(transfer.n_refinements) >= 1 and int(transfer.n_dofs) == int(retrace.n_dofs)
    assert (transfer.status.values == 0).all() and transfer.attrs["stop_reason"] == "reached"
    np.testing.assert_allclose(transfer.stretch.values, retrace.stretch.values, rtol=1e-7)
    for name in ("J_min", "J_max"):
        np.testing.assert_allclose(transfer[name].values, retrace[name].values, atol=1e-4)
    plain = refined_runs["plain", "transfer"]
    after = plain.mesh_refinements.values >= 1
    folded = np.nan_to_num(plain.J_min.values[after], nan=-np.inf)
    assert folded.min() < 0.5 or plain.attrs["stop_reason"] == "resolution"


def test_points_before_the_first_refinement_are_unchanged_with_the_penalty(refined_runs):
    """Reference: the run with adaptation off (the same computation until the first refinement; a
    tolerance at round-off all the same, the rule for values through a solver)."""
    on, off = refined_runs["penalty", "transfer"], refined_runs["penalty", "off"]
    before = on.mesh_refinements.values == 0
    assert before.sum() >= 3 and not before.all()
    np.testing.assert_allclose(on.stretch.values[before], off.stretch.values[before], rtol=1e-12)


def test_penalty_moves_lambda_less_than_the_mesh_error():
    """Reference: mesh convergence. On the coarse mesh to alpha = 6 the penalty moves lambda by less
    than half the coarse mesh's own error (against the mesh with every size halved), and by
    less on the halved mesh than on the coarse one (a consistent term fades with refinement)."""
    drop = pendant_drop(1.0)
    alphas = np.arange(0.0, 6.01, 2.0)
    run = {}
    for name, spec in (("coarse", COARSE), ("fine", COARSE.refined(2.0))):
        for penalty in (AxisPenalty(), PENALTY):
            run[name, penalty.enabled] = solve_drop(drop.r, drop.z, alphas, spec=spec, element="p2bubble_p1disc",
                                                    axis_penalty=penalty).stretch.values[1:]
    shift_coarse = np.abs(run["coarse", True] / run["coarse", False] - 1)
    shift_fine = np.abs(run["fine", True] / run["fine", False] - 1)
    mesh_error = np.abs(run["coarse", False] / run["fine", False] - 1)
    assert np.all(shift_coarse < 0.5 * mesh_error)
    assert shift_fine.max() < shift_coarse.max()


def test_settings_are_checked_by_their_config_key():
    """Reference: the schema's ranges (workflow/schemas/config.schema.yaml); absent means off."""
    assert not axis_penalty_from_config({}).enabled
    assert axis_penalty_from_config({"axis_penalty": {"strength": 1.0, "width": 0.2}}) == PENALTY
    with pytest.raises(ValueError, match="fem.axis_penalty.strength"):
        AxisPenalty(strength=-1.0)
    with pytest.raises(ValueError, match="fem.axis_penalty.width"):
        AxisPenalty(strength=1.0, width=0.0)
    with pytest.raises(TypeError):
        axis_penalty_from_config({"axis_penalty": {"strenght": 1.0}})
