"""Hair statistics: the log-normal seed drops, the transformed hair distribution and the fits.

Paper Fig. 4 and Eq. 4. Initial heights x = h0/l_c follow a log-normal LN(mu, sigma) (SciPy:
lognorm(s=sigma, scale=e^mu)) *cut at the stability limit* x_max ~ 2.1528 (larger drops drip,
PHYSICS.md). A drop becomes a hair of height y = f(x; alpha~); the hair density is

    P(y) = LN(f^{-1}(y)) |d f^{-1}/dy| / Phi_LN(x_max)   for y <= f(x_max),   0 above,    (Eq. 4)

i.e. the transformed *truncated* log-normal. Its support ends at f(x_max; alpha~), which depends on
the fitted parameter, so the likelihood is not regular there: it is -inf for every alpha~ below
alpha~_min, the value at which the largest hair comes from a drop exactly at the limit. The
profile-likelihood interval is cut at that edge (and says so).

The transform f is either the closed-form model of Eq. 3 (``Eq3Transform``; depends on beta alpha~
only, so only that product is identified, PHYSICS.md) or the FEM stretch surface lambda(h0/l_c, alpha)
(``SurfaceTransform``, beyond the paper). G follows from alpha~ = rho g_eff l_c / G.

Lengths are in l_c throughout.
"""

from __future__ import annotations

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


def fit_initial(x, cut=DEFAULT_CUT) -> LogNormalFit:
    """Maximum-likelihood LN(mu, sigma) of drop heights x = h0/l_c, honouring the cut at the stability limit.

    Without a cut the estimates are the mean and (population) standard deviation of log x. With it the
    truncated likelihood sum log LN(x_i) - n log Phi((log cut - mu)/sigma) is maximised over (mu, log sigma),
    starting from the uncut estimates (which the missing tail biases low).
    """
    x = _check_heights(x, "drop heights")
    if cut is not None and np.any(x > cut * (1 + _EDGE_RTOL)):
        raise ValueError(f"{int(np.sum(x > cut))} drop heights exceed the cut {cut} (drops above the stability limit drip)")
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

    def inverse(self, y, alpha_tilde):
        """(x, dx/dy) for hair heights y."""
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
        self.x_grid = np.geomspace(x_min, 1.0, n_grid // 3)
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

    def _inverse(self, y):
        if isinstance(self.transform, SurfaceTransform):
            return self.transform.inverse(y, self.alpha_tilde, self.cut)
        return self.transform.inverse(y, self.alpha_tilde)

    def logpdf(self, y):
        y = np.asarray(y, dtype=float)
        pos = y > 0
        ys = np.where(pos, y, 1.0)
        x, dxdy = self._inverse(ys)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = self.initial.logpdf(x) + np.log(dxdy)
        out = np.where(pos & np.isfinite(out), out, -np.inf)
        return out[()] if out.ndim == 0 else out

    def pdf(self, y):
        return np.exp(self.logpdf(y))

    def cdf(self, y):
        y = np.asarray(y, dtype=float)
        x, _ = self._inverse(np.where(y > 0, y, 1.0))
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
    if isinstance(transform, SurfaceTransform):
        x, dxdy = transform.inverse(y, alpha_tilde, cut)
    else:
        x, dxdy = transform.inverse(y, alpha_tilde)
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
    """
    y = _check_heights(y, "hair heights")
    transform = transform if transform is not None else Eq3Transform(beta)
    lo, hi = float(bounds[0]), float(bounds[1])
    hi = min(hi, transform.max_alpha_tilde(cut) * (1 - 1e-9))
    a_min = transform.alpha_tilde_for_edge(float(y.max()), cut) if cut is not None else 0.0
    a_lo = max(lo, a_min)
    nan = float("nan")
    if not a_lo < hi:
        return AlphaTildeFit(nan, nan, nan, level, -np.inf, np.inf, y.size, a_min, False, False, nan, nan, transform.describe(), nan, nan, nan, mu, sigma, cut)

    def ll(a):
        return hair_loglike(y, a, transform, mu, sigma, cut)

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
    rho_edge, drift = edge_information_ratio(y, a_hat, a_min, transform, mu, sigma, cut, ll, True) if cut is not None else (np.inf, np.inf)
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
    ks_stat = ks_p = nan
    if ks:
        dist = HairDistribution(a_hat, mu=mu, sigma=sigma, cut=cut, transform=transform)
        r = sps.kstest(y, dist.cdf)
        ks_stat, ks_p = float(r.statistic), float(r.pvalue)
    return AlphaTildeFit(
        a_hat, ci_low, ci_high, level, l_hat, 2.0 - 2.0 * l_hat, y.size, float(a_min), at_edge, mle_at_edge,
        ks_stat, ks_p, transform.describe(), float(rho_edge), float(2 * half), float(a_bc), mu, sigma, cut,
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
