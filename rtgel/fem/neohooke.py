"""Incompressible neo-Hookean stretching of a gelled drop by the acceleration jump (paper Figs. 2-3).

The paper's FEM model (Materials and Methods), with NGSolve in place of COMSOL:

* Reference configuration: the stress-free drop on its film (rtgel.fem.cell), lengths in l_c, G = 1.
* Material: incompressible neo-Hookean, W = (G/2)(lambda_1^2 + lambda_2^2 + lambda_3^2 - 3)
  = (G/2)(tr C - 3). Axisymmetric: with u = (u_r, u_z) in the (r, z) half plane,

      F = [[1 + du_r/dr, du_r/dz, 0], [du_z/dr, 1 + du_z/dz, 0], [0, 0, 1 + u_r/r]],

  and every integrand is weighted by r (the 2 pi is dropped). Quadrature points never lie on r = 0,
  so u_r / r is safe inside integrals.
* Incompressibility: mixed displacement-pressure (Taylor-Hood, order k / k-1); the Lagrangian

      L(u, p) = integral of [ W(F) - p (det F - 1) - b u_z ] r dr dz

  is stationary at equilibrium, b the body force density rho g_eff l_c / G = alpha / (h0/l_c)
  (alpha = rho g_eff h0 / G is the paper's Eq. 1 parameter of one drop, so with lengths in l_c the
  load is alpha-tilde = alpha l_c / h0). The force points along +z, from the film towards the tip.
* Boundary conditions: base bonded (u = 0), u_r = 0 on the axis and on the outer side (symmetry with
  the neighbouring cells), the free surface traction-free (surface tension plays no part after
  gelation).
* Solved by Newton on the saddle point (rtgel.fem.newton); the tolerance is absolute (G = 1,
  lengths in l_c).

The stretch is lambda = h / h0 with h the deformed height of the tip above the film surface at the
cell's outer side, h = h0 + u_z(tip) - u_z(edge): the paper's h is a drop height read off images,
measured from the film around the drop, and the film itself is pulled up a little by the load.
Both u_z(tip) and u_z(edge) are recorded, so (h0 + u_z(tip)) / h0 can be formed as well.
"""

from __future__ import annotations

import numpy as np

from .newton import NewtonSettings, SaddlePointNewton


