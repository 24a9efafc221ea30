"""Whether a hair-pattern fit gives a usable answer, and why not in the terms of the heights.

A fit of rtgel.fits.fit_pattern that finds no alpha~ returns NaN (the exact model, Eq. 4, when no alpha~
within the bounds can stretch a drop below the stability limit to the largest height; the FEM surface
beyond its converged reach). The workflow's fit_G rule and `fit-hairs` refuse such a pattern with
``require_estimate`` instead of writing NaN as a result; a compared model's failure is recorded with
``estimate_problem``'s reason beside its NaN.
"""

from __future__ import annotations

import numpy as np

from . import stats

#: Most of the heights a robust fit may put in the contamination (posterior > 0.5): its weight w is at most
#: stats.CONTAMINATION_CAP = 0.2, so a fit that calls over half the pattern contamination explains nothing of it.
MAX_FLAGGED_FRACTION = 0.5


def estimate_problem(pf, key="eq3"):
    """Why fit `key` of `pf` gives no usable alpha~, in the terms of the heights (None when it does): no alpha~
    in the bounds reaches the heights (the exact model, Eq. 4, needs every height from a drop below the
    stability limit), or the robust fit calls most heights contamination (a wrong unit or column)."""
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
    if pf.model == "robust":
        flagged = int(np.sum(stats.contamination_posterior(y, f, pf.transforms[key]) > 0.5))
        if flagged > MAX_FLAGGED_FRACTION * y.size:
            return (f"{flagged} of {y.size} heights fit no hair of the pattern (contamination posterior > 0.5): heights "
                    f"{np.min(y):.3g} to {np.max(y):.3g} l_c; are the unit and the column right?")
    return None


def require_estimate(pf, source, key="eq3"):
    """ValueError naming `source` (the heights' file) when fit `key` of `pf` gives no usable alpha~ (estimate_problem)."""
    problem = estimate_problem(pf, key)
    if problem:
        raise ValueError(f"{source}: {problem}")
