"""G from individual stretched drops: maximum likelihood with errors in h0 and h (paper Figs. 2B-C, 3).

The paper finds G by matching FEM stretches to single drops photographed before and after the speed-up ("we
rely on the FEM simulations to determine the shear modulus for each experiment"). The model of a row is
h = h0 lambda(h0/l_c, alpha), alpha = rho g_eff h0 / G (Eq. 1), lambda a surface of rtgel.calibration.surface.
Each drop's true height t is a nuisance parameter; with Gaussian errors of known sd the likelihood is

    -2 log L = sum_drops (h0_obs - t)^2 / s0^2 + sum_rows (h_obs - t lambda(t, a t / G))^2 / s^2,

a = rho g_eff of the row's step. t is profiled out drop by drop (Gauss-Newton), G maximises the profile and
its interval is {G : 2 (l_max - l_p(G)) <= chi2_1 quantile}. A drop's h0, repeated on each of its rows,
counts once. Rows outside the surface's h0 range or stretched beyond the FEM's stable reach are left out
and listed. Lengths in l_c, G in Pa.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
from scipy import optimize
from scipy import stats as sps

from .. import model
from ..ranges import LEVEL, level_text
from .drops import Drops

#: |standardised residual| above which a row is named as an outlier.
OUTLIER_SIGMA = 3.0
#: Measurement sds by which a row may lie outside the surface's h0 range or stable reach and still be used.
ADMIT_SIGMA = 2.0
#: Relative step of the finite-difference derivative dh/dh0 in the profile over each drop's true h0.
_DT = 1e-6
_GN_ITERATIONS = 30
_GN_RTOL = 1e-9
#: The largest alpha of the drops at the stiffest G searched: below it the stretch (lambda - 1 ~ beta alpha / 3)
#: is far below any measurement error, so the profile is flat there and a larger G tells nothing new.
_ALPHA_AT_CEILING = 1e-6


@dataclass(frozen=True)
class DropFit:
    """Maximum-likelihood G (Pa) of individual drops, its profile-likelihood interval and diagnostics.

    excluded, outliers, residuals: one dict per row (row numbered from 1, drop id); h0_fitted_over_lc: each
    used drop's profiled true height. Both interval ends are likelihood crossings (an interval reaching the
    FEM's reach or without an upper end is refused: ``_require_bounded``).
    """

    G_Pa: float
    G_low_Pa: float
    G_high_Pa: float
    level: float
    model: str
    n_used: int
    n_drops_used: int
    chi2: float
    dof: int
    excluded: list
    outliers: list
    shortened_rows: list
    residuals: list
    h0_fitted_over_lc: list


class _Profile:
    """-2 log L of the used rows profiled over each drop's true height t (Gauss-Newton, warm-started)."""

    def __init__(self, x, y, s0, s, counts_h0, group, a, surface):
        self.x, self.y, self.s0, self.s, self.w0, self.g, self.a, self.surface = x, y, s0, s, counts_h0, group, a, surface
        self.n_groups = int(group.max()) + 1
        self.t = self._sum(x * self.w0 / s0**2) / self._sum(self.w0 / s0**2)
        self.t_range = surface.h0_range
        self.t = np.clip(self.t, *self.t_range)
        self.best = self.t.copy()

    def _sum(self, v):
        return np.bincount(self.g, weights=v, minlength=self.n_groups)

    def heights(self, t, G):
        """Model h/l_c of every row for drop heights t (per group, or stacked: shape (k, groups)) and G."""
        tr = t[..., self.g]
        return tr * self.surface.stretch(tr, self.a * tr / G)

    def chi2(self, G, t=None):
        t = self.t if t is None else t
        rx = (self.x - t[self.g]) / self.s0
        ry = (self.y - self.heights(t, G)) / self.s
        return float(np.sum(self.w0 * rx**2) + np.sum(ry**2)), rx, ry

    def __call__(self, G):
        """min over t of -2 log L at this G (inf where a drop leaves the FEM's reach)."""
        t = self.best.copy()
        previous = np.zeros_like(t)
        for _ in range(_GN_ITERATIONS):
            f, up, down = self.heights(t * np.array([[1.0], [1 + _DT], [1 - _DT]]), G)
            J = (up - down) / (2 * _DT * t[self.g])
            if not (np.all(np.isfinite(f)) and np.all(np.isfinite(J))):
                return math.inf
            num = self._sum(self.w0 * (self.x - t[self.g]) / self.s0**2 + J * (self.y - f) / self.s**2)
            den = self._sum(self.w0 / self.s0**2 + J**2 / self.s**2)
            step = np.clip(t + num / den, *self.t_range) - t
            # the tabulated surface has kinks (bilinear cells): halve a step that turns back, so t settles on one
            step = np.where(step * previous < 0, 0.5 * step, step)
            t, previous = t + step, step
            if np.max(np.abs(step) / t) < _GN_RTOL:
                break
        self.t = t
        return self.chi2(G, t)[0]


