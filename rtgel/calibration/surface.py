"""The stretch surfaces lambda(h0/l_c, alpha) a drop fit or a process design reads (paper Figs. 2C, 3, Eq. 3).

``FemSurface``: the FEM family (results/fem/lambda_alpha.nc, rtgel.fem) interpolated in h0/l_c and alpha, with
the FEM's stable reach (the last converged alpha of each drop; docs/physics.md). ``Eq3Surface``: Eq. 3 with each
drop's own beta from its Young-Laplace shape (Eq. 2), no reach. Both have the transform interface of
rtgel.stats (forward, max_alpha_tilde, describe) so rtgel.stats.HairDistribution takes them. Lengths in l_c.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import CubicSpline, PchipInterpolator

from .. import model, stats
from ..datasets import read_dataset


class FemSurface:
    """The FEM stretch surface lambda(h0/l_c, alpha) of the shape family (Fig. 3), from converged points only.

    Along each computed drop h0_j, lambda_j(alpha) is a monotone cubic (PCHIP) through its converged points,
    from lambda(0) = 1. Across drops it is a not-a-knot cubic spline in h0/l_c through the drops converged at
    that alpha. rtgel.stats.SurfaceTransform blends linearly in h0 instead: against a direct FEM run at
    h0 = 0.875 l_c (between members) that blend is 0.55% off, this spline 0.19% (tests/test_calibration.py).
    SurfaceTransform keeps its numbers (the hair fits of rtgel.stats depend on them); drop fits and process
    design use this class. The surface is tabulated once on a fine grid (TABLE_STEPS) and read bilinearly,
    which adds < 0.001% and makes a fit's thousands of evaluations cheap. A drop between h0_j and h0_j+1 is
    within the FEM's stable reach up to alpha_reach = min(alpha_max_j, alpha_max_j+1), the largest converged
    alphas of the two (a member: its own); NaN beyond. Heights are clamped to the family's range.
    """

    name = "fem"
    #: (h0/l_c, alpha) spacing of the table: 1/25 and 1/10 of the default family's, so bilinear reading adds < 1e-5.
    TABLE_STEPS = (0.01, 0.025)

    def __init__(self, h0_over_lc, alpha, lam):
        h0, alpha, lam = (np.asarray(v, dtype=float) for v in (h0_over_lc, alpha, lam))
        if h0.size < 2 or alpha.size < 2:
            raise ValueError(f"an FEM family needs at least two drops and two alphas to interpolate between, got "
                             f"{h0.size} drop{'s' * (h0.size != 1)} and {alpha.size} alpha{'s' * (alpha.size != 1)}")
        order = np.argsort(h0)
        self.h0, lam = h0[order], lam[order]
        curves, alpha_max = zip(*(self._along_alpha(alpha, row) for row in lam))
        self.alpha_max = np.array(alpha_max)
        n_x = int(math.ceil((self.h0[-1] - self.h0[0]) / self.TABLE_STEPS[0])) + 1
        n_a = int(math.ceil(self.alpha_max.max() / self.TABLE_STEPS[1])) + 1
        self._x, self._a = np.linspace(self.h0[0], self.h0[-1], n_x), np.linspace(0.0, self.alpha_max.max(), n_a)
        on_grid = np.stack([c(np.minimum(self._a, top)) for c, top in zip(curves, self.alpha_max)])
        self._table = np.empty((n_x, n_a))
        # the drops converged at an alpha change only at the alpha_max_j: one cardinal spline per band of alpha
        bands = np.unique(self.alpha_max)
        band = np.searchsorted(bands, self._a)
        for b in np.unique(band):
            members = self.alpha_max >= bands[b]
            cols = band == b
            self._table[:, cols] = self._cardinal(self.h0[members], self._x) @ on_grid[members][:, cols]

    @staticmethod
    def _along_alpha(alpha, row):
        """(PCHIP of lambda(alpha) through the converged points from lambda(0) = 1, the last converged alpha)."""
        ok = np.isfinite(row) & (alpha >= 0)
        a, lm = alpha[ok], row[ok]
        if a.size == 0 or a.min() > 0:
            a, lm = np.concatenate([[0.0], a]), np.concatenate([[1.0], lm])
        return PchipInterpolator(a, lm, extrapolate=False), a.max()

    @staticmethod
    def _cardinal(h, x):
        """Weights w_j(x) of the not-a-knot cubic spline through nodes h: spline(x) = sum_j w_j(x) v_j."""
        if h.size >= 4:
            return CubicSpline(h, np.eye(h.size), axis=0)(x)
        if h.size >= 2:
            return np.stack([np.interp(x, h, b) for b in np.eye(h.size)], axis=-1)
        return np.ones((x.size, 1))

    @classmethod
    def from_file(cls, path):
        """The surface of a FEM family dataset (results/fem/lambda_alpha.nc: stretch and status); a ValueError
        naming the file if it holds no surface."""
        try:
            return cls(*stats.fem_stretch_table(read_dataset(path)))
        except ValueError as exc:
            raise ValueError(f"{path}: {exc}") from None

    @property
    def h0_range(self):
        return float(self.h0[0]), float(self.h0[-1])

    def reach_alpha(self, x):
        """Largest alpha within the converged FEM range for drops of height x = h0/l_c."""
        xc = np.clip(np.asarray(x, dtype=float), self.h0[0], self.h0[-1])
        j = np.clip(np.searchsorted(self.h0, xc, side="right") - 1, 0, self.h0.size - 2)
        between = np.minimum(self.alpha_max[j], self.alpha_max[j + 1])
        at_upper = np.where(xc == self.h0[j + 1], self.alpha_max[j + 1], between)
        return np.where(xc == self.h0[j], self.alpha_max[j], at_upper)

    def stretch(self, x, alpha):
        """lambda at heights x and accelerations alpha (broadcast); NaN beyond the reach or below alpha = 0."""
        x, alpha = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(alpha, dtype=float))
        xc = np.clip(x, self.h0[0], self.h0[-1])
        fx = (xc - self._x[0]) / (self._x[1] - self._x[0])
        fa = np.clip(alpha, 0.0, self._a[-1]) / (self._a[1] - self._a[0])
        i = np.minimum(fx.astype(int), self._x.size - 2)
        k = np.minimum(fa.astype(int), self._a.size - 2)
        wx, wa = fx - i, fa - k
        T = self._table
        lam = (1 - wx) * ((1 - wa) * T[i, k] + wa * T[i, k + 1]) + wx * ((1 - wa) * T[i + 1, k] + wa * T[i + 1, k + 1])
        return np.where((alpha > self.reach_alpha(xc)) | (alpha < 0), np.nan, lam)

    def forward(self, x, alpha_tilde):
        """Hair height y = x lambda(x, alpha~ x) of Eq. 4 (the transform interface of rtgel.stats)."""
        x = np.asarray(x, dtype=float)
        return x * self.stretch(x, alpha_tilde * x)

    def reach_limit(self, cut):
        """(largest alpha~ keeping every drop up to the cut within the reach, the drop h0/l_c that binds, its reach alpha)."""
        xs = np.linspace(self.h0[0], min(cut, self.h0[-1]), 800)
        ratio = self.reach_alpha(xs) / xs
        k = int(np.argmin(ratio))
        return float(ratio[k]), float(xs[k]), float(self.reach_alpha(xs[k]))

    def max_alpha_tilde(self, cut):
        """Largest alpha~ at which every drop up to the cut stays within the reach (alpha = alpha~ x)."""
        return self.reach_limit(cut)[0]

    def beyond_reach(self, alpha_tilde, cut):
        """Why alpha~ is beyond the reach: the binding drop and the alpha it would need."""
        top, x, a = self.reach_limit(cut)
        return (f"alpha~ = {alpha_tilde:.4g} is beyond the FEM's stable reach alpha~ <= {top:.4g}: the drop h0/l_c = {x:.3g} "
                f"would need alpha = {alpha_tilde * x:.4g}, past the last converged FEM point there (alpha = {a:.4g})")

    def describe(self):
        return {"model": self.name, "fem_h0_over_lc": self.h0.tolist(), "fem_alpha_max": self.alpha_max.tolist()}


class Eq3Surface:
    """Eq. 3 with each drop's own beta = z_c/h0 of its Young-Laplace shape (Eq. 2), PCHIP in h0/l_c (as
    rtgel.stats.interpolate_in_h0, built once here because a fit evaluates it at every row); no reach."""

    name = "eq3"

    def __init__(self, h0_over_lc, beta):
        order = np.argsort(h0_over_lc)
        self.h0 = np.asarray(h0_over_lc, dtype=float)[order]
        self._beta = np.asarray(beta, dtype=float)[order]
        self._interp = PchipInterpolator(self.h0, self._beta, extrapolate=True) if self.h0.size > 2 else None

    @classmethod
    def from_file(cls, path):
        """beta(h0/l_c) of a dataset with a beta variable: the shapes (results/shapes/shapes.nc) or the FEM family."""
        ds = read_dataset(path)
        missing = [name for name in ("h0_over_lc", "beta") if name not in ds.variables]
        if missing:
            raise ValueError(f"{path}: no {' and no '.join(map(repr, missing))}, so no beta(h0/l_c): give the shapes "
                             "(results/shapes/shapes.nc) or the FEM family's dataset")
        return cls(ds["h0_over_lc"].values, ds["beta"].values)

    @classmethod
    def constant(cls, beta=model.PAPER_BETA, cut=stats.DEFAULT_CUT):
        """One beta for every drop up to the cut: the paper's Fig. 4 model."""
        return cls([0.0, cut], [beta, beta])

    @property
    def h0_range(self):
        return float(self.h0[0]), float(self.h0[-1])

    def beta(self, x):
        x = np.asarray(x, dtype=float)
        return self._interp(x) if self._interp is not None else np.interp(x, self.h0, self._beta)

    def reach_alpha(self, x):
        return np.full(np.shape(x), np.inf)

    def stretch(self, x, alpha):
        return model.stretch(np.maximum(alpha, 0.0), self.beta(x))

    def forward(self, x, alpha_tilde):
        x = np.asarray(x, dtype=float)
        return x * self.stretch(x, alpha_tilde * x)

    def max_alpha_tilde(self, cut):
        return math.inf

    def describe(self):
        return {"model": self.name, "beta_h0_over_lc": self.h0.tolist(), "beta": self._beta.tolist()}
