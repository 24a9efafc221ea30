"""Maximisation of a smooth function on a box by projected Newton steps (the robust hair fits).

Finite-difference derivatives: a handful of likelihood evaluations per step, where a quasi-Newton search
needed several times more (rtgel.stats.robust_fits, docs/physics.md, "Observed heights").
"""

from __future__ import annotations

import numpy as np


def derivatives(f, x, fx, lo, hi, h):
    """Gradient and Hessian of f at x by finite differences, stencils kept inside the box [lo, hi]
    (one-sided second-order ones at a bound)."""
    k = x.size
    side = np.where(x - h < lo, 1.0, np.where(x + h > hi, -1.0, 0.0))
    g, H = np.empty(k), np.empty((k, k))
    step = np.where(side == 0, h, side * h)
    f1 = np.empty(k)
    for i in range(k):
        e = np.zeros(k)
        e[i] = step[i]
        f1[i] = f(x + e)
        if side[i] == 0:
            fm = f(x - e)
            g[i], H[i, i] = (f1[i] - fm) / (2 * h[i]), (f1[i] - 2 * fx + fm) / h[i] ** 2
        else:
            f2 = f(x + 2 * e)
            g[i], H[i, i] = (-3 * fx + 4 * f1[i] - f2) / (2 * step[i]), (fx - 2 * f1[i] + f2) / h[i] ** 2
    for i in range(k):
        for j in range(i + 1, k):
            e = np.zeros(k)
            e[i], e[j] = step[i], step[j]
            H[i, j] = H[j, i] = (f(x + e) - f1[i] - f1[j] + fx) / (step[i] * step[j])
    return g, H


def newton_max(f, x0, lo, hi, h, tol=1e-7, max_iter=40):
    """Maximum of a smooth f on the box [lo, hi] by projected Newton steps (finite-difference derivatives,
    bounds that the gradient pushes against held active, the Hessian made negative definite, step halving).
    Returns (x, f(x))."""
    x = np.clip(np.asarray(x0, dtype=float), lo, hi)
    fx = f(x)
    for _ in range(max_iter):
        g, H = derivatives(f, x, fx, lo, hi, h)
        free = ~(((x <= lo) & (g < 0)) | ((x >= hi) & (g > 0)))
        if not np.any(free):
            break
        lam, V = np.linalg.eigh(H[np.ix_(free, free)])
        lam = -np.maximum(np.abs(lam), 1e-8 * max(np.abs(lam).max(), 1e-300))
        d = np.zeros(x.size)
        d[free] = -V @ ((V.T @ g[free]) / lam)
        t = 1.0
        while True:
            xn = np.clip(x + t * d, lo, hi)
            fn = f(xn)
            if fn >= fx or t < 1e-6:
                break
            t *= 0.5
        gain = fn - fx
        if fn >= fx:
            x, fx = xn, fn
        if gain < tol or np.all(np.abs(t * d) < 1e-3 * h):
            break
    return x, fx
