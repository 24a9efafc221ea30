"""Adaptive refinement inside the load continuation (docs/physics.md#adaptive-refinement).

With a locally incompressible element (p2bubble_p1disc) every element's mean det F is 1, and the
pointwise det F departs from 1 only where the displacement is under-resolved inside an element.
So the validity check's own sample of det F is the indicator: per element the largest |log det F|
over the sample points (rtgel.fem.neohooke.NeoHookeanCell.sampled_J).

Between two continuation steps the continuation asks `Refiner.refine` whether to refine. Once the
indicator passes log(j_threshold), set well inside the validity band [1/j_factor, j_factor], the
elements past log(mark_threshold) and their neighbours (sharing a vertex) are bisected in the
reference configuration (NGSolve's mesh.Refine: total Lagrangian, new boundary vertices projected
onto the OCC geometry, then curved again). The state moves to the refined mesh exactly (Snapshot:
continuous fields by interpolation from a copy of the mesh taken before the refinement, L2
pressures by NGSolve's prolongation; its prolongation of a P2 field drops the high-order part,
hence the copy).

The refined mesh's equilibrium at the same load is then found by Newton from the transferred state
(resolve "transfer", config.yaml's choice) where the problem carries the axis penalty
(rtgel.fem.neohooke.AxisPenalty, on in config.yaml): without it that Newton converges to another
discrete equilibrium whose elements on the axis carry a det F far from 1 that the r-weighted energy
and constraint hardly see, worse with every refinement (docs/physics.md#adaptive-refinement). So
the library's default is resolve "retrace", which follows the path again from alpha = 0 on the
refined mesh, right with or without the penalty and several times dearer.

Settings (config.yaml fem.adapt): on or off, the two thresholds, the largest number of
refinements and of dofs, how to re-solve. Each refinement is logged and kept (Refinement).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, fields, replace

import numpy as np

log = logging.getLogger("rtgel.fem.continuation")

#: the retraced path (resolve "retrace") steps this many times longer than the curve's own path
RETRACE_STEPS = 2.0


@dataclass(frozen=True)
class AdaptSettings:
    """Refinement where det F departs from 1 (config.yaml fem.adapt).

    enabled: refine at all; j_threshold: refine the elements whose sampled det F leaves
    [1/j_threshold, j_threshold] (inside the validity band [1/j_factor, j_factor]);
    max_refinements: refinements per curve at most; max_dofs: no refinement once the mesh has
    this many degrees of freedom.
    """

    enabled: bool = True
    j_threshold: float = 1.25
    #: once refining, every element whose sampled det F leaves [1/mark_threshold, mark_threshold] is
    #: marked (with its neighbours), so one refinement covers where the strain is about to depart too
    mark_threshold: float = 1.1
    max_refinements: int = 12
    max_dofs: int = 12000
    #: how the refined mesh gets its equilibrium: "retrace" (the path from alpha = 0 again) or
    #: "transfer" (Newton at the same load from the exactly transferred state: with the axis penalty only)
    resolve: str = "retrace"

    def __post_init__(self):
        if not 1 < self.mark_threshold <= self.j_threshold:
            raise ValueError(f"fem.adapt: 1 < mark_threshold <= j_threshold is needed (got {self.mark_threshold}, "
                             f"{self.j_threshold})")
        if self.resolve not in ("retrace", "transfer"):
            raise ValueError(f"fem.adapt.resolve must be retrace or transfer (got {self.resolve!r})")
        if self.max_refinements < 0 or self.max_dofs < 0:
            raise ValueError("fem.adapt.max_refinements and fem.adapt.max_dofs must not be negative")


def adapt_from_config(fem_cfg) -> AdaptSettings:
    """AdaptSettings from config.yaml's `fem` section (`fem.adapt`; absent: the defaults)."""
    given = dict(fem_cfg.get("adapt") or {})
    unknown = set(given) - {f.name for f in fields(AdaptSettings)}
    if unknown:
        raise ValueError(f"fem.adapt: unknown settings {sorted(unknown)}")
    return AdaptSettings(**given)


@dataclass(frozen=True)
class Refinement:
    """One refinement: the load, the elements marked and why, the mesh before and after."""

    alpha: float
    marked: int
    elements_before: int
    elements_after: int
    dofs_before: int
    dofs_after: int
    #: the sampled det F range that asked for it, and where its worst |log det F| sat (reference, l_c)
    J_min: float
    J_max: float
    r: float
    z: float
    newton_iterations: int
    resolved_by: str


