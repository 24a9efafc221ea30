"""Joint fit of alpha~, mu, sigma from the initial drops and the hairs (profile likelihood), and one-sided G."""

import json

import numpy as np
import pytest
from scipy import optimize

from rtgel import params, stats
from rtgel.cli import main
from rtgel.fits import hair_fits, synthetic_sets
from rtgel.measurements import write_heights
from conftest import load_config

TRUE_MU, TRUE_SIGMA = 0.034, 0.36


def _draws(alpha_tilde, n_draws, seed, n_drops=754, n_hairs=380):
    d0 = stats.TruncatedLogNormal(TRUE_MU, TRUE_SIGMA)
    d = stats.HairDistribution(alpha_tilde, mu=TRUE_MU, sigma=TRUE_SIGMA)
    rng = np.random.default_rng(seed)
    for _ in range(n_draws):
        yield d0.rvs(n_drops, random_state=rng), d.rvs(n_hairs, random_state=rng)


def test_truncated_normal_solver_matches_the_initial_fit():
    """Reference: rtgel.stats.fit_initial, an independent Nelder-Mead maximisation of the truncated log-normal
    likelihood; the Newton solver on the sufficient statistics must find the same (mu, sigma), with and without
    the cut, from a poor start."""
    for seed in range(4):
        x = stats.TruncatedLogNormal(TRUE_MU, TRUE_SIGMA).rvs(754, random_state=seed)
        lx = np.log(x)
        for cut in (stats.DEFAULT_CUT, None):
            f = stats.fit_initial(x, cut=cut)
            L = None if cut is None else np.log(cut)
            mu, s, _, H = stats.lognormal.truncated_normal_ml(x.size, lx.sum(), lx @ lx, L, 0.5, 0.8)
            assert mu == pytest.approx(f.mu, abs=2e-8) and s == pytest.approx(f.sigma, abs=2e-8)
            # its Hessian gives the initial fit's standard errors (central differences there)
            se = np.sqrt(np.diag(np.linalg.inv(x.size * H)))
            if cut is not None:
                np.testing.assert_allclose(se, [f.mu_se, f.sigma_se], rtol=1e-3)


def test_profile_equals_brute_force_maximum_of_the_joint_likelihood():
    """Reference: the joint log-likelihood written as TruncatedLogNormal.loglike(drops) + HairDistribution.loglike
    (hairs) (the library's densities, not the pooled sufficient statistics), maximised over (mu, sigma) by
    Nelder-Mead at several alpha~."""
    x = stats.TruncatedLogNormal(TRUE_MU, TRUE_SIGMA).rvs(754, random_state=1)
    y = stats.HairDistribution(6.36).rvs(380, random_state=2)
    J = stats.JointLikelihood(y, x, stats.Eq3Transform(0.29))

    def full(a, mu, s):
        return stats.TruncatedLogNormal(mu, s).loglike(x) + stats.HairDistribution(a, mu=mu, sigma=s).loglike(y)

    assert J.loglike(6.5, 0.03, 0.35)[0] == pytest.approx(full(6.5, 0.03, 0.35), abs=1e-8)
    for a in (6.2, 6.5, 7.0):
        lp, mu, s, _ = J.profile_point(a)
        r = optimize.minimize(lambda p: -full(a, *p), [0.0, 0.4], method="Nelder-Mead", options={"xatol": 1e-9, "fatol": 1e-11, "maxiter": 4000})
        assert lp == pytest.approx(-r.fun, abs=1e-7)
        np.testing.assert_allclose([mu, s], r.x, atol=1e-6)
    # below the support edge no (mu, sigma) helps
    a_min = stats.Eq3Transform(0.29).alpha_tilde_for_edge(y.max(), stats.DEFAULT_CUT)
    assert J.profile(0.99 * a_min) == -np.inf and np.isfinite(J.profile(1.01 * a_min))


