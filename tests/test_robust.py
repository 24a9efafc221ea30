"""Tests of the robust hair fit (rtgel.stats.observed, rtgel.stats.robust_fits, fit_pattern's model='robust'):
the observed-height likelihood against independent numerics, and the robustness checks on samples drawn here
(paper values beta = 0.29, mu = 0.034, sigma = 0.36, cut at the stability limit, alpha~ = 4.4). The full-size
Monte Carlo of the four checks is benchmarks/robust_fits.py (docs/physics.md, "Observed heights"); these are
small versions that still fail when the property is lost."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate
from scipy import stats as sps

from rtgel import model, stats
from rtgel import stats as robust

TRUE = 4.4


@pytest.fixture(scope="module")
def eq3():
    return stats.Eq3Transform()


def _hairs(n, seed, alpha=TRUE):
    return stats.HairDistribution(alpha).rvs(n, np.random.default_rng(seed))


def _convolved_by_quad(s, sigma_m, alpha=TRUE):
    """ln of the Eq. 4 density of ln y (stats.HairDistribution) convolved with N(0, sigma_m^2), by adaptive quadrature."""
    d = stats.HairDistribution(alpha)
    s_max = math.log(d.support()[1])

    def f(t):
        return float(d.pdf(math.exp(t))) * math.exp(t) * sps.norm.pdf(s - t, scale=sigma_m)

    lo, hi = s - 12 * sigma_m, min(s_max, s + 12 * sigma_m)
    return math.log(integrate.quad(f, lo, hi, epsabs=0, epsrel=1e-9, limit=200, points=[min(max(s, lo), hi)])[0])


@pytest.mark.parametrize("sigma_m", [0.01, 0.05, 0.2])
def test_convolution_matches_adaptive_quadrature_of_eq4(eq3, sigma_m):
    """Against scipy.integrate.quad of stats.HairDistribution.pdf times the Gaussian error, in the bulk, across
    the edge and beyond it (hairs planted there so every grid of the likelihood is used)."""
    s_max = math.log(stats.HairDistribution(TRUE).support()[1])
    s = np.array([s_max - 2.0, s_max - 0.5, s_max - 3 * sigma_m, s_max - 0.3 * sigma_m, s_max + sigma_m, s_max + 2.5 * sigma_m, s_max + 9 * sigma_m])
    y = np.concatenate([np.exp(s), _hairs(50, 1)])
    L = robust.ObservedHairLikelihood(y, eq3)
    got = L.log_convolved(TRUE, stats.PAPER_MU, stats.PAPER_SIGMA, sigma_m)[: s.size]
    want = np.array([_convolved_by_quad(v, sigma_m) for v in s])
    np.testing.assert_allclose(got, want, atol=2e-5, rtol=0)


def test_observed_density_integrates_to_one(eq3):
    """Against total probability: the mixture density in y integrates to 1 over (0, inf) (trapezoid in ln y)."""
    y = _hairs(200, 2)
    s = np.linspace(math.log(y.min()) - 0.5, math.log(y.max()) + 0.5, 6001)
    # the contamination range of the fit's data, so the contamination part is the data's own log-uniform density
    L = robust.ObservedHairLikelihood(np.exp(s), eq3, contamination_range=robust.default_contamination_range(y))
    lc, lq = L.log_components(TRUE, stats.PAPER_MU, stats.PAPER_SIGMA, 0.03, 0.0)
    mass = np.trapezoid(np.exp(lc), s)
    assert mass == pytest.approx(1.0, abs=2e-4)  # the log-normal mass below the grid is < 1e-4


def test_small_error_limit_is_the_exact_eq4_likelihood(eq3):
    """Against stats.hair_loglike: with sigma_m -> 0 and w = 0 the observed-height likelihood is Eq. 4's."""
    y = _hairs(300, 3)
    a = 1.05 * TRUE  # every hair strictly inside the support
    L = robust.ObservedHairLikelihood(y, eq3)
    exact = stats.hair_loglike(y, a, eq3, stats.PAPER_MU, stats.PAPER_SIGMA)
    assert L.loglike(a, stats.PAPER_MU, stats.PAPER_SIGMA, 1e-4, 0.0) == pytest.approx(exact, abs=1e-3)


