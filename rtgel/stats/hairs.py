"""The hair heights: the truncated log-normal of the drops pushed through the transform (paper Eq. 4).

A drop of height x = h0/l_c becomes a hair of height y = f(x; alpha~); the hair density is

    P(y) = LN(f^{-1}(y)) |d f^{-1}/dy| / Phi_LN(x_max)   for y <= f(x_max),   0 above,    (Eq. 4)

i.e. the transformed *truncated* log-normal (docs/physics.md, the truncation). Its support ends at
f(x_max; alpha~), which moves with the fitted parameter: the likelihood is -inf for every alpha~ below
alpha~_min, the value at which the largest hair comes from a drop exactly at the limit.
"""

from __future__ import annotations

import numpy as np

from .. import model
from .lognormal import DEFAULT_CUT, PAPER_MU, PAPER_SIGMA, TruncatedLogNormal, beyond_cut, sample_loglike
from .transforms import Eq3Transform


class HairDistribution:
    """Distribution of hair heights y = h/l_c of Eq. 4: the truncated log-normal pushed through f(.; alpha~).

    scipy.stats-like: pdf, logpdf, cdf, sf, ppf, rvs, support, loglike. ``transform`` defaults to
    Eq. 3 with ``beta``; ``cut=None`` drops the truncation at the stability limit (the paper's plain
    Eq. 4).
    """

    def __init__(self, alpha_tilde, beta=model.PAPER_BETA, mu=PAPER_MU, sigma=PAPER_SIGMA, cut=DEFAULT_CUT, transform=None):
        if not alpha_tilde >= 0:
            raise ValueError(f"alpha_tilde must be >= 0, got {alpha_tilde}")
        self.alpha_tilde = float(alpha_tilde)
        self.transform = transform if transform is not None else Eq3Transform(beta)
        self.initial = TruncatedLogNormal(mu, sigma, cut)
        self.cut = cut

    def support(self):
        if self.cut is None:
            return 0.0, np.inf
        return 0.0, float(self.transform.forward(np.array([self.cut]), self.alpha_tilde)[0])

    def logpdf(self, y):
        y = np.asarray(y, dtype=float)
        pos = y > 0
        ys = np.where(pos, y, 1.0)
        x, dxdy = self.transform.inverse(ys, self.alpha_tilde, self.cut)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = self.initial.logpdf(x) + np.log(dxdy)
        out = np.where(pos & np.isfinite(out), out, -np.inf)
        return out[()] if out.ndim == 0 else out

    def pdf(self, y):
        return np.exp(self.logpdf(y))

    def cdf(self, y):
        y = np.asarray(y, dtype=float)
        x, _ = self.transform.inverse(np.where(y > 0, y, 1.0), self.alpha_tilde, self.cut)
        out = np.where(y > 0, self.initial.cdf(x), 0.0)
        return out[()] if out.ndim == 0 else out

    def sf(self, y):
        return 1.0 - self.cdf(y)

    def ppf(self, q):
        return self.transform.forward(np.asarray(self.initial.ppf(q)), self.alpha_tilde)

    def rvs(self, size=None, random_state=None):
        """Hair heights: truncated log-normal drops, each stretched by the transform."""
        return self.transform.forward(np.asarray(self.initial.rvs(size, random_state)), self.alpha_tilde)

    def loglike(self, y):
        return float(np.sum(self.logpdf(y)))


def drops_of_hairs(y, alpha_tilde, transform, cut):
    """(x, dx/dy) of the drops the hairs y came from at alpha~, or None when some hair lies off the support
    (no drop below the cut stretches to it, or the transform does not cover it)."""
    x, dxdy = transform.inverse(y, alpha_tilde, cut)
    if not np.all(np.isfinite(x)) or np.any(dxdy <= 0) or np.any(x <= 0) or np.any(beyond_cut(x, cut)):
        return None
    return x, dxdy


def hair_loglike(y, alpha_tilde, transform, mu, sigma, cut=DEFAULT_CUT):
    """Log-likelihood of hair heights y for one alpha~ (Eq. 4, with the Jacobian and the cut); fast path."""
    drops = drops_of_hairs(y, alpha_tilde, transform, cut)
    if drops is None:
        return -np.inf
    x, dxdy = drops
    return sample_loglike(np.log(x), mu, sigma, cut, np.sum(np.log(dxdy)))
