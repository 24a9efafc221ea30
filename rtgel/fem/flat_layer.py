"""The elastic Rayleigh–Taylor threshold of a flat layer: the FEM against a published formula.

Mora, Phou, Fromental & Pomeau (Phys. Rev. Lett., 2014; arXiv:1405.3198): an incompressible neo-Hookean
layer of thickness H, bonded to a rigid plate at z = 0, its free surface z = H facing the body force,
loses stability at

    rho g H / G = alpha*(kH) = 2kH (1 + 2 k^2 H^2 + cosh 2kH) / (sinh 2kH - 2kH),

minimum 6.2229 at kH = 2.1195. In the axisymmetric cell 0 <= r <= Rc (u_r = 0 on the axis and at
Rc) the modes are u_z ~ J0(k_n r), k_n = j_{1,n} / Rc, so the layer first goes unstable at the
minimum over n of alpha*(k_n H), through the n attaining it. X = k_1 H names the cell:
Rc = j_{1,1} H / X. See docs/physics.md#flat-layer-threshold and docs/physics.md#cell-modes.

The FEM side is the project's problem unchanged (rtgel.fem.neohooke.NeoHookeanCell on a
rtgel.fem.cell.Cell whose height h0 is H, so alpha = b h0 = rho g H / G is the formula's variable).
The base state is trivial (u = 0, p = 1 + b (z - H)); the threshold is bisected on the sign of
SaddlePointNewton.excess_negative_eigenvalues, the tangent's negative eigenvalues beyond the pressure
dofs (docs/physics.md#tangent-inertia). The formula plays no part in the search.

The inertia count is a dense LDL^T in LAPACK, whose own threads slow it down many times over on a
busy machine; the library sets no thread count (threadpoolctl is not a dependency), so run with
OPENBLAS_NUM_THREADS=1 there (measured in docs/physics.md#flat-layer-threshold).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np
from scipy.special import j0, jn_zeros

#: the fewest cell modes J0(k_n r) the formula and the mode projection consider
MIN_MODES = 12
#: the modes considered reach past this k_n H, beyond which alpha* only grows (its minimum is at 2.12)
KH_COVERED = 3.0
#: the bracket's upper end doubles from alpha = 1 up to this load before giving up
ALPHA_SEARCH_MAX = 1e3
#: the most dofs the dense inertia count is asked to handle (its copies of K take ~4 n^2 doubles)
MAX_DENSE_DOFS = 8000
#: k_1 H of the cells the command handles: below 0.01 the cell is over 380 H wide and needs thousands of
#: modes; above 500 alpha* ~ 2 kH passes ALPHA_SEARCH_MAX
KH_RANGE = (0.01, 500.0)
#: P2/P1 dofs per Rc H / maxh^2 of the layer's mesh: 10.8-15.8 measured from kH = 0.5 to 10 (maxh 0.05-0.4 H),
#: so the estimate below is a lower bound and refuses no mesh the count could handle
DOFS_PER_AREA = 10.0


def estimated_dofs(X: float, H: float, maxh: float) -> float:
    """A lower estimate of the layer mesh's dofs before meshing: DOFS_PER_AREA Rc H / maxh^2."""
    return DOFS_PER_AREA * cell_radius(X, H) * H / maxh / maxh  # maxh**2 would underflow to 0 first


# -- the formula (Mora et al. 2014) ------------------------------------------------------------------

def alpha_star(kH):
    """rho g H / G at which the mode of wavenumber k of a layer of thickness H goes unstable (PRL 2014)."""
    x = np.asarray(kH, float)
    # the formula with numerator and denominator times 2 exp(-2kH): cosh and sinh overflow past kH ~ 355
    t = np.exp(-2 * x)
    return 2 * x * (2 * t * (1 + 2 * x**2) + 1 + t**2) / (-np.expm1(-4 * x) - 4 * x * t)


def cell_radius(X: float, H: float = 1.0) -> float:
    """Rc such that the cell's fundamental mode J0(k_1 r) has k_1 H = X (k_1 = j_{1,1} / Rc)."""
    return float(jn_zeros(1, 1)[0] * H / X)


def mode_wavenumbers(X: float) -> np.ndarray:
    """k_n H, n = 1, 2, ..., of the cell with k_1 H = X: enough modes to pass KH_COVERED."""
    j11 = jn_zeros(1, 1)[0]
    # j_{1,n} > pi (n + 1/4), so this many modes reach k_n H > KH_COVERED
    count = max(MIN_MODES, math.ceil(KH_COVERED * j11 / (math.pi * X)) + 1)
    return jn_zeros(1, count) / j11 * X


def alpha_formula(X: float) -> tuple[float, int]:
    """(min over n of alpha*(k_n H), the n attaining it) for the cell with k_1 H = X."""
    values = alpha_star(mode_wavenumbers(X))
    n = int(np.argmin(values))
    return float(values[n]), n + 1


# -- the layer ------------------------------------------------------------------------------------

