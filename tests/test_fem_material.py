"""The elastic laws of the FEM (rtgel.fem.material) against closed forms and their limits.

The homogeneous incompressible uniaxial stretch is a state the P2 (and P3) displacement and every pressure
space hold exactly (u_r = (lambda^(-1/2) - 1) r, u_z = (lambda - 1) z, p constant), so the discrete
solution under a dead load is the continuum one to the Newton tolerance: any departure from the
closed-form nominal stress is an error of the energy, of its differentiation, or of the stress
observables, not of the mesh.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

ng = pytest.importorskip("ngsolve")

from rtgel.fem.cell import Cell, MeshSpec, drop_cell
from rtgel.fem.continuation import continuation
from rtgel.fem.curves import alpha_grid
from rtgel.fem.material import Material, mooney_rivlin_constants
from rtgel.fem.neohooke import NeoHookeanCell
from rtgel.pendant import pendant_drop

COARSE = MeshSpec(maxh_rel=0.3, maxh_max=0.4, refine_foot=0.5, refine_tip=0.5)
#: The laws checked: the paper's, and the two stiffening / softening forms at the sensitivity values.
LAWS = {
    "neo_hookean": Material(),
    "mooney_rivlin": Material("mooney_rivlin", c2_ratio=0.2),
    "gent": Material("gent", J_m=20.0),
}
#: Stiffness (G / l_c) of the spring holding the cylinder's bottom face in z: it removes the rigid
#: translation without constraining u_r; the bottom moves by traction / KAPPA uniformly, which the
#: stretch (top minus bottom) does not see.
KAPPA = 1e6


pytestmark = pytest.mark.usefixtures("one_ngsolve_thread")


def nominal_stress(material, lam):
    """The closed-form nominal (first Piola-Kirchhoff) stress of the incompressible uniaxial stretch,
    in G: neo-Hookean G (lambda - lambda^-2); Mooney-Rivlin 2 (C1 + C2 / lambda)(lambda - lambda^-2);
    Gent G J_m (lambda - lambda^-2) / (J_m - lambda^2 - 2 / lambda + 3). Written from the textbook
    forms, not from rtgel.fem.material's energies."""
    base = lam - lam**-2
    if material.law == "neo_hookean":
        return base
    if material.law == "mooney_rivlin":
        C1, C2 = mooney_rivlin_constants(material.c2_ratio)
        return 2 * (C1 + C2 / lam) * base
    return material.J_m * base / (material.J_m - lam**2 - 2 / lam + 3)


def uniaxial_cylinder(material, element, radius=0.5, length=1.0, maxh=0.3):
    """NeoHookeanCell on a cylinder (axisymmetric rectangle) whose bottom face slides (a stiff spring
    in z only) and whose top carries a dead load T (nominal stress, in G): the homogeneous uniaxial
    stretch. The body force stays 0. Returns (problem, T)."""
    from netgen.occ import OCCGeometry, Rectangle, X, Y

    face = Rectangle(radius, length).Face()
    face.edges.Min(Y).name = "bottom"  # no `base`: mixed_space holds u_r = 0 on the axis only
    face.edges.Min(X).name = "axis"
    face.edges.Max(X).name = "surface"
    face.edges.Max(Y).name = "top"
    mesh = ng.Mesh(OCCGeometry(face, dim=2).GenerateMesh(maxh=maxh))
    order = 3 if element == "p3bubble_p2disc" else 2  # the P3 element is defined at order 3 only
    mesh.Curve(order)
    cell = Cell(mesh=mesh, h0=length, film_height=0.0, radius=radius, r_foot=radius, spec=MeshSpec(order=order),
                profile_r=np.array([0.0, radius]), profile_z=np.array([length, length]))
    problem = NeoHookeanCell(cell, element=element, material=material)  # tip: top centre; edge: bottom rim
    (u, _) = problem.fes.TrialFunction()
    T = ng.Parameter(0.0)
    problem.form += ng.Variation((0.5 * KAPPA * u[1] * u[1] * ng.x) * ng.ds("bottom"))
    problem.form += ng.Variation((-T * u[1] * ng.x) * ng.ds("top"))
    return problem, T


