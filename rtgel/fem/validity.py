"""What each point of a lambda(alpha) curve is worth, and why the curve ends (docs/physics.md#range-of-validity).

A converged point is not yet physics. Per converged requested alpha the continuation records here:

* the pointwise range of J = det F over sample points of every element, and the element means;
* the largest mean stress sigma_m = tr(sigma) / 3 and where it sits in the reference cell;
* every `stability_every`-th point (and the last one), the number of negative eigenvalues of the
  tangent on the incompressibility constraint (0 on a stable equilibrium);
* valid: converged, on the stable path (not beyond alpha_unstable), every sampled J within
  [1 / j_factor, j_factor] and every sampled mean stress finite (not beyond the barrier of the Gent
  law, rtgel.fem.material). With j_factor = 2 the local fields (sigma_m, 2W) are mesh-converged to
  1-2 % where it holds, and lambda far beyond.

Per curve it derives:

* alpha_cavitation: the first alpha where max sigma_m exceeds cavitation_stress (5G/2, the
  neo-Hookean cavitation limit of Ball 1982), linearly interpolated, with its place;
* alpha_unstable: the first alpha where the tangent on the constraint loses positive definiteness,
  bisected to bisect_tolerance between the last stable and the first unstable checked point, with
  the unstable mode (NaN if never);
* stop_reason and alpha_stop: why and where the honest curve ends (STOP_REASONS).
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np

log = logging.getLogger("rtgel.fem.continuation")

#: Why a curve ends, in the order the rules are tried (`classify`).
STOP_REASONS = ("limit_point", "unstable", "resolution", "reached", "solver_failure")


class Tracker:
    """Validity and stability of one continuation's points; the curve's verdict at its end.

    `problem` is a rtgel.fem.neohooke.NeoHookeanCell, `settings` the ContinuationSettings (its
    j_factor, cavitation_stress, stability_every, stability_penalty, bisect_tolerance,
    critical_ratio).
    """

    def __init__(self, problem, settings):
        self.problem = problem
        self.settings = settings
        #: a problem without the validity observables (the 3D wedge of rtgel.fem3d) is not tracked
        self.enabled = settings.track_validity and hasattr(problem, "validity")
        self.n_recorded = 0
        self.last_stable = None  # (alpha, state) of the last point checked stable
        self.unstable = None  # (alpha, state) of the first point checked unstable
        self.cpu_s = 0.0  # CPU time spent here (the benchmark reports the tracking's share)

    def point(self, p) -> None:
        """Fill the validity fields of the converged point `p` (a CurvePoint) from the problem's state."""
        t0 = time.process_time()
        self._point(p)
        self.cpu_s += time.process_time() - t0
        log_point(p)

    def _point(self, p) -> None:
        s, pb = self.settings, self.problem
        if not self.enabled:
            p.valid = True
            return
        for key, value in pb.validity().items():
            setattr(p, key, value)
        # A sampled stress that is not finite: the field passes the law's barrier between quadrature
        # points (Gent: I1 - 3 = J_m, rtgel.fem.material.gent), so the mesh does not resolve the strain.
        resolved = math.isfinite(p.sigma_m_max)
        if not resolved:
            log.warning("alpha %g: a sampled mean stress is not finite (beyond the elastic law's barrier): not valid", p.alpha)
        p.valid = bool(1.0 / s.j_factor <= p.J_min and p.J_max <= s.j_factor and resolved)
        if self.unstable is None and self.n_recorded % s.stability_every == 0:
            p.negative_eigenvalues = self.check_stability()
        self.n_recorded += 1

    def check_stability(self) -> int:
        """The inertia test at the current state; the first unstable state ends the stable path."""
        pb = self.problem
        count = pb.constrained_negative_eigenvalues(self.settings.stability_penalty)
        if count == 0:
            self.last_stable = (pb.alpha, pb.state())
        elif self.unstable is None:
            self.unstable = (pb.alpha, pb.state())
        return count

    def remeshed(self) -> None:
        """After a refinement (rtgel.fem.adapt): the stable state kept for the bisection belonged to the
        old mesh, so the inertia is checked again at the refined state, which takes its place."""
        self.last_stable = None
        t0 = time.process_time()
        self.check_stability()
        self.cpu_s += time.process_time() - t0

    @property
    def found_instability(self) -> bool:
        return self.unstable is not None

    def finish(self, curve, solved, all_solved: bool, stopped_at_limit: bool, solver_gave_up: bool) -> None:
        """The curve's per-drop verdict (in place): cavitation, instability, stop reason and place.

        `solved` are the converged CurvePoints in order, `all_solved` whether they are all the
        requested ones; `stopped_at_limit` says the path ended at a load maximum, `solver_gave_up`
        that no smaller step converged (then the approach to a critical point is examined). The
        state where the path ended (the problem's current one, possibly between requested alphas)
        is checked too, so an instability after the last checked point is not missed.
        """
        t0 = time.process_time()
        self._finish(curve, solved, all_solved, stopped_at_limit, solver_gave_up)
        self.cpu_s += time.process_time() - t0
        curve.tracking_cpu_s = self.cpu_s

    def _finish(self, curve, solved, all_solved, stopped_at_limit, solver_gave_up) -> None:
        s, pb = self.settings, self.problem
        if not self.enabled:
            curve.alpha_valid_max = valid_reach(solved)
            curve.stop_reason, curve.alpha_stop = classify(curve, solved, all_solved, stopped_at_limit)
            return
        if self.unstable is None and solved and pb.constrained_negative_eigenvalues(s.stability_penalty) > 0:
            self.unstable = (pb.alpha, pb.state())
        alphas = np.array([p.alpha for p in solved])
        curve.alpha_cavitation, k = first_crossing(alphas, np.array([p.sigma_m_max for p in solved]), s.cavitation_stress)
        if k >= 0:
            curve.cavitation_r, curve.cavitation_z = solved[k].sigma_m_r, solved[k].sigma_m_z
        if self.unstable is not None and self.last_stable is not None:
            curve.alpha_unstable, curve.unstable_mode = self.bisect()
            curve.alpha_unstable_method = "bisection"
        elif self.unstable is not None:  # unstable at once after a refinement: no stable state on its mesh
            curve.alpha_unstable = self.unstable[0]
            curve.alpha_unstable_method = "first state checked unstable on a refined mesh (an upper bound)"
        elif solved and solver_gave_up:
            self.approach_to_critical(curve)
        curve.alpha_valid_max = valid_reach(solved)
        curve.stop_reason, curve.alpha_stop = classify(curve, solved, all_solved, stopped_at_limit)
        for p in solved:  # beyond the loss of stability the equilibria are not the drop's
            if p.alpha > curve.alpha_unstable:
                p.valid = False
        log.info("stop: %s at alpha %.4g (valid to %.4g; cavitation at %.4g; unstable at %.4g)", curve.stop_reason,
                 curve.alpha_stop, curve.alpha_valid_max, curve.alpha_cavitation, curve.alpha_unstable)

    def bisect(self):
        """alpha_unstable between the last stable and the first unstable checked state, and its mode.

        Each probe is a load-controlled Newton solve from the linearly interpolated state; a probe
        that does not converge counts as unstable (the stable branch has ended there), so the value
        is then a lower bound of the loss of stability.
        """
        s, pb = self.settings, self.problem
        (a_lo, (v_lo, _)), (a_hi, (v_hi, _)) = self.last_stable, self.unstable
        mode_state = self.unstable[1]
        while a_hi - a_lo > s.bisect_tolerance:
            mid = 0.5 * (a_lo + a_hi)
            w = (mid - a_lo) / (a_hi - a_lo)
            pb.restore(((1 - w) * v_lo + w * v_hi, pb.body_force(mid)))
            ok, _, _ = pb.newton()
            if ok and pb.constrained_negative_eigenvalues(s.stability_penalty) == 0:
                a_lo, v_lo = mid, pb.state()[0]
            else:
                a_hi = mid
                if ok:
                    v_hi, mode_state = pb.state()[0], pb.state()
        pb.restore(mode_state)
        _, mode_r, mode_z = pb.lowest_constrained_eigenvalue(s.stability_penalty, with_mode=True)
        return 0.5 * (a_lo + a_hi), np.stack([mode_r, mode_z], axis=1)

    def approach_to_critical(self, curve) -> None:
        """A path the solver could not continue, on a stable state: is the tangent nearly singular?

        The lowest eigenvalue on the constraint against the mass, mu, relative to its value in the
        stress-free state, is taken at the final state and at the last checked stable one before
        it. Below critical_ratio the path ends at a loss of stability just ahead (a bifurcation:
        displacement control cannot pass it, unlike a load maximum); alpha_unstable is then where
        the line through the two mu reaches 0, its mode that of the final state.
        """
        s, pb = self.settings, self.problem
        final = (pb.alpha, pb.state())
        mu_final = pb.lowest_constrained_eigenvalue(s.stability_penalty)
        pb.restore((0.0 * final[1][0], 0.0))
        pb.newton()  # the stress-free state: u = 0 with the pressure p = G that cancels tr b / 3
        mu_reference = pb.lowest_constrained_eigenvalue(s.stability_penalty)
        ratio = mu_final / mu_reference
        curve.critical_ratio = ratio
        if ratio < s.critical_ratio and self.last_stable is not None and self.last_stable[0] < final[0]:
            pb.restore(self.last_stable[1])
            mu_before = pb.lowest_constrained_eigenvalue(s.stability_penalty)
            if mu_before > mu_final:
                a0, a1 = self.last_stable[0], final[0]
                curve.alpha_unstable = float(a1 + mu_final * (a1 - a0) / (mu_before - mu_final))
                curve.alpha_unstable_method = "extrapolation of the lowest eigenvalue to 0"
                pb.restore(final[1])
                _, mode_r, mode_z = pb.lowest_constrained_eigenvalue(s.stability_penalty, with_mode=True)
                curve.unstable_mode = np.stack([mode_r, mode_z], axis=1)
        pb.restore(final[1])


