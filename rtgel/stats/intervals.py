"""Profile-likelihood intervals of alpha~ at a moving support edge (paper Fig. 4, Eq. 4).

The support of the hair density ends at f(x_max; alpha~), which moves with alpha~, so the likelihood is
not regular there and 2 log LR is not chi2_1. The interval's threshold comes from a local model of the
edge (``lr_threshold``: between chi2_1, regular, and chi2_2, the edge alone) given the estimated ratio of
bulk information to squared edge drift (``edge_information_ratio``); the same model gives the estimate's
O(1/n) bias (``edge_bias``). ``profile_interval`` maximises a 1-D (profile) log-likelihood and cuts its
interval at the edge (and says so). Quantile tables are tabulated once per level and process.
"""

from __future__ import annotations

import numpy as np
from scipy import optimize
from scipy import stats as sps

from .lognormal import TruncatedLogNormal


def _lr_quantile_table(level, n_rho=41, n_mc=20000, seed=20210301):
    """95% (level) quantiles of the local likelihood-ratio statistic at a moving support edge, on a grid of rho.

    Local model near the true alpha~ (s = (alpha~ - alpha~_0) n kappa, n kappa the edge drift): the log-likelihood
    is (Z sqrt(rho) - 1) s - rho s^2 / 2 on s >= -W, Z ~ N(0, 1) from the bulk, W ~ Exp(1) from the largest
    hair, rho = I / (n kappa)^2 the bulk Fisher information over the squared edge drift. 2 log LR is then
    chi2_1 for rho -> inf (regular) and 2 Exp(1) = chi2_2 for rho -> 0 (the edge alone, as for a uniform
    endpoint). Quantiles by Monte Carlo with a fixed seed (deterministic).
    """
    rng = np.random.default_rng(seed)
    z = rng.standard_normal(n_mc)
    w = rng.exponential(size=n_mc)
    log_rho = np.linspace(-4.0, 4.0, n_rho)
    q = np.empty(n_rho)
    bias = np.empty(n_rho)
    for i, lr in enumerate(log_rho):
        rho = 10.0**lr
        b = z * np.sqrt(rho) - 1.0
        s_star = b / rho
        stat = np.where(s_star >= -w, b**2 / rho, -2.0 * b * w - rho * w**2)
        q[i] = np.quantile(stat, level)
        bias[i] = np.mean(np.maximum(s_star, -w))
    return log_rho, q, bias


_LR_TABLES = {}


def lr_threshold(level, rho):
    """Threshold on 2 (l_max - l) for a `level` interval, given the edge/bulk information ratio rho."""
    if not np.isfinite(rho) or rho >= 1e4:
        return float(sps.chi2.ppf(level, 1))
    if rho <= 1e-4:
        return float(sps.chi2.ppf(level, 2))
    log_rho, q, _ = _lr_table(level)
    return float(np.interp(np.log10(rho), log_rho, q))


def _lr_table(level):
    tab = _LR_TABLES.get(level)
    if tab is None:
        tab = _LR_TABLES[level] = _lr_quantile_table(level)
    return tab


def edge_bias(rho):
    """Mean of the maximum-likelihood estimate minus the truth in the local edge model, in units of 1/(n kappa).

    -1 when the edge alone decides (rho -> 0: the estimate is the edge, which lies below the truth),
    0 in the regular limit."""
    if not np.isfinite(rho) or rho >= 1e4:
        return 0.0
    log_rho, _, bias = _lr_table(0.95)
    return float(np.interp(np.log10(max(rho, 1e-4)), log_rho, bias))


def edge_information_ratio(y, a_hat, a_min, transform, mu, sigma, cut, ll):
    """rho = I / (n kappa)^2 at the fit: I the curvature of the (smooth) log-likelihood above the edge,
    n kappa = n p(cut) (d f(cut)/d alpha~) / f'(cut) the rate at which the support edge moves past the
    largest hair (the mean slope of the log-likelihood that the edge induces). Returns (rho, n kappa);
    (inf, inf) when the drift is not positive (the edge does not bind)."""
    n = y.size
    h = 1e-4 * max(a_hat, 1e-3)
    a_c = max(a_hat, a_min * (1 + 1e-9)) + 2 * h
    l0, lp, lm = ll(a_c), ll(a_c + h), ll(a_c - h)
    curv = -(lp - 2 * l0 + lm) / h**2
    c = np.array([cut])
    hx = 1e-6 * cut
    fx = (transform.forward(c + hx, a_c) - transform.forward(c - hx, a_c))[0] / (2 * hx)
    fa = (transform.forward(c, a_c + h) - transform.forward(c, a_c - h))[0] / (2 * h)
    px = float(TruncatedLogNormal(mu, sigma, cut).pdf(cut))
    drift = n * px * fa / fx
    if not (np.isfinite(curv) and np.isfinite(drift)) or drift <= 0:
        return np.inf, np.inf
    rho = float(max(curv, 0.0) / drift**2)
    return rho, float(drift)


def profile_interval(ll, a_min, lo, hi, level, edge_stats):
    """Maximum of a 1-D (profile) log-likelihood ll(alpha~) on [max(lo, alpha~_min), hi] and its interval.

    edge_stats(a_hat) -> (rho, drift) of the local edge model at the estimate (``edge_information_ratio``).
    Returns a dict of the AlphaTildeFit fields (alpha_tilde, ci_low, ci_high, loglik, ci_low_at_edge,
    mle_at_edge, rho_edge, lr_threshold, alpha_tilde_bc). Shared by the fixed and the joint fit.
    """
    a_lo = max(lo, a_min)

    def nll(a):
        v = ll(a)
        return -v if np.isfinite(v) else 1e300

    # The edge itself is feasible (up to round-off); nudge it inside.
    a_lo_in = a_lo * (1 + 1e-9) + 1e-12 if a_min >= lo else a_lo
    res = optimize.minimize_scalar(nll, bounds=(a_lo_in, hi), method="bounded", options={"xatol": 1e-7 * max(1.0, a_lo_in)})
    a_hat, l_hat = float(res.x), -float(res.fun)
    l_edge = ll(a_lo_in)
    mle_at_edge = False
    if np.isfinite(l_edge) and l_edge >= l_hat:
        a_hat, l_hat, mle_at_edge = a_lo_in, l_edge, True
    rho_edge, drift = edge_stats(a_hat)
    a_bc = a_hat - edge_bias(rho_edge) / drift if np.isfinite(drift) else a_hat
    half = 0.5 * lr_threshold(level, rho_edge)

    def excess(a):
        v = ll(a)
        return (l_hat - v if np.isfinite(v) else 1e300) - half

    # upper end
    step = max(0.05 * a_hat, 1e-3)
    b = a_hat + step
    while b < hi and excess(b) < 0:
        step *= 2
        b = a_hat + step
    b = min(b, hi)
    ci_high = float(optimize.brentq(excess, a_hat, b, xtol=1e-9 * max(1.0, a_hat))) if excess(b) >= 0 else float(b)
    # lower end
    if excess(a_lo_in) < 0:
        ci_low, at_edge = float(a_lo), True
    else:
        ci_low, at_edge = float(optimize.brentq(excess, a_lo_in, a_hat, xtol=1e-9 * max(1.0, a_hat))), False
    return dict(
        alpha_tilde=a_hat, ci_low=ci_low, ci_high=ci_high, loglik=l_hat, ci_low_at_edge=at_edge, mle_at_edge=mle_at_edge,
        rho_edge=float(rho_edge), lr_threshold=float(2 * half), alpha_tilde_bc=float(a_bc),
    )