@pytest.mark.slow
def test_joint_interval_coverage_and_mu_sigma_recovery():
    """Reference: the binomial law of coverage. 3 alpha~ (the paper's) x 100 draws of an initial sample n = 754 and
    a hair sample n = 380 from the truncated log-normal (mu = 0.034, sigma = 0.36): the nominal 95% profile
    interval must cover the truth in 95% of draws. With 300 draws (kept few for time: ~5 s) the binomial
    sd is 1.26%; the band [91%, 99%] is +-3.2 sd. mu, sigma: each within 4 standard errors of the truth, and their means over the draws within half a
    standard error (the joint mu is pulled up by ~0.4 se because alpha~ sits at its support edge, below the truth)."""
    covered = total = 0
    mus, sigmas = [], []
    for k, a in enumerate((1.93, 6.36, 9.21)):
        for x, y in _draws(a, 100, 4242 + k):
            f = stats.fit_alpha_tilde_joint(y, x, ks=False)
            assert f.method == "joint" and f.n_drops == 754
            covered += f.ci_low <= a <= f.ci_high
            total += 1
            assert abs(f.mu - TRUE_MU) < 4 * f.mu_se and abs(f.sigma - TRUE_SIGMA) < 4 * f.sigma_se
            mus.append((f.mu - TRUE_MU) / f.mu_se)
            sigmas.append((f.sigma - TRUE_SIGMA) / f.sigma_se)
    assert 0.91 <= covered / total <= 0.99, covered / total
    assert abs(np.mean(mus)) < 0.5 and abs(np.mean(sigmas)) < 0.5, (np.mean(mus), np.mean(sigmas))


def test_joint_interval_contains_the_fixed_one_at_the_joint_mu_sigma():
    """Reference: the profile likelihood's definition. With theta^ = (mu^, sigma^) the joint estimate,
    l_p(a^) - l_p(a) <= l(a^, theta^) - l(a, theta^) for every a (checked on a grid), and the profile's curvature
    (the Schur complement) is at most the fixed one's, so its edge ratio rho is smaller: whenever the joint
    threshold is at least the fixed one, the joint interval contains the fixed interval at theta^. On the shipped
    4C pattern the fixed interval at the drops' own fit (the old workflow) misses the generating alpha~ and the
    joint one covers it (the reported defect)."""
    for x, y in _draws(6.36, 12, 99):
        fj = stats.fit_alpha_tilde_joint(y, x, ks=False)
        ff = stats.fit_alpha_tilde(y, mu=fj.mu, sigma=fj.sigma, ks=False)
        assert fj.rho_edge <= ff.rho_edge * (1 + 1e-3)
        J = stats.JointLikelihood(y, x, stats.Eq3Transform())
        l_hat = J.profile(fj.alpha_tilde)
        for a in np.linspace(fj.alpha_tilde_min, fj.ci_high * 1.2, 9)[1:]:
            cond = stats.hair_loglike(y, fj.alpha_tilde, stats.Eq3Transform(), fj.mu, fj.sigma) - stats.hair_loglike(y, a, stats.Eq3Transform(), fj.mu, fj.sigma)
            assert l_hat - J.profile(a) <= cond + 1e-7
        if fj.lr_threshold >= ff.lr_threshold:
            assert fj.ci_low <= ff.ci_low * (1 + 1e-7) and fj.ci_high >= ff.ci_high * (1 - 1e-7)
    syn = load_config()["synthetic"]
    sets = synthetic_sets(syn, stats.DEFAULT_CUT)
    x, y = sets["synthetic_initial"][0], sets["synthetic_fig4c_vps8"][0]
    f0 = stats.fit_initial(x)
    ff = stats.fit_alpha_tilde(y, beta=syn["beta"], mu=f0.mu, sigma=f0.sigma)
    fj = stats.fit_alpha_tilde_joint(y, x, beta=syn["beta"])
    a = syn["patterns"]["fig4c_vps8"]["alpha_tilde"]
    assert not ff.ci_low <= a <= ff.ci_high
    assert fj.ci_low <= a <= fj.ci_high