def log_point(p) -> None:
    """The progress line of a solved point (the FEM jobs' log files, for `tail -f`): its load, stretch
    and Newton work, the pointwise det F range, the largest mean stress and whether it is valid."""
    log.info(
        "alpha %g: lambda %.6g, %d Newton iterations, %d new factorisations, J [%.4g, %.4g], max sigma_m %.4g G%s",
        p.alpha, p.stretch, p.newton_iterations, p.factorisations, p.J_min, p.J_max, p.sigma_m_max,
        "" if p.valid else " (not valid)",
    )


def first_crossing(alphas, values, threshold):
    """(alpha where `values` first exceeds `threshold`, linearly interpolated; index of that point),
    (NaN, -1) if never."""
    above = np.flatnonzero(np.asarray(values) > threshold)
    if not len(above):
        return float("nan"), -1
    k = int(above[0])
    if k == 0 or not math.isfinite(values[k - 1]):
        return float(alphas[k]), k
    a0, a1, v0, v1 = alphas[k - 1], alphas[k], values[k - 1], values[k]
    return float(a0 + (threshold - v0) * (a1 - a0) / (v1 - v0)), k


def valid_reach(solved) -> float:
    """The last alpha of the leading run of valid points (NaN if the first point is not valid)."""
    reach = float("nan")
    for p in solved:
        if not p.valid:
            break
        reach = p.alpha
    return reach


