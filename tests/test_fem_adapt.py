"""Adaptive refinement inside the continuation (rtgel.fem.adapt; docs/physics.md#adaptive-refinement).

The references: analytic fields that both the old and the refined discrete spaces hold exactly (the
transfer must then be exact); the run with adaptation off (points before the first refinement are
the same computation); a uniformly refined mesh (lambda of a locally refined run agrees with it
within the mesh error); and the settings' own rules.
"""

import dataclasses

import numpy as np
import pytest

from rtgel.fem.adapt import AdaptSettings, Refiner, Snapshot, adapt_from_config, mark, pressure_carriers, refine_mesh
from rtgel.fem.cell import MeshSpec, cylinder_cell
from rtgel.fem.curves import solve_drop
from rtgel.fem.neohooke import NeoHookeanCell
from rtgel.pendant import pendant_drop

COARSE = MeshSpec(maxh_rel=0.3, maxh_max=0.4, refine_foot=0.5, refine_tip=0.5)


def _l2(cf, mesh):
    import ngsolve as ng

    return float(np.sqrt(ng.Integrate(ng.InnerProduct(cf, cf), mesh)))


@pytest.mark.parametrize("element", ["p2bubble_p1disc", "taylor_hood"])
def test_transfer_is_exact_for_fields_both_meshes_hold(element):
    """Reference: a quadratic displacement and a linear pressure lie in the discrete spaces of a
    straight-sided mesh and of every refinement of it (P2 and P1 are nested under bisection), so
    the transfer must reproduce them to round-off, over three successive refinements (the copy of
    a refined mesh numbers its dofs its own way: a vector copy would fail from the second on)."""
    import ngsolve as ng

    cell = cylinder_cell(radius=1.0, height=2.0, maxh=0.4)
    problem = NeoHookeanCell(cell, element=element)
    u_exact = ng.CF((ng.x * ng.y, ng.x ** 2 - 0.5 * ng.y * ng.y))
    p_exact = 1 + ng.x + 2 * ng.y
    problem.gf.components[0].Set(u_exact)
    problem.gf.components[1].Set(p_exact)
    problem.load.Set(0.7)
    carriers = pressure_carriers(problem)
    for k in range(3):
        r, z, tris = problem.mesh_arrays()
        centroid_r, centroid_z = r[tris].mean(axis=1), z[tris].mean(axis=1)
        marked = (centroid_r < 0.5 / (k + 1)) & (centroid_z < 1.0)
        snapshot = Snapshot(problem, carriers)
        refine_mesh(cell.mesh, marked, cell.spec.order)
        problem.remesh(cell)
        snapshot.transfer(problem)
        mesh = cell.mesh
        # round-off of an L2 projection per element on O(1) fields over an O(1) domain
        assert _l2(problem.u - u_exact, mesh) < 1e-11
        assert _l2(problem.p - p_exact, mesh) < 1e-11
        # the load parameter survives the transfer: it is set from 0.7 and read back, no arithmetic in between
        assert problem.load.Get() == pytest.approx(0.7, abs=1e-15)
    assert cell.mesh.ne > snapshot.mesh.ne  # the mesh did refine


def test_transfer_is_exact_for_the_order_3_element():
    """Reference: as above one order up: a cubic displacement and a quadratic pressure lie in the
    spaces of p3bubble_p2disc (P3 + quartic bubbles / discontinuous P2, order 3) on a straight-sided
    mesh and on every refinement of it, so the transfer reproduces them to round-off, over two
    successive refinements."""
    import ngsolve as ng

    cell = cylinder_cell(radius=1.0, height=2.0, maxh=0.5, order=3)
    problem = NeoHookeanCell(cell, element="p3bubble_p2disc")
    u_exact = ng.CF((ng.x * ng.y * ng.y, ng.x ** 3 - 0.5 * ng.x * ng.y * ng.y))
    p_exact = 1 + ng.x * ng.y + 2 * ng.y * ng.y
    problem.gf.components[0].Set(u_exact)
    problem.gf.components[1].Set(p_exact)
    carriers = pressure_carriers(problem)
    for k in range(2):
        r, z, tris = problem.mesh_arrays()
        marked = (r[tris].mean(axis=1) < 0.5 / (k + 1)) & (z[tris].mean(axis=1) < 1.0)
        snapshot = Snapshot(problem, carriers)
        refine_mesh(cell.mesh, marked, cell.spec.order)
        problem.remesh(cell)
        snapshot.transfer(problem)
        assert _l2(problem.u - u_exact, cell.mesh) < 1e-11
        assert _l2(problem.p - p_exact, cell.mesh) < 1e-11
    assert cell.mesh.ne > snapshot.mesh.ne


def test_marking_takes_the_neighbours():
    """Reference: the definition, on a strip of four triangles sharing vertices in a chain."""
    tris = np.array([[0, 1, 2], [1, 2, 3], [2, 3, 4], [4, 5, 6]])
    marked = mark(np.array([0.0, 0.0, 0.5, 0.0]), tris, threshold=1.2)  # log 1.2 = 0.18
    assert marked.tolist() == [True, True, True, True]
    marked = mark(np.array([0.5, 0.0, 0.0, 0.0]), tris, threshold=1.2)
    assert marked.tolist() == [True, True, True, False]


