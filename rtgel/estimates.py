"""Whether a hair-pattern fit gives a usable answer, and why not in the terms of the heights.

A fit of rtgel.fits.fit_pattern that finds no alpha~ returns NaN (the exact model, Eq. 4, when no alpha~
within the bounds can stretch a drop below the stability limit to the largest height; the FEM surface
beyond its converged reach). An estimate pressed against a search bound, or an interval that reaches one,
is no estimate either: the bound, not the heights, set that number (hairs no longer than the drops, two
hairs, five equal ones, a beta or l_c that makes every alpha~ alike), nor a robust estimate on a cliff of
its likelihood (a model that stops giving the heights a density right beside it, where the maximiser then
stops as on a bound). Nor is a G that is not a finite number, nor a robust fit that needs its measurement
error at the cap or calls most heights contamination.

The workflow's fit_G rule and `fit-hairs` refuse such a pattern with ``require_estimate`` instead of
writing the bound as a result; a compared model's (or the FEM surface's) refused fit is written as NaN
with ``estimate_problem``'s reason beside it (``withhold``). ``outliers`` names the heights the robust
model treats as contamination, by row and value.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from . import stats
from .ranges import level_text

#: Most of the heights a robust fit may put in the contamination (posterior > 0.5): its weight w is at most
#: stats.CONTAMINATION_CAP = 0.2, so a fit that calls over half the pattern contamination explains nothing of it.
MAX_FLAGGED_FRACTION = 0.5
#: An estimate or interval end within this relative distance of a search bound is "at" it: the maximisers stop
#: on a bound to ~1e-9 (rtgel.stats.intervals nudges the edge by 1e-9), far inside this.
AT_BOUND_RTOL = 1e-6
#: A robust estimate's profile log-likelihood is read this fraction of its interval's width to either side
#: (``_cliff``): about a smooth maximum it is lower there by ~1e-5 (half of (2 x 1.96 x 1e-3)^2), far
#: inside the interval's threshold; beside a cliff it is outside the interval already.
CLIFF_PROBE = 1e-3
#: ... and higher than the reported maximum by at most this (the maximisers stop at a gain < 1e-7).
MAX_GAIN_BESIDE = 1e-2
#: Posterior probability of the contamination above which the robust model treats a height as an outlier.
OUTLIER_POSTERIOR = 0.5


def search_bounds(pf, key):
    """(low, high) alpha~ bounds fit `key` searched in: the fit's bounds, the high one cut to the transform's
    range (the FEM surface's converged reach)."""
    lo, hi = (float(b) for b in pf.bounds)
    reach = pf.transforms[key].max_alpha_tilde(pf.cut)
    return lo, min(hi, reach * (1 - 1e-9))


def _at(value, bound):
    return abs(value - bound) <= AT_BOUND_RTOL * abs(bound)


def _heights(pf, key):
    """The heights in a few words: how many, their range and median, beside the median drop: of the Eq. 3
    fit where `pf` has one (the same words for every fit of a pattern), else of fit `key` (the error
    budget's refits of other surfaces have no Eq. 3 fit), else of the drops the fit was given."""
    y, f = pf.y, pf.fits.get("eq3", pf.fits[key])
    mu, sigma = (f.mu, f.sigma) if np.isfinite(f.mu) else (pf.mu, pf.sigma)
    x_med = float(stats.TruncatedLogNormal(mu, sigma, pf.cut).ppf(0.5))
    return (f"{y.size} heights from {np.min(y):.4g} to {np.max(y):.4g} l_c, median {np.median(y):.4g} l_c against "
            f"a median drop of {x_med:.4g} l_c")


def _cliff(pf, key):
    """(alpha~, log-likelihood) of a point CLIFF_PROBE of the interval's width beside robust fit `key`'s estimate
    (within the search bounds) where the profile is no finite number, falls outside the interval, or rises
    above the reported maximum by more than MAX_GAIN_BESIDE: the estimate sits on a cliff of the likelihood,
    not at a smooth maximum. None where it is one (or the fit is not robust: the exact model's support edge
    is a cliff by design, rtgel.stats.alpha_fits)."""
    f = pf.fits[key]
    if pf.model != "robust" or not np.all(np.isfinite([f.alpha_tilde, f.ci_low, f.ci_high])):
        return None
    lo, hi = search_bounds(pf, key)
    step = CLIFF_PROBE * (f.ci_high - f.ci_low)
    threshold = f.loglik - 0.5 * stats.wilks_threshold(pf.level)  # the interval's own end
    for a in (f.alpha_tilde - step, f.alpha_tilde + step):
        if lo <= a <= hi:
            ell = stats.profile_loglike(pf.y, f, a, pf.transforms[key], pf.drops)
            if not (np.isfinite(ell) and threshold <= ell <= f.loglik + MAX_GAIN_BESIDE):
                return a, ell
    return None


def _bound_problem(pf, key):
    """Why the estimate or interval of fit `key` is set by a search bound, not by the heights (None if not)."""
    f = pf.fits[key]
    lo, hi = search_bounds(pf, key)
    high_name = "the FEM surface's converged reach" if hi < float(pf.bounds[1]) else "the upper search bound"
    if _at(f.alpha_tilde, lo):
        return (f"alpha~ sits at the lower search bound {lo:.4g}: {_heights(pf, key)}; hairs no longer than their drops "
                "show no stretching to measure (is the column the stretched pattern, and l_c right?)")
    if _at(f.alpha_tilde, hi):
        return (f"alpha~ sits at {high_name} {hi:.4g}: {_heights(pf, key)}; the heights need more stretching than "
                "the search allows (check the unit and l_c, or widen the alpha~ bounds)")
    low_end = f.ci_low <= lo * (1 + AT_BOUND_RTOL) or getattr(f, "ci_low_at_bound", False)
    high_end = f.ci_high >= hi * (1 - AT_BOUND_RTOL) or getattr(f, "ci_high_at_bound", False)
    if low_end or high_end:
        which = " and ".join(w for w, at in ((f"the lower search bound {lo:.4g}", low_end), (f"{high_name} {hi:.4g}", high_end)) if at)
        return (f"the {level_text(pf.level)} interval of alpha~ reaches {which}: {_heights(pf, key)} do not pin alpha~ down "
                "(more hairs, or hairs clearly longer than the drops, are needed)")
    if cliff := _cliff(pf, key):
        model = "the FEM surface" if key == "fem" else "the stretch model"
        return (f"alpha~ = {f.alpha_tilde:.6g} sits on a cliff of the likelihood, not at a maximum: at alpha~ = {cliff[0]:.6g}, "
                f"a thousandth of its interval's width away, the log-likelihood is {cliff[1]:.6g} against {f.loglik:.6g}; "
                f"{model} gives {_heights(pf, key)} no smooth likelihood there (is it complete up to its reach?)")
    return None


def estimate_problem(pf, key="eq3"):
    """Why fit `key` of `pf` gives no usable alpha~, in the terms of the heights (None when it does): no alpha~
    in the bounds reaches the heights (the exact model, Eq. 4, needs every height from a drop below the
    stability limit), the estimate or its interval is set by a search bound, G is no finite number, or the
    robust fit needs its measurement error at the cap or calls most heights contamination (a wrong unit or column)."""
    f, y = pf.fits[key], pf.y
    top = int(np.argmax(y))
    largest = f"the largest height, {y[top]:.4g} l_c ({y[top] * pf.lc_m * 1e3:.4g} mm; row {top + 1})"
    if not pf.fitted(key):
        need = getattr(f, "alpha_tilde_min", float("nan"))
        if np.isfinite(need):
            return (f"no alpha~ within the bounds explains {largest}: it needs alpha~ >= {need:.4g} (a drop at the stability "
                    "limit stretched to it); the exact model (Eq. 4) has no room for a height outside the pattern: "
                    "check that height, or fit with the robust model")
        return f"no alpha~ within the bounds gives these heights ({key} transform; {largest})"
    if pf.model == "robust":  # first: heights that fit no hair also leave alpha~ to the bounds
        flagged = int(np.sum(stats.contamination_posterior(y, f, pf.transforms[key]) > OUTLIER_POSTERIOR))
        if flagged > MAX_FLAGGED_FRACTION * y.size:
            return (f"{flagged} of {y.size} heights fit no hair of the pattern (contamination posterior > 0.5): heights "
                    f"{np.min(y):.3g} to {np.max(y):.3g} l_c; are the unit and the column right?")
    if problem := _bound_problem(pf, key):
        return problem
    G = pf.shear_modulus(key)
    if G is not None and not np.all(np.isfinite(G) & (np.asarray(G) > 0)):
        return (f"G = rho g_eff l_c / alpha~ is no finite positive number (G {G[0]:.4g} Pa, interval [{G[1]:.4g}, {G[2]:.4g}]): "
                f"rho {pf.rho_kg_per_m3:g} kg/m^3, g_eff {pf.g_eff_m_per_s2:g} m/s^2, l_c {pf.lc_m:g} m are out of any real process")
    if pf.model == "robust" and not f.measurement_error_fixed and _at(f.measurement_error, stats.ERROR_CAP):
        return (f"the robust model needs its largest measurement error, sigma_m = {stats.ERROR_CAP:g} (the cap), to explain "
                f"{_heights(pf, key)}: they do not look like one stretched pattern of Eq. 4")
    return None


def require_estimate(pf, source, key="eq3"):
    """ValueError naming `source` (the heights' file) when fit `key` of `pf` gives no usable alpha~ (estimate_problem)."""
    problem = estimate_problem(pf, key)
    if problem:
        raise ValueError(f"{source}: {problem}")


def _no_estimate(f):
    """Fit `f` with every number that could pass for a result set to NaN (log-likelihood -inf, AIC inf)."""
    nan = float("nan")
    hull = {"ci_disconnected": False} if hasattr(f, "ci_disconnected") else {}  # no interval, so no hull of one
    return dataclasses.replace(f, alpha_tilde=nan, ci_low=nan, ci_high=nan, loglik=-np.inf, aic=np.inf, **hull)


def withhold(pf):
    """(pf with every refused fit's numbers set to NaN, {key: the reason in words}): what the datasets write
    for a fit ``estimate_problem`` refuses, so that no search bound is written as an estimate."""
    reasons = {key: p for key in pf.fits if (p := estimate_problem(pf, key))}
    if not reasons:
        return pf, {}
    fits = {key: _no_estimate(f) if key in reasons and pf.fitted(key) else f for key, f in pf.fits.items()}
    return dataclasses.replace(pf, fits=fits), reasons


def outliers(pf, key="eq3"):
    """The heights the robust fit `key` treats as contamination (posterior > OUTLIER_POSTERIOR), largest
    posterior first: a list of {row (data row from 1), h_over_lc, h_mm, posterior}; [] for the exact model."""
    if pf.model != "robust" or not pf.fitted(key):
        return []
    post = stats.contamination_posterior(pf.y, pf.fits[key], pf.transforms[key])
    rows = np.flatnonzero(post > OUTLIER_POSTERIOR)
    rows = rows[np.argsort(-post[rows], kind="stable")]
    return [{"row": int(i + 1), "h_over_lc": float(pf.y[i]), "h_mm": float(pf.y[i] * pf.lc_m * 1e3), "posterior": float(post[i])}
            for i in rows]


def outlier_text(items):
    """The outliers of ``outliers`` in one line: 'row 41: 2.4e+06 l_c (1e+06 mm, posterior 1)'."""
    return "; ".join(f"row {o['row']}: {o['h_over_lc']:.5g} l_c ({o['h_mm']:.5g} mm, posterior {o['posterior']:.3g})" for o in items)