@pytest.mark.parametrize("beta", [0.29, 0.2891, 0.25])
def test_shipped_synthetic_sets_are_covered_by_the_joint_intervals(beta):
    """Reference: config.yaml's synthetic section (the values the sets were drawn with, beta = 0.29). Only
    beta alpha~ is identified (docs/physics.md#identifiability), so with the beta used by the fit the generating value on that scale
    is 0.29 alpha~_true / beta; the joint interval must contain it for each pattern, and the joint mu, sigma
    are within 3 se of the generating ones."""
    syn = load_config()["synthetic"]
    sets = synthetic_sets(syn, stats.DEFAULT_CUT)
    x = sets["synthetic_initial"][0]
    for name, pat in syn["patterns"].items():
        f = stats.fit_alpha_tilde_joint(sets[f"synthetic_{name}"][0], x, beta=beta)
        target = syn["beta"] * pat["alpha_tilde"] / beta
        assert f.ci_low <= target <= f.ci_high, (name, f.ci_low, target, f.ci_high)
        assert abs(f.mu - syn["initial"]["mu"]) < 3 * f.mu_se and abs(f.sigma - syn["initial"]["sigma"]) < 3 * f.sigma_se


def test_joint_fit_with_the_fem_surface_transform():
    """Reference: the Eq. 3 joint fit; a 'FEM' surface built from Eq. 3 with the same beta gives the same
    estimate and interval (the joint machinery does not depend on the transform's form)."""
    from test_stats import _eq3_surface

    tr = stats.SurfaceTransform(*_eq3_surface(lambda h: 0.29))
    x = stats.TruncatedLogNormal().rvs(754, random_state=3)
    y = stats.HairDistribution(6.36).rvs(380, random_state=4)
    fe = stats.fit_alpha_tilde_joint(y, x, ks=False)
    ff = stats.fit_alpha_tilde_joint(y, x, transform=tr, ks=False)
    assert ff.alpha_tilde == pytest.approx(fe.alpha_tilde, rel=1e-3)
    assert ff.ci_high == pytest.approx(fe.ci_high, rel=3e-3)
    assert ff.mu == pytest.approx(fe.mu, abs=1e-3)


def test_g_interval_is_one_sided_when_the_estimate_is_the_support_edge():
    """Reference: G = rho g_eff l_c / alpha~ is decreasing, so G_low = G(alpha~_high) and G_high = G(alpha~_low);
    when the estimate is the support edge alpha~_min (nothing below it fits the largest hair), alpha~_low is the
    estimate, so G_high = G: the output must say the interval is one-sided instead of presenting it as two-sided."""
    syn = load_config()["synthetic"]
    sets = synthetic_sets(syn, stats.DEFAULT_CUT)
    y = sets["synthetic_fig4c_vps8"][0]
    f = stats.fit_alpha_tilde_joint(y, sets["synthetic_initial"][0])
    c = 1070 * 500.0 * 4e-4
    G, lo, hi = stats.shear_modulus_interval(f, 1070, 500.0, 4e-4)
    assert lo == pytest.approx(c / f.ci_high) and hi == pytest.approx(c / f.ci_low)
    assert f.mle_at_edge and f.ci_low_at_edge and f.interval_one_sided
    assert hi == pytest.approx(G, rel=1e-8) and f.alpha_tilde_min == pytest.approx(f.ci_low)
    exp = {"gamma_N_per_m": 0.021, "rho_kg_per_m3": 1070.0, "R_m": 0.0636, "omega1_rpm": 400.0, "omega2_rpm": 700.0}
    ds, rows = hair_fits("p", y, 0.29, "configured value", 0.05, 0.36, stats.DEFAULT_CUT, exp, drops=sets["synthetic_initial"][0], model="exact")
    g_row = next(r for r in rows if r["quantity"] == "G")
    assert "one-sided" in g_row["note"] and int(ds["alpha_tilde_eq3_at_edge"]) == 1  # a 0/1 flag
    # a pattern whose estimate is interior: two-sided, G strictly inside
    for seed in range(40):
        y2 = stats.HairDistribution(6.36).rvs(380, random_state=seed)
        f2 = stats.fit_alpha_tilde(y2, ks=False)
        if not f2.mle_at_edge:
            break
    assert not f2.interval_one_sided
    G2, lo2, hi2 = stats.shear_modulus_interval(f2, 1070, 500.0, 4e-4)
    assert lo2 < G2 < hi2