def _reach_stretch(surface, xc):
    """The stretch at the reach of drops xc (inf where the surface has no reach)."""
    a_reach = surface.reach_alpha(xc)
    lam_reach = np.full(xc.shape, np.inf)
    finite = np.isfinite(a_reach)
    lam_reach[finite] = surface.stretch(xc[finite], a_reach[finite])
    return a_reach, lam_reach


def _admit(drops, surface):
    """Rows a surface can model: h0 within its range, observed stretch within its stable reach, both up to
    ADMIT_SIGMA measurement sds (a drop at the stability limit is measured above it half the time)."""
    x, y, s0, s = drops.h0, drops.h, drops.h0_err, drops.h_err
    lo, hi = surface.h0_range
    a_reach, lam_reach = _reach_stretch(surface, np.clip(x, lo, hi))
    lam = y / x
    lam_sd = lam * np.hypot(s / y, s0 / x)
    out_of_range = (x < lo - ADMIT_SIGMA * s0) | (x > hi + ADMIT_SIGMA * s0)
    beyond = ~out_of_range & (lam > lam_reach + ADMIT_SIGMA * lam_sd)

    def entry(k, reason):
        return {"row": int(k) + 1, "drop": str(drops.drop[k]), "reason": reason}

    excluded = [entry(k, f"h0/l_c = {x[k]:.4g} outside the family's range [{lo:.4g}, {hi:.4g}]") for k in np.flatnonzero(out_of_range)]
    excluded += [entry(k, f"stretch h/h0 = {lam[k]:.4g} beyond the FEM's stable reach {lam_reach[k]:.4g} "
                          f"(alpha <= {a_reach[k]:.4g}) at h0/l_c = {x[k]:.4g}") for k in np.flatnonzero(beyond)]
    # a drop left out on one row is left out on all (its true h0 is shared)
    keep = ~np.isin(drops.drop, list({e["drop"] for e in excluded}))
    named = {e["row"] for e in excluded}
    excluded += [entry(k, "another row of this drop is left out") for k in np.flatnonzero(~keep) if k + 1 not in named]
    return keep, sorted(excluded, key=lambda e: e["row"])


def _groups(drop_ids, h0, h0_err):
    """Group index per row, and 1 on the rows whose h0 observation counts (a repeated (h0, sd) counts once)."""
    _, group = np.unique(drop_ids, return_inverse=True)
    seen, w0 = set(), np.zeros(h0.size)
    for k, (g, v, e) in enumerate(zip(group, h0, h0_err)):
        if (g, v, e) not in seen:
            seen.add((g, v, e))
            w0[k] = 1.0
    return group, w0


def _start_G(x, y, a):
    """A first G from Eq. 3 (paper beta) row by row: alpha from the observed stretch, G = a h0 / alpha."""
    lam = y / x
    ok = lam > 1.01
    if not np.any(ok):
        return float(np.median(a * x) / 0.1)
    return float(np.median(a[ok] * x[ok] / model.alpha_for_stretch(lam[ok])))


def _last_finite(f, inner, outer):
    """Bisect between a finite profile point and one beyond the reach to the last finite point."""
    lo, hi = inner, outer
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if math.isfinite(f(mid)) else (lo, mid)
    return lo


def _interval_end(prof, logG_hat, chi2_min, q, direction, log_floor, log_ceiling):
    """(log G, at a bound) of the profile's crossing of chi2_min + q on one side of the estimate. The floor
    (the FEM's reach) is returned with True when it comes first; on the stiff side, a profile still below the
    threshold at the ceiling (no stretch the errors could resolve) gives an open end, (inf, True)."""
    f = lambda lg: prof(math.exp(lg)) - chi2_min - q  # noqa: E731
    step, inner = 0.05, logG_hat
    for _ in range(60):
        outer = inner + direction * step
        if direction < 0 and outer < log_floor:
            outer = log_floor
        if direction > 0 and outer >= log_ceiling:
            if f(log_ceiling) < 0:
                return math.inf, True
            outer = log_ceiling
        v = f(outer)
        if not math.isfinite(v) or v > 0:
            if not math.isfinite(v):
                outer = _last_finite(f, inner, outer)
                if f(outer) < 0:
                    return outer, True
            return optimize.brentq(f, inner, outer, xtol=1e-10), False
        if direction < 0 and outer <= log_floor:
            return outer, True
        inner, step = outer, step * 2
    return inner, False


def _maximise(prof, log_g0, log_floor, log_ceiling):
    """(log G, -2 log L) at the profile's maximum: a coarse scan around the start (moved until the best point is
    inside it, or at the reach's floor or the ceiling), then a bounded search between the best point's
    neighbours."""
    centre = log_g0
    for _ in range(20):
        grid = centre + np.linspace(-1.0, 1.0, 11)
        grid = grid[(grid > log_floor) & (grid <= log_ceiling)]
        i = int(np.argmin([prof(math.exp(v)) for v in grid]))
        if 0 < i < grid.size - 1 or (i == 0 and grid[0] - log_floor < 0.2):
            break
        centre = grid[i]
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    res = optimize.minimize_scalar(lambda lg: prof(math.exp(lg)), bounds=(lo, hi), method="bounded", options={"xatol": 1e-9})
    prof(math.exp(float(res.x)))  # leaves the profile's heights at the estimate
    return float(res.x), float(res.fun)