def default_maxh(X: float, H: float = 1.0, per_half_wave: float = 6.0, layers: float = 4.0) -> float:
    """Element size resolving the modes within 50% of the lowest alpha*: `per_half_wave` P2 elements
    per half wavelength pi / k of the fastest of them, and `layers` across H (their decay length 1/k
    is then resolved too)."""
    kn_H = mode_wavenumbers(X)
    values = alpha_star(kn_H)
    k_max = kn_H[values <= 1.5 * values.min()].max() / H
    return float(min(H / layers, math.pi / k_max / per_half_wave))


def layer_cell(Rc: float, H: float, maxh: float, order: int = 2):
    """The rectangle 0 <= r <= Rc, 0 <= z <= H as a rtgel.fem.cell.Cell with the unit cell's
    boundary names (base bonded, axis, outer with u_r = 0, surface traction-free) and h0 = H."""
    import ngsolve as ng
    from netgen.occ import OCCGeometry, Rectangle, X, Y

    from .cell import Cell, MeshSpec

    face = Rectangle(Rc, H).Face()
    face.edges.Min(Y).name = "base"
    face.edges.Max(Y).name = "surface"
    face.edges.Min(X).name = "axis"
    face.edges.Max(X).name = "outer"
    mesh = ng.Mesh(OCCGeometry(face, dim=2).GenerateMesh(maxh=maxh))
    mesh.Curve(order)
    spec = MeshSpec(maxh_rel=maxh / H, maxh_max=maxh, maxh_min=maxh, order=order)
    return Cell(mesh=mesh, h0=float(H), film_height=0.0, radius=float(Rc), r_foot=float(Rc), spec=spec,
                profile_r=np.array([0.0, Rc]), profile_z=np.array([H, H]))


def flat_layer_problem(X: float, H: float = 1.0, maxh: float | None = None, order: int = 2):
    """(problem, mesh description): the project's NeoHookeanCell on the layer cell with k_1 H = X."""
    from .neohooke import NeoHookeanCell

    Rc = cell_radius(X, H)
    maxh = default_maxh(X, H) if maxh is None else float(maxh)
    cell = layer_cell(Rc, H, maxh, order)
    problem = NeoHookeanCell(cell)
    mesh = cell.mesh
    info = {"maxh": maxh, "elements": int(mesh.ne), "vertices": int(mesh.nv), "order": order,
            "dofs": int(problem.fes.ndof), "pressure_dofs": int(problem.fes.components[1].ndof),
            "H": float(H), "Rc": Rc}
    return problem, info


def base_state(problem, alpha: float) -> dict:
    """Newton at load alpha; returns its iterations and the state's L2 distance from the trivial
    base state u = 0, p = 1 + b (z - H) (b = alpha / H), which it reproduces to round-off."""
    import ngsolve as ng

    problem.set_alpha(alpha)
    ok, iterations, residual = problem.newton()
    if not ok:
        raise RuntimeError(f"Newton failed on the flat layer at alpha = {alpha} (residual {residual:.3g})")
    mesh, H = problem.cell.mesh, problem.h0
    b = problem.body_force(alpha)
    u_L2 = math.sqrt(ng.Integrate(ng.InnerProduct(problem.u, problem.u), mesh))
    p_L2 = math.sqrt(ng.Integrate((problem.p - 1 - b * (ng.y - H)) ** 2, mesh))
    return {"iterations": int(iterations), "u_L2": u_L2, "p_error_L2": p_L2}


# -- the mode -------------------------------------------------------------------------------------

def critical_vector(problem, iterations: int = 4, seed: int = 0) -> np.ndarray:
    """The tangent's eigenvector of smallest |eigenvalue| at the current state, by inverse iteration
    with the problem's own factorisation: near the threshold that eigenvalue is the one crossing
    zero, so its vector is the unstable mode (the others shrink by rtol-sized factors per step)."""
    problem.factorise()
    x = problem.gf.vec.CreateVector()
    y = problem.gf.vec.CreateVector()
    x.FV().NumPy()[:] = np.random.default_rng(seed).standard_normal(len(x))
    for _ in range(iterations):
        problem.solve(x, y)
        values = y.FV().NumPy()
        x.FV().NumPy()[:] = values / np.linalg.norm(values)
    return x.FV().NumPy().copy()


def mode_coefficients(problem, vector: np.ndarray, X: float, samples: int = 801) -> np.ndarray:
    """Coefficients of a state vector's u_z(r, H) on the J0(k_n r), n = 1, 2, ..., of the cell with
    k_1 H = X (mode_wavenumbers), normalised so that
    their squares are the fractions of the surface displacement's r-weighted L2 norm they carry."""
    import ngsolve as ng
    from scipy.integrate import trapezoid

    gf = ng.GridFunction(problem.fes)
    gf.vec.FV().NumPy()[:] = vector
    u = gf.components[0]
    mesh, H, Rc = problem.cell.mesh, problem.h0, problem.cell.radius
    # points strictly inside the rectangle: the point search needs an element around them
    r = np.linspace(1e-9, Rc - 1e-9, samples)
    uz = np.array([u(mesh(x, H - 1e-9))[1] for x in r])
    total = trapezoid(uz**2 * r, r)
    kn = mode_wavenumbers(X) / H
    return np.array([trapezoid(uz * j0(k * r) * r, r) / math.sqrt(trapezoid(j0(k * r) ** 2 * r, r) * total)
                     for k in kn])