@pytest.mark.parametrize("element", ["taylor_hood", "p2bubble_p1disc", "p3bubble_p2disc"])
@pytest.mark.parametrize("law", list(LAWS))
def test_uniaxial_stretch_matches_the_closed_form_nominal_stress(law, element):
    """Reference: the closed-form nominal stress of each law (nominal_stress). The cylinder is loaded
    by T = P(lambda*) at lambda* = 1.25 ... 2.5 (Gent J_m = 20: I1 - 3 up to 4.05, its stress 1.25
    times the neo-Hookean one at 2.5); the FEM's stretch gives back T to 1e-6 relative (measured:
    about 1e-10, the Newton tolerance), and its observables their closed forms at interior points:
    the mean stress tr(sigma)/3 = lambda P / 3 (sigma_rr = sigma_thth = 0) and 2W/G = 2 * integral
    of P from 1 to lambda (the work of the load, by quadrature). Tolerance 1e-6: the solver's
    residual tolerance (1e-9) over stresses of order 1, with room."""
    material = LAWS[law]
    problem, T = uniaxial_cylinder(material, element)
    points = [(0.1, 0.3), (0.35, 0.7), (0.45, 0.05)]
    fields = ng.CF((problem.mean_stress(), problem.energy_density_2W()))
    for target in (1.25, 1.5, 1.75, 2.0, 2.25, 2.5):
        load = nominal_stress(material, target)
        T.Set(load)
        ok, _, _ = problem.newton()
        assert ok, f"{law}, {element}: no convergence at lambda {target}"
        lam = problem.stretch()
        assert nominal_stress(material, lam) == pytest.approx(load, rel=1e-6)
        work = 2 * quad(lambda s: nominal_stress(material, s), 1.0, lam, epsabs=1e-13, epsrel=1e-13)[0]
        for r, z in points:
            sigma_m, two_w = fields(problem.cell.mesh(r, z))
            assert sigma_m == pytest.approx(lam * load / 3, rel=1e-6)
            assert two_w == pytest.approx(work, rel=1e-6)
        assert abs(problem.volume_change()) < 1e-8


def test_gent_is_stiffer_and_mooney_rivlin_softer_than_neo_hookean_in_the_closed_form():
    """Reference: the closed forms themselves (a check of the test's reference, independent of the
    FEM): all three agree to first order at lambda -> 1 (G is the small-strain modulus of each), and
    at lambda = 2 Gent (J_m = 20) lies above and Mooney-Rivlin (c2_ratio = 0.2) below neo-Hookean."""
    eps = 1e-6
    slopes = [nominal_stress(m, 1 + eps) / eps for m in LAWS.values()]
    assert slopes == pytest.approx([3.0] * 3, rel=1e-5)  # E = 3G
    nh, mr, gent = (nominal_stress(m, 2.0) for m in LAWS.values())
    assert mr < nh < gent


@pytest.fixture(scope="module")
def drop_runs():
    """lambda(alpha) of h0 = 1 l_c to alpha = 4 (coarse mesh, p2bubble_p1disc) under each law and
    the two limits of the neo-Hookean law."""
    drop = pendant_drop(1.0, n_points=101)
    runs = {}
    for name, material in {**LAWS, "gent_1e8": Material("gent", J_m=1e8), "mooney_rivlin_0": Material("mooney_rivlin", c2_ratio=0.0)}.items():
        problem = NeoHookeanCell(drop_cell(drop, spec=COARSE), element="p2bubble_p1disc", material=material)
        runs[name] = (problem, continuation(problem, alpha_grid(4.0, 0.5)))
    return runs


def test_gent_with_a_huge_limit_is_neo_hookean(drop_runs):
    """Reference: W_Gent = (G/2)(x + x^2 / (2 J_m) + ...), x = I1 - 3, is neo-Hookean as J_m -> infinity.
    With J_m = 1e8 lambda(alpha) of a drop agrees with the neo-Hookean curve to 1e-6 relative
    (measured: 3.4e-9, the O(x / J_m) term and the Newton tolerance)."""
    nh, gent = drop_runs["neo_hookean"][1], drop_runs["gent_1e8"][1]
    assert gent.stop_reason == nh.stop_reason == "reached"
    np.testing.assert_allclose(gent.array("stretch"), nh.array("stretch"), rtol=1e-6, atol=0)


