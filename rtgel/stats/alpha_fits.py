"""Maximum-likelihood alpha~ of one stretched pattern (paper Eq. 4, Fig. 4B-D), and G from it.

alpha~ is fitted either with mu, sigma held fixed (``fit_alpha_tilde``: taken as exact) or jointly with
them from the initial drops and the hairs (``fit_alpha_tilde_joint``: ell = ell_initial(mu, sigma | drops)
+ ell_hairs(alpha~, mu, sigma | hairs), alpha~'s interval from the profile likelihood), which carries the
initial fit's error into alpha~ and G. Both cut the interval at the support edge alpha~_min
(rtgel.stats.intervals). G follows from alpha~ = rho g_eff l_c / G.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np
from scipy import stats as sps

from .. import model
from .hairs import HairDistribution, drops_of_hairs, hair_loglike
from .intervals import edge_information_ratio, profile_interval
from .lognormal import (
    DEFAULT_CUT,
    PAPER_MU,
    PAPER_SIGMA,
    check_drops,
    check_heights,
    loglike_from_objective,
    require_spread,
    sample_loglike,
    truncated_normal_ml,
)
from .transforms import Eq3Transform

_NAN = float("nan")


@dataclass(frozen=True)
class AlphaTildeFit:
    """Maximum-likelihood alpha~ of one stretched pattern, with its profile-likelihood interval.

    ci_low_at_edge: the interval's lower end is the support edge alpha~_min (the likelihood is -inf
    below it), not a crossing of the threshold. rho_edge: bulk information over squared edge drift
    (0: the edge decides, inf: regular); lr_threshold: the threshold on 2 (l_max - l) it implies
    (chi2_1 quantile when regular, up to the chi2_2 one). alpha_tilde_bc: the estimate with the
    edge's O(1/n) downward bias removed (local model); the MLE itself lies at or above the edge, which
    lies below the truth.
    """

    alpha_tilde: float
    ci_low: float
    ci_high: float
    level: float
    loglik: float
    aic: float
    n: int
    alpha_tilde_min: float
    ci_low_at_edge: bool
    mle_at_edge: bool
    ks_statistic: float
    ks_pvalue: float
    transform: dict = field(default_factory=dict)
    rho_edge: float = _NAN
    lr_threshold: float = _NAN
    alpha_tilde_bc: float = _NAN
    mu: float = PAPER_MU
    sigma: float = PAPER_SIGMA
    cut: float | None = DEFAULT_CUT
    #: 'fixed': mu, sigma held at given values (hairs only); 'joint': mu, sigma fitted to drops and hairs together,
    #: the alpha~ interval from the profile likelihood (mu, sigma re-maximised at each alpha~).
    method: str = "fixed"
    #: joint fit: standard errors of mu, sigma (observed information of drops + hairs, alpha~ at its estimate),
    #: the number of drops, and the two parts of loglik (drops, hairs) at the estimate.
    mu_se: float = _NAN
    sigma_se: float = _NAN
    n_drops: int = 0
    loglik_drops: float = _NAN
    loglik_hairs: float = _NAN

    @classmethod
    def failed(cls, *, n, level, alpha_tilde_min, transform, cut, method="fixed", mu=_NAN, sigma=_NAN, n_drops=0):
        """The fit of a pattern no alpha~ within the bounds can produce (alpha~_min beyond the upper bound, or
        past the transform's range): every estimate NaN, log-likelihood -inf."""
        return cls(
            alpha_tilde=_NAN, ci_low=_NAN, ci_high=_NAN, level=level, loglik=-np.inf, aic=np.inf, n=n,
            alpha_tilde_min=alpha_tilde_min, ci_low_at_edge=False, mle_at_edge=False, ks_statistic=_NAN,
            ks_pvalue=_NAN, transform=transform, mu=mu, sigma=sigma, cut=cut, method=method, n_drops=n_drops,
        )

    @property
    def k(self):
        """Number of fitted parameters (AIC): alpha~, plus mu and sigma in the joint fit."""
        return 3 if self.method == "joint" else 1

    @property
    def interval_one_sided(self):
        """True when the estimate itself sits at the support edge alpha~_min: then the interval's low end is the
        estimate (nothing below alpha~_min is possible) and only its high end is a likelihood crossing, so the
        interval of G = c / alpha~ has G_high = G."""
        return bool(self.mle_at_edge and self.ci_low_at_edge)

    @property
    def beta(self):
        return self.transform.get("beta", _NAN)

    def as_dict(self):
        d = asdict(self)
        d["transform"] = dict(self.transform)
        return d


def _support_bounds(y, transform, cut, bounds):
    """(lower bound, upper bound within the transform's range, support edge alpha~_min)."""
    lo, hi = float(bounds[0]), float(bounds[1])
    hi = min(hi, transform.max_alpha_tilde(cut) * (1 - 1e-9))
    a_min = transform.alpha_tilde_for_edge(float(y.max()), cut) if cut is not None else 0.0
    return lo, hi, float(a_min)


def _ks_test(y, alpha_tilde, mu, sigma, cut, transform):
    """KS statistic and p-value of the hairs against the fitted Eq. 4 distribution (optimistic:
    the parameters were fitted to the same hairs)."""
    dist = HairDistribution(alpha_tilde, mu=mu, sigma=sigma, cut=cut, transform=transform)
    t = sps.kstest(y, dist.cdf)
    return float(t.statistic), float(t.pvalue)


def fit_alpha_tilde(
    y,
    beta=model.PAPER_BETA,
    mu=PAPER_MU,
    sigma=PAPER_SIGMA,
    cut=DEFAULT_CUT,
    transform=None,
    level=0.95,
    bounds=(1e-3, 60.0),
    ks=True,
) -> AlphaTildeFit:
    """Maximum-likelihood alpha~ of hair heights y = h/l_c (Eq. 4), mu, sigma and beta held fixed.

    1-D bounded maximisation of the log-likelihood over [max(lower bound, alpha~_min), upper bound];
    alpha~_min is the support edge (the largest hair from a drop exactly at the cut). The interval is
    {alpha~ >= alpha~_min : 2 (l_max - l(alpha~)) <= q}, found by root bracketing on each side; on the
    low side it stops at alpha~_min when the threshold is not crossed before it (ci_low_at_edge).
    Because the support moves with alpha~, 2 log LR is not chi2_1: q is the `level` quantile of the
    local edge model (``lr_threshold``), between chi2_1 (regular) and chi2_2 (edge-dominated), from the
    estimated information ratio rho (``edge_information_ratio``). With the plain chi2_1 threshold the
    coverage of a nominal 95% interval is 91-94% on n = 380 (measured); with q it is 95%.
    AIC = 2 k - 2 l with k = 1 (alpha~ is the only parameter fitted to the hairs).

    mu, sigma are taken as exact. When they are themselves estimates (a fitted initial pattern), their
    error is not propagated and the interval is too narrow: use ``fit_alpha_tilde_joint`` with the drops.
    """
    y = check_heights(y, "hair heights")
    transform = transform if transform is not None else Eq3Transform(beta)
    lo, hi, a_min = _support_bounds(y, transform, cut, bounds)
    if not max(lo, a_min) < hi:
        return AlphaTildeFit.failed(n=y.size, level=level, alpha_tilde_min=a_min, transform=transform.describe(), mu=mu, sigma=sigma, cut=cut)

    def ll(a):
        return hair_loglike(y, a, transform, mu, sigma, cut)

    def edge_stats(a_hat):
        if cut is None:
            return np.inf, np.inf
        return edge_information_ratio(y, a_hat, a_min, transform, mu, sigma, cut, ll)

    r = profile_interval(ll, a_min, lo, hi, level, edge_stats)
    ks_stat, ks_p = _ks_test(y, r["alpha_tilde"], mu, sigma, cut, transform) if ks else (_NAN, _NAN)
    return AlphaTildeFit(
        n=y.size, level=level, aic=2.0 - 2.0 * r["loglik"], alpha_tilde_min=a_min, ks_statistic=ks_stat, ks_pvalue=ks_p,
        transform=transform.describe(), mu=mu, sigma=sigma, cut=cut, method="fixed", loglik_hairs=r["loglik"], **r,
    )


class JointLikelihood:
    """ell(alpha~, mu, sigma) = ell_initial(mu, sigma | drops) + ell_hairs(alpha~, mu, sigma | hairs) and its profile.

    The drops and the hairs are independent samples of the same truncated log-normal (different drops: those of
    the initial pattern and those that became hairs). The inverse transform x(y; alpha~) does not involve mu,
    sigma, so at fixed alpha~ the hairs are a sample x_i(alpha~) of the drop law, and
    ell = [truncated log-normal log-likelihood of drops and x_i(alpha~) pooled] + sum log dx_i/dy_i.
    The profile ell_p(alpha~) = max over (mu, sigma) is therefore a truncated log-normal fit of the pooled
    sample (``truncated_normal_ml``, warm-started from the previous alpha~).
    """

    def __init__(self, y, drops, transform, cut=DEFAULT_CUT, mu0=None, sigma0=None):
        self.y = check_heights(y, "hair heights")
        self.transform, self.cut = transform, cut
        self._log_drops = require_spread(np.log(check_drops(drops, cut)))
        lx0 = self._log_drops
        self.n_drops = lx0.size
        self._d1, self._d2 = float(lx0.sum()), float(np.dot(lx0, lx0))
        self._L = None if cut is None else math.log(cut)
        #: drops and hairs pooled: the sample size of the profile's (mu, sigma) fit
        self.n_pooled = self.n_drops + self.y.size
        if mu0 is None or sigma0 is None:  # the drops' own truncated fit, from their uncut moments
            m = self._d1 / self.n_drops
            s = math.sqrt(max(self._d2 / self.n_drops - m * m, 1e-12))
            mu0, sigma0, _, _ = truncated_normal_ml(self.n_drops, self._d1, self._d2, self._L, m, s)
        self._start = (float(mu0), float(sigma0))
        self._warm = self._start
        self.evaluations = 0

    def profile_point(self, a):
        """(ell_p(alpha~), mu_hat(alpha~), sigma_hat(alpha~), per-sample Hessian in (mu, sigma)); -inf off the support."""
        self.evaluations += 1
        drops = drops_of_hairs(self.y, a, self.transform, self.cut)
        if drops is None:
            return -np.inf, np.nan, np.nan, None
        x, dxdy = drops
        lx = np.log(x)
        S1, S2 = self._d1 + float(lx.sum()), self._d2 + float(np.dot(lx, lx))
        try:
            mu, s, f, H = truncated_normal_ml(self.n_pooled, S1, S2, self._L, *self._warm)
        except (OverflowError, ValueError, ZeroDivisionError):
            mu, s, f, H = truncated_normal_ml(self.n_pooled, S1, S2, self._L, *self._start)
        if not (np.isfinite(f) and s > 0):
            return -np.inf, np.nan, np.nan, None
        self._warm = (mu, s)
        ll = loglike_from_objective(self.n_pooled, S1, f) + float(np.sum(np.log(dxdy)))
        return float(ll), mu, s, H

    def profile(self, a):
        return self.profile_point(a)[0]

    def loglike(self, a, mu, sigma):
        """The full ell(alpha~, mu, sigma) and its parts (drops, hairs)."""
        l_drops = sample_loglike(self._log_drops, mu, sigma, self.cut)
        l_hairs = hair_loglike(self.y, a, self.transform, mu, sigma, self.cut)
        return float(l_drops + l_hairs), float(l_drops), float(l_hairs)


def fit_alpha_tilde_joint(
    y,
    drops,
    beta=model.PAPER_BETA,
    cut=DEFAULT_CUT,
    transform=None,
    level=0.95,
    bounds=(1e-3, 60.0),
    ks=True,
) -> AlphaTildeFit:
    """Joint maximum likelihood of (alpha~, mu, sigma) from the initial drops and the hairs, alpha~ by its profile.

    ell(alpha~, mu, sigma) = ell_initial(mu, sigma | drops) + ell_hairs(alpha~, mu, sigma | hairs) (``JointLikelihood``).
    The estimate maximises the profile ell_p(alpha~) = max_{mu, sigma} ell; the interval is
    {alpha~ >= alpha~_min : 2 (ell_p,max - ell_p(alpha~)) <= q} with the support-edge calibration of
    ``fit_alpha_tilde``: q from the local edge model with rho = I_p / (n kappa)^2, I_p the curvature of the
    profile (the efficient information of alpha~, mu and sigma free) and n kappa the edge drift at the fitted
    mu, sigma (the edge f(cut; alpha~) does not move with mu, sigma, and their scores have mean zero, so the
    profile's drift is the same as the fixed one's). Unlike the fixed fit, the interval carries the error of
    mu, sigma. mu_se, sigma_se: observed information of the pooled sample with alpha~ at its estimate.
    AIC = 2 k - 2 loglik with k = 3 and loglik = ell at the joint estimate (drops + hairs; loglik_hairs is
    the hair part alone).
    """
    y = check_heights(y, "hair heights")
    transform = transform if transform is not None else Eq3Transform(beta)
    J = JointLikelihood(y, drops, transform, cut)
    lo, hi, a_min = _support_bounds(y, transform, cut, bounds)
    if not max(lo, a_min) < hi:
        return AlphaTildeFit.failed(n=y.size, level=level, alpha_tilde_min=a_min, transform=transform.describe(), cut=cut, method="joint", n_drops=J.n_drops)

    def edge_stats(a_hat):
        _, mu, s, _ = J.profile_point(a_hat)
        if cut is None:
            return np.inf, np.inf
        return edge_information_ratio(y, a_hat, a_min, transform, mu, s, cut, J.profile)

    r = profile_interval(J.profile, a_min, lo, hi, level, edge_stats)
    _, mu, s, H = J.profile_point(r["alpha_tilde"])
    try:
        cov = np.linalg.inv(J.n_pooled * H)
        mu_se, s_se = float(np.sqrt(cov[0, 0])), float(np.sqrt(cov[1, 1]))
    except (np.linalg.LinAlgError, TypeError):
        mu_se = s_se = _NAN
    _, l_drops, l_hairs = J.loglike(r["alpha_tilde"], mu, s)
    ks_stat, ks_p = _ks_test(y, r["alpha_tilde"], mu, s, cut, transform) if ks else (_NAN, _NAN)
    return AlphaTildeFit(
        n=y.size, level=level, aic=6.0 - 2.0 * r["loglik"], alpha_tilde_min=a_min, ks_statistic=ks_stat, ks_pvalue=ks_p,
        transform=transform.describe(), mu=float(mu), sigma=float(s), cut=cut, method="joint", mu_se=mu_se, sigma_se=s_se,
        n_drops=J.n_drops, loglik_drops=l_drops, loglik_hairs=l_hairs, **r,
    )


def shear_modulus(alpha_tilde, rho_kg_per_m3, g_eff_m_per_s2, lc_m):
    """G = rho g_eff l_c / alpha~ (Pa); monotone, so the alpha~ interval maps onto G's (ends swapped)."""
    return rho_kg_per_m3 * g_eff_m_per_s2 * lc_m / np.asarray(alpha_tilde, dtype=float)


def shear_modulus_interval(fit: AlphaTildeFit, rho_kg_per_m3, g_eff_m_per_s2, lc_m):
    """(G, G_low, G_high) in Pa from an alpha~ fit."""
    c = rho_kg_per_m3 * g_eff_m_per_s2 * lc_m
    with np.errstate(divide="ignore"):
        return float(c / fit.alpha_tilde), float(c / fit.ci_high), float(c / fit.ci_low) if fit.ci_low > 0 else float("inf")