class NeoHookeanCell(SaddlePointNewton):
    """The discrete saddle-point problem of one unit cell, with its state (u, p) and load alpha.

    `cell` is a rtgel.fem.cell.Cell; the drop height h0 (l_c) converts alpha into the body force.
    The solver (newton, tangent, state, the inertia check) comes from rtgel.fem.newton.
    """

    def __init__(self, cell, newton: NewtonSettings | None = None):
        import ngsolve as ng

        self.cell = cell
        mesh = cell.mesh
        k = cell.spec.order
        V = ng.VectorH1(mesh, order=k, dirichletx="base|axis|outer", dirichlety="base")
        Q = ng.H1(mesh, order=k - 1)
        self.fes = V * Q
        gf = ng.GridFunction(self.fes)
        self.u, self.p = gf.components
        #: body force density b = alpha l_c / h0 (rho g_eff l_c / G)
        load = ng.Parameter(0.0)

        # The Lagrangian density W(F) - p (det F - 1) - b u_z, weighted by r.
        (u, p) = self.fes.TrialFunction()
        r = ng.x
        F = self.deformation_gradient(u)
        C = F.trans * F
        J = ng.Det(F)
        W = 0.5 * (ng.Trace(C) - 3)
        energy = W - p * (J - 1) - load * u[1]
        form = ng.BilinearForm(self.fes, symmetric=False)
        form += ng.Variation((energy * r).Compile() * ng.dx)

        # The load vector d(residual)/d(load) = -(e_z, v) r: for the tangent predictor and tip control.
        (v, q) = self.fes.TestFunction()
        force = ng.LinearForm(self.fes)
        force += v[1] * r * ng.dx
        force.Assemble()
        super().__init__(form, gf, load, force, newton)

        self.reference_volume = ng.Integrate(r * ng.dx, mesh)
        Fg = self.deformation_gradient(self.u)
        self._J = ng.Det(Fg)
        self._I1 = ng.Trace(Fg.trans * Fg)
        self._tip = mesh(*cell.tip)
        self._edge = mesh(*cell.edge)
        #: u_z at the tip as a functional of the state (e . vec): what the bordered solve prescribes
        self.tip_vector = self._point_functional(cell.tip)
        # The work-conjugate displacement of the load, scaled so that an affine stretch of the drop
        # by lambda gives h0 (lambda - 1), like the tip displacement: c . u = h0 * integral of
        # u_z r / integral over the drop of z r. It keeps rising where the tip alone turns back.
        moment = ng.Integrate(ng.IfPos(ng.y, ng.y, 0) * r * ng.dx, mesh)
        self.work_vector = self.force.vec.CreateVector()
        self.work_vector.data = (self.h0 / moment) * self.force.vec

    @staticmethod
    def deformation_gradient(u):
        """The 3x3 axisymmetric deformation gradient of u = (u_r, u_z) (hoop stretch 1 + u_r/r)."""
        import ngsolve as ng

        g = ng.Grad(u)
        return ng.CF(
            (1 + g[0, 0], g[0, 1], 0, g[1, 0], 1 + g[1, 1], 0, 0, 0, 1 + u[0] / ng.x),
            dims=(3, 3),
        )

    # -- load ------------------------------------------------------------------------------------

    @property
    def h0(self) -> float:
        return self.cell.h0

    def body_force(self, alpha: float) -> float:
        """alpha = rho g_eff h0 / G (Eq. 1) as the body force density in l_c units, alpha l_c / h0."""
        return alpha / self.h0

    def set_alpha(self, alpha: float) -> None:
        self.load.Set(self.body_force(alpha))

    @property
    def alpha(self) -> float:
        return self.load.Get() * self.h0

    def displacement_functional(self, control: str):
        """The displacement the continuation controls past load maxima: "tip" or "work" (a functional)."""
        return self.work_vector if control == "work" else self.tip_vector

    def _point_functional(self, point):
        """The vector e with e . vec = u_z(point), built by evaluating unit dofs (vertex dofs only)."""
        import ngsolve as ng

        mesh = self.cell.mesh
        mp = mesh(*point)
        e = self.gf.vec.CreateVector()
        e[:] = 0.0
        # The point is a mesh vertex: only the dofs of elements around it can be nonzero there.
        vnr = int(np.argmin([np.hypot(v.point[0] - point[0], v.point[1] - point[1]) for v in mesh.vertices]))
        probe = ng.GridFunction(self.fes)
        dofs = set()
        for el in mesh[ng.NodeId(ng.VERTEX, vnr)].elements:
            dofs.update(self.fes.GetDofNrs(ng.ElementId(ng.VOL, el.nr)))
        for d in sorted(dofs):
            if d < 0:
                continue
            probe.vec[:] = 0.0
            probe.vec[d] = 1.0
            val = probe.components[0](mp)[1]
            if abs(val) > 1e-14:
                e[d] = val
        return e

    # -- observables -----------------------------------------------------------------------------

    def tip_displacement(self) -> float:
        return float(self.u(self._tip)[1])

    def edge_displacement(self) -> float:
        return float(self.u(self._edge)[1])

    def stretch(self) -> float:
        """lambda = h / h0, h the tip height above the film surface at the cell's outer side."""
        return (self.h0 + self.tip_displacement() - self.edge_displacement()) / self.h0

    def volume_change(self) -> float:
        """Relative change of the cell's volume, (integral of (det F - 1) r) / (integral of r)."""
        import ngsolve as ng

        return float(ng.Integrate((self._J - 1) * ng.x * ng.dx, self.cell.mesh) / self.reference_volume)

    def energy_density_2W(self):
        """2W/G as a CoefficientFunction: the isochoric form J^(-2/3) tr C - 3.

        It equals tr C - 3 (= lambda_1^2 + lambda_2^2 + lambda_3^2 - 3, the paper's 2W/G) where
        det F = 1; the mixed formulation enforces det F = 1 only weakly, so pointwise tr C - 3
        could dip slightly below zero, while the isochoric form is >= 0 by construction.
        """
        import ngsolve as ng

        return self._I1 * ng.IfPos(self._J, self._J, 1e-12) ** (-2.0 / 3.0) - 3

    # -- fields for Fig. 2B ---------------------------------------------------------------------

    def _eval(self, cf, r, z, normal=None):
        """Evaluate a CoefficientFunction at reference points; NaN where no element is found.

        The point search works on the straight-sided elements, so a point on the curved free
        surface between two vertices can lie just outside them: such points are moved inward
        along `normal` (unit inward normals, shape (n, 2)) by the smallest of 1e-9 ... 1e-2 l_c
        that finds an element. Axis points are moved off r = 0 by 1e-9 (u_r / r stays finite).
        """
        mesh = self.cell.mesh
        r = np.asarray(r, float)
        z = np.asarray(z, float)
        if normal is None:
            normal = np.tile([0.0, -1.0], (len(r), 1))
        out = np.full((len(r), cf.dim), np.nan)
        for k, (a, b) in enumerate(zip(r, z)):
            for d in (0.0, 1e-9, 1e-6, 1e-4, 1e-3, 3e-3, 1e-2):
                x = min(max(a + d * normal[k][0], 1e-9), self.cell.radius - 1e-9)
                mp = mesh(x, b + d * normal[k][1])
                if mp.nr >= 0:
                    v = cf(mp)
                    out[k] = v if cf.dim > 1 else [v]
                    break
        return out

    def fields(self, r, z, normal=None):
        """Deformed positions and 2W/G at reference points: arrays (r + u_r, z + u_z, 2W/G)."""
        import ngsolve as ng

        vals = self._eval(ng.CF((self.u[0], self.u[1], self.energy_density_2W())), r, z, normal)
        return np.asarray(r) + vals[:, 0], np.asarray(z) + vals[:, 1], vals[:, 2]

    def mesh_arrays(self):
        """Reference vertex coordinates (r, z) and the triangles (vertex numbers) of the mesh."""
        import ngsolve as ng

        mesh = self.cell.mesh
        pts = np.array([v.point for v in mesh.vertices])
        tris = np.array([[v.nr for v in el.vertices] for el in mesh.Elements(ng.VOL)], dtype=np.int64)
        return pts[:, 0], pts[:, 1], tris