def test_mooney_rivlin_without_c2_is_neo_hookean(drop_runs):
    """Reference: W_MR with C2 = 0 is C1 (I1 - 3) with C1 = G/2, the neo-Hookean energy. The I2 term
    enters as exact zeros (0 * x = 0, y + 0 = y), but it is a different expression for NGSolve's
    compiler, so the curve is compared to 1e-12 relative (rounding, not physics; measured: identical)."""
    nh, mr = drop_runs["neo_hookean"][1], drop_runs["mooney_rivlin_0"][1]
    np.testing.assert_allclose(mr.array("stretch"), nh.array("stretch"), rtol=1e-12, atol=0)
    np.testing.assert_allclose(mr.array("sigma_m_max"), nh.array("sigma_m_max"), rtol=1e-12, atol=0)


def test_the_laws_order_the_drop_stretch_as_their_uniaxial_stiffness(drop_runs):
    """Reference: the closed forms' order at large stretch (previous test): under the same load the
    stiffening Gent drop stretches least and the Mooney-Rivlin drop most; at small alpha (linear
    elasticity, G the same) the three agree to O(alpha^2): within 0.2% at alpha = 0.5."""
    lam = {name: run[1].array("stretch") for name, run in drop_runs.items()}
    assert lam["gent"][-1] < lam["neo_hookean"][-1] < lam["mooney_rivlin"][-1]
    for name in ("gent", "mooney_rivlin"):
        assert lam[name][1] == pytest.approx(lam["neo_hookean"][1], rel=2e-3)


def test_the_stability_tangent_follows_the_law():
    """The Finsler tangent of the stability test assembles the same Lagrangian as Newton: at the
    stretched state (alpha = 2) of the Gent drop (J_m = 20) its linearisation equals the Newton form's
    (uncondensed here) to round-off (1e-10 relative: the two forms differ only in compilation), and
    differs from the neo-Hookean one at the same state (so the law is in it)."""
    from rtgel.fem.newton import csr_matrix

    drop = pendant_drop(1.0, n_points=101)
    gent, nh = (NeoHookeanCell(drop_cell(drop, spec=COARSE), element="p2bubble_p1disc", condense=False, material=LAWS[name])
                for name in ("gent", "neo_hookean"))
    continuation(gent, [0.0, 1.0, 2.0])
    nh.gf.vec.FV().NumPy()[:] = gent.gf.vec.FV().NumPy()  # the same mesh and space: the same dofs
    stability = {}
    for problem in (gent, nh):
        problem._constrained_tangent(1e4)  # builds and assembles the stability form at the state
        stability[problem.material.law] = csr_matrix(problem._stability_form.mat)
    gent.form.AssembleLinearization(gent.gf.vec)
    newton = csr_matrix(gent.form.mat)
    scale = abs(newton).max()
    assert abs(stability["gent"] - newton).max() < 1e-10 * scale
    assert abs(stability["gent"] - stability["neo_hookean"]).max() > 1e-3 * scale


def test_gent_beyond_its_barrier_gives_no_finite_residual():
    """Reference: the Gent energy has no state with I1 - 3 >= J_m. A homogeneous stretch beyond it
    (lambda = 2 with J_m = 1: I1 - 3 = 2) makes the residual NaN, which Newton refuses
    (rtgel.fem.newton: a non-finite residual ends the iteration unconverged), and the observables NaN;
    without the guard ln's derivative would give a finite residual of the wrong sign. Inside it
    (J_m = 20) the same state has a finite residual."""
    lam = 2.0
    for J_m, finite in ((1.0, False), (20.0, True)):
        problem, _ = uniaxial_cylinder(Material("gent", J_m=J_m), "taylor_hood")
        problem.u.Set(ng.CF(((lam**-0.5 - 1) * ng.x, (lam - 1) * ng.y)))
        assert np.isfinite(problem.residual()) == finite
        sigma_m, two_w = ng.CF((problem.mean_stress(), problem.energy_density_2W()))(problem.cell.mesh(0.2, 0.5))
        assert np.isfinite(sigma_m) == finite and np.isfinite(two_w) == finite
        if not finite:
            ok, _, _ = problem.newton()
            assert not ok