def mark(indicator, triangles, threshold: float) -> np.ndarray:
    """Elements to refine: those whose indicator exceeds log(threshold), and their neighbours
    (every element sharing a vertex with one of them), as a boolean array."""
    hot = np.asarray(indicator) > math.log(threshold)
    near = np.zeros(int(triangles.max()) + 1, bool)
    near[np.unique(triangles[hot])] = True
    return near[triangles].any(axis=1)


def copy_mesh(mesh, order: int):
    """An independent copy of an NGSolve mesh (its netgen mesh with the geometry), curved to `order`."""
    import ngsolve as ng

    copy = ng.Mesh(mesh.ngmesh.Copy())
    copy.Curve(order)
    return copy


class Snapshot:
    """The state of a problem on a copy of its mesh taken before refinement, to transfer after it.

    Every component is interpolated onto the copy (the same geometry, so exactly; the copy numbers
    its dofs its own way, so not by copying vectors). After the refinement, continuous components
    (H1: the displacement, a Taylor-Hood pressure) are interpolated from the copy onto the refined
    mesh. Discontinuous ones (L2: the element pressures) are taken from `carriers`: L2 fields that
    live on the mesh itself since its first refinement and follow every refinement by NGSolve's
    prolongation, which is exact for L2 (a carrier made on an already refined mesh is not).
    """

    def __init__(self, problem, carriers):
        import ngsolve as ng

        from .neohooke import mixed_space

        order = problem.cell.spec.order
        self.mesh = copy_mesh(problem.cell.mesh, order)
        self.load = problem.load.Get()
        self.kept = ng.GridFunction(mixed_space(self.mesh, order, problem.element, condense=False)[0])
        for copied, part in zip(self.kept.components, problem.gf.components):
            copied.Set(part)
        self.carriers = carriers
        for carrier, part in zip(carriers, problem.gf.components):
            if carrier is not None:
                carrier.vec.data = part.vec

    def transfer(self, problem) -> None:
        """Write the state into `problem`, rebuilt on the refined mesh, at the same load."""
        for part, copied, carrier in zip(problem.gf.components, self.kept.components, self.carriers):
            if carrier is None:
                part.Set(copied)
            else:
                part.vec.data = carrier.vec
        problem.load.Set(self.load)

    def restore(self, problem) -> None:
        """Put `problem` back on the copy of the mesh before the refinement, in its state there."""
        problem.cell.mesh = self.mesh
        problem.remesh(problem.cell)
        problem.gf.vec.data = self.kept.vec  # the same space on the same mesh: the same numbering
        problem.load.Set(self.load)


def pressure_carriers(problem):
    """Per component of the problem's space: an autoupdating L2 field on its mesh for the L2 ones
    (rtgel.fem.adapt.Snapshot), None for the others."""
    import ngsolve as ng

    mesh = problem.cell.mesh
    return [ng.GridFunction(ng.L2(mesh, order=space.globalorder, autoupdate=True), autoupdate=True)
            if isinstance(space, ng.L2) else None for space in problem.fes.components]


def refine_mesh(mesh, marked, order: int) -> None:
    """Bisect the marked elements of `mesh` in place (conforming closure by NGSolve), the new
    boundary vertices on the geometry, then curve the mesh again to `order`."""
    import ngsolve as ng

    for el in mesh.Elements(ng.VOL):
        mesh.SetRefinementFlag(el, bool(marked[el.nr]))
    mesh.Refine()
    mesh.Curve(order)