def test_hair_fits_records_the_method_and_keeps_the_variables():
    """Reference: the fit stage's dataset layout before the joint fit (the variables the figures read): the same
    names exist for both methods, with fit_method saying which, and the joint mu, sigma are added."""
    syn = load_config()["synthetic"]
    sets = synthetic_sets(syn, stats.DEFAULT_CUT)
    x, y = sets["synthetic_initial"][0], sets["synthetic_fig4b_vps8"][0]
    exp = {"gamma_N_per_m": 0.021, "rho_kg_per_m3": 1070.0, "R_m": 0.0636, "omega1_rpm": 400.0, "omega2_rpm": 700.0}
    old = {"alpha_tilde_eq3", "alpha_tilde_eq3_low", "alpha_tilde_eq3_high", "alpha_tilde_eq3_bc", "loglik_eq3", "aic_eq3",
           "ks_eq3", "pdf_eq3", "G_eq3", "G_eq3_low", "G_eq3_high", "h_over_lc"}
    dj, rj = hair_fits("p", y, 0.29, "v", 0.05, 0.36, stats.DEFAULT_CUT, exp, drops=x, model="exact")
    df, rf = hair_fits("p", y, 0.29, "v", 0.05, 0.36, stats.DEFAULT_CUT, exp, model="exact")
    assert old <= set(dj.data_vars) and old <= set(df.data_vars)
    assert dj.attrs["fit_method"] == "joint" and df.attrs["fit_method"] == "fixed" and dj.attrs["n_drops"] == x.size
    # mu held fixed is the given 0.05, copied without arithmetic (tolerance only against a stored-type change); the joint
    # fit moves it by far more than that
    assert float(df["mu_eq3"]) == pytest.approx(0.05, abs=1e-12) and abs(float(dj["mu_eq3"]) - 0.05) > 1e-6 and "mu_eq3_se" in dj
    assert {"mu_joint", "sigma_joint"} <= {r["quantity"] for r in rj}
    assert set(rf[0]) == {"dataset", "fit", "quantity", "value", "low", "high", "unit", "note", "model"}