def test_fit_is_regular_with_a_wilks_interval(eq3):
    """Against the chi2_1 quantile: the estimate is interior and the interval's ends are where the profile has
    fallen by chi2_1(0.95)/2 (re-maximising sigma_m there)."""
    y = _hairs(500, 4)
    f = robust.fit_alpha_tilde_robust(y, eq3)
    assert f.ci_low < f.alpha_tilde < f.ci_high and not (f.ci_low_at_bound or f.ci_high_at_bound)
    for end in (f.ci_low, f.ci_high):
        assert 2 * (f.loglik - robust.profile_loglike(y, f, end, eq3)) == pytest.approx(sps.chi2.ppf(0.95, 1), abs=2e-3)


def test_one_long_hair_does_not_move_the_estimate(eq3):
    """Check 1 against the same hairs without the outlier: a hair at 1.6x the largest among 500 moves alpha~ by
    < 5 % (the exact fit's estimate jumps by > 30 %), and the interval still covers the truth."""
    y = _hairs(500, 5)
    y_out = np.append(y, 1.6 * y.max())
    clean, dirty = robust.fit_alpha_tilde_robust(y, eq3), robust.fit_alpha_tilde_robust(y_out, eq3)
    assert abs(dirty.alpha_tilde / clean.alpha_tilde - 1) < 0.05
    assert dirty.ci_low <= TRUE <= dirty.ci_high
    assert stats.fit_alpha_tilde(y_out, ks=False).alpha_tilde > 1.3 * stats.fit_alpha_tilde(y, ks=False).alpha_tilde


def test_relative_noise_bias_and_clean_rmse(eq3):
    """Checks 2 and 3, small: over 12 draws of 500 hairs, the mean with 5 % Gaussian relative noise is within 3 %
    of the truth (the draws' standard error is ~1 %), and on the clean draws the RMSE is at most 1.3 times
    that of the exact Eq. 4 fit (stats.fit_alpha_tilde, mu and sigma fixed)."""
    noisy, clean, exact = [], [], []
    for r in range(12):
        rng = np.random.default_rng([77, r])
        y = stats.HairDistribution(TRUE).rvs(500, rng)
        noisy.append(robust.fit_alpha_tilde_robust(y * (1 + 0.05 * rng.standard_normal(y.size)), eq3).alpha_tilde)
        clean.append(robust.fit_alpha_tilde_robust(y, eq3).alpha_tilde)
        exact.append(stats.fit_alpha_tilde(y, ks=False).alpha_tilde)
    assert abs(np.mean(noisy) / TRUE - 1) < 0.03
    rmse = lambda v: float(np.sqrt(np.mean((np.asarray(v) - TRUE) ** 2)))  # noqa: E731
    assert rmse(clean) <= 1.3 * rmse(exact)


@pytest.mark.slow
def test_interval_coverage_with_noise_and_an_outlier(eq3):
    """Check 4, small: the 95 % intervals cover the truth in at least 36 of 40 draws (n = 300) with 5 % noise and
    with one outlier; at a true 95 % the chance of fewer is 4 % per case. The exact fit covers < 50 % with the outlier."""
    hit_noise = hit_out = hit_exact = 0
    for r in range(40):
        rng = np.random.default_rng([78, r])
        y = stats.HairDistribution(TRUE).rvs(300, rng)
        f = robust.fit_alpha_tilde_robust(y * (1 + 0.05 * rng.standard_normal(y.size)), eq3)
        hit_noise += f.ci_low <= TRUE <= f.ci_high
        y_out = np.append(y, 1.6 * y.max())
        f = robust.fit_alpha_tilde_robust(y_out, eq3)
        hit_out += f.ci_low <= TRUE <= f.ci_high
        e = stats.fit_alpha_tilde(y_out, ks=False)
        hit_exact += e.ci_low <= TRUE <= e.ci_high
    assert hit_noise >= 36 and hit_out >= 36
    assert hit_exact < 20


