"""Hair statistics (paper Eq. 4, Fig. 4): truncated log-normal, transformed density, ML fits of alpha~ and beta."""

import numpy as np
import pytest
from scipy import integrate
from scipy import stats as sps

from rtgel import model, stats
from rtgel.fits import synthetic_sets
from conftest import load_config


def test_default_cut_is_the_pendant_stability_limit():
    """Reference: rtgel.pendant's volume maximum of the Young-Laplace family (the drops' stability limit).

    Tolerance 1e-6 relative: the place of a maximum is known only to the square root of the error of the
    function maximised, and h0 at the limit moves by up to 4e-7 with the ODE tolerance and by 1e-7 from
    one processor to another (docs/physics.md#stability-limit). A wrong constant (another digit, another
    shape model) is off by far more."""
    from rtgel import pendant

    assert stats.DEFAULT_CUT == pytest.approx(pendant.stability_limit().h0, rel=1e-6)


def test_truncated_lognormal_matches_scipy():
    """Reference: scipy.stats.lognorm(s=sigma, scale=e^mu) renormalised by its CDF at the cut."""
    d = stats.TruncatedLogNormal(0.034, 0.36, 2.15)
    base = sps.lognorm(s=0.36, scale=np.exp(0.034))
    x = np.linspace(0.1, 2.1, 9)
    np.testing.assert_allclose(d.pdf(x), base.pdf(x) / base.cdf(2.15), rtol=1e-12)
    assert d.pdf(2.2) == 0.0 and d.cdf(3.0) == 1.0  # exact by construction: zero past the cut, the cdf clipped at 1
    np.testing.assert_allclose(d.cdf(d.ppf([0.1, 0.5, 0.9])), [0.1, 0.5, 0.9], rtol=1e-10)


@pytest.mark.parametrize("alpha_tilde", [0.0, 1.93, 6.36, 9.21, 25.0])
@pytest.mark.parametrize("cut", [stats.DEFAULT_CUT, None])
def test_hair_density_integrates_to_one(alpha_tilde, cut):
    """Reference: adaptive quadrature (scipy.integrate.quad) of Eq. 4 over its support; the CDF agrees."""
    d = stats.HairDistribution(alpha_tilde, cut=cut)
    hi = d.support()[1]
    top = hi if np.isfinite(hi) else float(d.ppf(1 - 1e-12))
    total = integrate.quad(d.pdf, 0, top, limit=400, points=[0.5, 1, 2])[0]
    assert total == pytest.approx(1.0, abs=1e-7)
    y = d.ppf(0.3)
    assert integrate.quad(d.pdf, 0, y, limit=200)[0] == pytest.approx(0.3, abs=1e-7)
    if cut is not None:
        assert d.pdf(hi * 1.001) == 0.0 and d.pdf(hi * 0.999) > 0  # exact by construction: zero outside the support


def test_hair_density_is_the_transformed_sample():
    """Reference: a Monte Carlo sample of drops pushed through Eq. 3 (the definition of Eq. 4), KS test."""
    d = stats.HairDistribution(6.36)
    x = stats.TruncatedLogNormal().rvs(20000, random_state=11)
    y = model.hair_height(x, 6.36)
    assert sps.kstest(y, d.cdf).pvalue > 1e-3


def test_initial_fit_recovers_mu_sigma():
    """Reference: the generating mu, sigma (paper Fig. 4A), within 3.5 standard errors, over several seeds; the
    uncut estimate of sigma is biased low by the missing tail, the cut one is not (mean over seeds)."""
    d = stats.TruncatedLogNormal(0.034, 0.36)
    mus, sigmas, uncut = [], [], []
    for seed in range(8):
        f = stats.fit_initial(d.rvs(754, random_state=seed))
        assert abs(f.mu - 0.034) < 3.5 * f.mu_se and abs(f.sigma - 0.36) < 3.5 * f.sigma_se
        mus.append(f.mu)
        sigmas.append(f.sigma)
        uncut.append(stats.fit_initial(d.rvs(754, random_state=seed), cut=None).sigma)
    assert abs(np.mean(sigmas) - 0.36) < 0.01
    assert np.mean(uncut) < np.mean(sigmas) - 0.005
    with pytest.raises(ValueError, match="exceed the cut"):
        stats.fit_initial([1.0, 2.5])


