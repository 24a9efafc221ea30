"""The initial drops: a log-normal of x = h0/l_c cut at the stability limit (paper Fig. 4A).

Drops above the stability limit x_max ~ 2.1528 drip, so the observed drop heights follow LN(mu, sigma)
(SciPy: lognorm(s=sigma, scale=e^mu)) conditioned on x <= x_max (docs/physics.md, the truncation).
Every part of the statistics that needs the truncated log-normal's log-likelihood or its cut test takes
it from here:

- ``log_mass_below``: the truncation term log Phi((log x_max - mu) / sigma);
- ``beyond_cut``: which heights lie above the cut (with a relative slack for round-off);
- the log-likelihood in the three arrangements its users need: per height (``lognormal_logpdf``, the
  density), of a sample given its logs (``sample_loglike``, with the Jacobian of the hair transform when
  the sample comes from hairs), and from the sample's sufficient statistics (``truncated_normal_ml`` and
  ``loglike_from_objective``, the joint fit's profile). They are the same function of (mu, sigma); each
  keeps the order of its floating-point operations, since the recorded fits depend on it to the last bit.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy import optimize, special
from scipy import stats as sps

#: The stability limit h0/l_c of the pendant drops: pendant.stability_limit().h0 at the default ODE
#: tolerance 1e-10, as computed once. A constant here so that the statistics do not solve the
#: Young-Laplace family on import. It is good to about 5e-7 relative, not to its last digits: the
#: limit is a volume maximum, where V is flat, so the place of the maximum is only as precise as the
#: square root of the error in V. Recomputed, it moves by up to 4e-7 between ODE tolerances 1e-8 and
#: 1e-12 and by 1e-7 from one processor to another (docs/physics.md#stability-limit); the tests
#: check the constant against the computation to that accuracy.
DEFAULT_CUT = 2.152814836373488

#: The paper's initial distribution (Fig. 4A): mu, sigma of log(h0/l_c).
PAPER_MU = 0.034
PAPER_SIGMA = 0.36

LOG_SQRT_2PI = 0.5 * np.log(2.0 * np.pi)
#: Relative slack on the support edge, so a drop recovered at x_max up to round-off is not "beyond" it.
EDGE_RTOL = 1e-10


def log_mass_below(cut, mu, sigma):
    """log Phi((log cut - mu) / sigma): the log of the log-normal mass kept by the cut (0 if no cut)."""
    if cut is None:
        return 0.0
    return float(special.log_ndtr((np.log(cut) - mu) / sigma))


def beyond_cut(x, cut):
    """True where a drop height lies above the cut (up to round-off); all False without a cut."""
    if cut is None:
        return np.zeros(np.shape(x), dtype=bool)
    return np.asarray(x) > cut * (1 + EDGE_RTOL)


def lognormal_logpdf(x, mu, sigma):
    """log LN(x; mu, sigma) per height (no truncation term)."""
    lx = np.log(x)
    return -lx - np.log(sigma) - LOG_SQRT_2PI - 0.5 * ((lx - mu) / sigma) ** 2


def sample_loglike(lx, mu, sigma, cut, log_jacobian=0.0):
    """Truncated log-normal log-likelihood of a sample given its logs lx = log x, plus a log-Jacobian.

    sum log LN(x_i) + log_jacobian - n log Phi(cut): for hairs log_jacobian = sum log |dx/dy| (Eq. 4).
    """
    n = lx.size
    return float(
        -np.sum(lx) - n * (np.log(sigma) + LOG_SQRT_2PI) - 0.5 * np.sum(((lx - mu) / sigma) ** 2)
        + log_jacobian - n * log_mass_below(cut, mu, sigma)
    )


def loglike_from_objective(n, sum_log, f):
    """Log-likelihood of n heights with sum of logs `sum_log` from the per-sample objective f of
    ``truncated_normal_ml`` (the normal log-likelihood of the logs, less the change of variable)."""
    return -n * (f + LOG_SQRT_2PI) - sum_log


def check_heights(x, name="heights"):
    """Heights as a flat float array: at least two, all finite and positive."""
    x = np.asarray(x, dtype=float).ravel()
    if x.size < 2:
        raise ValueError(f"need at least two {name}, got {x.size}")
    if not np.all(np.isfinite(x)) or np.any(x <= 0):
        raise ValueError(f"{name} must be finite and positive")
    return x


def check_drops(x, cut):
    """Drop heights h0/l_c checked like any heights, and none above the cut (those drip)."""
    x = check_heights(x, "drop heights")
    above = np.flatnonzero(beyond_cut(x, cut))
    if above.size:
        rows = ", ".join(f"{k + 1} ({x[k]:.4g})" for k in above[:5]) + (", ..." if above.size > 5 else "")
        raise ValueError(f"{above.size} drop heights exceed the cut {cut:.5g} l_c (drops above the stability limit drip): "
                         f"rows {rows}")
    return x


class TruncatedLogNormal:
    """Log-normal LN(mu, sigma) of x = h0/l_c conditioned on x <= cut (cut=None: no cut), scipy.stats-like."""

    def __init__(self, mu=PAPER_MU, sigma=PAPER_SIGMA, cut=DEFAULT_CUT):
        if not sigma > 0:
            raise ValueError(f"sigma must be > 0, got {sigma}")
        if cut is not None and not cut > 0:
            raise ValueError(f"cut must be > 0 or None, got {cut}")
        self.mu, self.sigma, self.cut = float(mu), float(sigma), cut
        self._base = sps.lognorm(s=self.sigma, scale=np.exp(self.mu))
        self._logmass = log_mass_below(cut, self.mu, self.sigma)
        self._mass = np.exp(self._logmass)

    def support(self):
        return 0.0, (np.inf if self.cut is None else float(self.cut))

    def logpdf(self, x):
        x = np.asarray(x, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = np.where(x > 0, lognormal_logpdf(np.where(x > 0, x, 1.0), self.mu, self.sigma), -np.inf)
        out = np.where(beyond_cut(x, self.cut), -np.inf, out - self._logmass)
        return out[()] if out.ndim == 0 else out

    def pdf(self, x):
        return np.exp(self.logpdf(x))

    def cdf(self, x):
        x = np.asarray(x, dtype=float)
        return np.minimum(self._base.cdf(x) / self._mass, 1.0)

    def ppf(self, q):
        return self._base.ppf(np.asarray(q, dtype=float) * self._mass)

    def rvs(self, size=None, random_state=None):
        rng = np.random.default_rng(random_state)
        return self.ppf(rng.uniform(size=size))

    def loglike(self, x):
        return float(np.sum(self.logpdf(x)))


@dataclass(frozen=True)
class LogNormalFit:
    """Maximum-likelihood mu, sigma of the initial drops (standard errors from the observed information)."""

    mu: float
    sigma: float
    mu_se: float
    sigma_se: float
    loglik: float
    n: int
    cut: float | None
    ks_statistic: float
    ks_pvalue: float

    def distribution(self) -> TruncatedLogNormal:
        return TruncatedLogNormal(self.mu, self.sigma, self.cut)

    def as_dict(self):
        return asdict(self)


#: Smallest sd of log h0 fitted: below it the drops are one height repeated (identical to six digits).
MIN_LOG_SPREAD = 1e-6


def require_spread(log_x):
    """`log_x` (the logs of drop heights) if their sd exceeds MIN_LOG_SPREAD, else a ValueError: as sigma -> 0
    there is no log-normal to fit, and no standard errors (every fit that takes mu, sigma from drops)."""
    spread = float(np.std(log_x))
    if not spread > MIN_LOG_SPREAD:
        raise ValueError(f"the {np.size(log_x)} drop heights do not spread (sd of log h0 = {spread:.3g}): a log-normal "
                         "needs drops of different heights")
    return log_x


def fit_initial(x, cut=DEFAULT_CUT) -> LogNormalFit:
    """Maximum-likelihood LN(mu, sigma) of drop heights x = h0/l_c, honouring the cut at the stability limit.

    Without a cut the estimates are the mean and (population) standard deviation of log x. With it the
    truncated likelihood sum log LN(x_i) - n log Phi((log cut - mu)/sigma) is maximised over (mu, log sigma),
    starting from the uncut estimates (which the missing tail biases low).
    """
    x = check_drops(x, cut)
    lx = require_spread(np.log(x))
    n = x.size
    mu0, s0 = float(lx.mean()), float(lx.std())

    def nll(p):
        # -log-likelihood in (mu, log sigma) without the terms free of them
        mu, ls = p
        s = np.exp(ls)
        return n * ls + 0.5 * np.sum((lx - mu) ** 2) / s**2 + n * log_mass_below(cut, mu, s)

    if cut is None:
        mu, sigma = mu0, s0
    else:
        res = optimize.minimize(nll, [mu0, np.log(s0)], method="Nelder-Mead", options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 4000})
        mu, sigma = float(res.x[0]), float(np.exp(res.x[1]))
    mu_se, sigma_se = _standard_errors(lambda p: nll([p[0], np.log(p[1])]), np.array([mu, sigma]))
    dist = TruncatedLogNormal(mu, sigma, cut)
    ks = sps.kstest(x, dist.cdf)
    return LogNormalFit(mu, sigma, mu_se, sigma_se, dist.loglike(x), n, cut, float(ks.statistic), float(ks.pvalue))


def _standard_errors(nll, p0):
    """Standard errors of (mu, sigma) from the observed information, by central differences of nll at p0."""
    h = np.array([1e-4, 1e-4]) * max(p0[1], 1e-3)
    H = np.empty((2, 2))
    for i in range(2):
        for j in range(2):
            ei, ej = np.eye(2)[i] * h[i], np.eye(2)[j] * h[j]
            H[i, j] = (nll(p0 + ei + ej) - nll(p0 + ei - ej) - nll(p0 - ei + ej) + nll(p0 - ei - ej)) / (4 * h[i] * h[j])
    try:
        cov = np.linalg.inv(H)
        return float(np.sqrt(cov[0, 0])), float(np.sqrt(cov[1, 1]))
    except np.linalg.LinAlgError:
        return float("nan"), float("nan")


def _tn_objective(m1, m2, L, mu, s):
    """(t, log Phi(t), q, f) of ``truncated_normal_ml`` at (mu, s): t = (L - mu)/s, q = m2 - 2 mu m1 + mu^2."""
    t = (L - mu) / s
    lnp = float(special.log_ndtr(t))
    q = m2 - 2 * mu * m1 + mu * mu
    return t, lnp, q, math.log(s) + 0.5 * q / (s * s) + lnp


def _tn_derivatives(m1, mu, s, t, lnp, q):
    """Gradient (g0, g1) and Hessian (h00, h01, h11) of the objective in (mu, s), through the inverse Mills
    ratio lam = phi/Phi, lam' = -lam (t + lam)."""
    lam = math.exp(-0.5 * t * t - LOG_SQRT_2PI - lnp)
    dlam = -lam * (t + lam)
    s2 = s * s
    g0 = -(m1 - mu) / s2 - lam / s
    g1 = 1 / s - q / (s2 * s) - lam * t / s
    h00 = (1 + dlam) / s2
    h01 = 2 * (m1 - mu) / (s2 * s) + lam / s2 + dlam * t / s2
    h11 = -1 / s2 + 3 * q / (s2 * s2) + (dlam * t * t + 2 * lam * t) / s2
    return g0, g1, h00, h01, h11


