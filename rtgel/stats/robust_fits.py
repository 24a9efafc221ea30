"""Hair fits that a few wrong hairs cannot hijack: alpha~ from the observed-height likelihood (Eq. 4 with error).

The likelihood is rtgel.stats.observed's (Eq. 4 convolved with a multiplicative measurement error of log-sd
sigma_m, mixed with a contamination of weight w). It has no support edge, so the estimator is regular, its
maximum interior, and the intervals are Wilks profile-likelihood intervals (chi2_1), the free nuisance
parameters re-maximised at each alpha~ (docs/physics.md, "Observed heights").

Nuisance parameters: sigma_m (fixed, or estimated on [floor, ERROR_CAP]) and w (fixed, or estimated on
[0, CONTAMINATION_CAP]); in the joint fit also mu, sigma, with the initial drops' likelihood added.
Maximisation: rtgel.stats.maximise. The defaults (sigma_m estimated with a floor of DEFAULT_ERROR_FLOOR,
w fixed at DEFAULT_CONTAMINATION) follow from the simulations of benchmarks/robust_fits.py (docs/physics.md).
``influence`` gives alpha~ without each of the largest hairs and the contamination posterior of every hair.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np
from scipy import optimize
from scipy import stats as sps

from .lognormal import DEFAULT_CUT, PAPER_MU, PAPER_SIGMA, TruncatedLogNormal, fit_initial
from .maximise import derivatives, newton_max
from .observed import ERROR_CAP, ObservedHairLikelihood, log_density_log_height
from .transforms import Eq3Transform

#: Default smallest relative measurement error sigma_m (log-sd) when it is estimated: with 0.01 the 95 %
#: intervals under 5 % noise covered 92.8 % of 400 draws, with 0.03 95.0 % (docs/physics.md).
DEFAULT_ERROR_FLOOR = 0.03
#: Default contamination weight (held fixed).
DEFAULT_CONTAMINATION = 0.01
#: Largest contamination weight when it is estimated.
CONTAMINATION_CAP = 0.2
#: sigma_m at which the joint maximisation is started (the best one is kept, see _Profile._best_start).
_ERROR_STARTS = (0.01, 0.03, 0.09)
_BOUNDS = (1e-3, 60.0)


@dataclass(frozen=True)
class RobustFit:
    """Maximum-likelihood alpha~ of the robust model with its Wilks profile-likelihood interval.

    measurement_error: sigma_m (log-sd of the multiplicative error), contamination: w; *_fixed says whether
    it was held or estimated. ci_*_at_bound: the profile did not cross the threshold before the search bound.
    method: 'fixed' (mu, sigma held) or 'joint' (mu, sigma fitted with the initial drops, mu_se, sigma_se
    from the observed information of the full likelihood at the estimate).
    """

    alpha_tilde: float
    ci_low: float
    ci_high: float
    level: float
    loglik: float
    aic: float
    n: int
    measurement_error: float
    contamination: float
    mu: float
    sigma: float
    cut: float | None
    measurement_error_fixed: bool
    contamination_fixed: bool
    method: str = "fixed"
    transform: dict = field(default_factory=dict)
    ci_low_at_bound: bool = False
    ci_high_at_bound: bool = False
    mu_se: float = float("nan")
    sigma_se: float = float("nan")
    n_drops: int = 0
    model: str = "robust"
    error_floor: float = DEFAULT_ERROR_FLOOR
    #: the set {2 (l_hat - ell_p) <= chi2_1(level)} is more than one interval: [ci_low, ci_high] is its hull
    ci_disconnected: bool = False

    @classmethod
    def failed(cls, *, n, level, transform, cut, mu, sigma, measurement_error, contamination, error_floor, method, n_drops):
        """The fit of a pattern no alpha~ within the bounds can produce (the transform's range ends below
        them, or the likelihood still rises where it ends): every estimate NaN, log-likelihood -inf
        (as rtgel.stats.AlphaTildeFit.failed)."""
        nan = float("nan")
        return cls(
            alpha_tilde=nan, ci_low=nan, ci_high=nan, level=level, loglik=-np.inf, aic=np.inf, n=n,
            measurement_error=nan if measurement_error is None else measurement_error,
            contamination=nan if contamination is None else contamination, mu=nan if mu is None else mu,
            sigma=nan if sigma is None else sigma, cut=cut, measurement_error_fixed=measurement_error is not None,
            contamination_fixed=contamination is not None, method=method, transform=transform, n_drops=n_drops,
            error_floor=error_floor,
        )

    # The names rtgel.stats.AlphaTildeFit's users read, with their meaning for a regular fit (no support edge).
    mle_at_edge = ci_low_at_edge = interval_one_sided = False

    @property
    def alpha_tilde_bc(self):
        """No edge bias to remove: the estimate itself."""
        return self.alpha_tilde

    @property
    def k(self):
        """Number of fitted parameters (AIC): alpha~ and the free nuisance parameters."""
        return 1 + (not self.measurement_error_fixed) + (not self.contamination_fixed) + 2 * (self.method == "joint")

    @property
    def beta(self):
        return self.transform.get("beta", float("nan"))

    def as_dict(self):
        d = asdict(self)
        d["transform"] = dict(self.transform)
        return d



class _Profile:
    """ell(alpha~, nuisance) and its profile over the free nuisance parameters.

    The nuisance vector is (ln sigma_m, w, mu, ln sigma) restricted to the free ones; the profile at each
    alpha~ is a projected Newton maximisation warm-started from the nearest alpha~ already profiled.
    """

    _STEPS = {"ln_sm": 1e-3, "w": 1e-4, "mu": 1e-4, "ln_s": 1e-4}

    def __init__(self, L, mu, sigma, sigma_m, w, error_floor, w_max, drops=None):
        self.L, self.error_floor = L, error_floor
        self.fixed = {"ln_sm": None if sigma_m is None else math.log(sigma_m), "w": w, "mu": mu, "ln_s": None if sigma is None else math.log(sigma)}
        self.free = [k for k, v in self.fixed.items() if v is None]
        box = {"ln_sm": (math.log(error_floor), math.log(ERROR_CAP)), "w": (0.0, w_max), "mu": (-3.0, 3.0), "ln_s": (math.log(0.02), math.log(3.0))}
        self.lo = np.array([box[k][0] for k in self.free])
        self.hi = np.array([box[k][1] for k in self.free])
        self.h = np.array([self._STEPS[k] for k in self.free])
        self.drops = None if drops is None else np.asarray(drops, dtype=float).ravel()
        self._ln_drops = None if drops is None else np.log(self.drops)
        self._warm = {}

    def params(self, nu):
        p = dict(self.fixed)
        p.update(zip(self.free, nu))
        return p["mu"], math.exp(p["ln_s"]), math.exp(p["ln_sm"]), p["w"]

    def full(self, a, nu):
        mu, sigma, sm, w = self.params(nu)
        ll = self.L.loglike(a, mu, sigma, sm, w)
        if self._ln_drops is not None:
            ll += float(np.sum(log_density_log_height(self._ln_drops, mu, sigma, self.L.cut) - self._ln_drops))
        return ll if np.isfinite(ll) else -1e300

    def start(self, values):
        """Start the maximisation from these nuisance values (a dict over all four names)."""
        self._warm = {}
        self._nu0 = np.clip([values[k] for k in self.free], self.lo, self.hi).astype(float)

    def point(self, a):
        """(ell_p(a), nuisance at the maximum)."""
        if not self.free:
            return self.full(a, []), np.array([])
        near = min(self._warm, key=lambda b: abs(b - a)) if self._warm else None
        nu0 = self._warm[near] if near is not None else self._nu0
        nu, l = newton_max(lambda nu: self.full(a, nu), nu0, self.lo, self.hi, self.h)
        self._warm[float(a)] = nu
        return l, nu

    def _best_start(self, a0, bounds, h):
        """(alpha~, nuisance) to start the joint maximisation from. With sigma_m free, the likelihood has a
        curved ridge (a sharper edge trades against a smaller alpha~ with the edge hairs left to the
        contamination) that can hold two shallow maxima: alpha~ is maximised at each of a few sigma_m and
        the best taken."""
        nu0 = self._nu0.copy()
        if "ln_sm" not in self.free:
            return np.concatenate([[a0], nu0])
        i = self.free.index("ln_sm")
        best = None
        for sm in _ERROR_STARTS:
            nu = nu0.copy()
            nu[i] = min(max(math.log(sm), self.lo[i]), self.hi[i])
            x, l = newton_max(lambda p: self.full(p[0], nu), [a0 if best is None else best[1][0]], [bounds[0]], [bounds[1]], np.array([h]), tol=1e-3)
            if best is None or l > best[0]:
                best = (l, np.concatenate([x, nu]))
        return best[1]

    def maximise(self, a0, bounds):
        """Joint maximum over (alpha~, nuisance) from (a0, the start): (alpha~, ell, nuisance, profile curvature)."""
        lo, hi = np.concatenate([[bounds[0]], self.lo]), np.concatenate([[bounds[1]], self.hi])
        h = np.concatenate([[1e-4 * a0], self.h])
        f = lambda p: self.full(p[0], p[1:])  # noqa: E731
        x0 = self._best_start(a0, bounds, h[0])
        x, l = newton_max(f, x0, lo, hi, h)
        self._warm[float(x[0])] = x[1:]
        _, H = derivatives(f, x, l, lo, hi, h)
        # the profile's curvature in alpha~: the nuisance parameters not held at a bound re-maximised
        free = np.concatenate([[True], (x[1:] > self.lo + 1e-12) & (x[1:] < self.hi - 1e-12)])
        Hf = H[np.ix_(free, free)]
        curv = -Hf[0, 0] + (float(Hf[0, 1:] @ np.linalg.solve(Hf[1:, 1:], Hf[1:, 0])) if Hf.shape[0] > 1 else 0.0)
        return float(x[0]), l, x[1:], curv, H


def _initial_alpha(y, transform, mu, sigma, cut, bounds):
    """alpha~ at which the median drop becomes the median hair: the starting point of the fit."""
    x_med = float(TruncatedLogNormal(mu, sigma, cut).ppf(0.5))
    y_med = float(np.median(y))
    g = lambda a: float(transform.forward(np.array([x_med]), a)[0]) - y_med  # noqa: E731
    lo, hi = bounds
    if not g(lo) < 0 < g(hi):
        return float(np.clip(1.0, lo, hi))
    return float(optimize.brentq(g, lo, hi, xtol=1e-6))


#: The profile is followed outward until 2 (l_hat - ell_p) exceeds the threshold by this much, so that a
#: profile that dips below the threshold again further out (more than one interval) is seen.
_BEYOND = 4.0
#: Largest number of outward steps per end before the search bound is taken as the end.
_MAX_STEPS = 60


def wilks_threshold(level) -> float:
    """2 (l_hat - ell_p) at the ends of the `level` Wilks interval of a robust fit: chi2_1(level) (the fit is
    regular, docs/physics.md#observed-heights)."""
    return float(sps.chi2.ppf(level, 1))


def _profile_interval(P, a_hat, l_hat, curv, level, bounds):
    """Wilks interval {a : 2 (l_hat - ell_p(a)) <= chi2_1(level)}: ((low, at bound), (high, at bound), disconnected).

    Each end is found by bracketing, then refined inside its bracket: the profile is stepped outward from
    the estimate (first step the quadratic guess, then growing steps) until the signed root
    r = sqrt(2 (l_hat - ell_p)) exceeds sqrt(chi2_1(level)), and the crossing is solved by Brent's method
    in the last step (an end that moves smoothly with the likelihood: no iteration cap that returns
    whichever point it stopped at). The stepping goes on until 2 (l_hat - ell_p) exceeds the threshold
    by _BEYOND: if the profile falls below the threshold again, the set is more than one interval and
    the end returned is its outermost crossing (the interval is the set's hull; `disconnected` says so).
    An end not crossed before the bound is the bound (at bound True).
    """
    q = wilks_threshold(level)
    target = math.sqrt(q)
    far = math.sqrt(q + _BEYOND)

    def root(a):
        return math.sqrt(max(2.0 * (l_hat - P.point(a)[0]), 0.0))

    se = 1.0 / math.sqrt(curv) if curv > 0 else 0.1 * a_hat
    ends, disconnected = [], False
    for sign, bound in ((-1, bounds[0]), (1, bounds[1])):
        inside, crossing = a_hat, None  # the outermost point known inside; (inside, outside) bracketing a crossing
        dist = target * se  # the quadratic guess first
        for _ in range(_MAX_STEPS):
            a = min(max(a_hat + sign * dist, bounds[0]), bounds[1])
            r = root(a)
            if r < target:
                disconnected |= crossing is not None  # below the threshold again beyond a crossing
                inside, crossing = a, None
            elif crossing is None:
                crossing = (inside, a)
            if a == bound or (crossing is not None and r >= far):
                break
            # r grows about linearly with the distance: aim at `far`, by a factor 1.25 to 4
            dist *= min(max(1.25, far / max(r, 1e-3)), 4.0)
        if crossing is None:  # not crossed before the bound: the end is the bound
            ends.append((float(bound), True))
            continue
        lo, hi = sorted(crossing)
        end = optimize.brentq(lambda a: root(a) - target, lo, hi, xtol=1e-12 * max(abs(a_hat), 1.0), rtol=4 * np.finfo(float).eps, maxiter=200)
        ends.append((float(end), False))
    return ends[0], ends[1], disconnected


def _fit(L, P, a0, level, bounds, method):
    a_hat, l_hat, nu, curv, H = P.maximise(a0, bounds)
    (lo, lo_b), (hi, hi_b), disconnected = _profile_interval(P, a_hat, l_hat, curv, level, bounds)
    mu, sigma, sm, w = P.params(nu)
    mu_se, sigma_se = _joint_standard_errors(P, nu, H) if method == "joint" else (float("nan"), float("nan"))
    return RobustFit(
        alpha_tilde=a_hat, ci_low=lo, ci_high=hi, level=level, loglik=l_hat, aic=2.0 * (1 + len(P.free)) - 2.0 * l_hat,  # k of RobustFit
        n=L.y.size, measurement_error=sm, contamination=w, mu=mu, sigma=sigma, cut=L.cut,
        measurement_error_fixed="ln_sm" not in P.free, contamination_fixed="w" not in P.free, method=method,
        transform=L.transform.describe(), ci_low_at_bound=lo_b, ci_high_at_bound=hi_b, mu_se=mu_se, sigma_se=sigma_se,
        n_drops=0 if P.drops is None else P.drops.size, error_floor=P.error_floor, ci_disconnected=disconnected,
    )


def _joint_standard_errors(P, nu, H):
    """Standard errors of mu, sigma from the observed information in (alpha~, free nuisance), the nuisance
    parameters held at a bound left out."""
    inside = np.concatenate([[True], (nu > P.lo + 1e-12) & (nu < P.hi - 1e-12)])
    keep = [n for n, k in zip(["alpha_tilde"] + P.free, inside) if k]
    try:
        cov = np.linalg.inv(-H[np.ix_(inside, inside)])
    except np.linalg.LinAlgError:
        return float("nan"), float("nan")
    i_mu, i_s = keep.index("mu"), keep.index("ln_s")
    sigma = P.params(nu)[1]
    return float(math.sqrt(max(cov[i_mu, i_mu], 0.0))), float(sigma * math.sqrt(max(cov[i_s, i_s], 0.0)))


def _transform_or_eq3(transform):
    """The given transform, or Eq. 3 with the paper's beta."""
    return transform if transform is not None else Eq3Transform()


def _setup(y, transform, cut, mu, sigma, measurement_error, contamination, error_floor, drops=None):
    """(likelihood, profile with its start, starting alpha~); mu, sigma None: fitted with the drops."""
    transform = _transform_or_eq3(transform)
    L = ObservedHairLikelihood(y, transform, cut)
    if drops is not None:
        ini = fit_initial(drops, cut)
        mu0, sigma0 = ini.mu, ini.sigma
    else:
        mu0, sigma0 = mu, sigma
    P = _Profile(L, mu, sigma, measurement_error, contamination, error_floor, CONTAMINATION_CAP, drops)
    P.start({"ln_sm": math.log(0.03), "w": DEFAULT_CONTAMINATION, "mu": mu0, "ln_s": math.log(sigma0)})
    return L, P, _initial_alpha(L.y, transform, mu0, sigma0, cut, _BOUNDS)


def _within_transform(transform, cut, bounds):
    """The alpha~ bounds cut to the transform's range (the FEM surface without continuation ends)."""
    hi = min(float(bounds[1]), transform.max_alpha_tilde(cut) * (1 - 1e-9))
    return float(bounds[0]), hi


def _fit_or_fail(y, transform, cut, mu, sigma, measurement_error, contamination, error_floor, level, bounds, drops=None):
    transform = _transform_or_eq3(transform)
    within = _within_transform(transform, cut, bounds)
    method = "fixed" if drops is None else "joint"

    def failed():
        return RobustFit.failed(
            n=np.size(y), level=level, transform=transform.describe(), cut=cut, mu=mu, sigma=sigma, measurement_error=measurement_error,
            contamination=contamination, error_floor=error_floor, method=method, n_drops=0 if drops is None else np.size(drops),
        )

    if not within[0] < within[1]:
        return failed()
    L, P, a0 = _setup(y, transform, cut, mu, sigma, measurement_error, contamination, error_floor, drops)
    fit = _fit(L, P, min(max(a0, within[0]), within[1]), level, within, method)
    # an estimate pressed against the end of the transform's range (the FEM surface's valid points)
    # is no estimate: the pattern needs the surface further than it goes
    if within[1] < float(bounds[1]) and fit.alpha_tilde >= within[1] * (1 - 1e-6):
        return failed()
    return fit


def fit_alpha_tilde_robust(
    y,
    transform=None,
    mu=PAPER_MU,
    sigma=PAPER_SIGMA,
    cut=DEFAULT_CUT,
    measurement_error=None,
    contamination=DEFAULT_CONTAMINATION,
    error_floor=DEFAULT_ERROR_FLOOR,
    level=0.95,
    bounds=_BOUNDS,
) -> RobustFit:
    """alpha~ of hair heights y under the robust model (mu, sigma held fixed), with its profile interval.

    measurement_error: sigma_m held fixed, or None to estimate it on [error_floor, ERROR_CAP];
    contamination: w held fixed, or None to estimate it on [0, CONTAMINATION_CAP]. The interval is the
    Wilks profile-likelihood interval of alpha~, the free nuisance parameters maximised at each alpha~.
    transform: Eq3Transform (default, beta = 0.29) or SurfaceTransform.
    """
    return _fit_or_fail(y, transform, cut, mu, sigma, measurement_error, contamination, error_floor, level, bounds)


def fit_alpha_tilde_robust_joint(
    y,
    drops,
    transform=None,
    cut=DEFAULT_CUT,
    measurement_error=None,
    contamination=DEFAULT_CONTAMINATION,
    error_floor=DEFAULT_ERROR_FLOOR,
    level=0.95,
    bounds=_BOUNDS,
) -> RobustFit:
    """alpha~ with mu, sigma fitted jointly from the initial drops and the hairs (robust hair part).

    ell = ell_initial(mu, sigma | drops) + ell_robust(alpha~, mu, sigma, sigma_m, w | hairs) (as in
    rtgel.stats.fit_alpha_tilde_joint, whose drops are measured at the cut too: they are taken as exact here).
    alpha~'s interval is the profile-likelihood one with mu, sigma (and the free sigma_m, w) re-maximised.
    """
    return _fit_or_fail(y, transform, cut, None, None, measurement_error, contamination, error_floor, level, bounds, drops)


def contamination_posterior(y, fit: RobustFit, transform):
    """Per hair, the posterior probability of the contamination component at the fitted parameters."""
    L = ObservedHairLikelihood(y, transform, fit.cut)
    return L.contamination_posterior(fit.alpha_tilde, fit.mu, fit.sigma, fit.measurement_error, fit.contamination)


@dataclass(frozen=True)
class Influence:
    """The k largest hairs (index into y, height), alpha~ without each and its relative change; the
    contamination posterior of every hair and the flags (posterior > 0.5)."""

    index: np.ndarray
    height: np.ndarray
    alpha_tilde_without: np.ndarray
    relative_change: np.ndarray
    posterior: np.ndarray
    flagged: np.ndarray


def _refit_setup(y, fit: RobustFit, transform, drops):
    """The profile of hairs y with the model choices of `fit` (what it held fixed, held at the same values)."""
    sm = fit.measurement_error if fit.measurement_error_fixed else None
    w = fit.contamination if fit.contamination_fixed else None
    mu, sigma = (None, None) if fit.method == "joint" else (fit.mu, fit.sigma)
    return _setup(y, transform, fit.cut, mu, sigma, sm, w, fit.error_floor, drops)[1]


def profile_loglike(y, fit: RobustFit, alpha_tilde, transform=None, drops=None):
    """The profile log-likelihood ell_p(alpha~) of the hairs y (and the drops of a joint fit) under the model
    choices of `fit`: the free nuisance parameters re-maximised, started from the fit's values. Its interval
    ends are where 2 (fit.loglik - ell_p) reaches the chi2_1 quantile."""
    P = _refit_setup(np.asarray(y, dtype=float).ravel(), fit, _transform_or_eq3(transform), drops)
    P.start({"ln_sm": math.log(fit.measurement_error), "w": fit.contamination, "mu": fit.mu, "ln_s": math.log(fit.sigma)})
    return P.point(float(alpha_tilde))[0]


def influence(y, fit: RobustFit, transform=None, k=5, drops=None, bounds=_BOUNDS) -> Influence:
    """Leave-one-out alpha~ (estimate only) for the k largest hairs, with the model choices of `fit` (drops:
    those of a joint fit), and the contamination posterior of every hair."""
    transform = _transform_or_eq3(transform)
    y = np.asarray(y, dtype=float).ravel()
    order = np.argsort(y)[::-1][:k]
    without = np.full(order.size, np.nan)
    if not np.isfinite(fit.alpha_tilde):
        nan = np.full(y.size, np.nan)
        return Influence(order, y[order], without, without, nan, np.zeros(y.size, bool))
    bounds = _within_transform(transform, fit.cut, bounds)
    for j, i in enumerate(order):
        without[j] = _refit_setup(np.delete(y, i), fit, transform, drops).maximise(fit.alpha_tilde, bounds)[0]
    post = contamination_posterior(y, fit, transform)
    return Influence(order, y[order], without, without / fit.alpha_tilde - 1.0, post, post > 0.5)
