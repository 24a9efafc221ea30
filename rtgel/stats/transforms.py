"""The transform x = h0/l_c -> y = h/l_c of a drop into a hair, and its inverse (paper Eq. 3 and 4).

Two transforms with one interface (forward, inverse with dx/dy, the support edge alpha~_min, the largest
alpha~ they cover, describe): the closed-form model of Eq. 3 (``Eq3Transform``; depends on beta alpha~
only, so only that product is identified, docs/physics.md) and the FEM stretch surface
lambda(h0/l_c, alpha) (``SurfaceTransform``, beyond the paper), read from the FEM family dataset by
``fem_stretch_table``. Lengths are in l_c.
"""

from __future__ import annotations

import numpy as np
from scipy import optimize
from scipy.interpolate import PchipInterpolator

from .. import model
from ..fem.continuation import STATUS_CONVERGED
from .lognormal import DEFAULT_CUT


class Eq3Transform:
    """The closed-form stretch of Eq. 3: y = x lambda(alpha~ x), inverse and Jacobian in closed form."""

    name = "eq3"

    def __init__(self, beta=model.PAPER_BETA):
        if not beta > 0:
            raise ValueError(f"beta must be > 0, got {beta}")
        self.beta = float(beta)

    def forward(self, x, alpha_tilde):
        return model.hair_height(x, alpha_tilde, self.beta)

    def inverse(self, y, alpha_tilde, cut=None):
        """(x, dx/dy) for hair heights y (closed form everywhere, so `cut` plays no part)."""
        x = model.drop_height(y, alpha_tilde, self.beta)
        return x, model.ddrop_height_dy(y, alpha_tilde, self.beta, x=x)

    def alpha_tilde_for_edge(self, y_max, cut):
        """Smallest alpha~ with f(cut; alpha~) >= y_max (0 if y_max <= cut): closed form from the cubic."""
        lam = y_max / cut
        if lam <= 1.0:
            return 0.0
        return float(model.alpha_for_stretch(lam, self.beta) / cut)

    def max_alpha_tilde(self, cut):
        return np.inf

    def describe(self):
        return {"transform": self.name, "beta": self.beta}


