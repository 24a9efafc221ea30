"""The likelihood of *observed* hair heights: Eq. 4 convolved with a measurement error, plus contamination.

The exact Eq. 4 density (rtgel.stats.hairs) ends at the support edge f(cut; alpha~), so its maximum-likelihood
alpha~ is set by the largest hair (docs/physics.md, "Edge fragility"). Here the likelihood is that of the
observed heights (docs/physics.md, "Observed heights"). In log-height s = ln y,

    p_obs(s) = (1 - w) (p_S * N(0, sigma_m^2))(s) + w q(s),

with p_S the Eq. 4 density of s = ln f(x) (x ~ log-normal cut at the stability limit), convolved with a
multiplicative log-normal measurement error of log-sd sigma_m, and mixed with a contamination component
of weight w. Log-normal rather than Gaussian relative error: heights stay positive, the convolution is a
plain Gaussian one in s, and the two differ by O(sigma_m^2) at the few-percent errors of Fig. 3.
q is uniform in s over [ln(min y / 2), ln(2 max y)] (log-uniform in y), fixed from the data: it is
scale-free like the outliers it absorbs (torn hairs short, hairs holding voids long) and covers every
observation with a margin, and being fixed it carries no parameter of its own.

The convolution p_S * N is a quadrature over the error z = (s - t) / sigma_m: Gauss-Hermite where the
whole error range lies below s_max = ln f(cut), Gauss-Legendre on [(s - s_max)/sigma_m, Z] across the
edge: the cut is the end of the integration range, so p_obs is smooth in alpha~, sigma_m, mu, sigma
and positive beyond the edge, and the fits built on it (rtgel.stats.robust_fits) are regular.
The quadrature runs on grids in s (the bulk, and a finer one across the edge) interpolated at the
hairs, so its cost does not grow with n; ln x(t) and ln dx/dt come from the transform's inverse
(closed form for Eq. 3, the FEM table for the surface) tabulated once per alpha~, and the log-normal
enters analytically, so mu, sigma, w change without recomputing either.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import special
from scipy.interpolate import CubicSpline

from .lognormal import DEFAULT_CUT

#: Largest sigma_m the fits consider: beyond it heights carry almost no information on alpha~.
ERROR_CAP = 0.3

_LOG_SQRT_2PI = 0.5 * math.log(2.0 * math.pi)
_Z_MAX = 7.0  # error range in units of sigma_m: the mass beyond is 3e-12
#: sigma_m at which the joint maximisation is started (the best one is kept, see _Profile._best_start).
_ERROR_STARTS = (0.01, 0.03, 0.09)
_N_GRID = 320  # grid in t for the inverse transform: spline error < 1e-7
_N_BULK, _N_EDGE = 100, 128  # grids in s of the convolved density (interpolation error < 1e-5, checked in the tests)
# Quadrature over the error z ~ N(0, 1): log-density error < 1e-7 for sigma_m <= ERROR_CAP (checked in the tests).
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(20)
_LOG_GL_WEIGHTS = np.log(_GL_WEIGHTS)
_GH_NODES, _GH_WEIGHTS = np.polynomial.hermite_e.hermegauss(10)
_LOG_GH_WEIGHTS = np.log(_GH_WEIGHTS / math.sqrt(2.0 * math.pi))


def log_density_log_height(u, mu, sigma, cut):
    """Log-density of u = ln x for x ~ TruncatedLogNormal(mu, sigma, cut) (rtgel.stats.lognormal): a normal cut at ln cut."""
    lm = 0.0 if cut is None else float(special.log_ndtr((math.log(cut) - mu) / sigma))
    return -0.5 * ((u - mu) / sigma) ** 2 - math.log(sigma) - _LOG_SQRT_2PI - lm


def _lagrange4(x0, h, values, x):
    """Four-point (cubic) Lagrange interpolation of values on the uniform grid x0 + h j at points x."""
    u = (x - x0) / h
    i = np.clip(np.floor(u).astype(int), 1, values.size - 3)
    p = u - i
    v0, v1, v2, v3 = values[i - 1], values[i], values[i + 1], values[i + 2]
    return (-p * (p - 1) * (p - 2) * v0 + 3 * (p + 1) * (p - 1) * (p - 2) * v1 - 3 * (p + 1) * p * (p - 2) * v2 + (p + 1) * p * (p - 1) * v3) / 6.0


def default_contamination_range(y):
    """(min y / 2, 2 max y): the range of the log-uniform contamination, covering every hair with a margin."""
    y = np.asarray(y, dtype=float)
    return 0.5 * float(y.min()), 2.0 * float(y.max())


class ObservedHairLikelihood:
    """Log-likelihood of observed hair heights y under the robust model (module docstring).

    The convolution is computed by quadrature on grids in s (the bulk, and a finer one across the edge
    s_max +- Z sigma_m where the density falls on the scale sigma_m), interpolated at the hairs (cubic
    Lagrange); hairs beyond the edge grid get their own quadrature. The cost does not grow with n. The
    inverse transform is tabulated once per alpha~ and the quadrature nodes once per (alpha~, sigma_m), so
    changing mu, sigma, w costs only the log-normal at the nodes. Heights are in l_c; the likelihood is a
    density in y (comparable with rtgel.stats.hair_loglike). contamination_range: (low, high) of the
    log-uniform contamination in y (default ``default_contamination_range`` of y itself; pass the data's
    range to evaluate the fitted density on another set of heights, e.g. a grid).
    """

    def __init__(self, y, transform, cut=DEFAULT_CUT, contamination_range=None):
        self.y = np.asarray(y, dtype=float).ravel()
        if self.y.size < 2 or not np.all(np.isfinite(self.y)) or np.any(self.y <= 0):
            raise ValueError("need at least two finite, positive hair heights")
        self.s = np.log(self.y)
        self.transform, self.cut = transform, cut
        lo, hi = contamination_range if contamination_range is not None else default_contamination_range(self.y)
        self.contamination_range = (float(lo), float(hi))
        #: ln q of the log-uniform contamination, in s = ln y; -inf outside its range
        self.log_q = np.where((self.y >= lo) & (self.y <= hi), -math.log(math.log(hi / lo)), -np.inf)
        self._t_lo = float(self.s.min()) - _Z_MAX * ERROR_CAP
        self._tables, self._nodes = {}, {}
        self.evaluations = 0

    def _table(self, a):
        """(s_max, spline of (ln x, ln dx/dt)(t)) for alpha~ = a, t = ln y; None where the transform fails."""
        key = float(a)
        if key not in self._tables:
            if self.cut is None:
                s_max = math.inf
                top = float(self.s.max()) + _Z_MAX * ERROR_CAP
            else:
                s_max = top = float(np.log(self.transform.forward(np.array([self.cut]), a)[0]))
            t = np.linspace(min(self._t_lo, top - 1.0), top, _N_GRID)
            yt = np.exp(t)
            x, dxdy = self.transform.inverse(yt, a, self.cut)
            tab = None
            if np.all(np.isfinite(x)) and np.all(x > 0) and np.all(dxdy > 0):
                tab = (s_max, CubicSpline(t, np.column_stack([np.log(x), np.log(dxdy * yt / x)])))
            if len(self._tables) > 64:
                self._tables.clear()
            self._tables[key] = tab
        return self._tables[key]

    def _quadrature_nodes(self, a, sigma_m):
        """[(interpolation or None, blocks)] for (alpha~, sigma_m); None where the transform fails.

        interpolation: (g0, h, hairs on the grid) of one uniform grid; None: the blocks are at the hairs
        themselves. blocks: (rows, ln x at the nodes, log weight + log Jacobian at the nodes)."""
        key = (float(a), float(sigma_m))
        if key not in self._nodes:
            tab = self._table(a)
            pieces = None
            if tab is not None:
                s_max, spline = tab
                ends = [self.s.min(), self.s.max()] if s_max == math.inf else [self.s.min(), s_max - _Z_MAX * sigma_m, s_max + _Z_MAX * sigma_m]
                pieces, covered = [], np.zeros(self.s.shape, bool)
                for (g0, g1), n_grid in zip(zip(ends[:-1], ends[1:]), (_N_BULK, _N_EDGE)):
                    if g1 <= g0:  # sigma_m so large that no hair lies in the bulk
                        continue
                    grid = np.linspace(g0, g1, n_grid)
                    on = (self.s >= g0) & (self.s <= g1) & ~covered
                    covered |= on
                    pieces.append(((g0, grid[1] - g0, on), self._blocks(grid, s_max, spline, sigma_m)))
                if not np.all(covered):  # beyond the edge grid
                    pieces.append(((None, None, ~covered), self._blocks(self.s[~covered], s_max, spline, sigma_m)))
            if len(self._nodes) > 256:
                self._nodes.clear()
            self._nodes[key] = pieces
        return self._nodes[key]

    @staticmethod
    def _blocks(s, s_max, spline, sigma_m):
        """Quadrature over the error z at points s: the whole range (Gauss-Hermite) more than Z sigma_m below
        the edge, the range cut at the edge (Gauss-Legendre on [(s - s_max)/sigma_m, max(Z, . + 4)]) above."""
        inner = s <= s_max - _Z_MAX * sigma_m
        blocks = []
        if np.any(inner):
            t = s[inner, None] - sigma_m * _GH_NODES
            ln_x, ln_jac = np.moveaxis(spline(t), -1, 0)
            blocks.append((inner, ln_x, ln_jac + _LOG_GH_WEIGHTS))
        if not np.all(inner):
            lo = (s[~inner] - s_max) / sigma_m
            half = 0.5 * (np.maximum(_Z_MAX, lo + 4.0) - lo)
            z = half[:, None] * (_GL_NODES + 1.0) + lo[:, None]
            ln_x, ln_jac = np.moveaxis(spline(s[~inner, None] - sigma_m * z), -1, 0)
            blocks.append((~inner, ln_x, ln_jac + np.log(half)[:, None] + _LOG_GL_WEIGHTS - 0.5 * z * z - _LOG_SQRT_2PI))
        return blocks

    def log_convolved(self, a, mu, sigma, sigma_m):
        """ln (p_S * N(0, sigma_m^2))(s_i) per hair: the error-convolved Eq. 4 density of s = ln y."""
        self.evaluations += 1
        pieces = self._quadrature_nodes(a, sigma_m)
        if pieces is None:
            return np.full(self.s.shape, -np.inf)
        out = np.empty(self.s.shape)
        for (g0, h, on), blocks in pieces:
            values = np.empty(blocks[0][0].shape)
            for rows, ln_x, base in blocks:
                terms = base + log_density_log_height(ln_x, mu, sigma, self.cut)
                m = terms.max(axis=1)
                values[rows] = m + np.log(np.sum(np.exp(terms - m[:, None]), axis=1))
            out[on] = values if g0 is None else _lagrange4(g0, h, values, self.s[on])
        return out

    def log_components(self, a, mu, sigma, sigma_m, w):
        """(ln (1 - w) p_conv(s_i), ln w q) in s: the two parts of the mixture per observation."""
        with np.errstate(divide="ignore"):
            return math.log1p(-w) + self.log_convolved(a, mu, sigma, sigma_m), (math.log(w) if w > 0 else -math.inf) + self.log_q

    def loglike(self, a, mu, sigma, sigma_m, w):
        """The log-likelihood of the heights: sum of ln p_obs, as a density in y."""
        lc, lq = self.log_components(a, mu, sigma, sigma_m, w)
        return float(np.sum(np.logaddexp(lc, lq)) - np.sum(self.s))

    def logpdf(self, a, mu, sigma, sigma_m, w):
        """ln p_obs per height, as a density in y: the fitted density of the observed heights."""
        lc, lq = self.log_components(a, mu, sigma, sigma_m, w)
        return np.logaddexp(lc, lq) - self.s

    def contamination_posterior(self, a, mu, sigma, sigma_m, w):
        """Posterior probability that each hair comes from the contamination component."""
        lc, lq = self.log_components(a, mu, sigma, sigma_m, w)
        return np.exp(lq - np.logaddexp(lc, lq))