def classify(curve, solved, all_solved: bool, stopped_at_limit: bool):
    """(stop_reason, alpha_stop) of a curve, trying STOP_REASONS in order.

    limit_point: the path ended at a load maximum reached on valid states (alpha_stop: the maximum);
    unstable: the tangent on the constraint lost positive definiteness on valid states (alpha_stop:
    alpha_unstable); resolution: some point is not valid, the mesh no longer resolves the strain
    (alpha_stop: the last valid alpha); reached: every requested alpha solved and valid;
    solver_failure: none of these. An instability or a load maximum met only on under-resolved
    states is not trusted: it falls under resolution.
    """
    reach = curve.alpha_valid_max
    invalid = any(not p.valid for p in solved)
    trusted = math.inf if not invalid else reach
    if not solved:
        return "solver_failure", float("nan")
    if stopped_at_limit and math.isfinite(curve.limit_alpha) and curve.limit_alpha <= trusted + 1e-12:
        return "limit_point", curve.limit_alpha
    if math.isfinite(curve.alpha_unstable) and curve.alpha_unstable <= trusted + 1e-12:
        return "unstable", curve.alpha_unstable
    if invalid:
        return "resolution", reach
    if all_solved:
        return "reached", solved[-1].alpha
    return "solver_failure", solved[-1].alpha