def _left_out(drops, surface):
    """The rows to use; the others are listed in a warning, and none left is a ValueError."""
    keep, excluded = _admit(drops, surface)
    if excluded:
        listed = "; ".join(f"row {e['row']} ({e['drop']}): {e['reason']}" for e in excluded)
        warnings.warn(f"{drops.path}: {len(excluded)} rows left out: {listed}", stacklevel=3)
    if not np.any(keep):
        raise ValueError(f"{drops.path}: no drop left to fit: every row is outside the {surface.name} model's range or reach")
    return keep, excluded


def _residual_rows(drops, keep, w0, rx, ry):
    used = np.flatnonzero(keep)
    residuals = [{"row": int(k) + 1, "drop": str(drops.drop[k]), "h0_residual": float(rx[i]) if w0[i] else None,
                  "h_residual": float(ry[i])} for i, k in enumerate(used)]
    outliers = [r for r in residuals if abs(r["h_residual"]) > OUTLIER_SIGMA
                or (r["h0_residual"] is not None and abs(r["h0_residual"]) > OUTLIER_SIGMA)]
    return residuals, outliers


def fit_drops(drops: Drops, surface, lc_m, rho_kg_per_m3, g_eff_m_per_s2, level=0.95) -> DropFit:
    """Maximum-likelihood G (Pa) of the drops (errors in h0 and h), with its profile-likelihood interval.

    g_eff_m_per_s2: one value, or one per row. Rows the surface cannot model are left out with a warning
    (and listed); with none left, a ValueError.
    """
    LEVEL.require(level, "the confidence level")
    x, y = drops.h0, drops.h
    a = rho_kg_per_m3 * np.broadcast_to(np.asarray(g_eff_m_per_s2, float), x.shape) * lc_m
    keep, excluded = _left_out(drops, surface)
    x, y, a = x[keep], y[keep], a[keep]
    group, w0 = _groups(drops.drop[keep], x, drops.h0_err[keep])
    prof = _Profile(x, y, drops.h0_err[keep], drops.h_err[keep], w0, group, a, surface)
    # the smallest G keeping every used drop within the reach (alpha = a h0 / G <= alpha_reach)
    log_floor = math.log(float(np.max(a * x / surface.reach_alpha(x)))) if surface.name == "fem" else -math.inf
    log_ceiling = math.log(float(np.max(a * x)) / _ALPHA_AT_CEILING)
    g0 = max(_start_G(x, y, a), math.exp(log_floor) * 1.05 if math.isfinite(log_floor) else 0.0)
    logG, chi2_min = _maximise(prof, min(math.log(g0), log_ceiling - 1.0), log_floor, log_ceiling)
    if logG > log_ceiling - 1.0:
        raise ValueError(f"{drops.path}: the drops show no stretch the errors can resolve (h = h0 within errors, "
                         "or shorter): G has no upper bound, so no estimate")
    prof.best = prof.t.copy()
    t_hat = prof.t.copy()
    q = float(sps.chi2.ppf(level, 1))
    lg_lo, at_reach = _interval_end(prof, logG, chi2_min, q, -1, log_floor, log_ceiling)
    lg_hi, _ = _interval_end(prof, logG, chi2_min, q, +1, log_floor, log_ceiling)
    _require_bounded(drops, surface, level, lg_lo, at_reach, lg_hi)
    _, rx, ry = prof.chi2(math.exp(logG), t_hat)
    residuals, outliers = _residual_rows(drops, keep, w0, rx, ry)
    n_obs = int(keep.sum() + w0.sum())
    return DropFit(
        math.exp(logG), math.exp(lg_lo), math.exp(lg_hi), level, surface.name, int(keep.sum()), prof.n_groups, chi2_min,
        n_obs - prof.n_groups - 1, excluded, outliers, drops.shortened_rows, residuals, t_hat.tolist(),
    )


def _require_bounded(drops, surface, level, lg_lo, at_reach, lg_hi):
    """ValueError naming the file when the interval of G reaches a search bound: the drops did not bound G there,
    the bound did (an interval end that is a bound is no likelihood crossing, and a G beside it no estimate)."""
    if not math.isfinite(lg_hi):
        raise ValueError(f"{drops.path}: the {level_text(level)} interval of G has no upper end (G >= {math.exp(lg_lo):.4g} Pa only): "
                         "the drops' stretches lie within their errors of no stretch at all, so any stiffer gel explains them "
                         "as well; smaller errors (h_err columns, --rel-err) or faster speed steps are needed")
    if at_reach:
        raise ValueError(f"{drops.path}: the {level_text(level)} interval of G reaches the {surface.name} model's stable reach "
                         f"(G = {math.exp(lg_lo):.4g} Pa, the softest gel that keeps every used drop within the converged FEM "
                         "points): the drops do not bound G from below; slower speed steps, or an FEM family computed further, are needed")
