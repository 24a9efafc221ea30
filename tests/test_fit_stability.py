"""FEM-surface fits against round-off in the surface (docs/physics.md#transform, #observed-heights).

Two runs whose FEM curves differ only at round-off (another sparse solver, another processor's BLAS) must
give the same fits to a small multiple of that round-off where the likelihood is smooth. The surface is the
default family of tests/data/calibration (a default run's lambda_alpha), its lambda perturbed by a random
relative 1e-12 or 1e-9; the hairs are drawn from the unperturbed surface as rtgel.eq3_bias draws them and
fitted as its FEM fit does (robust model, mu, sigma held, sigma_m estimated, w = 0.01).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats as sps

from rtgel import stats
from rtgel.datasets import read_dataset
from rtgel.stats.robust_fits import _profile_interval

from conftest import ROOT

FEM_FILE = ROOT / "tests/data/calibration/lambda_alpha_default.nc"
CUT = 2.1528145916729113  # the stability limit of the default shapes (results/shapes/shapes.nc)
MU, SIGMA = 0.034, 0.36


def _table():
    return stats.fem_stretch_table(read_dataset(FEM_FILE))


def _surface(eps=0.0, seed=0):
    """The family's surface, its lambda times (1 + eps u), u uniform on [-1, 1] per point."""
    h0, alpha, lam = _table()
    u = np.random.default_rng([7, seed]).uniform(-1.0, 1.0, lam.shape)
    return stats.SurfaceTransform(h0, alpha, lam * (1.0 + eps * u))


def _fit(y, surface):
    return stats.fit_alpha_tilde_robust(y, surface, mu=MU, sigma=SIGMA, cut=CUT, measurement_error=None)


END = _surface().max_alpha_tilde(CUT)
#: (alpha~, n, seed): small, middle and large alpha~, the last 2 % inside the surface's end (where the
#: interval's upper end meets it), n of the paper and eight times it.
PATTERNS = [(1.0, 380, 1), (2.4, 380, 2), (3.7, 380, 3), (0.98 * END, 380, 1), (1.9, 3040, 0), (0.98 * END, 3040, 2)]


def _pattern(alpha_tilde, n, seed):
    hairs = stats.HairDistribution(alpha_tilde, mu=MU, sigma=SIGMA, cut=CUT, transform=_surface())
    return hairs.rvs(n, np.random.default_rng([20261216, n, seed]))


@pytest.fixture(scope="module")
def reference():
    return {p: _fit(_pattern(*p), _surface()) for p in PATTERNS}


@pytest.mark.parametrize("eps, tol", [(1e-12, 1e-7), (1e-9, 1e-5)])
@pytest.mark.parametrize("pattern", PATTERNS, ids=lambda p: f"a{p[0]:.2f}-n{p[1]}-s{p[2]}")
def test_interval_ends_move_with_the_surface_round_off_only(reference, pattern, eps, tol):
    """Property: the Wilks interval's ends are roots of a smooth profile, so a relative change eps of the
    surface moves them by O(eps) times the likelihood's sensitivity (a few hundred hairs: at most ~1e3 eps),
    not by a jump to another root or to wherever a capped iteration stopped. The tolerance, 1e5 eps, allows
    for the profile's nuisance maximum (finite-difference Newton: perturbations of the likelihood grow by
    up to 1/h^2 in its Hessian, h = 1e-3) and Brent's 1e-12; a jump to another root moves an end by a
    sizeable part of the interval (0.74 relative on a default run's surfaces before the fix)."""
    base = reference[pattern]
    fit = _fit(_pattern(*pattern), _surface(eps, seed=1))
    assert np.isfinite(base.ci_low) and np.isfinite(base.ci_high)
    assert fit.ci_low == pytest.approx(base.ci_low, rel=tol)
    assert fit.ci_high == pytest.approx(base.ci_high, rel=tol)
    assert getattr(fit, "ci_disconnected", False) == getattr(base, "ci_disconnected", False)


@pytest.mark.parametrize("pattern", PATTERNS, ids=lambda p: f"a{p[0]:.2f}-n{p[1]}-s{p[2]}")
def test_point_estimate_moves_with_the_surface_round_off_only(reference, pattern):
    """Property: the maximum of a smooth likelihood moves by O(eps) under a relative change eps = 1e-12 of
    the surface; the tolerance 1e-5 (relative) is the joint maximisation's own (its stopping rule, gain
    < 1e-7, puts alpha~ within ~sqrt(2e-7 / I) of the maximum, I ~ 1e2 to 1e4 its curvature), far below
    a statistical error (5 to 20 %) and the 1 % jumps of a rough likelihood with many local maxima."""
    base = reference[pattern]
    fit = _fit(_pattern(*pattern), _surface(1e-12, seed=2))
    assert fit.alpha_tilde == pytest.approx(base.alpha_tilde, rel=1e-5)
    assert fit.loglik == pytest.approx(base.loglik, abs=1e-6)