class Refiner:
    """Refines a NeoHookeanCell's mesh between continuation steps where det F departs from 1.

    `events` lists the refinements done (Refinement); `initial_mesh` is a copy of the mesh before
    the first one (for `refined_elements`).
    """

    def __init__(self, settings: AdaptSettings | None = None):
        self.settings = settings or AdaptSettings()
        self.events: list[Refinement] = []
        self.initial_mesh = None
        self.carriers = None
        self.stopped = False  # budget spent, or a re-solve failed: no more refinement on this curve

    @property
    def count(self) -> int:
        return len(self.events)

    def within_budget(self, problem) -> bool:
        s = self.settings
        if self.count < s.max_refinements and problem.fes.ndof < s.max_dofs:
            return True
        log.info("refinement budget spent at alpha %g: %d refinements, %d dofs (fem.adapt.max_refinements %d, "
                 "max_dofs %d)", problem.alpha, self.count, problem.fes.ndof, s.max_refinements, s.max_dofs)
        self.stopped = True
        return False

    def refine(self, problem, tracker=None):
        """Refine while the indicator asks and the budget allows, re-solving at the same load each
        time. Returns (Newton iterations, residual) of the last re-solve, or None if the mesh was
        left as it is. A re-solve that fails goes back to the mesh and state before it, and ends
        the refinement of this curve."""
        done = None
        while self.settings.enabled and not self.stopped:
            J = problem.sampled_J()
            indicator = np.abs(np.log(np.where(J > 0, J, 1e-300))).max(axis=1)
            if indicator.max() <= math.log(self.settings.j_threshold) or not self.within_budget(problem):
                break
            result = self._refine_once(problem, indicator, (float(J.min()), float(J.max())),
                                       tracker.settings if tracker is not None else None)
            self.stopped = result is None
            done = result or done
        if done is not None and tracker is not None:
            tracker.remeshed()
        return done

    def _refine_once(self, problem, indicator, j_range, continuation_settings):
        """One refinement, its transfer and re-solve, logged and recorded; None if the re-solve failed."""
        s, mesh, order = self.settings, problem.cell.mesh, problem.cell.spec.order
        r, z, tris = problem.mesh_arrays()
        marked = mark(indicator, tris, s.mark_threshold)
        worst = tris[int(np.argmax(indicator))]
        before = (mesh.ne, problem.fes.ndof)
        if self.initial_mesh is None:
            self.initial_mesh = copy_mesh(mesh, order)
            self.carriers = pressure_carriers(problem)
        snapshot = Snapshot(problem, self.carriers)
        refine_mesh(mesh, marked, order)
        problem.remesh(problem.cell)
        ok, its, res, how = self._resolve(problem, snapshot, continuation_settings)
        if not ok:
            log.info("refinement at alpha %g abandoned: no equilibrium found on the refined mesh; back to the "
                     "mesh before it, no further refinement", snapshot.load * problem.h0)
            snapshot.restore(problem)
            return None
        event = Refinement(problem.alpha, int(marked.sum()), before[0], mesh.ne, before[1], problem.fes.ndof,
                           j_range[0], j_range[1], float(r[worst].mean()), float(z[worst].mean()), its, how)
        self.events.append(event)
        log.info("refinement %d at alpha %g: det F in [%.4g, %.4g] leaves [1/%g, %g] (worst at r %.4g, z %.4g l_c); "
                 "%d of %d elements marked with their neighbours; %d -> %d elements, %d -> %d dofs; re-solved by %s",
                 self.count, event.alpha, event.J_min, event.J_max, s.j_threshold, s.j_threshold, event.r, event.z,
                 event.marked, event.elements_before, event.elements_before, event.elements_after, event.dofs_before,
                 event.dofs_after, how)
        return its, res

    def _resolve(self, problem, snapshot, continuation_settings):
        """The equilibrium on the refined mesh at the load of `snapshot`: (converged, Newton iterations,
        residual, how). "retrace": the path again from alpha = 0 on the refined mesh, untracked (the
        transferred state re-equilibrated at the same load can be another equilibrium, see the
        module docstring); then, or with "transfer", Newton from the exactly transferred state."""
        from .continuation import STATUS_NOT_REACHED, ContinuationSettings, continuation

        alpha = snapshot.load * problem.h0
        if self.settings.resolve == "retrace":
            given = continuation_settings or ContinuationSettings()
            # untracked, and in longer steps: only the end of this path is kept
            quiet = replace(given, track_validity=False, stop_at_invalid=False,
                            initial_step=RETRACE_STEPS * given.initial_step, max_step=RETRACE_STEPS * given.max_step)
            log.disabled = True  # its progress line is not a point of the curve
            try:
                point = continuation(problem, np.array([alpha]), quiet).points[0]
            finally:
                log.disabled = False
            if point.status != STATUS_NOT_REACHED and abs(problem.alpha - alpha) < 1e-12:
                return True, point.newton_iterations, point.residual, "the path from alpha = 0"
        snapshot.transfer(problem)
        ok, its, res = problem.newton()
        return ok, its, res, "Newton from the transferred state"

    def refined_elements(self, problem) -> np.ndarray:
        """Per triangle of the initial mesh, the elements of the final mesh inside it (1: never
        refined), told by where each final element's centroid lies in the initial mesh."""
        r, z, tris = problem.mesh_arrays()
        if self.initial_mesh is None:
            return np.ones(len(tris), np.int32)
        centroids = np.stack([r[tris].mean(axis=1), z[tris].mean(axis=1)], axis=1)
        parents = np.array([self.initial_mesh(float(a), float(b)).nr for a, b in centroids])
        return np.bincount(parents[parents >= 0], minlength=self.initial_mesh.ne).astype(np.int32)