@pytest.mark.slow
def test_alpha_tilde_interval_coverage():
    """Reference: the binomial law of coverage. 3 alpha~ (the paper's) x 150 draws of n = 380 (two seeds
    streams): the nominal 95% profile-likelihood interval must cover the truth in 95% of draws; with 450 draws
    the binomial standard deviation is 1.03%, and the band [91.5%, 98.5%] is +-3.4 sd. The bias-corrected
    estimate is unbiased to within 3 standard errors of the mean."""
    covered = total = 0
    for k, a in enumerate((1.93, 6.36, 9.21)):
        d = stats.HairDistribution(a)
        rng = np.random.default_rng(1000 + k)
        est = []
        for _ in range(150):
            f = stats.fit_alpha_tilde(d.rvs(380, random_state=rng), ks=False)
            covered += f.ci_low <= a <= f.ci_high
            total += 1
            est.append(f.alpha_tilde_bc)
        est = np.array(est)
        assert abs(est.mean() - a) < 3 * est.std() / np.sqrt(est.size)
    assert 0.915 <= covered / total <= 0.985, covered / total


def test_identifiability_only_beta_alpha_tilde():
    """Reference: Eq. 3 depends on beta and alpha~ only through their product (docs/physics.md#identifiability): fits with two betas
    give the same beta alpha~ and likelihood."""
    y = stats.HairDistribution(6.36, beta=0.29).rvs(400, random_state=5)
    f1 = stats.fit_alpha_tilde(y, beta=0.29, ks=False)
    f2 = stats.fit_alpha_tilde(y, beta=0.35, ks=False)
    assert 0.29 * f1.alpha_tilde == pytest.approx(0.35 * f2.alpha_tilde, rel=1e-6)
    assert f1.loglik == pytest.approx(f2.loglik, abs=1e-6)


def test_shipped_synthetic_sets_are_recovered():
    """Reference: the parameters in config.yaml's synthetic section that the sets are drawn with; each pattern's
    interval (beta, mu, sigma as generated) contains its alpha~, and G = rho g_eff l_c / alpha~ its G."""
    cfg = load_config()
    syn = cfg["synthetic"]
    sets = synthetic_sets(syn, stats.DEFAULT_CUT)
    x, meta = sets["synthetic_initial"]
    assert meta["synthetic"] == "true" and len(x) == syn["initial"]["n"]
    f0 = stats.fit_initial(x)
    assert abs(f0.mu - syn["initial"]["mu"]) < 3 * f0.mu_se and abs(f0.sigma - syn["initial"]["sigma"]) < 3 * f0.sigma_se
    for name, pat in syn["patterns"].items():
        y, meta = sets[f"synthetic_{name}"]
        assert all(k.startswith("synthetic") for k in sets) and meta["note"].startswith("SYNTHETIC")
        f = stats.fit_alpha_tilde(y, beta=syn["beta"], mu=syn["initial"]["mu"], sigma=syn["initial"]["sigma"])
        assert f.ci_low <= pat["alpha_tilde"] <= f.ci_high, (name, f)
        exp = dict(cfg["experiments"][name], **cfg["melts"][cfg["experiments"][name]["melt"]])
        from rtgel import params

        lc = params.capillary_length(exp["gamma_N_per_m"], exp["rho_kg_per_m3"], exp["R_m"], exp["omega1_rpm"])
        w2 = params.omega2_for_alpha_tilde(exp["gamma_N_per_m"], exp["rho_kg_per_m3"], exp["R_m"], exp["omega1_rpm"], pat["G_Pa"], pat["alpha_tilde"])
        g = params.acceleration_jump(exp["R_m"], exp["omega1_rpm"], w2)
        G, lo, hi = stats.shear_modulus_interval(f, exp["rho_kg_per_m3"], g, lc)
        assert lo <= pat["G_Pa"] <= hi


@pytest.mark.slow
def test_uncut_fit_is_biased_low():
    """Reference: docs/physics.md#uncut-bias, the claim that fitting the uncut density biases alpha~ low by several percent (mean
    over draws of n = 380 at alpha~ = 6.36), while the cut, bias-corrected fit is within 1%."""
    d = stats.HairDistribution(6.36)
    rng = np.random.default_rng(3)
    cut, uncut = [], []
    for _ in range(40):
        y = d.rvs(380, random_state=rng)
        cut.append(stats.fit_alpha_tilde(y, ks=False).alpha_tilde_bc)
        uncut.append(stats.fit_alpha_tilde(y, cut=None, ks=False).alpha_tilde)
    assert np.mean(uncut) < 0.97 * 6.36
    assert abs(np.mean(cut) / 6.36 - 1) < 0.01