def test_influence_flags_the_outlier_only(eq3):
    """Against the planted outlier: it is the only hair the contamination claims (posterior > 0.5), and leaving it
    out moves alpha~ by < 1 %."""
    y = np.append(_hairs(400, 6), 0.0)
    y[-1] = 1.6 * y[:-1].max()
    f = robust.fit_alpha_tilde_robust(y, eq3)
    inf = robust.influence(y, f, eq3, k=3)
    assert inf.index[0] == y.size - 1 and list(np.flatnonzero(inf.flagged)) == [y.size - 1]
    assert abs(inf.relative_change[0]) < 0.01
    assert inf.alpha_tilde_without.shape == (3,)


def test_estimated_contamination_stays_in_its_range(eq3):
    """Against the fixed-w fit: with w estimated on [0, 0.2] the estimate agrees within 2 % and w is about the
    outlier share (1 of 401, well under 0.05)."""
    y = np.append(_hairs(400, 7), 0.0)
    y[-1] = 1.6 * y[:-1].max()
    fixed = robust.fit_alpha_tilde_robust(y, eq3)
    free = robust.fit_alpha_tilde_robust(y, eq3, contamination=None)
    assert not free.contamination_fixed and 0 <= free.contamination < 0.05
    assert free.alpha_tilde == pytest.approx(fixed.alpha_tilde, rel=0.02)


def test_fixed_measurement_error_is_held(eq3):
    """Against the argument: a fixed sigma_m is reported as given and counted out of AIC's parameters."""
    y = _hairs(300, 8)
    f = robust.fit_alpha_tilde_robust(y, eq3, measurement_error=0.03)
    assert f.measurement_error == pytest.approx(0.03) and f.measurement_error_fixed
    assert f.aic == pytest.approx(2 - 2 * f.loglik)


def test_surface_transform_built_from_eq3_gives_the_eq3_fit(eq3):
    """Against Eq3Transform: a FEM-like surface whose curves are Eq. 3 itself gives the same robust fit."""
    h0, alpha = np.linspace(0.2, 2.3, 6), np.linspace(0.0, 16.0, 161)
    surface = stats.SurfaceTransform(h0, alpha, np.array([model.stretch(alpha, model.PAPER_BETA) for _ in h0]), extrapolate="eq3")
    y = np.append(_hairs(300, 9), 0.0)
    y[-1] = 1.6 * y[:-1].max()
    f_eq3, f_fem = robust.fit_alpha_tilde_robust(y, eq3), robust.fit_alpha_tilde_robust(y, surface)
    assert f_fem.alpha_tilde == pytest.approx(f_eq3.alpha_tilde, rel=2e-3)
    assert f_fem.ci_high == pytest.approx(f_eq3.ci_high, rel=5e-3)
    assert f_fem.transform["transform"] == "fem"


def test_joint_fit_with_drops_resists_an_outlier(eq3):
    """Against the truth and stats.fit_alpha_tilde_joint: with mu, sigma fitted from 300 drops, the robust joint
    interval covers alpha~ = 4.4 with an outlier present, mu, sigma come out near the truth with finite standard
    errors, and the exact joint fit is hijacked (> 6)."""
    rng = np.random.default_rng(10)
    drops = stats.TruncatedLogNormal().rvs(300, rng)
    y = stats.HairDistribution(TRUE).rvs(400, rng)
    y = np.append(y, 1.6 * y.max())
    f = robust.fit_alpha_tilde_robust_joint(y, drops, eq3)
    assert f.method == "joint" and f.n_drops == 300
    assert f.ci_low <= TRUE <= f.ci_high
    assert abs(f.mu - stats.PAPER_MU) < 4 * f.mu_se and abs(f.sigma - stats.PAPER_SIGMA) < 4 * f.sigma_se
    assert stats.fit_alpha_tilde_joint(y, drops, ks=False).alpha_tilde > 6