def test_settings_reject_bad_values_by_their_config_key():
    """Reference: the documented ranges of fem.adapt (config.schema.yaml)."""
    with pytest.raises(ValueError, match="fem.adapt"):
        AdaptSettings(j_threshold=1.0)
    with pytest.raises(ValueError, match="fem.adapt"):
        AdaptSettings(j_threshold=1.2, mark_threshold=1.3)
    with pytest.raises(ValueError, match="fem.adapt.resolve"):
        AdaptSettings(resolve="guess")
    with pytest.raises(ValueError, match="fem.adapt: unknown"):
        adapt_from_config({"adapt": {"j_treshold": 1.2}})
    assert adapt_from_config({}) == AdaptSettings()


@pytest.fixture(scope="module")
def runs():
    """h0 = l_c on the coarse mesh to alpha = 6: adaptation off, on (refining early, at a low
    threshold), and off on the uniformly refined mesh."""
    drop = pendant_drop(1.0)
    alphas = np.arange(0.0, 6.01, 1.0)
    adapt = AdaptSettings(j_threshold=1.06, mark_threshold=1.03, max_dofs=8000)
    common = dict(element="p2bubble_p1disc")
    off = solve_drop(drop.r, drop.z, alphas, spec=COARSE, **common)
    on = solve_drop(drop.r, drop.z, alphas, spec=COARSE, adapt=adapt, **common)
    uniform = solve_drop(drop.r, drop.z, alphas, spec=COARSE.refined(2.0), **common)
    return off, on, uniform


def test_points_before_the_first_refinement_are_unchanged(runs):
    """Reference: the run with adaptation off. Until the first refinement both runs do the same
    computation; a tolerance at round-off all the same (the rule for values through a solver)."""
    off, on, _ = runs
    assert int(on.n_refinements) >= 1
    before = on.mesh_refinements.values == 0
    assert before.sum() >= 3 and not before.all()
    for name in ("stretch", "J_min", "J_max", "sigma_m_max", "volume_change"):
        np.testing.assert_allclose(on[name].values[before], off[name].values[before], rtol=1e-12, atol=1e-14)


def test_refined_lambda_agrees_with_the_uniformly_refined_mesh(runs):
    """Reference: mesh convergence. lambda of the coarse mesh is within 0.1% of the uniformly
    refined one up to alpha = 6; the locally refined run must be at least that close."""
    off, on, uniform = runs
    solved = on.status.values == 0
    assert solved.all()
    error_off = np.abs(off.stretch.values / uniform.stretch.values - 1)
    error_on = np.abs(on.stretch.values / uniform.stretch.values - 1)
    assert error_off.max() < 1e-3
    assert error_on.max() <= error_off.max() + 1e-6


def test_the_dataset_says_where_and_when_the_mesh_was_refined(runs):
    """Reference: the run's own bookkeeping. One entry per refinement, dofs growing from one to the
    next, per point the mesh it was solved on, per first-mesh triangle the elements inside it."""
    _, on, _ = runs
    n = int(on.n_refinements)
    assert on.sizes["refinement"] == n
    assert np.all(np.diff(on.refinement_dofs.values) > 0)
    assert int(on.refinement_dofs.values[-1]) == int(on.n_dofs)
    dofs = on.mesh_dofs.values
    assert np.all(np.diff(dofs) >= 0) and dofs[-1] == int(on.n_dofs)
    assert on.mesh_refinements.values[-1] == n
    inside = on.refined_elements.values
    assert inside.max() > 1 and inside.min() >= 1
    # a child on the curved boundary may lie just outside the first mesh and is then not counted
    assert 0.99 * int(on.n_elements) <= inside.sum() <= int(on.n_elements)
    assert on.attrs["adaptive_refinement"].startswith("where sampled det F leaves")


def test_refinement_budget_is_respected():
    """Reference: fem.adapt.max_refinements; no refinement at all when it is 0."""
    drop = pendant_drop(1.0)
    alphas = np.arange(0.0, 4.01, 2.0)
    adapt = AdaptSettings(j_threshold=1.02, mark_threshold=1.01, max_refinements=1)
    ds = solve_drop(drop.r, drop.z, alphas, spec=COARSE, element="p2bubble_p1disc", adapt=adapt)
    assert int(ds.n_refinements) == 1
    none = dataclasses.replace(adapt, max_refinements=0)
    ds = solve_drop(drop.r, drop.z, alphas, spec=COARSE, element="p2bubble_p1disc", adapt=none)
    assert int(ds.n_refinements) == 0 and ds.sizes["refinement"] == 0


def test_refiner_leaves_a_resolved_state_alone():
    """Reference: the threshold. The stress-free state has det F = 1 everywhere: nothing to refine."""
    cell = cylinder_cell(radius=1.0, height=2.0, maxh=0.5)
    problem = NeoHookeanCell(cell, element="p2bubble_p1disc")
    problem.set_alpha(0.0)
    assert problem.newton()[0]
    refiner = Refiner(AdaptSettings())
    assert refiner.refine(problem) is None and refiner.count == 0