class SurfaceTransform:
    """The FEM stretch surface lambda(h0/l_c, alpha) in place of Eq. 3 (beyond the paper).

    Along each computed drop shape h0_j, lambda_j(alpha) is a monotone (PCHIP) interpolant of the
    converged points, starting at lambda(0) = 1; across shapes it is a cubic Hermite interpolant in
    h0/l_c (slopes of the parabola through each shape and its neighbours, one-sided at the ends), so
    that lambda, y = x lambda(x, alpha~ x) and dy/dx are continuous across the shapes: a blend linear in
    h0 makes dx/dy, and with it the hair density, jump at every computed shape (by up to 6 %), and the
    likelihood of the observed heights, a quadrature over those jumps, rough in sigma_m and alpha~
    (docs/physics.md#transform). Clamped outside the computed range (drops smaller than the smallest
    computed one stretch like it; they carry little probability and see small alpha). y is tabulated on
    a fine x grid for each alpha~, inverted by a monotone interpolant, and differentiated from it (dx/dy).
    A drop between shapes h0_j and h0_j+1 uses the curves j-1 to j+2 (those that exist) where all of them
    are defined, and the linear blend of curves j and j+1 where an outer one has ended: the surface ends
    where the bracketing curves do.
    Beyond a shape's last converged alpha the transform is undefined (``extrapolate=None``), or
    continued with the Eq. 3 shape scaled to match there (``extrapolate="eq3"``, with beta_j from the
    initial slope).
    """

    name = "fem"

    def __init__(self, h0_over_lc, alpha, lam, extrapolate=None, n_grid=600, x_min=1e-3):
        h0 = np.asarray(h0_over_lc, dtype=float)
        alpha = np.asarray(alpha, dtype=float)
        lam = np.asarray(lam, dtype=float)
        if lam.shape != (h0.size, alpha.size):
            raise ValueError(f"lam must have shape (h0, alpha) = {(h0.size, alpha.size)}, got {lam.shape}")
        order = np.argsort(h0)
        h0, lam = h0[order], lam[order]
        self.h0 = h0
        self.extrapolate = extrapolate
        self._curves, self.alpha_max, self._beta_tail = [], [], []
        for j in range(h0.size):
            ok = np.isfinite(lam[j]) & (alpha >= 0)
            a, l = alpha[ok], lam[j][ok]
            if a.size == 0 or a.min() > 0:
                a, l = np.concatenate([[0.0], a]), np.concatenate([[1.0], l])
            srt = np.argsort(a)
            a, l = a[srt], l[srt]
            if a.size < 2:
                raise ValueError(f"FEM curve at h0/l_c = {h0[j]} has no converged point")
            self._curves.append(PchipInterpolator(a, l, extrapolate=False))
            self.alpha_max.append(a[-1])
            # beta of Eq. 3 matching this curve's last point, used by the eq3 continuation
            self._beta_tail.append(float(model.alpha_for_stretch(l[-1], 1.0) / a[-1]) if a[-1] > 0 else model.PAPER_BETA)
        self.alpha_max = np.array(self.alpha_max)
        self._slopes = _hermite_slopes(h0)
        self._n_grid = n_grid
        self._x_min = x_min
        self._cache = {}

    def stretch(self, x, alpha):
        """lambda at drop heights x and local accelerations alpha (NaN where undefined)."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        alpha = np.broadcast_to(np.asarray(alpha, dtype=float), x.shape)
        per_curve = np.empty((self.h0.size, x.size))
        for j, c in enumerate(self._curves):
            v = c(np.minimum(alpha, self.alpha_max[j]))
            beyond = alpha > self.alpha_max[j]
            if np.any(beyond):
                if self.extrapolate == "eq3":
                    bj = self._beta_tail[j]
                    v = np.where(beyond, model.stretch(alpha, bj), v)
                else:
                    v = np.where(beyond, np.nan, v)
            per_curve[j] = v
        if self.h0.size == 1:
            return per_curve[0]
        # the C1 blend where every curve of its stencil is defined; where one of the outer two has
        # ended (a shorter curve's own stop, e.g. a small drop's loss of stability) the linear blend of
        # the two bracketing curves, so that a neighbour's end does not end the surface for drops it
        # does not bracket
        missing = np.isnan(per_curve.T)
        values = np.where(missing, 0.0, per_curve.T)
        W = self._weights(x)
        out = np.sum(W * values, axis=1)
        incomplete = np.any((W != 0) & missing, axis=1)
        if np.any(incomplete):  # only there: the linear blend, or NaN where a bracketing curve has ended too
            L = self._linear_weights(x[incomplete])
            linear = np.sum(L * values[incomplete], axis=1)
            out[incomplete] = np.where(np.any((L != 0) & missing[incomplete], axis=1), np.nan, linear)
        return out

    def _interval(self, x):
        """(index j of the shapes h0_j <= x < h0_j+1 bracketing each drop, x clamped to the computed range)."""
        xc = np.clip(x, self.h0[0], self.h0[-1])
        return np.clip(np.searchsorted(self.h0, xc) - 1, 0, self.h0.size - 2), xc

    def _weights(self, x):
        """The interpolant across shapes as weights on the curves: lambda(x, .) = sum_k W[i, k] lambda_k(.),
        cubic Hermite on [h0_j, h0_j+1] with the node slopes linear in the curves (``_hermite_slopes``)."""
        idx, xc = self._interval(x)
        d = self.h0[idx + 1] - self.h0[idx]
        t = (xc - self.h0[idx]) / d
        h00, h10, h01, h11 = (2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2)
        rows = np.arange(x.size)
        W = (h10 * d)[:, None] * self._slopes[idx] + (h11 * d)[:, None] * self._slopes[idx + 1]
        W[rows, idx] += h00
        W[rows, idx + 1] += h01
        return W

    def _linear_weights(self, x):
        """The blend linear in h0/l_c between the two shapes bracketing each drop, as weights on the curves
        (where the C1 blend's stencil reaches a curve that has ended)."""
        idx, xc = self._interval(x)
        t = (xc - self.h0[idx]) / (self.h0[idx + 1] - self.h0[idx])
        rows = np.arange(x.size)
        L = np.zeros((x.size, self.h0.size))
        L[rows, idx] = 1 - t
        L[rows, idx + 1] += t
        return L

    def forward(self, x, alpha_tilde):
        x = np.asarray(x, dtype=float)
        return x * self.stretch(x, alpha_tilde * x).reshape(x.shape)

    def _table(self, alpha_tilde, cut):
        key = (float(alpha_tilde), cut)
        tab = self._cache.get(key)
        if tab is None:
            top = cut if cut is not None else 4.0
            xs = np.unique(np.concatenate([np.geomspace(self._x_min, 0.2, self._n_grid // 6), np.linspace(0.2, top, self._n_grid)]))
            ys = self.forward(xs, alpha_tilde)
            if not np.all(np.isfinite(ys)) or np.any(np.diff(ys) <= 0):
                tab = None
            else:
                tab = (xs, ys, PchipInterpolator(ys, xs, extrapolate=True))
            if len(self._cache) > 256:
                self._cache.clear()
            self._cache[key] = tab
        return tab

    def inverse(self, y, alpha_tilde, cut=DEFAULT_CUT):
        """(x, dx/dy); NaN where the FEM surface does not cover the drops that matter."""
        y = np.asarray(y, dtype=float)
        tab = self._table(alpha_tilde, cut)
        if tab is None:
            nan = np.full(y.shape, np.nan)
            return nan, nan
        xs, ys, interp = tab
        x = interp(y)
        dxdy = interp.derivative()(y)
        small = y < ys[0]  # below the table: lambda ~ 1
        x = np.where(small, y / (ys[0] / xs[0]), x)
        dxdy = np.where(small, xs[0] / ys[0], dxdy)
        return x, dxdy

    def alpha_tilde_for_edge(self, y_max, cut):
        if y_max <= cut:
            return 0.0
        hi = self.max_alpha_tilde(cut)
        g = lambda a: float(self.forward(np.array([cut]), a)[0]) - y_max  # noqa: E731
        if not np.isfinite(hi):
            hi = 1.0
            while g(hi) < 0 and hi < 1e4:
                hi *= 2
        if g(hi) < 0 or not np.isfinite(g(hi)):
            return np.inf
        return float(optimize.brentq(g, 0.0, hi, xtol=1e-12, rtol=1e-12))

    def max_alpha_tilde(self, cut):
        """Largest alpha~ for which every drop up to the cut stays within the converged FEM range."""
        if self.extrapolate == "eq3":
            return np.inf
        top = cut if cut is not None else 4.0
        # drop x uses the curves on either side of it; the binding one is the largest x
        xs = np.linspace(1e-3, top, 400)
        if self.h0.size == 1:
            return float(np.min(self.alpha_max[0] / xs))
        # the curves a drop needs: the two bracketing it (``stretch`` falls back to their linear blend
        # where an outer curve of the C1 stencil has ended; only one where the drop sits on a shape)
        used = self._linear_weights(xs) != 0
        amax = np.min(np.where(used, self.alpha_max[None, :], np.inf), axis=1)
        return float(np.min(amax / xs))

    def describe(self):
        return {"transform": self.name, "extrapolate": str(self.extrapolate), "fem_h0_over_lc": self.h0.tolist(), "fem_alpha_max": self.alpha_max.tolist()}


def _hermite_slopes(h0):
    """(K, K) matrix S: the slopes d lambda / d h0 at the K shapes h0 are S @ lambda (lambda at the shapes).

    Interior shapes: the slope of the parabola through the shape and its two neighbours (exact for a
    quadratic); the ends: that parabola's slope at the end (one-sided, three points); two shapes: the
    secant (the interpolant is then linear). Linear in the curves, so lambda stays as smooth in alpha as
    the curves are."""
    K = h0.size
    S = np.zeros((K, K))
    if K < 2:
        return S
    d = np.diff(h0)
    if K == 2:
        S[0] = S[1] = np.array([-1.0, 1.0]) / d[0]
        return S

    def secant(k):  # coefficients of (lambda_k+1 - lambda_k) / d_k
        row = np.zeros(K)
        row[k], row[k + 1] = -1.0 / d[k], 1.0 / d[k]
        return row

    for k in range(1, K - 1):
        S[k] = (d[k] * secant(k - 1) + d[k - 1] * secant(k)) / (d[k - 1] + d[k])
    S[0] = ((2 * d[0] + d[1]) * secant(0) - d[0] * secant(1)) / (d[0] + d[1])
    S[-1] = ((2 * d[-1] + d[-2]) * secant(K - 2) - d[-1] * secant(K - 3)) / (d[-1] + d[-2])
    return S


def fem_stretch_table(ds):
    """(h0_over_lc, alpha, lam) from the FEM family dataset, lam NaN where the point is not usable.

    The dataset's variables ``stretch``, ``status`` and ``valid`` over (h0_over_lc, alpha), as the FEM
    curve datasets write them; only status-converged points enter (not_reached and past_limit_point
    do not), and of those only the valid ones (docs/physics.md#range-of-validity; a dataset written
    before validity tracking has no ``valid``, and then every converged point enters), each curve
    up to its first point that is not.
    """
    missing = [name for name in ("stretch", "status") if name not in ds.variables]
    if missing:  # another dataset of the workflow (the shapes, a fit) given in its place
        raise ValueError(f"no {' and no '.join(map(repr, missing))} over (h0_over_lc, alpha): not a FEM family dataset "
                         "(results/fem/lambda_alpha.nc)")
    lam = np.array(ds["stretch"].transpose("h0_over_lc", "alpha").values, dtype=float)
    usable = ds["status"].transpose("h0_over_lc", "alpha").values == STATUS_CONVERGED
    if "valid" in ds:
        usable &= ds["valid"].transpose("h0_over_lc", "alpha").values == 1
    usable = np.cumprod(usable, axis=1).astype(bool)  # each curve up to its first unusable point
    lam = np.where(usable, lam, np.nan)
    return np.asarray(ds["h0_over_lc"].values, float), np.asarray(ds["alpha"].values, float), lam
