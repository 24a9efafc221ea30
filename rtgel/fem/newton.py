"""Newton on a discrete saddle-point problem: chord reuse, the bordered solve, the inertia check.

Solver mechanics only, apart from any energy (the neo-Hookean problem of rtgel.fem.neohooke builds
on it): the problem supplies a nonlinear form, its state (a GridFunction of displacement and
pressure), the load parameter and the load vector, plus the displacement functional that the
bordered (displacement-controlled) solve prescribes.

* Newton with a direct solver that pivots through the zero pressure block (`DirectSolver`:
  SuperLU or UMFPACK); a factorisation is reused (chord steps) while the residual contracts fast
  enough. With static condensation the factorisation is of the Schur complement on the coupling
  dofs and every solve recovers the element-local dofs (NGSolve's harmonic extension and inner
  solve).
* The bordered solve: a displacement is prescribed and the load is the extra unknown, solved with two
  back-substitutions of one factorisation (this is how the continuation passes load maxima).
* The tangent inertia: the number of negative eigenvalues beyond the pressure dofs, which flags a
  loss of stability.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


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
    #: the sparse direct solver of the Jacobian (DirectSolver): "superlu" or "umfpack"
    direct_solver: str = "superlu"

    def __post_init__(self):
        if self.direct_solver not in DIRECT_SOLVERS:
            raise ValueError(f"direct_solver must be one of {', '.join(DIRECT_SOLVERS)}, not {self.direct_solver!r}")


#: the direct solvers DirectSolver knows, by the name a dataset's `formulation` gives them
DIRECT_SOLVERS = {"superlu": "SuperLU", "umfpack": "UMFPACK"}


def free_mask(bits) -> np.ndarray:
    """An NGSolve BitArray (free dofs) as a numpy boolean mask."""
    return np.array([bits[i] for i in range(len(bits))], dtype=bool)


def csr_matrix(mat):
    """An NGSolve sparse matrix as a scipy CSR matrix (a copy of its values)."""
    import scipy.sparse as sp

    val, col, ind = mat.CSR()
    return sp.csr_matrix((np.asarray(val), np.asarray(col), np.asarray(ind)), shape=(mat.height, mat.width))


class DirectSolver:
    """A factorisation of an NGSolve sparse matrix on its free dofs: `solve(rhs, out)` sets
    out = K^-1 rhs on them and 0 elsewhere; `update()` refactorises after the matrix changed.

    "superlu": scipy's SuperLU of the free block (COLAMD ordering, partial pivoting, which passes
    the zero pressure block). "umfpack": NGSolve's UMFPACK. Both factorise the same matrix to
    round-off; on the condensed order-3 cell (6.8k coupling dofs) SuperLU factorises in 0.7 and
    back-substitutes in 0.17 of UMFPACK's time (docs/physics.md#newton), and the chord iterations
    are mostly back-substitutions.
    """

    def __init__(self, mat, freedofs, kind: str = "superlu"):
        self.mat = mat
        self.kind = kind
        if kind == "umfpack":
            self._inv = mat.Inverse(freedofs, inverse="umfpack")
        else:
            self._free = np.flatnonzero(free_mask(freedofs))
            self.update()

    def update(self) -> None:
        if self.kind == "umfpack":
            self._inv.Update()
            return
        from scipy.sparse.linalg import splu

        free = self._free
        self._lu = splu(csr_matrix(self.mat)[free][:, free].tocsc(), permc_spec="COLAMD")

    def solve(self, rhs, out) -> None:
        if self.kind == "umfpack":
            out.data = self._inv * rhs
            return
        x = self._lu.solve(rhs.FV().NumPy()[self._free])
        y = out.FV().NumPy()
        y[:] = 0.0
        y[self._free] = x


class SaddlePointNewton:
    """Newton iterations on `form` at the state `gf` (components: displacement, pressure).

    `load` is the ngsolve Parameter scaling the body force and `force` the assembled load vector
    d(residual)/d(load). A subclass sets `tip_vector`, the functional e with e . vec = the
    displacement the bordered solve prescribes.
    """

    tip_vector: object

    def __init__(self, form, gf, load, force, settings: NewtonSettings | None = None, condense: bool = False):
        self.form = form
        self.gf = gf
        self.load = load
        self.force = force
        self.newton_settings = settings or NewtonSettings()
        self.condense = condense
        fes = gf.space
        # what the factorisation sees (the coupling dofs when condensed) ...
        self.freedofs = fes.FreeDofs(coupling=condense)
        # ... and where the residual carries equations (every free dof)
        free = fes.FreeDofs()
        self._free_mask = free_mask(free)
        self._rhs = gf.vec.CreateVector()
        self.res = gf.vec.CreateVector()
        self.du = gf.vec.CreateVector()
        self.work = gf.vec.CreateVector()
        self._inv = None
        self._stale = False  # the factorisation belongs to an abandoned state: refresh it first
        self.assemblies = 0
        self.factorisations = 0
        self.residual_evaluations = 0
        self.last_factorisations = 0

    # -- linear algebra --------------------------------------------------------------------------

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
        """Assemble the Jacobian at the current state and factorise it (DirectSolver)."""
        self.form.AssembleLinearization(self.gf.vec)
        self.assemblies += 1
        if self._inv is None:
            self._inv = DirectSolver(self.form.mat, self.freedofs, self.newton_settings.direct_solver)
        else:
            self._inv.update()
        self.factorisations += 1

    def solve(self, rhs, out) -> None:
        """out = K^{-1} rhs with the last factorisation (free dofs; zero on Dirichlet dofs).

        Condensed: eliminate the local dofs from rhs, solve the Schur complement, extend the
        coupling part into the elements and add the local solve (as ngsolve.solvers.Newton does).
        """
        if not self.condense:
            self._inv.solve(rhs, out)
            return
        f = self._rhs
        f.data = rhs
        f.data += self.form.harmonic_extension_trans * f
        self._inv.solve(f, out)
        out.data += self.form.harmonic_extension * out
        out.data += self.form.inner_solve * f

    def tangent(self, out) -> None:
        """d(state)/d(load) from the last factorisation (K du = f), for the predictor."""
        if self._inv is None or self._stale:
            self.factorise()
            self._stale = False
        self.solve(self.force.vec, out)

    # -- Newton ----------------------------------------------------------------------------------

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
        max_total = s.max_iterations + s.max_chord_iterations
        stalls = 0
        for it in range(max_total + 1):
            if res < tol and self._on_target(tip_target):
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
            self._correction(tip_target)
            self.gf.vec.data -= self.du
            new = self.residual()
            stalls = stalls + 1 if not new < res else 0
            if stalls >= s.max_stalls:
                return False, it + 1, new
            refactor = not (new < s.reuse_contraction * res)
            res = new
        return False, it, res

    def _on_target(self, tip_target) -> bool:
        return tip_target is None or abs(self.tip_vector.InnerProduct(self.gf.vec) - tip_target) < 1e-12

    def _correction(self, tip_target) -> None:
        """The Newton correction du (u <- u - du); bordered, with the load update, under tip control."""
        self.solve(self.res, self.du)
        if tip_target is None:
            return
        e = self.tip_vector
        # K w = f: the displacement per unit load; pick d(load) so the tip lands on target.
        self.solve(self.force.vec, self.work)
        current = e.InnerProduct(self.gf.vec) - e.InnerProduct(self.du)
        dload = (tip_target - current) / e.InnerProduct(self.work)
        self.du.data -= dload * self.work
        self.load.Set(self.load.Get() + dload)

    # -- state -----------------------------------------------------------------------------------

    def state(self):
        return self.gf.vec.FV().NumPy().copy(), self.load.Get()

    def restore(self, state, stale: bool = True) -> None:
        """Go back to a saved state; unless told otherwise the factorisation is refreshed next."""
        self._stale = self._stale or stale
        vec, load = state
        self.gf.vec.FV().NumPy()[:] = vec
        self.load.Set(load)

    # -- stability -------------------------------------------------------------------------------

    def excess_negative_eigenvalues(self) -> int:
        """Negative eigenvalues of the tangent (Jacobian) K at the state, minus the free pressure dofs.

        On a stable equilibrium the saddle-point tangent has exactly one negative eigenvalue per
        free pressure dof (the Hessian constrained to det F = 1 is positive definite: Sylvester's
        law of inertia for the bordered matrix), so this is 0; it is positive once the
        equilibrium has lost stability (a bifurcation or a load maximum passed). The inertia comes
        from a dense symmetric LDL^T (Bunch-Kaufman, scipy.linalg.ldl): a diagnostic for a
        failed continuation, seconds on the default meshes, not for every step.

        Refused (ValueError) for a condensed form: its matrix is then the Schur complement on the
        coupling dofs, whose inertia is not the tangent's.
        """
        from scipy.linalg import ldl

        if self.condense:
            raise ValueError(
                "excess_negative_eigenvalues needs the uncondensed tangent: build the problem with condense=False "
                "or count with constrained_negative_eigenvalues"
            )

        self.form.AssembleLinearization(self.gf.vec)
        self._stale = True  # the matrix changed under the factorisation: refresh it next time
        fes = self.gf.space
        K = csr_matrix(self.form.mat)
        free = self._free_mask
        Kf = K[free][:, free].toarray()
        _, d, _ = ldl(0.5 * (Kf + Kf.T), lower=True)
        negative = int(np.sum(np.linalg.eigvalsh(d) < 0)) if d.shape[0] < 2 else _block_negatives(d)
        return negative - int(np.sum(free[-fes.components[1].ndof:]))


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