# -- the threshold --------------------------------------------------------------------------------

@dataclass
class Threshold:
    """The FEM's first loss of stability of a flat-layer cell beside the formula's."""

    kH: float
    alpha_critical: float
    bracket: tuple[float, float]
    mode: int
    mode_purity: float
    alpha_formula: float
    mode_formula: int
    mesh: dict
    #: (alpha, excess negative eigenvalues) of every inertia count of the search, in order
    counts: list = field(default_factory=list)
    max_newton_iterations: int = 0
    max_base_u_L2: float = 0.0
    max_base_p_error_L2: float = 0.0

    @property
    def relative_error(self) -> float:
        return self.alpha_critical / self.alpha_formula - 1

    def as_dict(self) -> dict:
        return {**asdict(self), "bracket": list(self.bracket), "relative_error": self.relative_error}


def unexplained_counts(X: float, counts, margin: float = 0.01) -> list:
    """The (alpha, excess, predicted) of `counts` where the FEM's count differs from the number of
    cell modes the formula calls unstable there (alpha*(k_n H) < alpha), leaving out alphas within
    `margin` (relative) of some alpha*(k_n H), where the discretisation error may flip one mode.
    Empty: no spurious negative eigenvalue anywhere along the search."""
    values = alpha_star(mode_wavenumbers(X))
    return [(a, excess, int(np.sum(values < a))) for a, excess in counts
            if not np.any(np.abs(a / values - 1) < margin) and excess != int(np.sum(values < a))]


def fem_threshold(X: float, H: float = 1.0, maxh: float | None = None, order: int = 2,
                  rtol: float = 1e-5) -> Threshold:
    """The first loss of stability of the flat layer with k_1 H = X, by bisection on alpha.

    At each alpha the project's Newton converges to the base state and excess_negative_eigenvalues
    says stable (0) or not (> 0). The bracket's upper end doubles from alpha = 1 (alpha = 0 must
    count 0) until unstable; bisection stops once its width is below rtol times its upper end. The
    mode is the n of the J0(k_n r) carrying most of the critical vector's surface u_z at that end.
    ValueError if the mesh has more than MAX_DENSE_DOFS dofs.
    """
    if not KH_RANGE[0] <= X <= KH_RANGE[1]:
        raise ValueError(f"kH = {X:g} is outside [{KH_RANGE[0]:g}, {KH_RANGE[1]:g}]: the cell would be {cell_radius(X, H):.3g} H wide"
                         if X < KH_RANGE[0] else f"kH = {X:g} is outside [{KH_RANGE[0]:g}, {KH_RANGE[1]:g}]: its threshold "
                         f"alpha* ~ 2 kH passes the search's {ALPHA_SEARCH_MAX:g}")
    h = default_maxh(X, H) if maxh is None else float(maxh)
    if (estimate := estimated_dofs(X, H, h)) > MAX_DENSE_DOFS:
        raise ValueError(f"maxh = {h:.3g} H would mesh the cell (Rc = {cell_radius(X, H):.3g} H) with about {estimate:.3g} dofs, "
                         f"beyond the dense inertia count's {MAX_DENSE_DOFS}: pass a larger maxh")
    problem, mesh = flat_layer_problem(X, H, maxh, order)
    if mesh["dofs"] > MAX_DENSE_DOFS:
        raise ValueError(f"{mesh['dofs']} dofs (maxh = {mesh['maxh']:.3g} H) exceed the dense inertia count's "
                         f"{MAX_DENSE_DOFS}: pass a larger maxh")
    counts, states = [], []

    def excess(alpha):
        states.append(base_state(problem, alpha))
        counts.append((alpha, problem.excess_negative_eigenvalues()))
        return counts[-1][1]

    if excess(0.0) != 0:
        raise RuntimeError("the unloaded layer counts excess negative eigenvalues: spurious modes")
    lo, hi = 0.0, 1.0
    while excess(hi) == 0:
        if hi >= ALPHA_SEARCH_MAX:
            raise RuntimeError(f"the layer stays stable up to alpha = {hi:g} (kH = {X} too large)")
        lo, hi = hi, 2 * hi
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if excess(mid) == 0 else (lo, mid)
    base_state(problem, hi)
    coeffs = np.abs(mode_coefficients(problem, critical_vector(problem), X))
    a_formula, n_formula = alpha_formula(X)
    return Threshold(
        kH=float(X), alpha_critical=0.5 * (lo + hi), bracket=(lo, hi), mode=int(np.argmax(coeffs)) + 1,
        mode_purity=float(coeffs.max() ** 2), alpha_formula=a_formula, mode_formula=n_formula, mesh=mesh,
        counts=counts, max_newton_iterations=max(s["iterations"] for s in states),
        max_base_u_L2=max(s["u_L2"] for s in states), max_base_p_error_L2=max(s["p_error_L2"] for s in states),
    )
