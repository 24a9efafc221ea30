"""Load continuation of the neo-Hookean cell: lambda(alpha) from the stress-free drop (paper Figs. 2-3).

Solver mechanics apart from the physics (rtgel.fem.neohooke): adaptive steps in alpha with a predictor,
landing on every requested alpha; a controlled displacement (rtgel.fem.newton's bordered solve) where the
curve rises steeply or passes a load maximum. Every solved requested alpha is judged and logged by
rtgel.fem.validity; the path stops at the first invalid point or loss of stability, and its verdict says
why. Between steps rtgel.fem.adapt may refine the mesh. One module near 500 lines: the settings, the
curve and the stepping class that fills it are one idea, each only meaningful with the others.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .validity import Tracker

#: Status codes of the curve points, written into the datasets (``flag_meanings`` spells them out).
STATUS_CONVERGED = 0
STATUS_NOT_REACHED = 1  # the continuation stopped below this alpha
STATUS_PAST_LIMIT = 2  # converged, on a branch past a load maximum (alpha decreasing along it)
STATUS_FLAG_MEANINGS = "converged not_reached past_limit_point"

#: How the messages of the two stops the verdict tells apart begin (rtgel.fem.validity).
STOPPED_AT_LOAD_MAXIMUM = "stopped: load maximum"
STOPPED_TIP_CONTROL_FAILED = "stopped: tip-controlled continuation failed"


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
    #: validity and stability tracking (rtgel.fem.validity, docs/physics.md#range-of-validity); off,
    #: and always for problems without its observables (the 3D wedge of rtgel.fem3d), every
    #: converged point is valid and the verdict knows only limit_point, reached and solver_failure
    track_validity: bool = True
    #: a point is valid where every sampled det F lies in [1 / j_factor, j_factor]
    j_factor: float = 2.0
    #: stop at the first point that is not valid (beyond it the mesh no longer resolves the strain,
    #: and neither the figures nor the fits use the points); false: go on and flag them
    stop_at_invalid: bool = True
    #: mean stress (in G) above which the neo-Hookean solid cavitates (5/2, Ball 1982)
    cavitation_stress: float = 2.5
    #: the tangent's inertia is checked at every stability_every-th requested alpha and at the end
    stability_every: int = 4
    #: rho of the Finsler matrix A + rho B^T D^-1 B (in G), see NeoHookeanCell._constrained_tangent
    stability_penalty: float = 1e4
    #: alpha_unstable is bisected to this width
    bisect_tolerance: float = 0.01
    #: a path the solver cannot continue ends at a loss of stability where the lowest eigenvalue on
    #: the constraint has fallen below this fraction of its stress-free value (rtgel.fem.validity)
    critical_ratio: float = 0.05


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
    # validity (rtgel.fem.validity): pointwise and element-mean det F, the largest mean stress and where
    J_min: float = float("nan")
    J_max: float = float("nan")
    J_mean_min: float = float("nan")
    J_mean_max: float = float("nan")
    sigma_m_max: float = float("nan")
    sigma_m_r: float = float("nan")
    sigma_m_z: float = float("nan")
    #: negative eigenvalues of the tangent on the constraint (-1: not checked at this point)
    negative_eigenvalues: int = -1
    valid: bool = False
    #: the mesh it was solved on (rtgel.fem.adapt): its dofs and the refinements before it (-1: not solved)
    dofs: int = -1
    refinements: int = -1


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
    # the verdict (rtgel.fem.validity.Tracker.finish)
    alpha_cavitation: float = float("nan")
    cavitation_r: float = float("nan")
    cavitation_z: float = float("nan")
    alpha_unstable: float = float("nan")
    #: how alpha_unstable was found: "bisection" (between checked points) or an extrapolation ("": never)
    alpha_unstable_method: str = ""
    #: the mode where the stability is lost, array (vertex, (r, z)) (None: never)
    unstable_mode: np.ndarray | None = None
    #: at a stop the solver could not continue: lowest eigenvalue on the constraint / its stress-free value
    critical_ratio: float = float("nan")
    alpha_valid_max: float = float("nan")
    stop_reason: str = ""
    alpha_stop: float = float("nan")
    steps: int = 0
    failed_steps: int = 0
    tip_steps: int = 0
    assemblies: int = 0
    factorisations: int = 0
    residual_evaluations: int = 0
    wall_time_s: float = 0.0
    #: CPU time of the validity and stability tracking within it
    tracking_cpu_s: float = 0.0
    message: str = ""

    def array(self, name):
        return np.array([getattr(p, name) for p in self.points])


class _Path:
    """Bookkeeping of one continuation: records requested points, tracks the load maximum."""

    def __init__(self, problem, alphas, save_alphas, on_save, tracker):
        self.problem = problem
        self.tracker = tracker
        self.alphas = alphas
        self.points = [CurvePoint(alpha=float(a)) for a in alphas]
        self.i = 0  # next requested alpha
        self.save = {float(a) for a in save_alphas}
        self.on_save = on_save
        self.limit_alpha = float("nan")
        self.alpha_max = 0.0  # largest load met along the path
        self.refinements = 0  # of the mesh (rtgel.fem.adapt)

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
        p.stretch, p.tip_displacement, p.edge_displacement = pb.stretch(), pb.tip_displacement(), pb.edge_displacement()
        p.newton_iterations, p.factorisations, p.residual = its, pb.last_factorisations, res
        p.volume_change = pb.volume_change()
        p.dofs, p.refinements = pb.gf.space.ndof, self.refinements
        self.tracker.point(p)
        if self.on_save is not None and p.alpha in self.save:
            self.on_save(pb, p.alpha)
        self.i += 1


class Continuation:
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
    `problem` is a rtgel.fem.neohooke.NeoHookeanCell.
    """

    def __init__(self, problem, alphas, settings: ContinuationSettings | None = None, save_alphas=(), on_save=None,
                 refiner=None):
        self.settings = s = settings or ContinuationSettings()
        self.refiner = refiner  # a rtgel.fem.adapt.Refiner, or None: the mesh stays as it is
        alphas = np.asarray(alphas, float)
        if alphas.ndim != 1 or len(alphas) == 0 or np.any(np.diff(alphas) <= 0) or alphas[0] < 0:
            raise ValueError("the requested alphas must be non-negative and strictly increasing")
        self.t0 = time.perf_counter()
        self.problem = problem
        self.tracker = Tracker(problem, s)
        self.path = _Path(problem, alphas, save_alphas, on_save, self.tracker)
        self.curve = Curve(h0=problem.h0, alphas=alphas, points=self.path.points)
        self.h0 = problem.h0
        #: the displacement stepped along under displacement control
        self.control = problem.displacement_functional(s.control)
        self.tangent = problem.gf.vec.CreateVector()
        self.tangent_valid = False
        self.counters0 = (problem.assemblies, problem.factorisations, problem.residual_evaluations)
        self.alpha, self.lam = 0.0, 1.0  # the last converged state
        self.mode = "load"
        self.step = s.initial_step  # load step (alpha) under load control
        self.dtip = None  # displacement step (l_c) under displacement control
        self.tip_failures = 0
        self.load_history = []  # converged load-controlled states (alpha, vector), the last three
        self.tip_history = []  # converged tip-controlled states (tip, load, vector), the last two
        self.message = ""
        self.steps = self.failed = self.tip_steps = 0

    def run(self) -> Curve:
        """Solve the reference state, then take load or tip steps until every requested alpha is
        solved or a stopping rule ends the path; say why it ended."""
        if not self.solve_reference():
            self.curve.message = "the reference state is not an equilibrium at alpha = 0"
            return self.finish()
        while not self.path.done and self.within_step_budget() and self.may_go_on():
            self.steps += 1
            if not (self.load_step() if self.mode == "load" else self.tip_step()):
                break
            self.adapt_mesh()
        self.explain_stop()
        return self.finish()

    # -- the path's ends ---------------------------------------------------------------------------

    def solve_reference(self) -> bool:
        """The stress-free reference state is the equilibrium at alpha = 0."""
        pb = self.problem
        pb.gf.vec[:] = 0.0
        pb.set_alpha(0.0)
        ok, its, res = pb.newton()
        if not ok:
            return False
        while not self.path.done and self.path.next_alpha == 0.0:
            self.path.record(its, res)
        self.load_history = [(0.0, pb.state()[0])]
        return True

    def within_step_budget(self) -> bool:
        if self.steps >= self.settings.max_steps:
            self.message = f"stopped: step limit {self.settings.max_steps} reached at alpha = {self.alpha:.6g}"
            return False
        return True

    def may_go_on(self) -> bool:
        """The path goes on while the tracker has found no loss of stability (beyond it the
        quasi-static equilibrium is not the one the drop follows) and, if asked, while the points
        are valid."""
        if self.tracker.found_instability:
            self.message = f"stopped: the equilibrium lost stability below alpha = {self.tracker.unstable[0]:.6g}"
            return False
        last = self.path.points[self.path.i - 1] if self.path.i else None
        if self.settings.stop_at_invalid and last is not None and not last.valid:
            self.message = (f"stopped: det F at alpha = {last.alpha:.6g} leaves [1/{self.settings.j_factor:g}, "
                            f"{self.settings.j_factor:g}] (J in [{last.J_min:.3g}, {last.J_max:.3g}]): the mesh no longer resolves the strain")
            return False
        return True

    def explain_stop(self) -> None:
        """The curve's message, step counts and verdict (rtgel.fem.validity.Tracker.finish)."""
        curve, path = self.curve, self.path
        if self.tracker.found_instability and not self.message:  # found at the last requested alpha
            self.message = f"stopped: the equilibrium lost stability below alpha = {self.tracker.unstable[0]:.6g}"
        curve.message = self.message or "all requested alphas reached"
        curve.steps, curve.failed_steps, curve.tip_steps = self.steps, self.failed, self.tip_steps
        curve.limit_alpha = path.limit_alpha
        solved = [p for p in path.points if p.status != STATUS_NOT_REACHED]
        self.tracker.finish(curve, solved, path.done, self.message.startswith(STOPPED_AT_LOAD_MAXIMUM),
                            self.message.startswith(STOPPED_TIP_CONTROL_FAILED))

    def finish(self) -> Curve:
        """The curve's summary: largest alpha reached, solver counts, wall time."""
        curve, path, pb = self.curve, self.path, self.problem
        a0, f0, r0 = self.counters0
        reached = [p.alpha for p in path.points if p.status != STATUS_NOT_REACHED]
        curve.max_alpha_reached = max(reached) if reached else float("nan")
        curve.assemblies = pb.assemblies - a0
        curve.factorisations = pb.factorisations - f0
        curve.residual_evaluations = pb.residual_evaluations - r0
        curve.wall_time_s = time.perf_counter() - self.t0
        if not path.done and not curve.message.startswith("stopped"):
            curve.message = "stopped: " + curve.message
        return curve

    def adapt_mesh(self) -> None:
        """Between steps: refine where the refiner asks (rtgel.fem.adapt; it re-solves at the same load),
        drop what belonged to the old mesh, and solve a requested alpha just solved again."""
        solved = self.refiner.refine(self.problem, self.tracker) if self.refiner else None
        if solved is None:
            return
        pb, path = self.problem, self.path
        self.control = pb.displacement_functional(self.settings.control)
        self.tangent, self.tangent_valid = pb.gf.vec.CreateVector(), False
        self.load_history, self.tip_history, self.lam = [(self.alpha, pb.state()[0])], [], pb.stretch()
        path.refinements = self.refiner.count
        if path.i and path.points[path.i - 1].alpha == self.alpha:
            path.i -= 1
            path.record(*solved)

    # -- load control --------------------------------------------------------------------------

    def load_step(self) -> bool:
        """One step in alpha towards the next requested alpha; False when the path must stop."""
        s, pb = self.settings, self.problem
        target = min(self.alpha + self.step, self.path.next_alpha)
        saved = pb.state()
        self.predict_load(target)
        pb.set_alpha(target)
        ok, its, res = pb.newton()
        new_lam = pb.stretch() if ok else float("nan")
        if ok and new_lam > s.max_lambda:
            pb.restore(saved)
            self.message = f"stopped: the stretch exceeds max_lambda = {s.max_lambda} beyond alpha = {self.alpha:.6g}"
            return False
        if ok:
            self.accept_load_step(target, new_lam, its, res)
            return True
        pb.restore(saved)
        self.failed += 1
        self.step *= s.shrink
        if self.step < s.initial_step / 4:
            self.switch_to_tip_control(0.02 * self.h0)
        return True

    def predict_load(self, target: float) -> None:
        """Predictor at alpha = target: quadratic extrapolation through the last three converged
        states (no solve) if asked and available, else the tangent."""
        pb = self.problem
        if len(self.load_history) >= 3 and self.settings.predictor == "quadratic":
            (a1, v1), (a2, v2), (a3, v3) = self.load_history
            l1 = (target - a2) * (target - a3) / ((a1 - a2) * (a1 - a3))
            l2 = (target - a1) * (target - a3) / ((a2 - a1) * (a2 - a3))
            l3 = (target - a1) * (target - a2) / ((a3 - a1) * (a3 - a2))
            pb.gf.vec.FV().NumPy()[:] = l1 * v1 + l2 * v2 + l3 * v3
        else:
            self.update_tangent()
            pb.gf.vec.data += (pb.body_force(target) - pb.load.Get()) * self.tangent

    def accept_load_step(self, target, new_lam, its, res) -> None:
        """Record a converged load step, grow the step after an easy one, switch on a steep rise."""
        s, path = self.settings, self.path
        self.tangent_valid = False
        slope = (new_lam - self.lam) / (target - self.alpha)
        self.alpha, self.lam = target, new_lam
        self.load_history = (self.load_history + [(self.alpha, self.problem.state()[0])])[-3:]
        path.alpha_max = max(path.alpha_max, self.alpha)
        if target == path.next_alpha:
            path.record(its, res)
        if its <= s.easy_iterations:
            self.step = min(self.step * s.grow, s.max_step)
        if slope > s.switch_slope:
            self.switch_to_tip_control(min(s.max_tip_step, slope * self.step) * self.h0)

    def switch_to_tip_control(self, dtip: float) -> None:
        self.mode, self.dtip, self.tip_history = "tip", dtip, []
        self.load_history = []

    def update_tangent(self) -> None:
        """The tangent d(state)/d(load) at the last converged state, solved once per state."""
        if not self.tangent_valid:
            self.problem.tangent(self.tangent)
            self.tangent_valid = True

    # -- displacement control ----------------------------------------------------------------------

    def tip_step(self) -> bool:
        """One step of the controlled displacement; False when the path must stop."""
        s, pb, path = self.settings, self.problem, self.path
        self.tip_steps += 1
        saved = pb.state()
        tip = self.control.InnerProduct(pb.gf.vec)
        self.predict_tip()
        ok, its, res = pb.newton(tip_target=tip + self.dtip)
        new_lam = pb.stretch() if ok else float("nan")
        if not ok:
            return self.retry_tip_step(saved)
        if new_lam > s.max_lambda:
            pb.restore(saved)
            self.message = f"stopped: the stretch exceeds max_lambda = {s.max_lambda} beyond alpha = {self.alpha:.6g}"
            return False
        self.tangent_valid = False
        self.tip_failures = 0
        new_alpha = pb.alpha
        if new_alpha < self.alpha and not math.isfinite(path.limit_alpha) and self.alpha >= path.alpha_max:
            path.limit_alpha = self.alpha  # the load passed a maximum: the loading path snaps here
        if math.isfinite(path.limit_alpha) and new_alpha < path.limit_alpha - s.max_descent:
            self.message = (f"{STOPPED_AT_LOAD_MAXIMUM} at alpha = {path.limit_alpha:.6g}; beyond it the load falls "
                            f"(to {new_alpha:.6g}) instead of rising again")
            return False
        here = pb.state()
        self.solve_crossed_alphas(saved, here, new_alpha)
        pb.restore(here, stale=False)
        self.accept_tip_step(tip, new_lam, new_alpha, its, here)
        return True

    def predict_tip(self) -> None:
        """Predictor for the next displacement step: linear extrapolation through the last two
        converged states (displacement and load), else the tangent scaled to the step."""
        pb, history = self.problem, self.tip_history
        if len(history) >= 2 and history[-1][0] != history[-2][0]:
            (t1, l1, v1), (t2, l2, v2) = history[-2], history[-1]
            w = self.dtip / (t2 - t1)
            pb.gf.vec.FV().NumPy()[:] = v2 + w * (v2 - v1)
            pb.load.Set(l2 + w * (l2 - l1))
        else:
            self.update_tangent()
            slope_tip = self.control.InnerProduct(self.tangent)
            if slope_tip > 0:
                dload = self.dtip / slope_tip
                pb.gf.vec.data += dload * self.tangent
                pb.load.Set(pb.load.Get() + dload)

    def retry_tip_step(self, saved) -> bool:
        """After a failed displacement step: back to `saved` with a shorter step, or stop."""
        s = self.settings
        self.problem.restore(saved)
        self.failed += 1
        self.dtip *= s.shrink
        self.tip_failures += 1
        if self.dtip < s.min_tip_step * self.h0 or self.tip_failures > s.max_tip_failures:
            self.message = f"{STOPPED_TIP_CONTROL_FAILED} beyond alpha = {self.alpha:.6g}, lambda = {self.lam:.6g}"
            return False
        return True

    def solve_crossed_alphas(self, saved, here, new_alpha) -> None:
        """Requested alphas crossed by the step while the load rises beyond everything met so far,
        solved under load control from the state interpolated between `saved` and `here`."""
        pb, path, alpha = self.problem, self.path, self.alpha
        while not path.done and alpha < path.next_alpha <= new_alpha and path.next_alpha > path.alpha_max - 1e-14:
            target = path.next_alpha
            w = (target - alpha) / (new_alpha - alpha)
            pb.gf.vec.FV().NumPy()[:] = (1 - w) * saved[0] + w * here[0]
            pb.set_alpha(target)
            ok, its, res = pb.newton()
            if not ok:
                break
            path.record(its, res)

    def accept_tip_step(self, tip, new_lam, new_alpha, its, here) -> None:
        """Take the converged displacement step; back to load control on a gently rising branch,
        else adapt the displacement step (grow after an easy step, cap the load change)."""
        s, path = self.settings, self.path
        local_slope = (new_lam - self.lam) / (new_alpha - self.alpha) if new_alpha != self.alpha else math.inf
        d_alpha = abs(new_alpha - self.alpha)
        self.alpha, self.lam = new_alpha, new_lam
        rising_beyond = self.alpha >= path.alpha_max
        path.alpha_max = max(path.alpha_max, self.alpha)
        self.tip_history = (self.tip_history + [(tip + self.dtip, here[1], here[0])])[-2:]
        if rising_beyond and 0 < local_slope < 0.5 * s.switch_slope:
            self.mode, self.step = "load", max(min(d_alpha, s.max_step), s.initial_step / 4)
            self.load_history = [(self.alpha, here[0])]
            return
        if its <= s.easy_iterations:
            self.dtip = min(self.dtip * s.grow, s.max_tip_step * self.h0)
        if d_alpha > s.max_step:
            self.dtip *= s.max_step / d_alpha


def continuation(problem, alphas, settings: ContinuationSettings | None = None, save_alphas=(), on_save=None,
                 refiner=None) -> Curve:
    """lambda(alpha) of `problem` through the requested alphas (see Continuation)."""
    return Continuation(problem, alphas, settings, save_alphas, on_save, refiner).run()
