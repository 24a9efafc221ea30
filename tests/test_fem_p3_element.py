"""The order-3 locally incompressible element (fem.element: p3bubble_p2disc, P3 + quartic bubbles /
discontinuous P2 on a mesh curved at order 3; rtgel.fem.neohooke.mixed_space) against its own
constraint, against itself uncondensed, against the order-2 element's converged lambda(alpha), and
its refusals. Its homogeneous uniaxial stretch is in tests/test_fem_material.py.

A coarse mesh (that of the tiny test config), h0 = l_c, short alpha grids, one thread.
"""

import numpy as np
import pytest

ng = pytest.importorskip("ngsolve")

from rtgel.fem.cell import MeshSpec, drop_cell
from rtgel.fem.continuation import STATUS_CONVERGED, continuation
from rtgel.fem.curves import alpha_grid, solve_drop
from rtgel.fem.neohooke import NeoHookeanCell, mixed_space
from rtgel.pendant import pendant_drop

COARSE3 = MeshSpec(maxh_rel=0.3, maxh_max=0.4, refine_foot=0.5, refine_tip=0.5, order=3)
ALPHAS = alpha_grid(4.0, 0.5)


pytestmark = pytest.mark.usefixtures("one_ngsolve_thread")


@pytest.fixture(scope="module")
def runs():
    """(problem at alpha = 4, curve) of h0 = l_c on the coarse order-3 mesh, condensed and not."""
    out = {}
    for condense in (True, False):
        problem = NeoHookeanCell(drop_cell(pendant_drop(1.0, n_points=101), spec=COARSE3),
                                 element="p3bubble_p2disc", condense=condense)
        curve = continuation(problem, ALPHAS)
        assert np.all(curve.array("status") == STATUS_CONVERGED), curve.message
        out[condense] = problem, curve
    return out


def test_condensation_is_exact(runs):
    """Reference: the same element uncondensed. Condensing the bubbles and the non-constant element
    pressures is an exact elimination, so lambda agrees to round-off (1e-9)."""
    np.testing.assert_allclose(runs[True][1].array("stretch"), runs[False][1].array("stretch"), rtol=0, atol=1e-9)


def test_element_mean_J_is_one(runs):
    """Reference: the element's constraint. Its discontinuous P2 pressure tests det F = 1 against
    the constant of each element, so every element's r-weighted mean of det F is 1 to the Newton
    tolerance at alpha = 4."""
    v = runs[True][0].validity()
    assert abs(v["J_mean_min"] - 1) < 1e-8 and abs(v["J_mean_max"] - 1) < 1e-8


def test_condensed_system_is_p3_plus_one_pressure_per_element(runs):
    """Reference: the element's dof count. Condensed, the factorised unknowns are the free P3
    displacement dofs on vertices and edges (every interior one, P3's own cubic bubble as well, is
    condensed) plus the element-constant pressures (one per triangle)."""
    problem = runs[True][0]
    mesh = problem.cell.mesh
    p3 = ng.VectorH1(mesh, order=3, dirichletx="base|axis|outer", dirichlety="base")
    assert sum(problem.freedofs) == sum(p3.FreeDofs(coupling=True)) + mesh.ne
    assert sum(problem.freedofs) < 0.6 * sum(runs[False][0].freedofs)


def test_lambda_agrees_with_the_converged_order_2_element(runs):
    """Reference: lambda(4) of h0 = l_c by the other element, p2bubble_p1disc, on the config mesh
    refined x4 (48.4k dofs, benchmarks/fem_element_convergence.py, docs/physics.md#higher-order-element),
    1.4865206, itself 1.5e-5 from its value on the mesh refined x2. The order-3 element on the
    coarse mesh (7.1k dofs) is within 2e-5 of it (measured: 1.4865128, -5.2e-6)."""
    curve = runs[True][1]
    lam4 = curve.array("stretch")[np.flatnonzero(np.isclose(curve.array("alpha"), 4.0))[0]]
    assert lam4 == pytest.approx(1.4865206, rel=2e-5)


def test_order_other_than_3_is_refused():
    """Reference: the element's definition (order 3 only)."""
    mesh = drop_cell(pendant_drop(1.0, n_points=101), spec=MeshSpec(maxh_rel=0.5, maxh_max=0.5)).mesh
    with pytest.raises(ValueError, match="order-3.*fem.mesh.order must be 3"):
        mixed_space(mesh, 2, "p3bubble_p2disc")


def test_dataset_names_the_element():
    """Reference: the element's description. A short run (alpha 0..1) through solve_drop names
    P3 + quartic bubbles / discontinuous P2, condensed, in the dataset's formulation."""
    drop = pendant_drop(1.0, n_points=101)
    ds = solve_drop(drop.r, drop.z, alpha_grid(1.0, 0.5), [], COARSE3, element="p3bubble_p2disc")
    assert "P3 + quartic bubbles / discontinuous P2" in ds.attrs["formulation"]
    assert "condensed" in ds.attrs["formulation"]
    assert int(ds.valid.sel(alpha=1.0)) == 1