def test_cli_drops_option_runs_the_joint_fit(tmp_path, capsys):
    """Reference: rtgel.stats.fit_alpha_tilde_joint on the same two files; --drops with --mu is refused."""
    x = stats.TruncatedLogNormal().rvs(754, random_state=5)
    y = stats.HairDistribution(6.36).rvs(380, random_state=6)
    pd_, ph = tmp_path / "drops.csv", tmp_path / "hairs.csv"
    write_heights(pd_, x, ["example, synthetic"], column="h0_over_lc")
    write_heights(ph, y, ["example, synthetic"])
    assert main(["fit-hairs", str(ph), "--drops", str(pd_), "--omega2", "700", "--model", "exact", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    f = stats.fit_alpha_tilde_joint(y, x)
    assert out["method"] == "joint" and out["n_drops"] == 754
    assert out["alpha_tilde"] == pytest.approx(f.alpha_tilde, rel=1e-7)
    assert out["alpha_tilde_high"] == pytest.approx(f.ci_high, rel=1e-7)
    assert out["mu"] == pytest.approx(f.mu, rel=1e-7)
    lc = params.capillary_length(0.021, 1070, 0.0636, 400)
    g = params.acceleration_jump(0.0636, 400, 700)
    assert out["G_Pa"] == pytest.approx(1070 * g * lc / f.alpha_tilde, rel=1e-7)
    assert out["interval_one_sided"] == f.interval_one_sided
    main(["fit-hairs", str(ph), "--drops", str(pd_), "--omega2", "700"])
    table = capsys.readouterr().out
    assert "jointly" in table and "mu (joint)" in table
    assert main(["fit-hairs", str(ph), "--drops", str(pd_), "--mu", "0.1"]) == 2
    assert "not both" in capsys.readouterr().err
    assert main(["fit-hairs", str(ph), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["method"] == "fixed"


def test_fit_pattern_is_the_one_path_of_the_cli_and_the_dataset(tmp_path, capsys):
    """Reference: fit_pattern itself. The fit-hairs --json numbers and the fit_G dataset are read off one
    fit_pattern result, bit for bit, and the one-sided wording is the result's."""
    from rtgel.fits import fit_pattern, one_sided_note, pattern_tables
    from rtgel.measurements import read_heights

    sets = synthetic_sets(load_config()["synthetic"], stats.DEFAULT_CUT)
    ph, pd_ = tmp_path / "hairs.csv", tmp_path / "drops.csv"
    write_heights(ph, sets["synthetic_fig4c_vps8"][0], ["synthetic"])
    write_heights(pd_, sets["synthetic_initial"][0], ["synthetic"], column="h0_over_lc")
    lc = float(params.capillary_length(0.021, 1070.0, 0.0636, 400.0))
    g = float(params.acceleration_jump(0.0636, 400.0, 700.0))
    y, x = read_heights(ph, lc_m=lc), read_heights(pd_, lc_m=lc)
    pf = fit_pattern(y, 0.29, lc, g, 1070.0, drops=x, model="exact")
    assert main(["fit-hairs", str(ph), "--drops", str(pd_), "--omega2", "700", "--model", "exact", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    f = pf.fits["eq3"]
    assert (out["alpha_tilde"], out["alpha_tilde_low"], out["alpha_tilde_high"]) == (f.alpha_tilde, f.ci_low, f.ci_high)
    assert (out["G_Pa"], out["G_low_Pa"], out["G_high_Pa"]) == pf.shear_modulus("eq3")
    ds, rows = pattern_tables("p", pf, "configured value")
    assert float(ds["G_eq3_high"]) == pf.shear_modulus("eq3")[2] and float(ds["mu_eq3"]) == f.mu
    assert f.interval_one_sided and one_sided_note(f, "G") in next(r for r in rows if r["quantity"] == "G")["note"]


def test_a_pattern_no_alpha_tilde_can_produce_is_a_failed_fit():
    """Reference: the failed-fit contract (NaN estimates, log-likelihood -inf, AIC inf, the method and the given
    mu, sigma kept), here with an upper bound below the support edge alpha~_min; no G and no density follow."""
    from rtgel.fits import fit_pattern, one_sided_note

    y = stats.HairDistribution(6.36).rvs(380, random_state=2)
    x = stats.TruncatedLogNormal().rvs(754, random_state=3)
    ff = stats.fit_alpha_tilde(y, mu=0.05, bounds=(1e-3, 0.5))
    fj = stats.fit_alpha_tilde_joint(y, x, bounds=(1e-3, 0.5))
    for f, method in ((ff, "fixed"), (fj, "joint")):
        assert np.isnan(f.alpha_tilde) and np.isnan(f.ci_low) and np.isnan(f.ci_high)
        assert f.loglik == -np.inf and f.aic == np.inf and f.method == method and f.alpha_tilde_min > 0.5
    assert ff.mu == pytest.approx(0.05, abs=1e-12) and np.isnan(fj.mu) and fj.n_drops == 754  # the fixed mu, copied
    pf = fit_pattern(y, 0.29, 4e-4, 500.0, 1070.0, bounds=(1e-3, 0.5), model="exact")
    assert all(np.isnan(pf.shear_modulus("eq3"))) and np.all(np.isnan(pf.density("eq3", [1.0, 2.0])))
    assert one_sided_note(pf.fits["eq3"]) == ""