def test_mixture_density_integrates_to_one_with_the_contamination(eq3):
    """Against total probability: with w = 0.2 the observed density (logpdf, a density in y) still integrates to 1
    over (0, inf) on a grid spanning the contamination range."""
    y = _hairs(200, 11)
    lo, hi = robust.default_contamination_range(y)
    s = np.linspace(math.log(lo), math.log(hi), 8001)
    L = robust.ObservedHairLikelihood(np.exp(s), eq3, contamination_range=(lo, hi))
    dens = np.exp(L.logpdf(TRUE, stats.PAPER_MU, stats.PAPER_SIGMA, 0.05, 0.2))
    assert np.trapezoid(dens * np.exp(s), s) == pytest.approx(1.0, abs=5e-4)


def test_fit_pattern_exact_model_is_the_exact_fit_bit_for_bit():
    """Against stats.fit_alpha_tilde and fit_alpha_tilde_joint: model='exact' gives the paper's Eq. 4 fit unchanged
    (every field equal), and the default model is the robust one."""
    from rtgel.fits import fit_pattern

    y, x = _hairs(300, 12), stats.TruncatedLogNormal().rvs(200, random_state=13)
    assert fit_pattern(y, 0.29, 4e-4, model="exact").fits["eq3"] == stats.fit_alpha_tilde(y, 0.29)
    assert fit_pattern(y, 0.29, 4e-4, drops=x, model="exact").fits["eq3"] == stats.fit_alpha_tilde_joint(y, x, 0.29)
    pf = fit_pattern(y, 0.29, 4e-4)
    assert pf.model == "robust" and isinstance(pf.fits["eq3"], robust.RobustFit)
    with pytest.raises(ValueError, match="model"):
        fit_pattern(y, 0.29, 4e-4, model="huber")


def test_pattern_tables_record_both_models_the_influence_and_the_flags():
    """Against the planted outlier and the fits themselves: the dataset of the robust model holds the exact one beside
    it (suffix _exact, same numbers as fit_pattern's), alpha~ without each of the 5 largest hairs, the contamination
    posterior and the flag of the outlier; every row names its model."""
    from rtgel.fits import fit_pattern, pattern_tables

    y = np.append(_hairs(300, 14), 0.0)
    y[-1] = 1.6 * y[:-1].max()
    robust_pf, exact_pf = (fit_pattern(y, 0.29, 4e-4, 500.0, 1070.0, model=m) for m in ("robust", "exact"))
    ds, rows = pattern_tables("p", robust_pf, "configured value", compare=[exact_pf])
    assert ds.attrs["model"] == "robust" and ds.attrs["models_compared"] == "exact" and ds.attrs["contamination"] == "0.01"
    assert float(ds["alpha_tilde_eq3"]) == robust_pf.fits["eq3"].alpha_tilde
    assert float(ds["alpha_tilde_eq3_exact"]) == exact_pf.fits["eq3"].alpha_tilde and "ks_eq3_exact" in ds
    assert ds["alpha_tilde_without_eq3"].shape == (5,) and int(ds["largest_index_eq3"][0]) == y.size - 1
    assert abs(float(ds["relative_change_eq3"][0])) < 0.01
    assert int(ds["flagged_eq3"][-1]) == 1 and float(ds["contamination_posterior_eq3"][-1]) > 0.5
    assert 0.02 < float(ds["measurement_error_eq3"]) < 0.3 and np.all(np.isfinite(ds["pdf_eq3"]))
    assert {r["model"] for r in rows} == {"robust", "exact"}
    a = {r["model"]: r["value"] for r in rows if r["quantity"] == "alpha_tilde"}
    assert a["exact"] > 1.3 * a["robust"]  # the exact fit is hijacked by the outlier, the robust one is not


