"""Hair statistics: the log-normal seed drops, the transformed hair distribution and the fits.

Paper Fig. 4 and Eq. 4. Initial heights x = h0/l_c follow a log-normal LN(mu, sigma) (SciPy:
lognorm(s=sigma, scale=e^mu)) *cut at the stability limit* x_max ~ 2.1528 (larger drops drip,
PHYSICS.md). A drop becomes a hair of height y = f(x; alpha~); the hair density is

    P(y) = LN(f^{-1}(y)) |d f^{-1}/dy| / Phi_LN(x_max)   for y <= f(x_max),   0 above,    (Eq. 4)

i.e. the transformed *truncated* log-normal. Its support ends at f(x_max; alpha~), which depends on
the fitted parameter, so the likelihood is not regular there: it is -inf for every alpha~ below
alpha~_min, the value at which the largest hair comes from a drop exactly at the limit. The
profile-likelihood interval is cut at that edge (and says so).

alpha~ is fitted either with mu, sigma held fixed (``fit_alpha_tilde``: taken as exact) or jointly with them
from the initial drops and the hairs (``fit_alpha_tilde_joint``: ell = ell_initial(mu, sigma | drops) +
ell_hairs(alpha~, mu, sigma | hairs), alpha~'s interval from the profile likelihood), which carries the
initial fit's error into alpha~ and G.

The transform f is either the closed-form model of Eq. 3 (``Eq3Transform``; depends on beta alpha~
only, so only that product is identified, PHYSICS.md) or the FEM stretch surface lambda(h0/l_c, alpha)
(``SurfaceTransform``, beyond the paper). G follows from alpha~ = rho g_eff l_c / G.

Lengths are in l_c throughout.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np
from scipy import optimize, special
from scipy import stats as sps
from scipy.interpolate import PchipInterpolator

from . import model

#: The stability limit h0/l_c of the pendant drops (pendant.stability_limit().h0, checked in the tests);
#: a constant here so that the statistics do not need to solve the Young-Laplace family on import.
DEFAULT_CUT = 2.152814836373488

#: The paper's initial distribution (Fig. 4A): mu, sigma of log(h0/l_c).
PAPER_MU = 0.034
PAPER_SIGMA = 0.36

_LOG_SQRT_2PI = 0.5 * np.log(2.0 * np.pi)
#: Relative slack on the support edge, so a drop recovered at x_max up to round-off is not "beyond" it.
_EDGE_RTOL = 1e-10


# --------------------------------------------------------------------------------------------------
# Initial drops: the truncated log-normal
# --------------------------------------------------------------------------------------------------


def _lognormal_logpdf(x, mu, sigma):
    lx = np.log(x)
    return -lx - np.log(sigma) - _LOG_SQRT_2PI - 0.5 * ((lx - mu) / sigma) ** 2


def _log_mass_below(cut, mu, sigma):
    """log Phi((log cut - mu) / sigma): the log of the log-normal mass kept by the cut (0 if no cut)."""
    if cut is None:
        return 0.0
    return float(special.log_ndtr((np.log(cut) - mu) / sigma))


class TruncatedLogNormal:
    """Log-normal LN(mu, sigma) of x = h0/l_c conditioned on x <= cut (cut=None: no cut), scipy.stats-like."""

    def __init__(self, mu=PAPER_MU, sigma=PAPER_SIGMA, cut=DEFAULT_CUT):
        if not sigma > 0:
            raise ValueError(f"sigma must be > 0, got {sigma}")
        if cut is not None and not cut > 0:
            raise ValueError(f"cut must be > 0 or None, got {cut}")
        self.mu, self.sigma, self.cut = float(mu), float(sigma), cut
        self._base = sps.lognorm(s=self.sigma, scale=np.exp(self.mu))
        self._logmass = _log_mass_below(cut, self.mu, self.sigma)
        self._mass = np.exp(self._logmass)

    def support(self):
        return 0.0, (np.inf if self.cut is None else float(self.cut))

    def logpdf(self, x):
        x = np.asarray(x, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = np.where(x > 0, _lognormal_logpdf(np.where(x > 0, x, 1.0), self.mu, self.sigma), -np.inf)
        out = out - self._logmass
        if self.cut is not None:
            out = np.where(x > self.cut * (1 + _EDGE_RTOL), -np.inf, out)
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


def _check_heights(x, name="heights"):
    x = np.asarray(x, dtype=float).ravel()
    if x.size < 2:
        raise ValueError(f"need at least two {name}, got {x.size}")
    if not np.all(np.isfinite(x)) or np.any(x <= 0):
        raise ValueError(f"{name} must be finite and positive")
    return x


def _check_drops(x, cut):
    """Drop heights h0/l_c checked like any heights, and none above the cut (those drip)."""
    x = _check_heights(x, "drop heights")
    if cut is not None and np.any(x > cut * (1 + _EDGE_RTOL)):
        raise ValueError(f"{int(np.sum(x > cut))} drop heights exceed the cut {cut} (drops above the stability limit drip)")
    return x


def fit_initial(x, cut=DEFAULT_CUT) -> LogNormalFit:
    """Maximum-likelihood LN(mu, sigma) of drop heights x = h0/l_c, honouring the cut at the stability limit.

    Without a cut the estimates are the mean and (population) standard deviation of log x. With it the
    truncated likelihood sum log LN(x_i) - n log Phi((log cut - mu)/sigma) is maximised over (mu, log sigma),
    starting from the uncut estimates (which the missing tail biases low).
    """
    x = _check_drops(x, cut)
    lx = np.log(x)
    n = x.size
    mu0, s0 = float(lx.mean()), float(lx.std())

    def nll(p):
        mu, ls = p
        s = np.exp(ls)
        return n * ls + 0.5 * np.sum((lx - mu) ** 2) / s**2 + n * _log_mass_below(cut, mu, s)

    if cut is None:
        mu, sigma = mu0, s0
    else:
        res = optimize.minimize(nll, [mu0, np.log(s0)], method="Nelder-Mead", options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 4000})
        mu, sigma = float(res.x[0]), float(np.exp(res.x[1]))
    # Observed information by central differences in (mu, sigma).
    p0 = np.array([mu, sigma])

    def nll_ms(p):
        return nll([p[0], np.log(p[1])])

    h = np.array([1e-4, 1e-4]) * max(sigma, 1e-3)
    H = np.empty((2, 2))
    for i in range(2):
        for j in range(2):
            ei, ej = np.eye(2)[i] * h[i], np.eye(2)[j] * h[j]
            H[i, j] = (nll_ms(p0 + ei + ej) - nll_ms(p0 + ei - ej) - nll_ms(p0 - ei + ej) + nll_ms(p0 - ei - ej)) / (4 * h[i] * h[j])
    try:
        cov = np.linalg.inv(H)
        mu_se, sigma_se = float(np.sqrt(cov[0, 0])), float(np.sqrt(cov[1, 1]))
    except np.linalg.LinAlgError:
        mu_se = sigma_se = float("nan")
    dist = TruncatedLogNormal(mu, sigma, cut)
    ks = sps.kstest(x, dist.cdf)
    return LogNormalFit(mu, sigma, mu_se, sigma_se, dist.loglike(x), n, cut, float(ks.statistic), float(ks.pvalue))


# --------------------------------------------------------------------------------------------------
# Transforms x -> y
# --------------------------------------------------------------------------------------------------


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
    converged points, starting at lambda(0) = 1; across shapes it is linear in h0/l_c and clamped
    outside the computed range (drops smaller than the smallest computed one stretch like it; they
    carry little probability and see small alpha). y = x lambda(x, alpha~ x) is tabulated on a fine x
    grid for each alpha~, inverted by a monotone interpolant, and differentiated from it (dx/dy).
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
        xc = np.clip(x, self.h0[0], self.h0[-1])
        idx = np.clip(np.searchsorted(self.h0, xc) - 1, 0, self.h0.size - 2)
        w = (xc - self.h0[idx]) / (self.h0[idx + 1] - self.h0[idx])
        cols = np.arange(x.size)
        return (1 - w) * per_curve[idx, cols] + w * per_curve[idx + 1, cols]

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
        xc = np.clip(xs, self.h0[0], self.h0[-1])
        idx = np.clip(np.searchsorted(self.h0, xc) - 1, 0, max(self.h0.size - 2, 0))
        amax = np.minimum(self.alpha_max[idx], self.alpha_max[np.minimum(idx + 1, self.h0.size - 1)])
        return float(np.min(amax / xs))

    def describe(self):
        return {"transform": self.name, "extrapolate": str(self.extrapolate), "fem_h0_over_lc": self.h0.tolist(), "fem_alpha_max": self.alpha_max.tolist()}


# --------------------------------------------------------------------------------------------------
# The hair distribution (Eq. 4)
# --------------------------------------------------------------------------------------------------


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


def hair_loglike(y, alpha_tilde, transform, mu, sigma, cut=DEFAULT_CUT):
    """Log-likelihood of hair heights y for one alpha~ (Eq. 4, with the Jacobian and the cut); fast path."""
    x, dxdy = transform.inverse(y, alpha_tilde, cut)
    if not np.all(np.isfinite(x)) or np.any(dxdy <= 0):
        return -np.inf
    if cut is not None and np.max(x) > cut * (1 + _EDGE_RTOL):
        return -np.inf
    lx = np.log(x)
    return float(
        -np.sum(lx) - y.size * (np.log(sigma) + _LOG_SQRT_2PI) - 0.5 * np.sum(((lx - mu) / sigma) ** 2)
        + np.sum(np.log(dxdy)) - y.size * _log_mass_below(cut, mu, sigma)
    )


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
    rho_edge: float = float("nan")
    lr_threshold: float = float("nan")
    alpha_tilde_bc: float = float("nan")
    mu: float = PAPER_MU
    sigma: float = PAPER_SIGMA
    cut: float | None = DEFAULT_CUT
    #: 'fixed': mu, sigma held at given values (hairs only); 'joint': mu, sigma fitted to drops and hairs together,
    #: the alpha~ interval from the profile likelihood (mu, sigma re-maximised at each alpha~).
    method: str = "fixed"
    #: joint fit: standard errors of mu, sigma (observed information of drops + hairs, alpha~ at its estimate),
    #: the number of drops, and the two parts of loglik (drops, hairs) at the estimate.
    mu_se: float = float("nan")
    sigma_se: float = float("nan")
    n_drops: int = 0
    loglik_drops: float = float("nan")
    loglik_hairs: float = float("nan")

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
        return self.transform.get("beta", float("nan"))

    def as_dict(self):
        d = asdict(self)
        d["transform"] = dict(self.transform)
        return d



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


def edge_information_ratio(y, a_hat, a_min, transform, mu, sigma, cut, ll, return_drift=False):
    """rho = I / (n kappa)^2 at the fit: I the curvature of the (smooth) log-likelihood above the edge,
    n kappa = n p(cut) (d f(cut)/d alpha~) / f'(cut) the rate at which the support edge moves past the
    largest hair (the mean slope of the log-likelihood that the edge induces)."""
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
        return (np.inf, np.inf) if return_drift else np.inf
    rho = float(max(curv, 0.0) / drift**2)
    return (rho, float(drift)) if return_drift else rho


def _interval_1d(ll, a_min, lo, hi, level, edge_stats):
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


def _support_bounds(y, transform, cut, bounds):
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
    y = _check_heights(y, "hair heights")
    transform = transform if transform is not None else Eq3Transform(beta)
    lo, hi, a_min = _support_bounds(y, transform, cut, bounds)
    nan = float("nan")
    if not max(lo, a_min) < hi:
        return AlphaTildeFit(nan, nan, nan, level, -np.inf, np.inf, y.size, a_min, False, False, nan, nan, transform.describe(), nan, nan, nan, mu, sigma, cut)

    def ll(a):
        return hair_loglike(y, a, transform, mu, sigma, cut)

    def edge_stats(a_hat):
        if cut is None:
            return np.inf, np.inf
        return edge_information_ratio(y, a_hat, a_min, transform, mu, sigma, cut, ll, True)

    r = _interval_1d(ll, a_min, lo, hi, level, edge_stats)
    ks_stat, ks_p = _ks_test(y, r["alpha_tilde"], mu, sigma, cut, transform) if ks else (nan, nan)
    return AlphaTildeFit(
        n=y.size, level=level, aic=2.0 - 2.0 * r["loglik"], alpha_tilde_min=a_min, ks_statistic=ks_stat, ks_pvalue=ks_p,
        transform=transform.describe(), mu=mu, sigma=sigma, cut=cut, method="fixed", loglik_hairs=r["loglik"], **r,
    )


# --------------------------------------------------------------------------------------------------
# Joint fit: drops and hairs together, alpha~ by the profile likelihood
# --------------------------------------------------------------------------------------------------


def _tn_solve(N, S1, S2, L, mu0, s0, tol=1e-13, max_iter=60):
    """Maximum-likelihood (mu, s) of a normal sample cut above at L (L None: no cut), from its sufficient
    statistics N, S1 = sum v, S2 = sum v^2 (v = log x), by damped Newton from (mu0, s0).

    Minimises f = log s + (m2 - 2 mu m1 + mu^2) / (2 s^2) + log Phi((L - mu)/s) (the per-sample negative
    log-likelihood up to constants), with its analytic gradient and Hessian (inverse Mills ratio
    lam = phi/Phi, lam' = -lam (t + lam)). Returns (mu, s, f, H) with H the per-sample Hessian in (mu, s).
    The truncated normal is an exponential family on a fixed support, so the optimum is unique.
    """
    m1, m2 = S1 / N, S2 / N
    if L is None:
        mu = m1
        s = math.sqrt(max(m2 - m1 * m1, 1e-300))
        H = np.array([[1 / s**2, 0.0], [0.0, 2 / s**2]])
        return mu, s, math.log(s) + 0.5, H

    def parts(mu, s):
        t = (L - mu) / s
        lnp = float(special.log_ndtr(t))
        q = m2 - 2 * mu * m1 + mu * mu
        return t, lnp, q, math.log(s) + 0.5 * q / (s * s) + lnp

    mu, s = float(mu0), float(s0)
    t, lnp, q, f = parts(mu, s)
    for _ in range(max_iter):
        lam = math.exp(-0.5 * t * t - _LOG_SQRT_2PI - lnp)
        dlam = -lam * (t + lam)
        s2 = s * s
        g0 = -(m1 - mu) / s2 - lam / s
        g1 = 1 / s - q / (s2 * s) - lam * t / s
        h00 = (1 + dlam) / s2
        h01 = 2 * (m1 - mu) / (s2 * s) + lam / s2 + dlam * t / s2
        h11 = -1 / s2 + 3 * q / (s2 * s2) + (dlam * t * t + 2 * lam * t) / s2
        det = h00 * h11 - h01 * h01
        if h00 > 0 and det > 0:
            d0, d1 = -(h11 * g0 - h01 * g1) / det, -(h00 * g1 - h01 * g0) / det
        else:  # not locally convex in (mu, s): a scaled gradient step
            d0, d1 = -g0 * s2, -g1 * s2
        step = 1.0
        while True:
            mu_n, s_n = mu + step * d0, s + step * d1
            if s_n > 0:
                t_n, lnp_n, q_n, f_n = parts(mu_n, s_n)
                if f_n <= f + 1e-15 * abs(f):
                    break
            step *= 0.5
            if step < 1e-12:
                mu_n, s_n, t_n, lnp_n, q_n, f_n = mu, s, t, lnp, q, f
                break
        done = abs(mu_n - mu) < tol * (1 + abs(mu)) and abs(s_n - s) < tol * s
        mu, s, t, lnp, q, f = mu_n, s_n, t_n, lnp_n, q_n, f_n
        if done:
            break
    lam = math.exp(-0.5 * t * t - _LOG_SQRT_2PI - lnp)
    dlam = -lam * (t + lam)
    s2 = s * s
    H = np.array([
        [(1 + dlam) / s2, 2 * (m1 - mu) / (s2 * s) + lam / s2 + dlam * t / s2],
        [2 * (m1 - mu) / (s2 * s) + lam / s2 + dlam * t / s2, -1 / s2 + 3 * q / (s2 * s2) + (dlam * t * t + 2 * lam * t) / s2],
    ])
    return mu, s, f, H


class JointLikelihood:
    """ell(alpha~, mu, sigma) = ell_initial(mu, sigma | drops) + ell_hairs(alpha~, mu, sigma | hairs) and its profile.

    The drops and the hairs are independent samples of the same truncated log-normal (different drops: those of
    the initial pattern and those that became hairs). The inverse transform x(y; alpha~) does not involve mu,
    sigma, so at fixed alpha~ the hairs are a sample x_i(alpha~) of the drop law, and
    ell = [truncated log-normal log-likelihood of drops and x_i(alpha~) pooled] + sum log dx_i/dy_i.
    The profile ell_p(alpha~) = max over (mu, sigma) is therefore a truncated log-normal fit of the pooled
    sample (``_tn_solve``, warm-started from the previous alpha~).
    """

    def __init__(self, y, drops, transform, cut=DEFAULT_CUT, mu0=None, sigma0=None):
        self.y = _check_heights(y, "hair heights")
        x0 = _check_drops(drops, cut)
        self.transform, self.cut = transform, cut
        lx0 = np.log(x0)
        self.n_drops = x0.size
        self._d1, self._d2 = float(lx0.sum()), float(np.dot(lx0, lx0))
        self._L = None if cut is None else math.log(cut)
        self._N = self.n_drops + self.y.size
        if mu0 is None or sigma0 is None:  # the drops' own truncated fit, from their uncut moments
            m = self._d1 / self.n_drops
            mu0, sigma0, _, _ = _tn_solve(self.n_drops, self._d1, self._d2, self._L, m, math.sqrt(max(self._d2 / self.n_drops - m * m, 1e-12)))
        self._start = (float(mu0), float(sigma0))
        self._warm = self._start
        self.evaluations = 0

    def profile_point(self, a):
        """(ell_p(alpha~), mu_hat(alpha~), sigma_hat(alpha~), per-sample Hessian in (mu, sigma)); -inf off the support."""
        self.evaluations += 1
        x, dxdy = self.transform.inverse(self.y, a, self.cut)
        if not np.all(np.isfinite(x)) or np.any(dxdy <= 0) or np.any(x <= 0):
            return -np.inf, np.nan, np.nan, None
        if self.cut is not None and np.max(x) > self.cut * (1 + _EDGE_RTOL):
            return -np.inf, np.nan, np.nan, None
        lx = np.log(x)
        S1, S2 = self._d1 + float(lx.sum()), self._d2 + float(np.dot(lx, lx))
        try:
            mu, s, f, H = _tn_solve(self._N, S1, S2, self._L, *self._warm)
        except (OverflowError, ValueError, ZeroDivisionError):
            mu, s, f, H = _tn_solve(self._N, S1, S2, self._L, *self._start)
        if not (np.isfinite(f) and s > 0):
            return -np.inf, np.nan, np.nan, None
        self._warm = (mu, s)
        N = self._N
        ll = -N * (f + _LOG_SQRT_2PI) - S1 + float(np.sum(np.log(dxdy)))
        return float(ll), mu, s, H

    def profile(self, a):
        return self.profile_point(a)[0]

    def loglike(self, a, mu, sigma):
        """The full ell(alpha~, mu, sigma) and its parts (drops, hairs)."""
        d = TruncatedLogNormal(mu, sigma, self.cut)
        n0 = self.n_drops
        l_drops = -self._d1 - n0 * (math.log(sigma) + _LOG_SQRT_2PI) - 0.5 * (self._d2 - 2 * mu * self._d1 + n0 * mu * mu) / sigma**2 - n0 * d._logmass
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
    y = _check_heights(y, "hair heights")
    transform = transform if transform is not None else Eq3Transform(beta)
    J = JointLikelihood(y, drops, transform, cut)
    lo, hi, a_min = _support_bounds(y, transform, cut, bounds)
    nan = float("nan")
    if not max(lo, a_min) < hi:
        return AlphaTildeFit(nan, nan, nan, level, -np.inf, np.inf, y.size, a_min, False, False, nan, nan, transform.describe(), nan, nan, nan, nan, nan, cut, method="joint", n_drops=J.n_drops)
    fitted = {}

    def edge_stats(a_hat):
        _, mu, s, _ = J.profile_point(a_hat)
        fitted["mu"], fitted["sigma"] = mu, s
        if cut is None:
            return np.inf, np.inf
        return edge_information_ratio(y, a_hat, a_min, transform, mu, s, cut, J.profile, True)

    r = _interval_1d(J.profile, a_min, lo, hi, level, edge_stats)
    l_hat, mu, s, H = J.profile_point(r["alpha_tilde"])
    try:
        cov = np.linalg.inv(J._N * H)
        mu_se, s_se = float(np.sqrt(cov[0, 0])), float(np.sqrt(cov[1, 1]))
    except (np.linalg.LinAlgError, TypeError):
        mu_se = s_se = nan
    _, l_drops, l_hairs = J.loglike(r["alpha_tilde"], mu, s)
    ks_stat, ks_p = _ks_test(y, r["alpha_tilde"], mu, s, cut, transform) if ks else (nan, nan)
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


# --------------------------------------------------------------------------------------------------
# beta: from the drop shapes and from the FEM curves
# --------------------------------------------------------------------------------------------------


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


def find_fem_variables(ds):
    """Names of the stretch and convergence variables of a FEM dataset over (h0_over_lc, alpha)."""
    lam_name = next((n for n in ("lam", "stretch", "lambda_", "lambda", "lam_tip") if n in ds.data_vars), None)
    if lam_name is None:
        raise KeyError(f"FEM dataset has no stretch variable (looked for lam, stretch, lambda); it has {list(ds.data_vars)}")
    status_name = next((n for n in ("converged", "status") if n in ds.data_vars), None)
    return lam_name, status_name


def fem_stretch_table(ds):
    """(h0_over_lc, alpha, lam) from a FEM dataset, lam NaN where the solver did not converge."""
    lam_name, status_name = find_fem_variables(ds)
    da = ds[lam_name].transpose("h0_over_lc", "alpha")
    lam = np.array(da.values, dtype=float)
    if status_name is not None:
        st = ds[status_name].transpose("h0_over_lc", "alpha").values
        if st.dtype.kind in "biu" and status_name == "converged":
            ok = st.astype(bool)
        elif st.dtype.kind == "b":
            ok = st
        elif st.dtype.kind in "iu":
            ok = st == 0  # status 0 = converged
        else:
            ok = np.char.lower(st.astype(str)) == "converged"
        lam = np.where(ok, lam, np.nan)
    return np.asarray(ds["h0_over_lc"].values, float), np.asarray(ds["alpha"].values, float), lam