def test_beta_from_an_eq3_curve_and_from_shapes():
    """Reference: a curve generated by Eq. 3 with beta = 0.3 gives back 0.3 by least squares; the shape beta
    at h0 = l_c is the centroid height ~0.29 of the paper."""
    a = np.linspace(0, 10, 41)
    lam = model.stretch(a, 0.3)
    lam[-3:] = np.nan  # unconverged points are ignored
    b, rms, n = stats.beta_from_curve(a, lam, (0, 6))
    assert b == pytest.approx(0.3, rel=1e-7) and rms < 1e-8 and n == 24
    assert stats.reference_h0(0.034, 0.36, "mode") == pytest.approx(np.exp(0.034 - 0.36**2))
    assert stats.reference_h0(0.034, 0.36, "lc") == 1.0  # exact by construction: the drop h0 = l_c


def _eq3_surface(beta_of_h0, h0=(0.25, 0.5, 1.0, 1.5, 2.0, 2.16), alpha=np.linspace(0, 25, 101)):
    h0 = np.asarray(h0)
    lam = np.stack([model.stretch(alpha, beta_of_h0(h)) for h in h0])
    return h0, alpha, lam


def test_fem_surface_transform_reproduces_eq3_when_built_from_it():
    """Reference: Eq. 3 itself. A synthetic 'FEM' surface built from Eq. 3 with a constant beta must give the
    same density (inverse by interpolation, Jacobian by the interpolant's derivative) and the same fit."""
    tr = stats.SurfaceTransform(*_eq3_surface(lambda h: 0.29))
    y = stats.HairDistribution(6.36).rvs(380, random_state=2)
    yy = np.linspace(0.1, 8, 40)
    x_fem, d_fem = tr.inverse(yy, 6.36)
    np.testing.assert_allclose(x_fem, model.drop_height(yy, 6.36), rtol=1e-4)
    np.testing.assert_allclose(d_fem, model.ddrop_height_dy(yy, 6.36), rtol=2e-3)
    f_eq3 = stats.fit_alpha_tilde(y)
    f_fem = stats.fit_alpha_tilde(y, transform=tr)
    assert f_fem.alpha_tilde == pytest.approx(f_eq3.alpha_tilde, rel=1e-3)
    assert f_fem.loglik == pytest.approx(f_eq3.loglik, abs=0.05)
    d = stats.HairDistribution(6.36, transform=tr)
    assert integrate.quad(d.pdf, 0, d.support()[1], limit=400)[0] == pytest.approx(1.0, abs=1e-4)


def test_fem_surface_with_shape_dependent_beta_wins_on_its_own_data():
    """Reference: data drawn from a surface whose beta grows with h0 (as the centroid's does) are fitted better
    (higher likelihood, lower AIC) by that surface than by Eq. 3 with one beta; beyond the surface's alpha range
    the transform is undefined unless continued with Eq. 3."""
    tr = stats.SurfaceTransform(*_eq3_surface(lambda h: 0.2 + 0.1 * h))
    d = stats.HairDistribution(6.36, transform=tr)
    y = d.rvs(380, random_state=4)
    f_fem = stats.fit_alpha_tilde(y, transform=tr)
    f_eq3 = stats.fit_alpha_tilde(y, beta=0.29)
    assert f_fem.ci_low <= 6.36 <= f_fem.ci_high
    assert f_fem.aic < f_eq3.aic
    short = stats.SurfaceTransform(*_eq3_surface(lambda h: 0.29, alpha=np.linspace(0, 8, 33)))
    assert short.max_alpha_tilde(stats.DEFAULT_CUT) == pytest.approx(8 / stats.DEFAULT_CUT, rel=1e-2)
    assert np.isnan(stats.fit_alpha_tilde(y, transform=short).alpha_tilde)
    cont = stats.SurfaceTransform(*_eq3_surface(lambda h: 0.29, alpha=np.linspace(0, 8, 33)), extrapolate="eq3")
    assert np.isfinite(stats.fit_alpha_tilde(y, transform=cont).alpha_tilde)


def test_fem_table_reads_status_codes():
    """Reference: the FEM dataset convention of rtgel.fem.continuation (status 0 converged, 1 not reached, 2 past a
    limit point): only status-0 points enter."""
    import xarray as xr

    h0, alpha, lam = _eq3_surface(lambda h: 0.29, h0=(0.5, 1.0), alpha=np.linspace(0, 4, 5))
    status = np.zeros(lam.shape, int)
    status[1, -1] = 1
    ds = xr.Dataset({"stretch": (("h0_over_lc", "alpha"), lam), "status": (("h0_over_lc", "alpha"), status)}, coords={"h0_over_lc": list(h0), "alpha": alpha})
    _, _, out = stats.fem_stretch_table(ds)
    assert np.isnan(out[1, -1]) and np.isfinite(out[0, -1])
