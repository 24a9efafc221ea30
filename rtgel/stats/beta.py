"""beta of Eq. 2-3: read at a reference drop, interpolated across the drop family, fitted to FEM curves.

The shape beta (centroid, Eq. 2) and the FEM beta (least squares of Eq. 3 to lambda(alpha)) are per
drop height; a single beta for the G fits is read at the reference drop (docs/physics.md, the
definition of beta).
"""

from __future__ import annotations

import numpy as np
from scipy import optimize
from scipy.interpolate import PchipInterpolator

from .. import model


def reference_h0(mu, sigma, at="mode"):
    """The drop height at which a single beta is read: 'mode' e^(mu - sigma^2) (the most probable drop),
    'median' e^mu, or 'lc' h0 = l_c (where alpha = alpha~ exactly, the paper's definition)."""
    if at == "mode":
        return float(np.exp(mu - sigma**2))
    if at == "median":
        return float(np.exp(mu))
    if at == "lc":
        return 1.0
    raise ValueError(f"unknown reference drop {at!r}: use 'mode', 'median' or 'lc'")


def interpolate_in_h0(h0, values, x):
    """Monotone cubic (PCHIP) interpolation of a per-shape quantity in h0/l_c (linear for two shapes)."""
    h0, values = np.asarray(h0, float), np.asarray(values, float)
    ok = np.isfinite(values)
    h0, values = h0[ok], values[ok]
    srt = np.argsort(h0)
    h0, values = h0[srt], values[srt]
    if h0.size == 0:
        return float("nan")
    if h0.size == 1:
        return float(values[0])
    if h0.size == 2:
        return float(np.interp(x, h0, values))
    return float(PchipInterpolator(h0, values, extrapolate=True)(x))


def beta_from_curve(alpha, lam, alpha_range=(0.0, 6.0)):
    """Least-squares beta of Eq. 3 to one stretch curve lambda(alpha), over alpha in alpha_range.

    Returns (beta, rms residual, number of points). Non-finite points (unconverged) are ignored.
    """
    alpha, lam = np.asarray(alpha, float), np.asarray(lam, float)
    ok = np.isfinite(lam) & (alpha >= alpha_range[0]) & (alpha <= alpha_range[1]) & (alpha > 0)
    a, l = alpha[ok], lam[ok]
    if a.size == 0:
        return float("nan"), float("nan"), 0

    def sse(b):
        return float(np.sum((model.stretch(a, b) - l) ** 2))

    res = optimize.minimize_scalar(sse, bounds=(1e-4, 2.0), method="bounded", options={"xatol": 1e-12})
    return float(res.x), float(np.sqrt(res.fun / a.size)), int(a.size)
