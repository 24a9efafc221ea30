"""Incompressible neo-Hookean stretching of a gelled drop by the acceleration jump (paper Figs. 2-3).

The paper's FEM model (Materials and Methods), with NGSolve in place of COMSOL:

* Reference configuration: the stress-free drop on its film (rtgel.cell), lengths in l_c, G = 1.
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
* Newton on the saddle point with a direct solver (UMFPACK, which pivots through the zero pressure
  block); the tolerance is absolute (G = 1, lengths in l_c).

The stretch is lambda = h / h0 with h the deformed height of the tip above the film surface at the
cell's outer side, h = h0 + u_z(tip) - u_z(edge): the paper's h is a drop height read off images,
measured from the film around the drop, and the film itself is pulled up a little by the load.
Both u_z(tip) and u_z(edge) are recorded, so (h0 + u_z(tip)) / h0 can be formed as well.

Load continuation (``continuation``) is kept apart from the physics: adaptive steps in alpha with
a predictor (settings.predictor: quadratic extrapolation or the tangent), halving on failure and
growth on easy steps, landing exactly on every requested alpha; past a load maximum it switches to controlling the tip displacement.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

#: Status codes written into the datasets (attribute ``flag_meanings`` spells them out).
STATUS_CONVERGED = 0
STATUS_NOT_REACHED = 1  # the continuation stopped below this alpha
STATUS_PAST_LIMIT = 2  # converged, on a branch past a load maximum (alpha decreasing along it)
STATUS_FLAG_MEANINGS = "converged not_reached past_limit_point"


@dataclass(frozen=True)
class NewtonSettings:
    """Newton on the saddle point: absolute residual tolerance (G = 1, l_c units), iteration cap."""

    atol: float = 1e-9
    rtol: float = 1e-11
    max_iterations: int = 6
    #: give up after this many iterations in a row that do not reduce the residual
    max_stalls: int = 2
    #: keep the factorisation while each iteration cuts the residual at least by this factor
    reuse_contraction: float = 0.2
    #: chord iterations (reusing a factorisation) allowed on top of max_iterations
    max_chord_iterations: int = 20
    #: start a new load step with the previous step's factorisation
    reuse_first: bool = True
    #: a step is abandoned if the residual grows by this factor (divergence, element inversion)
    divergence_factor: float = 1e4


@dataclass(frozen=True)
class ContinuationSettings:
    """Adaptive load stepping in alpha.

    initial_step: first step in alpha; max_step: cap; min_step: the continuation gives up below it;
    grow: step factor after an easy step (at most easy_iterations Newton iterations);
    shrink: factor on failure; switch_slope: above this d(lambda)/d(alpha) the continuation
    switches to tip-displacement control (to follow a steep rise or pass a load maximum);
    max_tip_step: cap on the tip-displacement step (in h0) under displacement control;
    max_lambda: stop when the stretch exceeds this (the paper's hairs tear long before).
    """

    initial_step: float = 0.25
    max_step: float = 1.0
    min_step: float = 1e-4
    grow: float = 1.6
    shrink: float = 0.5
    easy_iterations: int = 3
    switch_slope: float = 2.0
    max_tip_step: float = 0.1
    #: tip control gives up below this tip step (in h0) or after this many failures in a row
    min_tip_step: float = 1e-3
    max_tip_failures: int = 2
    max_lambda: float = 30.0
    max_steps: int = 2000
    #: the displacement controlled past load maxima: "tip" (u_z at the tip) or "work" (the load's
    #: work-conjugate mean displacement, which keeps rising where the tip alone turns back)
    control: str = "tip"
    #: load-step predictor: "tangent" (du/dalpha from the last factorisation) or "quadratic"
    #: (extrapolation through the last three converged states, tangent until there are three)
    predictor: str = "quadratic"
    #: past a load maximum, give up once the load has fallen this far below it (the branch
    #: descends instead of rising again: no larger alpha on the quasi-static path)
    max_descent: float = 1.0


class NeoHookeanCell:
    """The discrete saddle-point problem of one unit cell, with its state (u, p) and load alpha.

    `cell` is a rtgel.cell.Cell; the drop height h0 (l_c) converts alpha into the body force.
    """

    def __init__(self, cell, newton: NewtonSettings | None = None):
        import ngsolve as ng

        self.cell = cell
        self.newton_settings = newton or NewtonSettings()
        mesh = cell.mesh
        k = cell.spec.order
        V = ng.VectorH1(mesh, order=k, dirichletx="base|axis|outer", dirichlety="base")
        Q = ng.H1(mesh, order=k - 1)
        self.fes = V * Q
        self.gf = ng.GridFunction(self.fes)
        self.u, self.p = self.gf.components
        #: body force density b = alpha l_c / h0 (rho g_eff l_c / G)
        self.load = ng.Parameter(0.0)

        (u, p) = self.fes.TrialFunction()
        r = ng.x
        F = self.deformation_gradient(u)
        J = ng.Det(F)
        energy = 0.5 * (ng.Trace(F.trans * F) - 3) - p * (J - 1) - self.load * u[1]
        self.form = ng.BilinearForm(self.fes, symmetric=False)
        self.form += ng.Variation((energy * r).Compile() * ng.dx)

        # The load vector d(residual)/d(load) = -(e_z, v) r: for the tangent predictor and tip control.
        (v, q) = self.fes.TestFunction()
        self.force = ng.LinearForm(self.fes)
        self.force += v[1] * r * ng.dx
        self.force.Assemble()

        self.freedofs = self.fes.FreeDofs()
        self._free_mask = np.array([self.freedofs[i] for i in range(len(self.freedofs))], dtype=bool)
        self.res = self.gf.vec.CreateVector()
        self.du = self.gf.vec.CreateVector()
        self.work = self.gf.vec.CreateVector()
        self._inv = None
        self._stale = False  # the factorisation belongs to an abandoned state: refresh it first
        self.assemblies = 0
        self.factorisations = 0
        self.residual_evaluations = 0
        self.reference_volume = ng.Integrate(r * ng.dx, mesh)
        Fg = self.deformation_gradient(self.u)
        self._J = ng.Det(Fg)
        self._I1 = ng.Trace(Fg.trans * Fg)
        self._tip = mesh(*cell.tip)
        self._edge = mesh(*cell.edge)
        self._tip_vector = self._point_functional(cell.tip)
        # The work-conjugate displacement of the load, scaled so that an affine stretch of the drop
        # by lambda gives h0 (lambda - 1), like the tip displacement: c . u = h0 * integral of
        # u_z r / integral over the drop of z r.
        moment = ng.Integrate(ng.IfPos(ng.y, ng.y, 0) * r * ng.dx, mesh)
        self._work_vector = self.force.vec.CreateVector()
        self._work_vector.data = (self.h0 / moment) * self.force.vec
        self.control = self._tip_vector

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

    # -- Newton ----------------------------------------------------------------------------------

    def residual(self) -> float:
        """Assemble the residual at the current state; return its max norm over free dofs."""
        self.form.Apply(self.gf.vec, self.res)
        self.residual_evaluations += 1
        return self._free_norm(self.res)

    def _free_norm(self, vec) -> float:
        """Max norm over the free dofs (Dirichlet rows of the residual carry no equation)."""
        v = vec.FV().NumPy()[self._free_mask]
        return float(np.max(np.abs(v))) if v.size else 0.0

    def factorise(self) -> None:
        """Assemble the Jacobian at the current state and factorise it (UMFPACK)."""
        self.form.AssembleLinearization(self.gf.vec)
        self.assemblies += 1
        if self._inv is None:
            self._inv = self.form.mat.Inverse(self.freedofs, inverse="umfpack")
        else:
            self._inv.Update()
        self.factorisations += 1

    def solve(self, rhs, out) -> None:
        """out = K^{-1} rhs with the last factorisation (free dofs; zero on Dirichlet dofs)."""
        out.data = self._inv * rhs

    def newton(self, tip_target: float | None = None):
        """Newton iterations at the current load, or under tip-displacement control.

        The Jacobian is assembled and factorised at the first iteration; later iterations reuse
        that factorisation while the residual contracts by at least `reuse_contraction` per
        iteration (a chord step is a back-substitution and one residual, several times cheaper
        than assembling and factorising), and refactorise otherwise.
        With tip_target set, the tip displacement u_z(tip) is prescribed and the load is the extra
        unknown (a bordered system solved with two back-substitutions of the same factorisation).
        Returns (converged, iterations, residual max-norm); `last_factorisations` holds the
        number of factorisations it used.
        """
        s = self.newton_settings
        scale = self._free_norm(self.force.vec) * max(abs(self.load.Get()), 1.0)
        tol = max(s.atol, s.rtol * scale)
        res0 = res = self.residual()
        # Start from the factorisation of the previous step if asked (a chord step), else refresh it.
        refactor = not s.reuse_first or self._stale
        self._stale = False
        self.last_factorisations = 0
        e = self._tip_vector
        max_total = s.max_iterations + s.max_chord_iterations
        stalls = 0
        for it in range(max_total + 1):
            tip_ok = tip_target is None or abs(e.InnerProduct(self.gf.vec) - tip_target) < 1e-12
            if res < tol and tip_ok:
                return True, it, res
            if not math.isfinite(res) or res > s.divergence_factor * max(res0, tol):
                return False, it, res
            if it == max_total or self.last_factorisations >= s.max_iterations and refactor:
                break
            if refactor or self._inv is None:
                try:
                    self.factorise()
                except Exception:  # a singular Jacobian (element inversion): report, do not crash
                    return False, it, float("nan")
                self.last_factorisations += 1
            self.solve(self.res, self.du)  # Newton correction: u <- u - du
            if tip_target is not None:
                # K w = f: the displacement per unit load; pick d(load) so the tip lands on target.
                self.solve(self.force.vec, self.work)
                current = e.InnerProduct(self.gf.vec) - e.InnerProduct(self.du)
                dload = (tip_target - current) / e.InnerProduct(self.work)
                self.du.data -= dload * self.work
                self.load.Set(self.load.Get() + dload)
            self.gf.vec.data -= self.du
            new = self.residual()
            stalls = stalls + 1 if not new < res else 0
            if stalls >= s.max_stalls:
                return False, it + 1, new
            refactor = not (new < s.reuse_contraction * res)
            res = new
        return False, it, res

    def excess_negative_eigenvalues(self) -> int:
        """Negative eigenvalues of the tangent (Jacobian) K at the state, minus the free pressure dofs.

        On a stable equilibrium the saddle-point tangent has exactly one negative eigenvalue per
        free pressure dof (the Hessian constrained to det F = 1 is positive definite: Sylvester's
        law of inertia for the bordered matrix), so this is 0; it is positive once the
        equilibrium has lost stability (a bifurcation or a load maximum passed). The inertia comes
        from a dense symmetric LDL^T (Bunch-Kaufman, scipy.linalg.ldl): a diagnostic for a
        failed continuation, seconds on the default meshes, not for every step.
        """
        import scipy.sparse as sp
        from scipy.linalg import ldl

        self.form.AssembleLinearization(self.gf.vec)
        self._stale = True  # the matrix changed under the factorisation: refresh it next time
        val, col, ind = self.form.mat.CSR()
        n = self.fes.ndof
        K = sp.csr_matrix((np.asarray(val), np.asarray(col), np.asarray(ind)), shape=(n, n))
        free = self._free_mask
        Kf = K[free][:, free].toarray()
        _, d, _ = ldl(0.5 * (Kf + Kf.T), lower=True)
        negative = int(np.sum(np.linalg.eigvalsh(d) < 0)) if d.shape[0] < 2 else _block_negatives(d)
        return negative - int(np.sum(free[-self.fes.components[1].ndof:]))

    def tangent(self, out) -> None:
        """d(state)/d(load) from the last factorisation (K du = f), for the predictor."""
        if self._inv is None or self._stale:
            self.factorise()
            self._stale = False
        self.solve(self.force.vec, out)

    # -- state -----------------------------------------------------------------------------------

    def state(self):
        return self.gf.vec.FV().NumPy().copy(), self.load.Get()

    def restore(self, state, stale: bool = True) -> None:
        """Go back to a saved state; unless told otherwise the factorisation is refreshed next."""
        self._stale = self._stale or stale
        vec, load = state
        self.gf.vec.FV().NumPy()[:] = vec
        self.load.Set(load)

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


def _block_negatives(d) -> int:
    """Negative eigenvalues of the block-diagonal D (1x1 and 2x2 blocks) of an LDL^T factorisation."""
    n, i, count = d.shape[0], 0, 0
    while i < n:
        if i + 1 < n and d[i + 1, i] != 0.0:
            count += int(np.sum(np.linalg.eigvalsh(d[i:i + 2, i:i + 2]) < 0))
            i += 2
        else:
            count += int(d[i, i] < 0)
            i += 1
    return count


@dataclass
class CurvePoint:
    """The solution at one requested alpha (NaN and status not_reached where it was not solved)."""

    alpha: float
    status: int = STATUS_NOT_REACHED
    stretch: float = float("nan")
    tip_displacement: float = float("nan")
    edge_displacement: float = float("nan")
    newton_iterations: int = 0
    factorisations: int = 0
    residual: float = float("nan")
    volume_change: float = float("nan")


@dataclass
class Curve:
    """lambda(alpha) of one drop with diagnostics.

    limit_alpha: the load at the first load maximum passed (NaN if none); the requested alphas
    above it lie on the branch reached after the snap and carry status past_limit_point.
    """

    h0: float
    alphas: np.ndarray
    points: list
    max_alpha_reached: float = float("nan")
    limit_alpha: float = float("nan")
    #: the continuation stopped at a loss of stability (tangent with an extra negative eigenvalue)
    stability_lost: bool = False
    steps: int = 0
    failed_steps: int = 0
    tip_steps: int = 0
    assemblies: int = 0
    factorisations: int = 0
    residual_evaluations: int = 0
    wall_time_s: float = 0.0
    message: str = ""

    def array(self, name):
        return np.array([getattr(p, name) for p in self.points])


class _Path:
    """Bookkeeping of one continuation: records requested points, tracks the load maximum."""

    def __init__(self, problem, alphas, save_alphas, on_save):
        self.problem = problem
        self.alphas = alphas
        self.points = [CurvePoint(alpha=float(a)) for a in alphas]
        self.i = 0  # next requested alpha
        self.save = {float(a) for a in save_alphas}
        self.on_save = on_save
        self.limit_alpha = float("nan")
        self.alpha_max = 0.0  # largest load met along the path

    @property
    def done(self):
        return self.i >= len(self.alphas)

    @property
    def next_alpha(self):
        return float(self.alphas[self.i])

    def record(self, its, res):
        pb = self.problem
        p = self.points[self.i]
        p.status = STATUS_PAST_LIMIT if math.isfinite(self.limit_alpha) else STATUS_CONVERGED
        p.stretch = pb.stretch()
        p.tip_displacement = pb.tip_displacement()
        p.edge_displacement = pb.edge_displacement()
        p.newton_iterations = its
        p.factorisations = pb.last_factorisations
        p.residual = res
        p.volume_change = pb.volume_change()
        if self.on_save is not None and p.alpha in self.save:
            self.on_save(pb, p.alpha)
        self.i += 1


def continuation(problem: NeoHookeanCell, alphas, settings: ContinuationSettings | None = None, save_alphas=(), on_save=None) -> Curve:
    """Follow the equilibrium from the stress-free drop (alpha = 0) through the requested alphas.

    Load control: adaptive steps in alpha with a predictor (``settings.predictor``: the tangent
    du/dalpha from the last factorisation, or quadratic extrapolation through the last three
    converged states), shrinking on failure, growing after easy steps, landing exactly on every
    requested alpha. Where d(lambda)/d(alpha) exceeds `switch_slope` or load steps keep failing
    (a steep rise or a load maximum: the elastic Rayleigh-Taylor instability of flat drops), it
    switches to tip-displacement control, which passes load maxima; every requested alpha crossed
    while the load rises is then solved exactly under load control from an interpolated
    predictor. Past a load maximum the quasi-static loading path snaps: requested alphas above
    that maximum are taken from the branch where the load rises again beyond it and are marked
    past_limit_point. Back on a gently rising branch it returns to load control.

    Never raises on non-convergence: points it cannot reach keep status not_reached and NaN.
    `on_save(problem, alpha)` is called at every requested alpha in `save_alphas` once solved.
    """
    s = settings or ContinuationSettings()
    alphas = np.asarray(alphas, float)
    if alphas.ndim != 1 or len(alphas) == 0 or np.any(np.diff(alphas) <= 0) or alphas[0] < 0:
        raise ValueError("the requested alphas must be non-negative and strictly increasing")
    t0 = time.perf_counter()
    path = _Path(problem, alphas, save_alphas, on_save)
    curve = Curve(h0=problem.h0, alphas=alphas, points=path.points)
    h0 = problem.h0
    problem.control = problem._work_vector if s.control == "work" else problem._tip_vector
    e = problem.control
    tangent = problem.gf.vec.CreateVector()
    a0, f0, r0 = problem.assemblies, problem.factorisations, problem.residual_evaluations

    problem.gf.vec[:] = 0.0  # the stress-free reference state is the equilibrium at alpha = 0
    problem.set_alpha(0.0)
    ok, its, res = problem.newton()
    if not ok:
        curve.message = "the reference state is not an equilibrium at alpha = 0"
        return _finish(curve, path, problem, t0, a0, f0, r0)
    while not path.done and path.next_alpha == 0.0:
        path.record(its, res)

    alpha, lam = 0.0, 1.0
    step = s.initial_step
    mode = "load"
    dtip = None
    tangent_valid = False
    tip_failures = 0
    history = []
    load_history = [(0.0, problem.state()[0])]  # converged load-controlled states (alpha, vector)  # converged tip-controlled states (tip, load, vector)
    message = ""
    steps = failed = tip_steps = 0
    while not path.done:
        if steps >= s.max_steps:
            message = f"stopped: step limit {s.max_steps} reached at alpha = {alpha:.6g}"
            break
        steps += 1
        if mode == "load":
            target = min(alpha + step, path.next_alpha)
            saved = problem.state()
            if len(load_history) >= 3 and s.predictor == "quadratic":
                # quadratic extrapolation through the last three converged states (no solve)
                (a1, v1), (a2, v2), (a3, v3) = load_history
                l1 = (target - a2) * (target - a3) / ((a1 - a2) * (a1 - a3))
                l2 = (target - a1) * (target - a3) / ((a2 - a1) * (a2 - a3))
                l3 = (target - a1) * (target - a2) / ((a3 - a1) * (a3 - a2))
                problem.gf.vec.FV().NumPy()[:] = l1 * v1 + l2 * v2 + l3 * v3
            else:
                if not tangent_valid:
                    problem.tangent(tangent)
                    tangent_valid = True
                problem.gf.vec.data += (problem.body_force(target) - problem.load.Get()) * tangent
            problem.set_alpha(target)
            ok, its, res = problem.newton()
            new_lam = problem.stretch() if ok else float("nan")
            if ok and new_lam > s.max_lambda:
                problem.restore(saved)
                message = f"stopped: the stretch exceeds max_lambda = {s.max_lambda} beyond alpha = {alpha:.6g}"
                break
            if ok:
                tangent_valid = False
                slope = (new_lam - lam) / (target - alpha)
                alpha, lam = target, new_lam
                load_history = (load_history + [(alpha, problem.state()[0])])[-3:]
                path.alpha_max = max(path.alpha_max, alpha)
                if target == path.next_alpha:
                    path.record(its, res)
                if its <= s.easy_iterations:
                    step = min(step * s.grow, s.max_step)
                if slope > s.switch_slope:
                    mode, dtip, history = "tip", min(s.max_tip_step, slope * step) * h0, []
                    load_history = []
                continue
            problem.restore(saved)
            failed += 1
            step *= s.shrink
            if step < s.initial_step / 4:
                mode, dtip, history = "tip", 0.02 * h0, []
                load_history = []
            continue

        # -- tip-displacement control -----------------------------------------------------------
        tip_steps += 1
        saved = problem.state()
        tip = e.InnerProduct(problem.gf.vec)
        if len(history) >= 2 and history[-1][0] != history[-2][0]:
            (t1, l1, v1), (t2, l2, v2) = history[-2], history[-1]
            w = dtip / (t2 - t1)
            problem.gf.vec.FV().NumPy()[:] = v2 + w * (v2 - v1)
            problem.load.Set(l2 + w * (l2 - l1))
        else:
            if not tangent_valid:
                problem.tangent(tangent)
                tangent_valid = True
            slope_tip = e.InnerProduct(tangent)
            if slope_tip > 0:
                dload = dtip / slope_tip
                problem.gf.vec.data += dload * tangent
                problem.load.Set(problem.load.Get() + dload)
        ok, its, res = problem.newton(tip_target=tip + dtip)
        new_lam = problem.stretch() if ok else float("nan")
        if not ok:
            problem.restore(saved)
            failed += 1
            dtip *= s.shrink
            tip_failures += 1
            if dtip < s.min_tip_step * h0 or tip_failures > s.max_tip_failures:
                message = f"stopped: tip-controlled continuation failed beyond alpha = {alpha:.6g}, lambda = {lam:.6g}"
                break
            continue
        if new_lam > s.max_lambda:
            problem.restore(saved)
            message = f"stopped: the stretch exceeds max_lambda = {s.max_lambda} beyond alpha = {alpha:.6g}"
            break
        tangent_valid = False
        tip_failures = 0
        new_alpha = problem.alpha
        if new_alpha < alpha and not math.isfinite(path.limit_alpha) and alpha >= path.alpha_max:
            path.limit_alpha = alpha  # the load passed a maximum: the loading path snaps here
        if math.isfinite(path.limit_alpha) and new_alpha < path.limit_alpha - s.max_descent:
            message = (f"stopped: load maximum at alpha = {path.limit_alpha:.6g}; beyond it the load falls "
                       f"(to {new_alpha:.6g}) instead of rising again")
            break
        here = problem.state()
        # requested alphas crossed while the load rises beyond everything met so far
        while not path.done and alpha < path.next_alpha <= new_alpha and path.next_alpha > path.alpha_max - 1e-14:
            target = path.next_alpha
            w = (target - alpha) / (new_alpha - alpha)
            problem.gf.vec.FV().NumPy()[:] = (1 - w) * saved[0] + w * here[0]
            problem.set_alpha(target)
            ok2, its2, res2 = problem.newton()
            if not ok2:
                break
            path.record(its2, res2)
        problem.restore(here, stale=False)
        local_slope = (new_lam - lam) / (new_alpha - alpha) if new_alpha != alpha else math.inf
        d_alpha = abs(new_alpha - alpha)
        alpha, lam = new_alpha, new_lam
        rising_beyond = alpha >= path.alpha_max
        path.alpha_max = max(path.alpha_max, alpha)
        history = (history + [(tip + dtip, here[1], here[0])])[-2:]
        if rising_beyond and 0 < local_slope < 0.5 * s.switch_slope:
            mode, step = "load", max(min(d_alpha, s.max_step), s.initial_step / 4)
            load_history = [(alpha, here[0])]
            continue
        if its <= s.easy_iterations:
            dtip = min(dtip * s.grow, s.max_tip_step * h0)
        if d_alpha > s.max_step:
            dtip *= s.max_step / d_alpha

    if message.startswith("stopped: tip-controlled continuation failed") and problem.excess_negative_eigenvalues() > 0:
        # Newton stagnates because the path runs into a loss of stability, not a solver weakness
        curve.stability_lost = True
        message = (f"stopped: the equilibrium lost stability beyond alpha = {alpha:.6g}, lambda = {lam:.6g} (the "
                   "tangent stiffness has an extra negative eigenvalue: a bifurcation while the load still rises, "
                   "located at the hair's root above the bonded film, where the hydrostatic tension is largest)")
    curve.message = message or "all requested alphas reached"
    curve.steps, curve.failed_steps, curve.tip_steps = steps, failed, tip_steps
    curve.limit_alpha = path.limit_alpha
    return _finish(curve, path, problem, t0, a0, f0, r0)


def _finish(curve, path, problem, t0, a0, f0, r0):
    reached = [p.alpha for p in path.points if p.status != STATUS_NOT_REACHED]
    curve.max_alpha_reached = max(reached) if reached else float("nan")
    curve.assemblies = problem.assemblies - a0
    curve.factorisations = problem.factorisations - f0
    curve.residual_evaluations = problem.residual_evaluations - r0
    curve.wall_time_s = time.perf_counter() - t0
    if not path.done and not curve.message.startswith("stopped"):
        curve.message = "stopped: " + curve.message
    return curve


# -- one drop's curve as a dataset, and the family ---------------------------------------------

#: How lambda is defined, written into the datasets.
STRETCH_DEFINITION = (
    "lambda = h / h0 with h = h0 + u_z(tip) - u_z(film surface at the cell's outer side): the deformed "
    "height of the tip above the film around the drop"
)


def alpha_grid(alpha_max: float, alpha_step: float) -> np.ndarray:
    """The requested alphas 0, step, ..., alpha_max (alpha_max included)."""
    n = int(round(alpha_max / alpha_step))
    if n < 1 or abs(n * alpha_step - alpha_max) > 1e-9 * max(1.0, alpha_max):
        raise ValueError(f"alpha_max = {alpha_max} must be a positive multiple of alpha_step = {alpha_step}")
    return np.round(np.arange(n + 1) * alpha_step, 12)


def _surface_reference_points(cell, n_film: int = 21):
    """Reference free-surface points: the drop profile tip to foot, then the film to the edge."""
    film_r = np.linspace(cell.r_foot, cell.radius, n_film)[1:]
    r = np.concatenate([cell.profile_r, film_r])
    z = np.concatenate([cell.profile_z, np.zeros_like(film_r)])
    # inward normals of the surface traversed tip -> edge (the material lies to its right)
    tr, tz = np.gradient(r), np.gradient(z)
    norm = np.hypot(tr, tz)
    normal = np.stack([tz / norm, -tr / norm], axis=1)
    return r, z, normal


def solve_drop(
    r,
    z,
    alphas,
    save_alphas=(),
    spec=None,
    newton: NewtonSettings | None = None,
    settings: ContinuationSettings | None = None,
    film_height: float | None = None,
    radius: float | None = None,
    threads: int = 1,
):
    """lambda(alpha) of the drop with profile (r, z) (tip to foot, l_c) as an xarray Dataset.

    Builds the unit cell (rtgel.cell), follows the load from alpha = 0 through `alphas`, and at
    the `save_alphas` records the deformed free surface, the deformed mesh and 2W/G (Fig. 2B).
    `threads` pins NGSolve's task manager to that many threads.
    """
    import ngsolve as ng

    from . import cell as cellmod

    ng.SetNumThreads(int(threads))
    film_height = cellmod.FILM_HEIGHT if film_height is None else film_height
    radius = cellmod.CELL_RADIUS if radius is None else radius
    alphas = np.asarray(alphas, float)
    save_alphas = np.array(sorted(float(a) for a in save_alphas if np.any(np.isclose(alphas, a, atol=1e-12))))
    save_alphas = np.array([alphas[np.argmin(abs(alphas - a))] for a in save_alphas])
    with ng.TaskManager():
        cell = cellmod.build_cell(r, z, film_height, radius, spec)
        problem = NeoHookeanCell(cell, newton)
        sr, sz, snormal = _surface_reference_points(cell)
        vr, vz, tris = problem.mesh_arrays()
        nsave = len(save_alphas)
        surf = np.full((3, nsave, len(sr)), np.nan)
        vert = np.full((3, nsave, len(vr)), np.nan)

        def on_save(pb, alpha):
            k = int(np.argmin(abs(save_alphas - alpha)))
            surf[:, k] = pb.fields(sr, sz, snormal)
            vert[:, k] = pb.fields(vr, vz)

        curve = continuation(problem, alphas, settings, save_alphas, on_save)
    # No timings in the dataset: identical inputs must give identical files (the job log has them).
    return curve_dataset(curve, cell, problem, save_alphas, (sr, sz, surf), (vr, vz, tris, vert), spec, settings, newton)


def curve_dataset(curve, cell, problem, save_alphas, surface, vertices, spec, settings, newton):
    """The xarray Dataset of one drop's curve (see solve_drop); lengths in l_c, stresses in G."""
    import xarray as xr

    sr, sz, surf = surface
    vr, vz, tris, vert = vertices
    h0 = curve.h0
    status = curve.array("status").astype(np.int8)
    stretch = curve.array("stretch")
    A = ("alpha",)
    one = "1"
    ds = xr.Dataset(
        {
            "stretch": (A, stretch, {"units": one, "long_name": "stretch lambda = h / h0", "definition": STRETCH_DEFINITION}),
            "tip_height": (A, stretch * h0, {"units": "l_c", "long_name": "deformed drop height h above the film at the cell edge"}),
            "tip_displacement": (A, curve.array("tip_displacement"), {"units": "l_c", "long_name": "axial displacement u_z of the tip"}),
            "edge_displacement": (A, curve.array("edge_displacement"), {"units": "l_c", "long_name": "axial displacement u_z of the film surface at the cell edge"}),
            "status": (A, status, {"units": one, "long_name": "solution status", "flag_values": np.array([0, 1, 2], np.int8), "flag_meanings": STATUS_FLAG_MEANINGS}),
            "past_limit_point": (A, (status == STATUS_PAST_LIMIT).astype(np.int8), {"units": one, "long_name": "1 where the point lies on the branch reached after a load maximum (snap-through)"}),
            "newton_iterations": (A, curve.array("newton_iterations").astype(np.int32), {"units": one, "long_name": "Newton iterations of the final solve at this alpha"}),
            "factorisations": (A, curve.array("factorisations").astype(np.int32), {"units": one, "long_name": "Jacobian factorisations of the final solve at this alpha"}),
            "residual": (A, curve.array("residual"), {"units": "G l_c^2", "long_name": "max-norm of the final residual over free dofs"}),
            "volume_change": (A, curve.array("volume_change"), {"units": one, "long_name": "relative volume change of the cell, integral of (det F - 1) r / integral of r"}),
            "surface_r": (("alpha_saved", "surface_point"), surf[0], {"units": "l_c", "long_name": "deformed radial coordinate of the free surface"}),
            "surface_z": (("alpha_saved", "surface_point"), surf[1], {"units": "l_c", "long_name": "deformed axial coordinate of the free surface (film surface at 0 in the reference)"}),
            "surface_two_w": (("alpha_saved", "surface_point"), surf[2], {"units": one, "long_name": "strain-energy density 2W/G on the free surface"}),
            "surface_r_ref": (("surface_point",), sr, {"units": "l_c", "long_name": "reference radial coordinate of the free-surface point"}),
            "surface_z_ref": (("surface_point",), sz, {"units": "l_c", "long_name": "reference axial coordinate of the free-surface point"}),
            "vertex_r_ref": (("vertex",), vr, {"units": "l_c", "long_name": "reference radial coordinate of the mesh vertex"}),
            "vertex_z_ref": (("vertex",), vz, {"units": "l_c", "long_name": "reference axial coordinate of the mesh vertex"}),
            "vertex_r": (("alpha_saved", "vertex"), vert[0], {"units": "l_c", "long_name": "deformed radial coordinate of the mesh vertex"}),
            "vertex_z": (("alpha_saved", "vertex"), vert[1], {"units": "l_c", "long_name": "deformed axial coordinate of the mesh vertex"}),
            "vertex_two_w": (("alpha_saved", "vertex"), vert[2], {"units": one, "long_name": "strain-energy density 2W/G at the mesh vertex"}),
            "triangles": (("triangle", "corner"), tris.astype(np.int32), {"units": one, "long_name": "mesh triangles as vertex indices (-1: padding)"}),
            "max_alpha_reached": ((), curve.max_alpha_reached, {"units": one, "long_name": "largest requested alpha solved"}),
            "limit_alpha": ((), curve.limit_alpha, {"units": one, "long_name": "alpha at the first load maximum passed (NaN: none)"}),
            "stability_lost": ((), np.int8(curve.stability_lost), {"units": one, "long_name": "1 if the continuation stopped where the equilibrium lost stability (tangent stiffness with an extra negative eigenvalue) beyond max_alpha_reached"}),
            "factorisations_total": ((), curve.factorisations, {"units": one, "long_name": "Jacobian factorisations over the whole continuation"}),
            "n_elements": ((), cell.mesh.ne, {"units": one, "long_name": "mesh triangles"}),
            "n_dofs": ((), problem.fes.ndof, {"units": one, "long_name": "degrees of freedom (displacement and pressure)"}),
        },
        coords={
            "alpha": ("alpha", curve.alphas, {"units": one, "long_name": "alpha = rho g_eff h0 / G (Eq. 1)"}),
            "alpha_saved": ("alpha_saved", np.asarray(save_alphas, float), {"units": one, "long_name": "alpha at which fields are saved"}),
            "surface_point": ("surface_point", np.arange(len(sr)), {"units": one, "long_name": "free-surface point, tip (0) to foot, then film to the cell edge"}),
            "vertex": ("vertex", np.arange(len(vr)), {"units": one, "long_name": "mesh vertex"}),
            "triangle": ("triangle", np.arange(len(tris)), {"units": one, "long_name": "mesh triangle"}),
            "corner": ("corner", np.arange(3), {"units": one, "long_name": "triangle corner"}),
        },
        attrs={
            "h0_over_lc": h0,
            "message": curve.message,
            "stretch_definition": STRETCH_DEFINITION,
            "length_unit": "capillary length l_c",
            "stress_unit": "shear modulus G",
            "film_height_lc": cell.film_height,
            "cell_radius_lc": cell.radius,
            "formulation": "axisymmetric incompressible neo-Hookean, Taylor-Hood P%d/P%d, Newton + UMFPACK" % (cell.spec.order, cell.spec.order - 1),
            "continuation_steps": curve.steps,
            "continuation_failed_steps": curve.failed_steps,
            "continuation_tip_steps": curve.tip_steps,
        },
    )
    return ds


def _pad(a, n, axis, fill):
    if a.shape[axis] == n:
        return a
    shape = list(a.shape)
    shape[axis] = n - a.shape[axis]
    return np.concatenate([a, np.full(shape, fill, dtype=a.dtype)], axis=axis)


def collect_curves(curves, shapes=None):
    """One dataset over h0_over_lc from per-drop curve datasets (mesh arrays padded with NaN / -1).

    `shapes` (the shapes dataset) adds beta from the shape for Eq. 3 comparisons.
    """
    import xarray as xr

    curves = sorted(curves, key=lambda c: c.attrs["h0_over_lc"])
    h0 = np.array([c.attrs["h0_over_lc"] for c in curves])
    for c in curves[1:]:
        if not (np.array_equal(c.alpha.values, curves[0].alpha.values) and np.array_equal(c.alpha_saved.values, curves[0].alpha_saved.values)):
            raise ValueError("all curves must share the alpha grid and the saved alphas")
    sizes = {d: max(c.sizes[d] for c in curves) for d in ("vertex", "triangle", "surface_point")}
    data = {}
    for name in curves[0].data_vars:
        v0 = curves[0][name]
        arrays = []
        for c in curves:
            a = c[name].values
            for d, n in sizes.items():
                if d in c[name].dims:
                    fill = -1 if np.issubdtype(a.dtype, np.integer) else np.nan
                    a = _pad(a, n, c[name].dims.index(d), fill)
            arrays.append(a)
        data[name] = (("h0_over_lc",) + v0.dims, np.stack(arrays), dict(v0.attrs))
    coords = {k: (v.dims, np.arange(sizes[k]) if k in sizes else v.values, dict(v.attrs)) for k, v in curves[0].coords.items()}
    coords["h0_over_lc"] = ("h0_over_lc", h0, {"units": "1", "long_name": "drop height h0 / l_c"})
    ds = xr.Dataset(data, coords=coords)
    ds["message"] = ("h0_over_lc", np.array([c.attrs["message"] for c in curves], dtype=object), {"units": "1", "long_name": "how the continuation ended"})
    ds["n_vertices"] = ("h0_over_lc", np.array([c.sizes["vertex"] for c in curves], np.int32), {"units": "1", "long_name": "mesh vertices of this drop (the rest is padding)"})
    ds["n_triangles"] = ("h0_over_lc", np.array([c.sizes["triangle"] for c in curves], np.int32), {"units": "1", "long_name": "mesh triangles of this drop (the rest is padding)"})
    if shapes is not None:
        beta = np.array([float(shapes.beta.sel(h0_over_lc=h, method="nearest")) for h in h0])
        ds["beta"] = ("h0_over_lc", beta, {"units": "1", "long_name": "beta = z_c / h0 from the shape (Eq. 2)", "definition": shapes.attrs.get("beta_definition", "")})
    keep = ("stretch_definition", "length_unit", "stress_unit", "film_height_lc", "cell_radius_lc", "formulation")
    ds.attrs.update({k: curves[0].attrs[k] for k in keep})
    ds.attrs["flag_meanings_status"] = STATUS_FLAG_MEANINGS
    return ds
