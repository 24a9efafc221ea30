"""The locally incompressible element (fem.element: p2bubble_p1disc) against Taylor-Hood, against its
own constraint and against itself uncondensed (rtgel.fem.neohooke.mixed_space; docs/physics.md#incompressibility).

The default mesh (MeshSpec(), the shipped config's), alpha 0..6 in steps of 0.5, one thread.
"""

import logging

import numpy as np
import pytest

ng = pytest.importorskip("ngsolve")

from rtgel.fem import flat_layer
from rtgel.fem.cell import MeshSpec, drop_cell
from rtgel.fem.continuation import STATUS_CONVERGED, continuation
from rtgel.fem.curves import alpha_grid, solve_drop
from rtgel.fem.neohooke import NeoHookeanCell, mixed_space
from rtgel.pendant import pendant_drop

ALPHAS = alpha_grid(6.0, 0.5)
VARIANTS = {"th": ("taylor_hood", False), "p2b": ("p2bubble_p1disc", True), "p2b_full": ("p2bubble_p1disc", False)}


pytestmark = pytest.mark.usefixtures("one_ngsolve_thread")


def _run(h0, element, condense):
    problem = NeoHookeanCell(drop_cell(pendant_drop(h0, n_points=101), spec=MeshSpec()), element=element, condense=condense)
    curve = continuation(problem, ALPHAS)
    assert np.all(curve.array("status") == STATUS_CONVERGED), curve.message
    return problem, curve


@pytest.fixture(scope="module")
def runs():
    """(problem at alpha = 6, curve) per (h0, variant); the uncondensed element for h0 = 1 only."""
    out = {}
    for h0 in (1.0, 0.5):
        for name in ("th", "p2b") + (("p2b_full",) if h0 == 1.0 else ()):
            out[h0, name] = _run(h0, *VARIANTS[name])
    return out


@pytest.mark.parametrize("h0", [1.0, 0.5])
def test_agrees_with_taylor_hood(runs, h0):
    """Reference: the other element (Taylor-Hood P2/P1). Both discretise the same problem, so up to
    alpha = 6, where Taylor-Hood's J is still close to 1, lambda agrees to < 0.05% (measured:
    0.007% for h0 = 1, 0.03% for h0 = 0.5)."""
    th = runs[h0, "th"][1].array("stretch")
    p2b = runs[h0, "p2b"][1].array("stretch")
    assert np.max(np.abs(p2b / th - 1)) < 5e-4


def test_condensation_is_exact(runs):
    """Reference: the same element uncondensed. Static condensation is an exact elimination, so the
    Newton iterates, and lambda, agree to round-off (1e-9)."""
    full = runs[1.0, "p2b_full"][1].array("stretch")
    condensed = runs[1.0, "p2b"][1].array("stretch")
    np.testing.assert_allclose(condensed, full, rtol=0, atol=1e-9)


def test_element_mean_J_is_one(runs):
    """Reference: the element's constraint. Its pressure tests det F = 1 against the constant of
    each element, so the r-weighted element mean of det F is 1 to the Newton tolerance at alpha = 6;
    Taylor-Hood's continuous pressure does not impose it element by element (it is off by > 1e-3)."""
    for h0 in (1.0, 0.5):
        p2b = runs[h0, "p2b"][0].validity()
        assert abs(p2b["J_mean_min"] - 1) < 1e-8 and abs(p2b["J_mean_max"] - 1) < 1e-8
        th = runs[h0, "th"][0].validity()
        assert max(1 - th["J_mean_min"], th["J_mean_max"] - 1) > 1e-3


def test_condensed_system_is_p2_plus_one_pressure_per_element(runs):
    """Reference: the element's dof count. Condensed, the factorised unknowns are the free P2
    displacement dofs plus the element-constant pressures (one per triangle)."""
    problem = runs[1.0, "p2b"][0]
    mesh = problem.cell.mesh
    p2 = ng.VectorH1(mesh, order=2, dirichletx="base|axis|outer", dirichlety="base")
    global_dofs = sum(problem.freedofs)
    assert global_dofs == sum(p2.FreeDofs()) + mesh.ne
    assert global_dofs < 0.6 * sum(runs[1.0, "p2b_full"][0].freedofs)


def test_dense_inertia_refuses_the_condensed_form(runs):
    """Reference: linear algebra. The condensed form's matrix is the Schur complement, whose inertia
    is not the tangent's: the dense count refuses it rather than give a wrong number."""
    with pytest.raises(ValueError, match="uncondensed"):
        runs[1.0, "p2b"][0].excess_negative_eigenvalues()


def test_sparse_inertia_on_the_flat_layer():
    """Reference: the flat layer's published threshold (Mora et al. 2014, 6.2229 at kH = 2.12) and
    the dense count. The sparse count on the constraint is 0 below it and 1 above it for the
    condensed element, and equals the dense excess count for Taylor-Hood."""
    cell = flat_layer.layer_cell(flat_layer.cell_radius(2.12, 1.0), 1.0, 0.25, 2)
    condensed = NeoHookeanCell(cell, element="p2bubble_p1disc")
    th = NeoHookeanCell(cell)
    for alpha, expected in ((5.9, 0), (6.6, 1)):
        flat_layer.base_state(condensed, alpha)
        assert condensed.constrained_negative_eigenvalues() == expected
        flat_layer.base_state(th, alpha)
        assert th.constrained_negative_eigenvalues() == th.excess_negative_eigenvalues() == expected


def test_unknown_element_and_order_are_refused():
    """Reference: the element list (rtgel.fem.neohooke.ELEMENTS) and the element's order 2."""
    mesh = drop_cell(pendant_drop(1.0, n_points=101), spec=MeshSpec(maxh_rel=0.5, maxh_max=0.5)).mesh
    with pytest.raises(ValueError, match="unknown element"):
        mixed_space(mesh, 2, "crouzeix_raviart")
    with pytest.raises(ValueError, match="order-2"):
        mixed_space(mesh, 3, "p2bubble_p1disc")


def test_dataset_names_the_element_and_the_log_has_one_line_per_alpha(caplog):
    """Reference: the requested alphas. The job log gets one progress line per solved alpha (with
    the pointwise J range and the largest mean stress) and one verdict line, and the dataset's
    formulation names the element."""
    drop = pendant_drop(1.0, n_points=101)
    coarse = MeshSpec(maxh_rel=0.3, maxh_max=0.4, refine_foot=0.5, refine_tip=0.5)
    with caplog.at_level(logging.INFO, logger="rtgel.fem.continuation"):
        ds = solve_drop(drop.r, drop.z, alpha_grid(2.0, 1.0), [2.0], coarse, element="p2bubble_p1disc")
    lines = [r.getMessage() for r in caplog.records if r.name == "rtgel.fem.continuation"]
    assert [line.split(":")[0] for line in lines] == ["alpha 0", "alpha 1", "alpha 2", "stop"]
    assert "J [" in lines[-2] and "max sigma_m" in lines[-2] and lines[-1].startswith("stop: reached at alpha 2")
    assert "discontinuous P1" in ds.attrs["formulation"] and "condensed" in ds.attrs["formulation"]
