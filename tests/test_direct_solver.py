"""The sparse direct solvers of Newton (rtgel.fem.newton.DirectSolver: SuperLU and UMFPACK).

Checked against what does not depend on the factorisation: the residual of the linear system from
scipy's own product with the assembled matrix, and the discrete equilibrium itself, which Newton
reaches with either solver. Small meshes; the timings are printed by benchmarks/bench_fem_curve.py.
"""

import numpy as np
import pytest

ng = pytest.importorskip("ngsolve")

from rtgel.config_values import apply_schema
from rtgel.fem.cell import MeshSpec, drop_cell
from rtgel.fem.continuation import STATUS_CONVERGED, continuation
from rtgel.fem.curves import alpha_grid
from rtgel.fem.neohooke import NeoHookeanCell
from rtgel.fem.newton import DIRECT_SOLVERS, DirectSolver, NewtonSettings, csr_matrix, free_mask
from rtgel.pendant import pendant_drop

COARSE = MeshSpec(maxh_rel=0.3, maxh_max=0.4, refine_foot=0.5, refine_tip=0.5)
#: every element the 2D cell offers, condensed where it has element-local dofs and not: each gives
#: the direct solver another matrix (the full saddle point with its zero pressure block, or the
#: Schur complement on the coupling dofs)
ELEMENTS = [("taylor_hood", False), ("p2bubble_p1disc", True), ("p2bubble_p1disc", False), ("p3bubble_p2disc", True)]

pytestmark = pytest.mark.usefixtures("one_ngsolve_thread")


def cell_at(alpha, element, condense, solver="superlu", order=None):
    """The coarse h0 = l_c cell of `element`, continued to `alpha` (a deformed state, so the
    Jacobian is the nonlinear tangent, not the small-strain one)."""
    spec = COARSE if order is None else MeshSpec(maxh_rel=0.3, maxh_max=0.4, refine_foot=0.5, refine_tip=0.5, order=order)
    problem = NeoHookeanCell(drop_cell(pendant_drop(1.0, n_points=101), spec=spec), NewtonSettings(direct_solver=solver),
                             element=element, condense=condense)
    curve = continuation(problem, alpha_grid(alpha, 0.5))
    return problem, curve


def order_of(element):
    return 3 if element.startswith("p3") else None


@pytest.mark.parametrize("solver", list(DIRECT_SOLVERS))
@pytest.mark.parametrize("element, condense", ELEMENTS)
def test_a_solve_satisfies_the_linear_system_on_the_free_dofs(solver, element, condense):
    """Property of a direct solve: x = K^-1 b has K_ff x_f = b_f to round-off, the residual taken
    with scipy's product with the assembled matrix (not with the factors), and x = 0 off the free
    dofs. Round-off: the relative residual of a backward-stable LU is a few ulps times the growth
    and the condition of the scaling, far below the 1e-9 allowed here."""
    problem, curve = cell_at(2.0, element, condense, order=order_of(element))
    assert all(curve.array("status") == STATUS_CONVERGED)
    problem.form.AssembleLinearization(problem.gf.vec)
    direct = DirectSolver(problem.form.mat, problem.freedofs, solver)
    free = free_mask(problem.freedofs)
    b = problem.gf.vec.CreateVector()
    b.FV().NumPy()[:] = np.random.default_rng(3).standard_normal(len(b))
    x = problem.gf.vec.CreateVector()
    direct.solve(b, x)
    K = csr_matrix(problem.form.mat)[free][:, free]
    xf, bf = x.FV().NumPy()[free], b.FV().NumPy()[free]
    assert np.linalg.norm(K @ xf - bf) <= 1e-9 * np.linalg.norm(bf)
    assert np.all(x.FV().NumPy()[~free] == 0.0)  # set, not computed


@pytest.mark.parametrize("solver", list(DIRECT_SOLVERS))
def test_a_refactorisation_follows_the_matrix(solver):
    """After the Jacobian is assembled at another state, update() factorises the new matrix: its
    solve satisfies the new system (residual as above), not the old one."""
    problem, _ = cell_at(1.0, "p2bubble_p1disc", True)
    problem.form.AssembleLinearization(problem.gf.vec)
    direct = DirectSolver(problem.form.mat, problem.freedofs, solver)
    problem.gf.vec.data *= 2.0  # another state: the tangent there differs
    problem.form.AssembleLinearization(problem.gf.vec)
    direct.update()
    free = free_mask(problem.freedofs)
    b, x = problem.gf.vec.CreateVector(), problem.gf.vec.CreateVector()
    b.FV().NumPy()[:] = 1.0
    direct.solve(b, x)
    K = csr_matrix(problem.form.mat)[free][:, free]
    assert np.linalg.norm(K @ x.FV().NumPy()[free] - b.FV().NumPy()[free]) <= 1e-9 * np.linalg.norm(b.FV().NumPy()[free])


@pytest.mark.parametrize("element, condense", [("taylor_hood", False), ("p2bubble_p1disc", True)])
def test_both_solvers_reach_the_same_equilibrium(element, condense):
    """The discrete equilibrium does not depend on the linear solver: lambda(alpha) to alpha = 4
    agrees between SuperLU and UMFPACK within 1e-9 relative (Newton stops at a residual of 1e-9
    G l_c^2 with either, so the states differ by at most that over the tangent's stiffness)."""
    curves = {s: cell_at(4.0, element, condense, s)[1] for s in DIRECT_SOLVERS}
    lam = {s: c.array("stretch") for s, c in curves.items()}
    assert all(all(c.array("status") == STATUS_CONVERGED) for c in curves.values())
    np.testing.assert_allclose(lam["superlu"], lam["umfpack"], rtol=1e-9)


def test_an_unknown_solver_is_refused_by_name():
    """NewtonSettings refuses a solver it does not have (mumps and pardiso are not in NGSolve's
    PyPI wheel), and the config's schema refuses it under fem.newton.direct_solver."""
    with pytest.raises(ValueError, match="direct_solver"):
        NewtonSettings(direct_solver="mumps")
    from conftest import tiny_config

    cfg = tiny_config()
    cfg["fem"]["newton"] = {"direct_solver": "mumps"}
    with pytest.raises(Exception) as info:
        apply_schema(cfg)
    assert "direct_solver" in str(info.value) and "mumps" in str(info.value)