def test_fem_surface_without_continuation_caps_the_robust_bounds(eq3):
    """Against the transform's range: a FEM surface whose curves end at alpha = 4 (no continuation) cannot produce
    alpha~ = 4.4 hairs up to the cut; the robust fit stays inside max_alpha_tilde (or fails with NaN), as the exact one."""
    h0, alpha = np.linspace(0.2, 2.3, 6), np.linspace(0.0, 4.0, 41)
    surface = stats.SurfaceTransform(h0, alpha, np.array([model.stretch(alpha, model.PAPER_BETA) for _ in h0]))
    y = _hairs(200, 15, alpha=1.0)
    f = robust.fit_alpha_tilde_robust(y, surface)
    cap = surface.max_alpha_tilde(stats.DEFAULT_CUT)
    assert np.isnan(f.alpha_tilde) or f.ci_high <= cap
    failed = robust.fit_alpha_tilde_robust(y, surface, bounds=(2 * cap, 60.0))
    assert np.isnan(failed.alpha_tilde) and failed.loglik == -np.inf


def test_cli_defaults_to_the_robust_model_and_keeps_the_json_keys(tmp_path, capsys):
    """Against stats.fit_alpha_tilde_robust on the same file and the --json contract: the old keys stay, model,
    measurement_error, contamination are added; --measurement-error is held; an out-of-range value is refused."""
    import json

    from rtgel.cli import main
    from rtgel.measurements import write_heights

    y = _hairs(300, 16)
    p = tmp_path / "hairs.csv"
    write_heights(p, y, ["synthetic"])
    assert main(["fit-hairs", str(p), "--omega2", "700", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    f = robust.fit_alpha_tilde_robust(y, stats.Eq3Transform(0.29))
    assert {"alpha_tilde", "alpha_tilde_low", "alpha_tilde_high", "G_Pa", "G_low_Pa", "G_high_Pa", "interval_one_sided"} <= set(out)
    assert out["model"] == "robust" and out["contamination"] == 0.01  # exact by construction: the default, echoed
    # the CSV holds the heights to 12 digits
    assert [out[k] for k in ("alpha_tilde", "alpha_tilde_low", "alpha_tilde_high")] == pytest.approx([f.alpha_tilde, f.ci_low, f.ci_high], rel=1e-6)
    assert out["measurement_error"] == pytest.approx(f.measurement_error, rel=1e-6)
    assert main(["fit-hairs", str(p), "--measurement-error", "0.05", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["measurement_error"] == pytest.approx(0.05)
    with pytest.raises(SystemExit):
        main(["fit-hairs", str(p), "--measurement-error", "nan"])
    assert "measurement-error" in capsys.readouterr().err


@pytest.mark.parametrize(
    "edit, ok",
    [
        ({}, True),
        ({"measurement_error": 0.05, "contamination": None, "model": "exact"}, True),
        ({"model": "huber"}, False),
        ({"measurement_error": float("inf")}, False),
        ({"measurement_error": 0.5}, False),
        ({"measurement_error_floor": 0.0}, False),
        ({"contamination": 0.2}, False),
        ({"contamination": -0.01}, False),
    ],
)
def test_schema_takes_the_robust_settings_finite_and_in_range(edit, ok):
    """Against workflow/schemas/config.schema.yaml: fit.model is robust or exact, fit.measurement_error null or a finite
    number in (0, 0.3], the floor in (0, 0.3], fit.contamination null or in [0, 0.2)."""
    import jsonschema
    import yaml

    from conftest import ROOT

    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg["fit"].update(edit)
    fit_schema = dict(schema["properties"]["fit"], **{"$defs": schema["$defs"]})
    valid = jsonschema.Draft202012Validator(fit_schema).is_valid(cfg["fit"])
    assert valid == ok


def test_non_finite_settings_are_refused_by_the_config_checks_and_fit_pattern():
    """Against the contract that fit settings are finite: NaN passes JSON-schema ranges, so the config cross-checks and
    fit_pattern refuse it, naming the key."""
    import yaml

    from conftest import ROOT
    from rtgel.config import check_config
    from rtgel.fits import fit_pattern

    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg["fit"]["measurement_error"] = float("nan")
    with pytest.raises(ValueError, match="fit.measurement_error"):
        check_config(cfg)
    with pytest.raises(ValueError, match="contamination"):
        fit_pattern(_hairs(50, 17), 0.29, 4e-4, contamination=float("nan"))
