"""Incompressible hyperelastic stretching of a gelled drop by the acceleration jump (paper Figs. 2-3).

The paper's FEM model (Materials and Methods), with NGSolve in place of COMSOL:

* Reference configuration: the stress-free drop on its film (rtgel.fem.cell), lengths in l_c, G = 1.
* Material: incompressible, the paper's neo-Hookean W = (G/2)(lambda_1^2 + lambda_2^2 + lambda_3^2 - 3)
  = (G/2)(tr C - 3) by default, or another law W(F) of rtgel.fem.material (config.yaml fem.material).
  Axisymmetric: with u = (u_r, u_z) in the (r, z) half plane,

      F = [[1 + du_r/dr, du_r/dz, 0], [du_z/dr, 1 + du_z/dz, 0], [0, 0, 1 + u_r/r]],

  and every integrand is weighted by r (the 2 pi is dropped). Quadrature points never lie on r = 0,
  so u_r / r is safe inside integrals.
* Incompressibility: mixed displacement-pressure, the element chosen by `mixed_space` (Taylor-Hood
  P_k / P_(k-1), or the locally incompressible P2 + cubic bubbles / discontinuous P1, or its next
  sibling P3 + quartic bubbles / discontinuous P2); the Lagrangian

      L(u, p) = integral of [ W(F) - p (det F - 1) - b u_z ] r dr dz

  is stationary at equilibrium, b the body force density rho g_eff l_c / G = alpha / (h0/l_c)
  (alpha = rho g_eff h0 / G is the paper's Eq. 1 parameter of one drop, so with lengths in l_c the
  load is alpha-tilde = alpha l_c / h0). The force points along +z, from the film towards the tip.
* Boundary conditions: base bonded (u = 0), u_r = 0 on the axis and on the outer side (symmetry with
  the neighbouring cells), the free surface traction-free (surface tension plays no part after
  gelation).
* Near the axis the r-weighted energy and constraint hardly see what the elements do, so with
  p2bubble_p1disc a discrete state can fold along the axis (pointwise det F far from 1, even < 0) at
  almost no cost. An optional axis penalty (AxisPenalty, config.yaml fem.axis_penalty) adds

      (k/2) integral of w(r) (det F - 1)^2 dr dz,   w(r) = max(0, 1 - r/width),

  not weighted by r. It vanishes with its derivative wherever det F = 1, as it does in the continuum,
  so it is consistent (like grad-div stabilisation): it only removes the discrete axis fold
  (docs/physics.md#axis-penalty).
* Solved by Newton on the saddle point (rtgel.fem.newton); the tolerance is absolute (G = 1,
  lengths in l_c).

The stretch is lambda = h / h0 with h the deformed height of the tip above the film surface at the
cell's outer side, h = h0 + u_z(tip) - u_z(edge): the paper's h is a drop height read off images,
measured from the film around the drop, and the film itself is pulled up a little by the load.
Both u_z(tip) and u_z(edge) are recorded, so (h0 + u_z(tip)) / h0 can be formed as well.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .material import Material, invariants
from .newton import NewtonSettings, SaddlePointNewton, csr_matrix


#: The mixed elements (config.yaml fem.element; docs/physics.md#incompressibility).
ELEMENTS = ("taylor_hood", "p2bubble_p1disc", "p3bubble_p2disc")

#: The locally incompressible elements and the one displacement (and mesh curving) order each is
#: defined for (fem.mesh.order): (displacement order, bubble order, discontinuous pressure order).
BUBBLE_ELEMENTS = {"p2bubble_p1disc": (2, 3, 1), "p3bubble_p2disc": (3, 4, 2)}

#: A largest mean stress below this (in G) is zero to round-off (the stress-free state at alpha = 0,
#: where |sigma_m| is 1e-10 to 1e-8 G and its place depends on the linear solver's last bits): it has
#: no place, and sigma_m_r, sigma_m_z are NaN. At alpha = 0.25 it is 0.21-0.30 G over the family.
SIGMA_M_ROUNDOFF = 1e-6


@dataclass(frozen=True)
class AxisPenalty:
    """The consistent penalty on det F - 1 near the axis (config.yaml fem.axis_penalty;
    docs/physics.md#axis-penalty): (strength/2) integral of w(r) (det F - 1)^2 dr dz with the hat
    w(r) = max(0, 1 - r/width). Not weighted by r, so on the axis it outweighs the r-weighted energy
    and constraint: strength in G l_c (the r-weighted energy's weight at r = strength), width in l_c.
    strength 0: off, the plain formulation."""

    strength: float = 0.0
    width: float = 0.2

    def __post_init__(self):
        if not (np.isfinite(self.strength) and self.strength >= 0):
            raise ValueError(f"fem.axis_penalty.strength must be finite and >= 0 (got {self.strength})")
        if not (np.isfinite(self.width) and self.width > 0):
            raise ValueError(f"fem.axis_penalty.width must be finite and > 0 (got {self.width})")

    @property
    def enabled(self) -> bool:
        return self.strength > 0

    def description(self) -> str:
        """In words, for the datasets' metadata."""
        if not self.enabled:
            return "none"
        return (f"(k/2) integral of max(0, 1 - r/w) (det F - 1)^2 dr dz, not r-weighted, k = {self.strength:g} G l_c, "
                f"w = {self.width:g} l_c")


def mixed_space(mesh, order: int, element: str = "taylor_hood", condense: bool = True):
    """The product space (u, p) of the element, and whether its forms condense element-local dofs.

    taylor_hood: continuous P_k / P_(k-1); det F = 1 holds only weakly, against continuous pressures
    (`condense` is ignored: at k = 2 it has no element-local dofs). p2bubble_p1disc: P2 plus cubic bubbles
    / discontinuous P1, inf-sup stable with an element-wise pressure, so every element's r-weighted
    mean of det F is 1 (local incompressibility). With `condense` its bubbles and the linear part of
    each element's pressure are eliminated element by element; the element-constant pressure stays
    global, because the local block of the bubbles (2 dofs) against all 3 pressure dofs is singular.
    The factorised system is then P2 plus one pressure per element. p3bubble_p2disc: the next element
    of the family, P3 plus quartic bubbles / discontinuous P2 (order 3 only, the mesh curved at 3),
    condensed the same way (its interior displacement dofs and the 5 non-constant pressures of each
    element; the element constant stays global for the same reason): the factorised system is P3 on
    vertices and edges plus one pressure per element (docs/physics.md#higher-order-element).
    """
    import ngsolve as ng

    if element not in ELEMENTS:
        raise ValueError(f"unknown element {element!r}: one of {ELEMENTS}")
    dirichlet = dict(dirichletx="base|axis|outer", dirichlety="base")
    if element == "taylor_hood":
        return ng.VectorH1(mesh, order=order, **dirichlet) * ng.H1(mesh, order=order - 1), False
    k, bubble, pressure = BUBBLE_ELEMENTS[element]
    if order != k:
        raise ValueError(f"{element} is an order-{k} element (mesh order {order}; fem.mesh.order must be {k})")
    V = ng.VectorH1(mesh, order=k, orderinner=bubble, **dirichlet)
    Q = ng.L2(mesh, order=pressure)
    if condense:
        # Dof 0 of NGSolve's orthogonal L2 basis is the element constant. The product space copies
        # the coupling types when it is built (later changes are not seen), so set them here.
        for el in mesh.Elements(ng.VOL):
            Q.SetCouplingType(Q.GetDofNrs(el)[0], ng.COUPLING_TYPE.INTERFACE_DOF)
    return V * Q, bool(condense)


class NeoHookeanCell(SaddlePointNewton):
    """The discrete saddle-point problem of one unit cell, with its state (u, p) and load alpha.

    `cell` is a rtgel.fem.cell.Cell; the drop height h0 (l_c) converts alpha into the body force.
    `element` and `condense` choose the mixed space (mixed_space), `material` the elastic law
    (rtgel.fem.material; None: neo-Hookean), `axis_penalty` the consistent penalty on det F - 1 near
    the axis (AxisPenalty; None: off). The solver (newton, tangent, state, the inertia check) comes
    from rtgel.fem.newton.
    """

    def __init__(self, cell, newton: NewtonSettings | None = None, element: str = "taylor_hood", condense: bool = True,
                 material: Material | None = None, axis_penalty: AxisPenalty | None = None):
        import ngsolve as ng

        self.cell = cell
        self.element = element
        self.material = material or Material()
        self.axis_penalty = axis_penalty or AxisPenalty()
        mesh = cell.mesh
        self.fes, condense = mixed_space(mesh, cell.spec.order, element, condense)
        gf = ng.GridFunction(self.fes)
        self.u, self.p = gf.components
        #: body force density b = alpha l_c / h0 (rho g_eff l_c / G)
        load = ng.Parameter(0.0)

        # The Lagrangian density W(F) - p (det F - 1) - b u_z, weighted by r, plus the axis penalty,
        # which is not (AxisPenalty: on the axis it must outweigh the r-weighted terms).
        (u, p) = self.fes.TrialFunction()
        r = ng.x
        F = self.deformation_gradient(u)
        J = ng.Det(F)
        energy = self.material.energy(F) - p * (J - 1) - load * u[1]
        lagrangian = energy * r
        if self.axis_penalty.enabled:
            k, width = self.axis_penalty.strength, self.axis_penalty.width
            lagrangian = lagrangian + 0.5 * k * ng.IfPos(width - r, 1 - r / width, 0) * (J - 1) ** 2
        form = ng.BilinearForm(self.fes, symmetric=False, condense=condense)
        form += ng.Variation(lagrangian.Compile() * ng.dx)
        self._lagrangian = lagrangian  # for the uncondensed tangent of the stability test

        # The load vector d(residual)/d(load) = -(e_z, v) r: for the tangent predictor and tip control.
        (v, q) = self.fes.TestFunction()
        force = ng.LinearForm(self.fes)
        force += v[1] * r * ng.dx
        force.Assemble()
        super().__init__(form, gf, load, force, newton, condense)

        self.reference_volume = ng.Integrate(r * ng.dx, mesh)
        Fg = self.deformation_gradient(self.u)
        self._J = ng.Det(Fg)
        self._I1, self._I2 = invariants(Fg)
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
        #: the reference vertices fields and modes are reported at: the first mesh's, kept by remesh
        self.output_vertices = self.mesh_arrays()[:2]

    def remesh(self, cell) -> None:
        """Rebuild the problem on `cell` (its mesh refined, rtgel.fem.adapt), keeping the solver's
        counters and the output vertices; the state is zero until the caller transfers it."""
        kept = {k: getattr(self, k) for k in ("assemblies", "factorisations", "residual_evaluations", "output_vertices")}
        settings = (self.newton_settings, self.element, self.condense, self.material, self.axis_penalty)
        self.__dict__.clear()  # every form, space and cache belonged to the old mesh
        self.__init__(cell, *settings)
        self.__dict__.update(kept)

    @property
    def element_description(self) -> str:
        """The mixed element in words, for the datasets' `formulation` attribute."""
        k = self.cell.spec.order
        if self.element == "taylor_hood":
            return "Taylor-Hood P%d/P%d" % (k, k - 1)
        if self.element == "p3bubble_p2disc":
            return "P3 + quartic bubbles / discontinuous P2" + (
                " (bubbles and non-constant pressures condensed)" if self.condense else "")
        return "P2 + cubic bubbles / discontinuous P1" + (" (bubbles and linear pressures condensed)" if self.condense else "")

    @property
    def formulation_description(self) -> str:
        """The element and, where on, the axis penalty, in words (the datasets' `formulation`)."""
        if not self.axis_penalty.enabled:
            return self.element_description
        return f"{self.element_description}, axis penalty {self.axis_penalty.description()}"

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
        axial = len(point) - 1  # u_z is the last component, in the (r, z) plane as in 3D (rtgel.fem3d)
        e = self.gf.vec.CreateVector()
        e[:] = 0.0
        # The point is a mesh vertex: only the dofs of elements around it can be nonzero there.
        vertices = np.array([v.point for v in mesh.vertices])
        vnr = int(np.argmin(np.linalg.norm(vertices - np.asarray(point), axis=1)))
        probe = ng.GridFunction(self.fes)
        dofs = set()
        for el in mesh[ng.NodeId(ng.VERTEX, vnr)].elements:
            dofs.update(self.fes.GetDofNrs(ng.ElementId(ng.VOL, el.nr)))
        for d in sorted(dofs):
            if d < 0:
                continue
            probe.vec[:] = 0.0
            probe.vec[d] = 1.0
            val = probe.components[0](mp)[axial]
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
        """2W/G of the law (rtgel.fem.material) as a CoefficientFunction, at the isochoric invariants
        J^(-2/3) I1 and J^(-4/3) I2: neo-Hookean J^(-2/3) tr C - 3.

        It equals 2W(I1, I2) (neo-Hookean: lambda_1^2 + lambda_2^2 + lambda_3^2 - 3, the paper's 2W/G)
        where det F = 1; the mixed formulation enforces det F = 1 only weakly, so pointwise tr C - 3
        could dip slightly below zero, while the isochoric invariants are >= 3 by construction.
        """
        import ngsolve as ng

        J = ng.IfPos(self._J, self._J, 1e-12)
        return self.material.two_w(self._I1 * J ** (-2.0 / 3.0), self._I2 * J ** (-4.0 / 3.0))

    def mean_stress(self):
        """sigma_m / G = tr(sigma) / 3 = (2 W1 I1 + 4 W2 I2) / (3 J) - p, the Cauchy stress of
        W - p (det F - 1) (rtgel.fem.material; neo-Hookean: sigma = b / J - p I, b = F F^T, which at
        det F = 1 is G b - p I): hydrostatic tension where positive."""
        return self.material.mean_stress(self._I1, self._I2, self._J, self.p)

    def _sample_points(self):
        """Where pointwise fields are sampled in every element, mapped once to all elements: the
        order-4 quadrature points (where det F = 1 is tested) and three points near the corners
        (where a quadratic det F peaks), with their reference coordinates (r, z)."""
        import ngsolve as ng

        if getattr(self, "_samples", None) is None:
            near = 0.02
            points = [tuple(ip.point[:2]) for ip in ng.IntegrationRule(ng.TRIG, 4)]
            points += [(near, near), (1 - 2 * near, near), (near, 1 - 2 * near)]
            rule = ng.IntegrationRule(points=points, weights=[1.0] * len(points))
            self._samples = self.cell.mesh.MapToAllElements(rule, ng.VOL)
            self._sample_rz = np.asarray(ng.CF((ng.x, ng.y))(self._samples)).reshape(-1, 2)
            self._element_moment = np.asarray(ng.Integrate(ng.x * ng.dx, self.cell.mesh, element_wise=True))
        return self._samples

    def sampled_J(self):
        """Pointwise det F at the sample points, array (element, sample point): rtgel.fem.adapt's indicator."""
        return np.asarray(self._J(self._sample_points())).reshape(self.cell.mesh.ne, -1)

    def validity(self) -> dict:
        """Local observables of the state (docs/physics.md#range-of-validity), about 10 ms a call.

        J_min, J_max: pointwise det F over the sample points of every element; J_mean_min,
        J_mean_max: the range of the elements' r-weighted means of det F (exactly 1 for
        p2bubble_p1disc, whose pressure tests det F = 1 element by element); sigma_m_max: the
        largest mean stress over the sample points (in G), at reference (sigma_m_r, sigma_m_z; NaN
        where it is zero to round-off, below SIGMA_M_ROUNDOFF).
        """
        import ngsolve as ng

        samples = self._sample_points()
        values = np.asarray(ng.CF((self._J, self.mean_stress()))(samples)).reshape(-1, 2)
        mesh = self.cell.mesh
        j_mean = np.asarray(ng.Integrate(self._J * ng.x * ng.dx, mesh, element_wise=True)) / self._element_moment
        k = int(np.argmax(values[:, 1]))
        r, z = self._sample_rz[k] if abs(values[k, 1]) >= SIGMA_M_ROUNDOFF else (np.nan, np.nan)
        return dict(
            J_min=float(values[:, 0].min()), J_max=float(values[:, 0].max()),
            J_mean_min=float(j_mean.min()), J_mean_max=float(j_mean.max()),
            sigma_m_max=float(values[k, 1]), sigma_m_r=float(r), sigma_m_z=float(z),
        )

    def _constrained_tangent(self, penalty: float):
        """The tangent on the constraint as a sparse displacement-sized matrix (Finsler's lemma).

        Finsler's lemma: the displacement Hessian A is positive definite on the kernel of the
        linearised constraint B iff A + rho B^T D^-1 B is, for rho large enough (D: the diagonal of
        the pressure mass matrix, so rho is in units of G). That matrix is displacement-sized and
        sparse. It assembles its own uncondensed tangent, so it serves both elements, condensed or
        not, and leaves the Newton factorisation alone.
        """
        import ngsolve as ng
        import scipy.sparse as sp

        if getattr(self, "_stability_form", None) is None:
            self._stability_form = ng.BilinearForm(self.fes, symmetric=False)
            self._stability_form += ng.Variation(self._lagrangian.Compile() * ng.dx)
            (_, p), (_, q) = self.fes.TnT()
            mass = ng.BilinearForm(self.fes)
            mass += p * q * ng.x * ng.dx
            mass.Assemble()
            nu = self.fes.components[0].ndof
            self._u_dofs = np.flatnonzero(self._free_mask[:nu])
            self._p_dofs = nu + np.flatnonzero(self._free_mask[nu:])
            self._p_mass = csr_matrix(mass.mat).diagonal()[self._p_dofs]
        self._stability_form.AssembleLinearization(self.gf.vec)
        K = csr_matrix(self._stability_form.mat)
        A = K[self._u_dofs][:, self._u_dofs]
        B = K[self._p_dofs][:, self._u_dofs]
        S = A + penalty * (B.T @ sp.diags(1.0 / self._p_mass) @ B)
        return (0.5 * (S + S.T)).tocsc()

    def constrained_negative_eigenvalues(self, penalty: float = 1e4) -> int:
        """Negative eigenvalues of the tangent on the constraint: 0 on a stable equilibrium.

        The inertia of the Finsler matrix (_constrained_tangent) from an LU without pivoting in
        SuperLU's symmetric mode (the signs of diag U are those of an LDL^T), about 0.06 s on the
        default mesh (docs/physics.md#tangent-inertia).
        """
        import scipy.sparse.linalg as spl

        lu = spl.splu(self._constrained_tangent(penalty), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                      options=dict(SymmetricMode=True))
        return int(np.sum(lu.U.diagonal() < 0))

    def lowest_constrained_eigenvalue(self, penalty: float = 1e4, with_mode: bool = False):
        """mu, the lowest eigenvalue of the tangent on the constraint against the r-weighted
        displacement mass (in G / l_c^2); with_mode: (mu, mode_r, mode_z), its mode at the mesh
        vertices scaled to a largest |component| of 1.

        Against the mass the eigenvalue is a property of the continuum (the plain matrix's lowest
        eigenvalues belong to the smallest elements); it falls towards 0 where the equilibrium
        approaches a loss of stability, and the mode is the shape the drop starts to buckle into.
        Shift-invert Lanczos about 0 (scipy eigsh) on the Finsler matrix.
        """
        import ngsolve as ng
        import scipy.sparse.linalg as spl

        S = self._constrained_tangent(penalty)
        if getattr(self, "_u_mass", None) is None:
            (u, _), (v, _) = self.fes.TnT()
            mass = ng.BilinearForm(self.fes)
            mass += u * v * ng.x * ng.dx
            mass.Assemble()
            self._u_mass = csr_matrix(mass.mat)[self._u_dofs][:, self._u_dofs].tocsc()
        # a fixed start vector: ARPACK's default is random, which would make the result (at round-off)
        # and the mode's sign depend on how many eigenproblems the process solved before
        values, vectors = spl.eigsh(S, M=self._u_mass, k=1, sigma=0.0, which="LM", v0=np.ones(S.shape[0]))
        if not with_mode:
            return float(values[0])
        # the vertex values are a point search per vertex: only for the mode that is kept
        mode = ng.GridFunction(self.fes)
        mode.vec[:] = 0.0
        mode.vec.FV().NumPy()[self._u_dofs] = vectors[:, 0]
        shape = self._eval(mode.components[0], *self.output_vertices)
        shape /= np.nanmax(np.abs(shape))
        return float(values[0]), shape[:, 0], shape[:, 1]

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

