"""The incompressible hyperelastic wedge of the hexagonal cell (the 3D check of paper Figs. 2-3).

The axisymmetric model's formulation (rtgel.fem.neohooke, docs/physics.md) in 3D, lengths in l_c,
G = 1: W(F) of rtgel.fem.material (neo-Hookean W = (1/2)(tr C - 3) by default), F = I + grad u,
Taylor-Hood P2/P1 (u, p), the Lagrangian

    L(u, p) = integral over the wedge of [ W(F) - p (det F - 1) - b u_z ] dV,  b = alpha l_c / h0,

and Newton with chord reuse and the bordered solve of rtgel.fem.newton, so the load continuation of
rtgel.fem.continuation runs on it unchanged. Boundary conditions (rtgel.fem3d.wedge): base bonded,
u_y = 0 on the plane y = 0 (a Dirichlet condition on one component); on the 30-degree plane and the
outer boundary the normal displacement is held by a penalty (kappa/2) (u . n)^2, kappa = 1e7 G / l_c,
so that the walls' normal slip is (traction) / kappa, about 2e-6 l_c at alpha = 8.
The stretch is the axisymmetric one (rtgel.fem.neohooke.NeoHookeanCell.stretch): lambda = h / h0,
h = h0 + u_z(tip) - u_z(film surface at the edge midpoint, r = a).
"""

from __future__ import annotations

import numpy as np

from rtgel.fem.material import Material, invariants
from rtgel.fem.neohooke import NeoHookeanCell
from rtgel.fem.newton import NewtonSettings, SaddlePointNewton

#: Normal-constraint penalty (G / l_c): the walls' normal slip is traction / PENALTY.
PENALTY = 1e7
#: Newton's settings where none are given: UMFPACK, whose ordering suits the 3D Jacobian. On the
#: hexagon wedge of h0 = l_c (34.7k dofs) one assembly and factorisation take 7.8 s against SuperLU's
#: 14.9 s (benchmarks/bench_fem3d.py); in 2D SuperLU is the quicker (rtgel.fem.newton.DirectSolver).
WEDGE_NEWTON = NewtonSettings(direct_solver="umfpack")


def _normals(wedge):
    """Unit outward normals of the penalised walls: the 30-degree plane and the outer boundary."""
    import ngsolve as ng

    s, c = np.sin(np.radians(30.0)), np.cos(np.radians(30.0))
    if wedge.outer == "hexagon":
        outer = ng.CF((1.0, 0.0, 0.0))
    else:
        rho = ng.sqrt(ng.x * ng.x + ng.y * ng.y)
        outer = ng.CF((ng.x / rho, ng.y / rho, 0.0))
    return wedge.mesh.BoundaryCF({"sym30": ng.CF((-s, c, 0.0)), "outer": outer}, default=ng.CF((0.0, 0.0, 0.0)))


class WedgeCell(SaddlePointNewton):
    """The discrete saddle-point problem of the wedge, with its state (u, p) and load alpha.

    The interface of rtgel.fem.neohooke.NeoHookeanCell that rtgel.fem.continuation uses: set_alpha,
    body_force, stretch, tip and edge displacements, volume_change, the tip functional (it has no
    validity observables, so the continuation does not track them). `material`: the elastic law
    (rtgel.fem.material; None: neo-Hookean).
    """

    def __init__(self, wedge, newton: NewtonSettings | None = None, penalty: float = PENALTY, material: Material | None = None):
        import ngsolve as ng

        self.cell = wedge
        self.material = material or Material()
        mesh = wedge.mesh
        k = wedge.spec.order
        V = ng.VectorH1(mesh, order=k, dirichlet="base", dirichlety="sym0")
        self.fes = V * ng.H1(mesh, order=k - 1)
        gf = ng.GridFunction(self.fes)
        self.u, self.p = gf.components
        load = ng.Parameter(0.0)
        (u, p) = self.fes.TrialFunction()
        F = ng.Id(3) + ng.Grad(u)
        energy = self.material.energy(F) - p * (ng.Det(F) - 1) - load * u[2]
        normal = _normals(wedge)
        form = ng.BilinearForm(self.fes, symmetric=False)
        form += ng.Variation(energy.Compile() * ng.dx)
        form += ng.Variation((0.5 * penalty * (u * normal) ** 2) * ng.ds("sym30|outer"))
        (v, _) = self.fes.TestFunction()
        force = ng.LinearForm(self.fes)
        force += v[2] * ng.dx
        force.Assemble()
        super().__init__(form, gf, load, force, newton or WEDGE_NEWTON, condense=False)
        self.reference_volume = ng.Integrate(ng.CF(1.0) * ng.dx, mesh)
        Fg = ng.Id(3) + ng.Grad(self.u)
        self._J = ng.Det(Fg)
        self._I1, self._I2 = invariants(Fg)
        self._points = {name: mesh(*getattr(wedge, name)) for name in ("tip", "edge", "corner")}
        self._points.update(foot_0=mesh(*wedge.foot(0.0)), foot_30=mesh(*wedge.foot(30.0)))
        self.tip_vector = self._point_functional(wedge.tip)

    # -- load: alpha = rho g_eff h0 / G (Eq. 1) as the body force alpha l_c / h0, as the axisymmetric cell

    h0 = NeoHookeanCell.h0
    body_force = NeoHookeanCell.body_force
    set_alpha = NeoHookeanCell.set_alpha
    alpha = NeoHookeanCell.alpha
    #: 2W/G of the law at the isochoric invariants (neo-Hookean: J^(-2/3) tr C - 3)
    energy_density_2W = NeoHookeanCell.energy_density_2W

    def displacement_functional(self, control: str):
        """Only the tip displacement is offered for displacement control."""
        if control != "tip":
            raise ValueError("the wedge offers tip control only")
        return self.tip_vector

    #: u_z at a mesh vertex as a functional of the state (the axial component is the last one)
    _point_functional = NeoHookeanCell._point_functional

    # -- observables -------------------------------------------------------------------------------

    def displacement_at(self, name: str):
        """u (3 components) at the tip, the film surface's edge midpoint or corner, or just outside
        the foot at 0 or 30 degrees (foot_0, foot_30)."""
        return np.asarray(self.u(self._points[name]), float)

    def tip_displacement(self) -> float:
        return float(self.displacement_at("tip")[2])

    def edge_displacement(self) -> float:
        return float(self.displacement_at("edge")[2])

    def stretch(self) -> float:
        """lambda = h / h0, h the tip height above the film surface at the edge midpoint (r = a)."""
        return (self.h0 + self.tip_displacement() - self.edge_displacement()) / self.h0

    def volume_change(self) -> float:
        """Relative change of the wedge's volume, (integral of (det F - 1)) / (integral of 1)."""
        import ngsolve as ng

        return float(ng.Integrate((self._J - 1) * ng.dx, self.cell.mesh) / self.reference_volume)

    def wall_normal_displacement(self) -> float:
        """Largest |u . n| over the vertices of the symmetry planes and the outer wall (l_c)."""
        import ngsolve as ng

        mesh = self.cell.mesh
        normal = _normals(self.cell)
        worst = 0.0
        for el in mesh.Elements(ng.BND):
            if el.mat in ("sym0", "sym30", "outer"):
                n0 = ng.CF((0.0, 1.0, 0.0)) if el.mat == "sym0" else normal
                for v in el.vertices:
                    mp = mesh(*mesh[v].point, ng.BND)
                    worst = max(worst, abs(float((self.u * n0)(mp))))
        return worst
