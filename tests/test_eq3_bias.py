"""How far Eq. 3 can be trusted for G (rtgel.eq3_bias) and synthetic.hair_model: the study on tiny grids.

The FEM surface here is a made-up one whose every curve is Eq. 3 with beta' (``eq3_surface``), so the
truth is known in closed form: Eq. 3 depends on beta alpha~ only (docs/physics.md#identifiability), so
Eq. 3 with beta fitted to hairs stretched with beta' finds alpha~ beta'/beta, and G_fit/G_true = beta/beta';
the FEM-surface fit of the same hairs must be unbiased. Drawn from Eq. 3 itself, the Eq. 3 fit must be
unbiased within its sampling spread and its intervals cover at about the nominal rate.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
import xarray as xr

from rtgel import model, stats
from rtgel.datasets import check_metadata
from rtgel.eq3_bias import BiasStudy, alpha_tilde_grid, eq3_bias, seed_summary, tolerance_crossings
from rtgel.fem.continuation import STATUS_CONVERGED
from rtgel.fits import synthetic_sets

BETA, BETA_SURFACE = 0.29, 0.35
CUT = stats.DEFAULT_CUT
PATTERNS = {"fig4b_vps8": 1.93, "fig4c_vps8": 6.36}


def eq3_surface(beta=BETA_SURFACE, alpha_max=8.0, step=0.25):
    """An FEM family dataset whose curves are all Eq. 3 with `beta` (every point converged and valid)."""
    h0 = np.array([0.5, 1.0, 1.5, 2.0, 2.2])
    alpha = np.arange(0.0, alpha_max + step / 2, step)
    lam = np.broadcast_to(model.stretch(alpha, beta), (h0.size, alpha.size))
    ones = np.ones(lam.shape, np.int8)
    dims = ("h0_over_lc", "alpha")
    return xr.Dataset({"stretch": (dims, lam), "status": (dims, STATUS_CONVERGED * ones), "valid": (dims, ones)},
                      coords={"h0_over_lc": h0, "alpha": alpha})


def study(fem, settings, truth=None, model_="exact"):
    options = dict(model=model_, level=0.95, bounds=(1e-3, 60.0), measurement_error=None, contamination=0.01, error_floor=0.03)
    return eq3_bias(fem, settings, beta=BETA, beta_note="test value", mu=stats.PAPER_MU, sigma=stats.PAPER_SIGMA, cut=CUT,
                    fit_options=options, patterns=PATTERNS, truth=truth)


def test_grid_runs_from_its_start_to_just_inside_the_surface_end():
    """The surface of Eq. 3 curves to alpha = 8 covers every drop below the cut up to alpha~ = 8/cut."""
    surface = stats.SurfaceTransform(*stats.fem_stretch_table(eq3_surface()))
    grid = alpha_tilde_grid(surface, CUT, BiasStudy(n_alpha_tilde=4))
    # a grid point through numpy.linspace arithmetic: a tolerance far below the grid spacing, far above rounding
    assert grid[0] == pytest.approx(1.0, abs=1e-12) and grid.size == 4
    assert grid[-1] == pytest.approx(0.98 * 8.0 / CUT, rel=1e-3)  # the grid of max_alpha_tilde's 400 drops
    with pytest.raises(ValueError, match="eq3_bias.alpha_tilde_min"):
        alpha_tilde_grid(surface, CUT, BiasStudy(alpha_tilde_min=4.0))


def test_crossings_of_a_straight_line_are_where_it_meets_the_tolerance():
    """ratio = 1.3 - 0.05 alpha~ meets 1.10 at alpha~ = 4 and 1.05 at 5 (by hand)."""
    a = np.linspace(1.0, 6.0, 6)
    ratio = 1.3 - 0.05 * a
    assert tolerance_crossings(a, ratio, 0.10) == pytest.approx([4.0])
    assert tolerance_crossings(a, ratio, 0.05) == pytest.approx([5.0])
    assert tolerance_crossings(a, np.ones(6), 0.05).size == 0


def test_seed_summary_counts_only_fits_with_an_estimate():
    """Three seeds, one without an estimate: mean, sd and coverage over the two others (by hand)."""
    a = np.array([[[1.0, 2.0, np.nan]]])
    lo, hi = a * 0.9, a * 1.1
    s = seed_summary(np.array([1.0]), (a, lo, hi))
    assert s["count"][0, 0] == 2
    assert s["mean"][0, 0] == pytest.approx(0.75)
    assert s["sd"][0, 0] == pytest.approx(np.std([1.0, 0.5], ddof=1))
    assert s["coverage"][0, 0] == pytest.approx(0.5)
    assert s["covered"][0, 0].tolist() == [1, 0, -1]


def test_eq3_fit_of_a_beta_prime_surface_gives_G_ratio_beta_over_beta_prime():
    """Identifiability: hairs stretched with beta' = 0.35 (the surface), fitted by Eq. 3 with beta = 0.29 and
    by the surface, give alpha~ in the ratio beta'/beta pattern by pattern, so G_fit/G_true of Eq. 3 over
    that of the surface is beta/beta' = 0.829 (rel. 1e-3: the surface's PCHIP in alpha). The surface's
    own fit is unbiased up to the finite-n bias of both models (about 2% at n = 300) and the spread of two
    patterns (sd of one about 0.02): within 0.05."""
    for fit_model in ("exact", "robust"):
        ds = study(eq3_surface(), BiasStudy(sample_sizes=(300,), n_alpha_tilde=2, alpha_tilde_min=2.0, seeds=1), model_=fit_model)
        check_metadata(ds)
        assert ds["G_fit_over_G_true_eq3"].shape == (1, 2, 1)
        assert (ds["n_fitted_eq3"] == 1).all() and (ds["n_fitted_fem"] == 1).all()
        paired = (ds["G_fit_over_G_true_eq3"] / ds["G_fit_over_G_true_fem"]).values.ravel()
        np.testing.assert_allclose(paired, BETA / BETA_SURFACE, rtol=1e-3)
        assert float(ds["G_fit_over_G_true_fem"].mean()) == pytest.approx(1.0, abs=0.05)
        assert ds["G_fit_over_G_true_eq3_mean"].values == pytest.approx(ds["G_fit_over_G_true_eq3"].mean("seed").values)
    assert ds.attrs["alpha_tilde_end"] == pytest.approx(8.0 / CUT, rel=1e-3)
    assert ds["paper_pattern_alpha_tilde"].values.tolist() == list(PATTERNS.values())


@pytest.mark.slow
@pytest.mark.parametrize("fit_model, drawn", [("exact", "eq3"), ("robust", "eq3"), ("robust", "surface")])
def test_patterns_fitted_with_the_transform_they_were_drawn_with_are_covered_at_the_nominal_rate(fit_model, drawn):
    """Hairs drawn from Eq. 3 with the fits' beta and fitted with Eq. 3, or drawn from the beta' surface and
    fitted with it (48 patterns at n = 380): the pooled 95% coverage within 0.85-1 (a binomial sd of 0.03),
    and the mean G_fit/G_true off 1 by less than the sd of one pattern's ratio (both models carry a
    finite-n bias of about +4% in G at n = 380, the support edge's, docs/physics.md#support-edge, against
    an sd of about 6%). The other fit of the same hairs finds alpha~ in the ratio of the betas, pattern by
    pattern (identifiability)."""
    settings = BiasStudy(sample_sizes=(380,), n_alpha_tilde=2 if fit_model == "exact" else 6, alpha_tilde_min=1.5, seeds=24 if fit_model == "exact" else 8)
    truth = stats.Eq3Transform(BETA) if drawn == "eq3" else None
    ds = study(eq3_surface(), settings, truth=truth, model_=fit_model)
    own, other = ("eq3", "fem") if drawn == "eq3" else ("fem", "eq3")
    # the surface's fit may lose an estimate at the grid's last point only, 2% inside the surface's end,
    # where it presses against the end (the dataset says so); a few of 8, not most
    found = np.isfinite(ds[f"G_fit_over_G_true_{own}"].values)
    assert found[:, :-1].all() and found[:, -1].sum() >= 6, found
    ratio = ds[f"G_fit_over_G_true_{own}"].values[found]
    assert abs(ratio.mean() - 1.0) < ratio.std(ddof=1), (ratio.mean(), ratio.std(ddof=1))
    covered = ds[f"covered_{own}"].values[found]
    assert 0.85 <= covered.mean() <= 1.0, covered.mean()
    paired = (ds[f"G_fit_over_G_true_{other}"] / ds[f"G_fit_over_G_true_{own}"]).values[found]
    beta_ratio = BETA_SURFACE / BETA if drawn == "eq3" else BETA / BETA_SURFACE
    np.testing.assert_allclose(paired, beta_ratio, rtol=1e-3)


def test_hair_model_fem_stretches_the_same_drops_with_the_surface():
    """synthetic.hair_model fem on a surface of Eq. 3 curves with the synthetic beta gives the Eq. 3 hairs
    again, drop for drop (one generator, same order), up to the surface's interpolation in alpha
    (PCHIP of a smooth curve on a 0.25 grid: relative 1e-3 at most)."""
    syn = {"seed": 7, "beta": BETA, "cut_at_stability_limit": True, "initial": {"n": 50, "mu": 0.034, "sigma": 0.36},
           "patterns": {"fig4b_vps8": {"alpha_tilde": 1.93, "G_Pa": 41.5, "n": 60}}}
    eq3 = synthetic_sets(dict(syn, hair_model="eq3"), CUT)
    fem = synthetic_sets(dict(syn, hair_model="fem"), CUT, eq3_surface(beta=BETA))
    assert np.array_equal(eq3["synthetic_initial"][0], fem["synthetic_initial"][0])
    np.testing.assert_allclose(fem["synthetic_fig4b_vps8"][0], eq3["synthetic_fig4b_vps8"][0], rtol=1e-3)
    assert fem["synthetic_fig4b_vps8"][1]["hair_model"] == "fem"
    assert "hair_model" not in eq3["synthetic_fig4b_vps8"][1]  # the paper's sets as before the key existed


def test_hair_model_fem_refuses_a_pattern_beyond_the_surface_and_a_missing_surface():
    syn = {"seed": 7, "beta": BETA, "cut_at_stability_limit": True, "hair_model": "fem", "initial": {"n": 50, "mu": 0.034, "sigma": 0.36},
           "patterns": {"fig4d_vps8": {"alpha_tilde": 9.21, "G_Pa": 54.9, "n": 60}}}
    with pytest.raises(ValueError, match=r"synthetic.patterns.fig4d_vps8.alpha_tilde = 9.21 is beyond the FEM surface's end"):
        synthetic_sets(syn, CUT, eq3_surface())
    with pytest.raises(ValueError, match="synthetic.hair_model is fem but no FEM family dataset"):
        synthetic_sets(syn, CUT)


@pytest.mark.workflow
@pytest.mark.slow
def test_hair_model_fem_makes_the_synthetic_sets_wait_for_the_fem_stage(tmp_path, tiny):
    """With hair_model fem the synthetic sets read lambda_alpha.nc, so a dry run of them schedules the FEM
    jobs; with eq3 (the default) they need only the shapes."""
    from conftest import run_snakemake

    def jobs(cfg):
        out = run_snakemake(tmp_path, cfg, "-n", "results/synthetic/synthetic.nc").stdout
        return set(re.findall(r"^(\w+)\s+\d+$", out.split("Job stats:")[1], flags=re.M)) - {"total"}

    assert jobs(tiny) == {"shapes", "synthetic_data"}
    tiny["synthetic"]["hair_model"] = "fem"
    assert {"fem", "fem_collect", "synthetic_data"} <= jobs(tiny)