def test_a_state_beyond_the_barrier_between_quadrature_points_is_not_valid():
    """Reference: the rule of rtgel.fem.validity. A Gent state beyond its barrier at the sample points
    (J_m = 1, the homogeneous lambda = 2: I1 - 3 = 2) has a NaN sampled mean stress, and the tracker
    marks the point not valid (whence the stop reason `resolution`) although det F = 1; the neo-Hookean
    law at the same state is valid. (The inertia check is stubbed: it is not what is tested.)"""
    from rtgel.fem.continuation import ContinuationSettings, CurvePoint
    from rtgel.fem.validity import Tracker

    lam = 2.0
    for material, valid in ((Material("gent", J_m=1.0), False), (Material(), True)):
        problem, _ = uniaxial_cylinder(material, "taylor_hood")
        problem.u.Set(ng.CF(((lam**-0.5 - 1) * ng.x, (lam - 1) * ng.y)))
        problem.constrained_negative_eigenvalues = lambda penalty: 0
        point = CurvePoint(alpha=1.0, status=0)
        Tracker(problem, ContinuationSettings()).point(point)
        assert point.J_min == pytest.approx(1.0, abs=1e-9) and point.J_max == pytest.approx(1.0, abs=1e-9)
        assert point.valid == valid and np.isfinite(point.sigma_m_max) == valid


def test_3d_block_uniaxial_stretch_matches_the_closed_form():
    """Reference: the closed-form nominal stress (nominal_stress), in 3D: a unit cube on three
    frictionless symmetry planes under a dead load on its top, W(F) of each law with F = I + grad u
    (the energy the 3D wedge, rtgel.fem3d.model, takes), Taylor-Hood P2/P1; its homogeneous
    stretch is exact in the space, so the stretch gives back the load to 1e-6 relative."""
    from netgen.occ import Box, OCCGeometry, Pnt, X, Y, Z

    box = Box(Pnt(0, 0, 0), Pnt(1, 1, 1))
    box.faces.Min(X).name, box.faces.Min(Y).name, box.faces.Min(Z).name, box.faces.Max(Z).name = "x0", "y0", "z0", "top"
    mesh = ng.Mesh(OCCGeometry(box).GenerateMesh(maxh=0.6))
    for material in LAWS.values():
        fes = ng.VectorH1(mesh, order=2, dirichletx="x0", dirichlety="y0", dirichletz="z0") * ng.H1(mesh, order=1)
        (u, p) = fes.TrialFunction()
        T = ng.Parameter(0.0)
        F = ng.Id(3) + ng.Grad(u)
        form = ng.BilinearForm(fes, symmetric=False)
        form += ng.Variation((material.energy(F) - p * (ng.Det(F) - 1)).Compile() * ng.dx)
        form += ng.Variation((-T * u[2]) * ng.ds("top"))
        gf = ng.GridFunction(fes)
        for target in (1.5, 2.0, 2.5):
            load = nominal_stress(material, target)
            T.Set(load)
            ng.solvers.Newton(form, gf, freedofs=fes.FreeDofs(), maxit=20, maxerr=1e-12, printing=False, inverse="umfpack")
            lam = 1 + gf.components[0](mesh(0.5, 0.5, 1.0))[2]
            assert nominal_stress(material, lam) == pytest.approx(load, rel=1e-6)


@pytest.mark.parametrize("section, words", [
    ({"law": "mooney_rivlin"}, ["fem.material.c2_ratio", "required"]),
    ({"law": "gent", "c2_ratio": 0.2}, ["fem.material.c2_ratio", "does not apply", "takes J_m"]),
    ({"law": "gent"}, ["fem.material.J_m", "required"]),
    ({"law": "neo_hookean", "J_m": 20.0}, ["fem.material.J_m", "does not apply"]),
    ({"law": "gent", "J_m": 0.0}, ["fem.material.J_m", "> 0"]),
    ({"law": "gent", "J_m": float("inf")}, ["fem.material.J_m", "finite"]),
    ({"law": "mooney_rivlin", "c2_ratio": 1.0}, ["fem.material.c2_ratio", "[0, 1)"]),
    ({"law": "hooke"}, ["fem.material.law", "'hooke'"]),
    ({"law": "gent", "J_m": 20.0, "jm": 3}, ["fem.material", "unknown keys"]),
])
def test_bad_material_is_refused_naming_the_key(section, words):
    """Each law takes its own parameter and no other, in range; the message names the config key."""
    with pytest.raises(ValueError) as info:
        Material.from_config(section)
    assert all(w in str(info.value) for w in words), str(info.value)