def truncated_normal_ml(N, S1, S2, L, mu0, s0, tol=1e-13, max_iter=60):
    """Maximum-likelihood (mu, s) of a normal sample cut above at L (L None: no cut), from its sufficient
    statistics N, S1 = sum v, S2 = sum v^2 (v = log x), by damped Newton from (mu0, s0).

    Minimises f = log s + (m2 - 2 mu m1 + mu^2) / (2 s^2) + log Phi((L - mu)/s) (the per-sample negative
    log-likelihood up to constants), with its analytic gradient and Hessian. Returns (mu, s, f, H) with H
    the per-sample Hessian in (mu, s). The truncated normal is an exponential family on a fixed support,
    so the optimum is unique.
    """
    m1, m2 = S1 / N, S2 / N
    if L is None:
        mu = m1
        s = math.sqrt(max(m2 - m1 * m1, 1e-300))
        H = np.array([[1 / s**2, 0.0], [0.0, 2 / s**2]])
        return mu, s, math.log(s) + 0.5, H
    mu, s = float(mu0), float(s0)
    t, lnp, q, f = _tn_objective(m1, m2, L, mu, s)
    for _ in range(max_iter):
        g0, g1, h00, h01, h11 = _tn_derivatives(m1, mu, s, t, lnp, q)
        det = h00 * h11 - h01 * h01
        if h00 > 0 and det > 0:
            d0, d1 = -(h11 * g0 - h01 * g1) / det, -(h00 * g1 - h01 * g0) / det
        else:  # not locally convex in (mu, s): a scaled gradient step
            d0, d1 = -g0 * (s * s), -g1 * (s * s)
        mu_n, s_n, t_n, lnp_n, q_n, f_n = _damped_step(m1, m2, L, mu, s, (t, lnp, q, f), d0, d1)
        done = abs(mu_n - mu) < tol * (1 + abs(mu)) and abs(s_n - s) < tol * s
        mu, s, t, lnp, q, f = mu_n, s_n, t_n, lnp_n, q_n, f_n
        if done:
            break
    _, _, h00, h01, h11 = _tn_derivatives(m1, mu, s, t, lnp, q)
    return mu, s, f, np.array([[h00, h01], [h01, h11]])


def _damped_step(m1, m2, L, mu, s, at, d0, d1):
    """Halve the Newton step (d0, d1) until the objective does not rise; (mu, s, *objective parts) after it."""
    f = at[3]
    step = 1.0
    while True:
        mu_n, s_n = mu + step * d0, s + step * d1
        if s_n > 0:
            parts = _tn_objective(m1, m2, L, mu_n, s_n)
            if parts[3] <= f + 1e-15 * abs(f):
                return (mu_n, s_n, *parts)
        step *= 0.5
        if step < 1e-12:
            return (mu, s, *at)