def test_surface_is_smooth_across_the_computed_shapes():
    """Property: the interpolant across shapes is C1, so dy/dx (and the hair density) has no jump at a
    computed shape h0_j: the one-sided slopes of y = x lambda(x, alpha~ x) on either side of each interior
    shape agree to the finite difference's O(step) (a linear blend in h0 jumps there by 1-6 %)."""
    s = _surface()
    step = 1e-5
    for h in s.h0[1:-1]:
        for a in (1.0, 3.0, 5.0):
            if not a * (h + 2 * step) < np.min(s.alpha_max):
                continue
            left = (s.forward(np.array([h]), a) - s.forward(np.array([h - step]), a)) / step
            right = (s.forward(np.array([h + step]), a) - s.forward(np.array([h]), a)) / step
            assert right[0] == pytest.approx(left[0], rel=1e-3), (h, a)


def test_a_shorter_neighbour_does_not_end_the_surface_for_drops_it_does_not_bracket():
    """Reference: the two curves bracketing a drop. The C1 blend also reads the outer neighbours; where
    one of them has ended (the smallest drop's curve stops at its loss of stability in the shipped
    family) the surface falls back to the linear blend of the bracketing two, so it ends where they do:
    its reach is the bracketing curves' own, and there it equals their linear blend exactly (weights
    1 - t and t on two numbers: exact to round-off). Below the short curve's end it is the C1 blend."""
    h0, alpha, lam = _table()
    short = lam.copy()
    short[0, alpha > 3.0] = np.nan  # the first curve ends at alpha = 3
    full, cut_short = stats.SurfaceTransform(h0, alpha, lam), stats.SurfaceTransform(h0, alpha, short)
    x = 0.5 * (h0[1] + h0[2])  # bracketed by curves 1 and 2; curve 0 is in its C1 stencil
    t = (x - h0[1]) / (h0[2] - h0[1])
    for a in (4.0, 6.0, 8.0):
        linear = (1 - t) * stats.SurfaceTransform(h0[1:2], alpha, lam[1:2]).stretch(0.0, a) \
            + t * stats.SurfaceTransform(h0[2:3], alpha, lam[2:3]).stretch(0.0, a)
        assert cut_short.stretch(x, a)[0] == pytest.approx(float(linear[0]), rel=1e-14)
    assert cut_short.stretch(x, 2.0)[0] == pytest.approx(full.stretch(x, 2.0)[0], rel=1e-14)
    # the reach: the short curve limits only the drops it brackets (those below h0[1])
    assert cut_short.max_alpha_tilde(CUT) == pytest.approx(min(3.0 / h0[1], full.max_alpha_tilde(CUT)), rel=1e-2)


# ------------------------------------------------------------------ a Wilks set of more than one interval


#: chi2_1(0.95): twice the log-likelihood drop at the ends of a 95% Wilks interval
Q95 = float(sps.chi2.ppf(0.95, 1))


class _Profile:
    """A profile log-likelihood in closed form, as _profile_interval reads it (P.point(a)[0]): twice its
    drop below the maximum 0 is Q95 g(a), so the 95% Wilks set is {g <= 1}."""

    def __init__(self, g):
        self.g = g

    def point(self, a):
        return (-0.5 * Q95 * self.g(a),)


def _interval(g, a_hat=1.5, bounds=(1e-3, 60.0)):
    """_profile_interval of g's profile about its maximum a_hat, whose curvature is Q95 g''/2 = 4 Q95."""
    return _profile_interval(_Profile(g), a_hat, 0.0, 4.0 * Q95, 0.95, bounds)


def test_a_wilks_set_of_two_intervals_is_given_as_its_hull_and_says_so():
    """Analytic profile: g = min(4 (a - 1.5)^2, 4 (a - 2.8)^2), two dips whose barrier between them (g = 1.69
    at a = 2.15, 2 (l_hat - ell) = 6.5) is lower than the stepping looks beyond the threshold (chi2 + 4 =
    7.8), so the set is [1, 2] U [2.3, 3.3]: the hull [1, 3.3], flagged. The ends are Brent roots of a
    smooth function: 1e-9."""
    (low, low_at), (high, high_at), disconnected = _interval(lambda a: min(4 * (a - 1.5) ** 2, 4 * (a - 2.8) ** 2))
    assert low == pytest.approx(1.0, abs=1e-9) and high == pytest.approx(3.3, abs=1e-9)
    assert disconnected and not low_at and not high_at


def test_a_wilks_set_of_one_interval_is_not_flagged():
    """Analytic profile g = 4 (a - 1.5)^2: the set is [1, 2], one interval; a second dip that stays above the
    threshold (g = 1.2 + 4 (a - 2.8)^2 >= 1.2) does not make it two."""
    (low, _), (high, _), disconnected = _interval(lambda a: 4 * (a - 1.5) ** 2)
    assert low == pytest.approx(1.0, abs=1e-9) and high == pytest.approx(2.0, abs=1e-9) and not disconnected
    (low, _), (high, _), disconnected = _interval(lambda a: min(4 * (a - 1.5) ** 2, 1.2 + 4 * (a - 2.8) ** 2))
    assert high == pytest.approx(2.0, abs=1e-9) and not disconnected
