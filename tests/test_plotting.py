"""Every figure module in process, on small datasets built by the library itself (no Snakemake): the quick
loop's check of rtgel.plotting. tests/test_figures.py renders the same figures through the workflow.

Each figure's table is checked against the dataset it was drawn from or an independent formula, and its
plot against its table (the lines drawn are the table's numbers).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import tiny_config
from rtgel import fits, instability, params, pendant, stats
from rtgel.config import experiment_params, settings_from_config
from rtgel.fem.curves import collect_curves, solve_drop
from rtgel.fem.figure_drops import stepped_drops, stretched_drops
from rtgel.plotting import drop_to_hair, evolution, fem_vs_model, hairs, instability as instability_figure
from rtgel.plotting import lambda_alpha, mean_stress, shape_family, stretching, style
from rtgel.plotting.common import stored_cut

CFG = tiny_config()
PLOTTING = {k: v for k, v in CFG["plotting"].items() if not isinstance(v, dict)}


def plotting_of(name):
    return {**PLOTTING, **CFG["plotting"].get(name, {})}


@pytest.fixture(scope="module")
def shapes():
    drops = pendant.family([0.5, 1.0], n_points=41)
    return pendant.family_dataset(drops, pendant.stability_limit())


@pytest.fixture(scope="module")
def fem(shapes):
    """The family's lambda(alpha) on a coarse mesh, alpha 0 to 2."""
    spec, newton, cont = settings_from_config(CFG["fem"])
    curves = []
    for h in shapes.h0_over_lc.values:
        r, z, _, _ = pendant.select_shape(shapes, f"h{h:g}")
        curves.append(solve_drop(r, z, [0.0, 1.0, 2.0], [2.0], spec, newton, cont))
    return collect_curves(curves, shapes)


@pytest.fixture(scope="module")
def fit_sets(shapes, fem):
    """The initial fit, beta and one hair pattern's fit (Eq. 3 and FEM surface), as the fit rules make them."""
    cut = float(shapes.attrs["stability_limit_h0_over_lc"])
    rng = np.random.default_rng(20261214)
    x = stats.TruncatedLogNormal(cut=cut).rvs(200, random_state=rng)
    exp = experiment_params(CFG, "fig1_vps8")
    lc, g, rho = fits.process_numbers(exp)
    alpha_tilde = params.alpha_tilde(rho, g, lc, 60.0)
    y = stats.HairDistribution(alpha_tilde, cut=cut).rvs(150, random_state=rng)
    initial, _ = fits.initial_fit_dataset("test_drops", x, stats.fit_initial(x, cut=cut), stats.fit_initial(x, cut=None))
    beta_ds, _ = fits.beta_fits(shapes, float(initial["mu"]), float(initial["sigma"]), "mode", fem, (0.0, 2.0))
    fit = fits.fit_pattern(y, 0.29, lc, g, rho, drops=x, cut=cut, fem=fem, fem_extrapolate="eq3")
    hair_ds, _ = fits.pattern_tables("test_hairs", fit, "beta 0.29")
    return initial, beta_ds, hair_ds


def lines_of(fig):
    return [line for ax in fig.axes for line in ax.get_lines()]


def test_shape_family_draws_the_profiles(shapes):
    """Reference: the shapes dataset; one profile line per drop, ending at the drop's height h0."""
    data = shape_family.figure_data(shapes, plotting_of("shape_family"))
    fig = shape_family.plot(data, plotting_of("shape_family"))
    assert len(lines_of(fig)) >= shapes.sizes["h0_over_lc"]
    for h in shapes.h0_over_lc.values:
        assert np.isclose(np.nanmax(data.table[np.isclose(data.table["h0_over_lc"], h)]["z_over_lc"]), h)
    style.plt.close(fig)


def test_instability_table_is_the_formula():
    """Reference: the fastest wavelength 2 pi sqrt(2) l_c with l_c = sqrt(gamma / (rho R Omega1^2))."""
    melts = CFG["melts"]
    sweep = instability.omega1_sweep(melts, CFG["cylinders_R_m"], np.linspace(200.0, 800.0, 4), 1.0, 1e-3)
    data = instability_figure.figure_data(sweep, plotting_of("instability"))
    row = data.table.iloc[0]
    melt = melts[row["melt"]]
    lc = math.sqrt(melt["gamma_N_per_m"] / (melt["rho_kg_per_m3"] * row["R_m"] * (row["omega1_rpm"] * 2 * math.pi / 60) ** 2))
    assert row["wavelength_m"] == pytest.approx(2 * math.pi * math.sqrt(2) * lc, rel=1e-12)
    fig = instability_figure.plot(data, plotting_of("instability"))
    assert len(lines_of(fig)) >= len(CFG["cylinders_R_m"])
    style.plt.close(fig)


def test_lambda_alpha_draws_the_fem_curves(fem, shapes):
    """Reference: the FEM dataset's stretch at each converged alpha, and Eq. 3 (lambda(0) = 1)."""
    data = lambda_alpha.figure_data(fem, shapes, None, plotting_of("lambda_alpha"))
    t = data.table
    for h in fem.h0_over_lc.values:
        got = t[np.isclose(t["h0_over_lc"], h)].sort_values("alpha")
        want = fem.stretch.sel(h0_over_lc=h).values
        assert np.allclose(got["stretch"].values, want[np.isfinite(want)])
    fig = lambda_alpha.plot(data, plotting_of("lambda_alpha"))
    drawn = {round(float(v), 12) for line in lines_of(fig) for v in np.asarray(line.get_ydata(), float)}
    assert round(float(t["stretch"].max()), 12) in drawn
    style.plt.close(fig)


def test_lambda_alpha_leaves_out_points_that_are_not_valid(fem, shapes):
    """Reference: the dataset's valid flag. A point marked not valid is not drawn as FEM curve,
    and a drop's alpha_cavitation is marked on its curve at the interpolated stretch."""
    h = float(fem.h0_over_lc.values[0])
    edited = fem.copy(deep=True)
    edited["valid"].loc[dict(h0_over_lc=h, alpha=2.0)] = 0
    edited["alpha_cavitation"].loc[dict(h0_over_lc=h)] = 1.5
    data = lambda_alpha.figure_data(edited, shapes, None, plotting_of("lambda_alpha"))
    fig = lambda_alpha.plot(data, plotting_of("lambda_alpha"))
    left_out = float(fem.stretch.sel(h0_over_lc=h, alpha=2.0))
    drawn = {round(float(v), 12) for line in lines_of(fig) for v in np.asarray(line.get_ydata(), float)}
    assert round(left_out, 12) not in drawn
    cav = data.drawn["cavitation"]
    want = np.interp(1.5, fem.alpha.values, fem.stretch.sel(h0_over_lc=h).values)
    assert len(cav) == 1 and cav.stretch.iloc[0] == pytest.approx(want, rel=1e-12)
    style.plt.close(fig)


def test_mean_stress_draws_the_dataset_and_the_cavitation_limit(fem):
    """Reference: the FEM dataset's sigma_m_max per drop and alpha, and Ball's 5G/2."""
    data = mean_stress.figure_data(fem, plotting_of("mean_stress"))
    t = data.table
    for h in fem.h0_over_lc.values:
        got = t[np.isclose(t["h0_over_lc"], h)].sort_values("alpha")["sigma_m_max_over_G"].values
        assert np.allclose(got, fem.sigma_m_max.sel(h0_over_lc=h).values, equal_nan=True)
    fig = mean_stress.plot(data, plotting_of("mean_stress"))
    horizontal = [line for line in lines_of(fig) if len(set(np.asarray(line.get_ydata(), float))) == 1]
    assert any(np.asarray(line.get_ydata(), float)[0] == 2.5 for line in horizontal)  # exact: the constant 5/2 drawn
    style.plt.close(fig)


def test_drop_to_hair_and_stretching_from_fem_runs():
    """Reference: Eq. 1 for the load of each drop; the hair is the FEM drop stretched (h = lambda h0 >= h0)."""
    fem_cfg, shapes_cfg = CFG["fem"], {"n_profile_points": 41, "rtol": 1e-8}
    exp = experiment_params(CFG, "fig1_vps8")
    ds = stretched_drops(exp, 60.0, [0.7], 2, fem_cfg, shapes_cfg)
    data = drop_to_hair.figure_data(ds, plotting_of("drop_to_hair"))
    heights = data.table.groupby("state")["h_mm"].first()
    assert heights["hair"] > heights["drop"] == pytest.approx(float(ds["h0_mm"][0]))
    style.plt.close(drop_to_hair.plot(data, plotting_of("drop_to_hair")))
    steps = stepped_drops(experiment_params(CFG, "fig2_pdms"), 224.0, [700.0], [0.8], 3, fem_cfg, shapes_cfg)
    plot_cfg = {**plotting_of("stretching"), "shown_h0_over_lc": 0.8}
    data = stretching.figure_data(steps, None, plot_cfg)
    curve = data.table[np.isfinite(data.table["h_mm"])].sort_values("omega_rpm")
    assert len(curve) >= 3 and np.all(np.diff(curve["h_mm"].values) >= 0)  # faster spin, longer drop
    style.plt.close(stretching.plot(data, plot_cfg))


def test_hairs_evolution_and_fem_vs_model_from_fits(fit_sets):
    """Reference: the fit datasets; the evolution starts from the initial log-normal (alpha~ = 0)."""
    initial, beta_ds, hair_ds = fit_sets
    data = hairs.figure_data(initial, [hair_ds], plotting_of("hairs"))
    assert len(data.table) > 0
    style.plt.close(hairs.plot(data, plotting_of("hairs")))
    data = evolution.figure_data(initial, beta_ds, "shapes", 0.29, plotting_of("evolution"))
    first = data.table[data.table["alpha_tilde"] == data.table["alpha_tilde"].min()]
    ln = stats.TruncatedLogNormal(float(initial["mu"]), float(initial["sigma"]), cut=stored_cut(initial))
    assert float(first["alpha_tilde"].iloc[0]) == 0.0  # exact by construction: linspace starts at its start, 0
    assert np.allclose(first["pdf_of_h_over_lc"], ln.pdf(first["h_over_lc"]), rtol=1e-6, atol=1e-12)
    style.plt.close(evolution.plot(data, plotting_of("evolution")))
    data = fem_vs_model.figure_data([hair_ds], plotting_of("fem_vs_model"))
    assert len(data.table) > 0
    style.plt.close(fem_vs_model.plot(data, plotting_of("fem_vs_model")))


@pytest.fixture(scope="module")
def beyond_surface(fem, fit_sets):
    """The hair pattern of fit_sets fitted again without continuing the FEM surface past its valid points
    (fem_extrapolate none): its drops need the surface beyond alpha = 2, so the FEM-surface fit has no estimate."""
    _, _, hair_ds = fit_sets
    exp = experiment_params(CFG, "fig1_vps8")
    lc, g, rho = fits.process_numbers(exp)
    cut = float(hair_ds.attrs["cut_h0_over_lc"])
    fit = fits.fit_pattern(hair_ds["h_over_lc"].values, 0.29, lc, g, rho, mu=float(hair_ds.attrs["mu"]), sigma=float(hair_ds.attrs["sigma"]),
                           cut=cut, fem=fem, fem_extrapolate="none")
    ds, _ = fits.pattern_tables("test_beyond", fit, "beta 0.29")
    return ds


def _words(text):
    return " ".join(text.split())


def test_fem_vs_model_draws_one_panel_per_set_and_says_why_a_fit_is_missing(fit_sets, beyond_surface):
    """Reference: the fit datasets (their densities and numbers, and the reason rtgel.fits stores beside a NaN
    fit). One histogram per set, in the order given, each with the set's table rows; the set whose FEM-surface
    fit has no estimate draws no FEM line and quotes the dataset's reason whole, the other its alpha~ and G."""
    _, _, fitted = fit_sets
    plotting = plotting_of("fem_vs_model")
    sets = [fitted, beyond_surface]
    reason = beyond_surface["alpha_tilde_fem"].attrs["missing_reason"]
    assert np.isfinite(float(fitted["alpha_tilde_fem"])) and not np.isfinite(float(beyond_surface["alpha_tilde_fem"]))
    assert reason.startswith("no FEM-surface fit: the pattern needs the FEM surface beyond its valid points")
    data = fem_vs_model.figure_data(sets, plotting)
    assert list(dict.fromkeys(data.table.dataset)) == ["test_hairs", "test_beyond"]
    for ds in sets:
        t = data.table[data.table.dataset == ds.attrs["dataset"]]
        assert set(t.curve) == {"histogram", "lognormal", "model_eq3", "model_fem"}
        for key in ("eq3", "fem"):
            assert np.array_equal(t[t.curve == f"model_{key}"].pdf_of_h_over_lc, ds[f"pdf_{key}"].values, equal_nan=True)
    fits_drawn = [p["fits"]["fem"] for p in data.drawn["panels"]]
    # the stored numbers, copied (no arithmetic): exact
    assert fits_drawn[0]["alpha_tilde"][0] == float(fitted["alpha_tilde_fem"]) and fits_drawn[0]["G"] == float(fitted["G_fem"])
    assert fits_drawn[1] == {"reason": reason}
    fig = fem_vs_model.plot(data, plotting)
    panels = [ax for ax in fig.axes if ax.get_visible() and ax.axison]
    assert [ax.get_title(loc="right") for ax in panels] == ["test_hairs", "test_beyond"]
    fem_lines = [[ln for ln in ax.get_lines() if ln.get_label() == "Eq. 4 with FEM surface"] for ax in panels]
    assert [len(x) for x in fem_lines] == [1, 0]
    notes = [_words(t.get_text()) for ax in fig.axes if not ax.axison for t in ax.texts]
    assert _words(reason) in notes[1] and _words(reason) not in notes[0]
    assert f"{float(fitted['alpha_tilde_fem']):.2f}" in notes[0] and "AIC (FEM" in notes[0]
    style.plt.close(fig)
    # the missing AIC comparison gives the same why as the fit it lacks: said once; a why of its own is quoted
    why = _words(reason.split(": ", 1)[1])
    aic_reason = beyond_surface["delta_aic_fem_minus_eq3"].attrs["missing_reason"]
    assert data.drawn["panels"][1]["delta_aic"] == aic_reason and why in _words(aic_reason)
    assert notes[1].count(why) == 1
    other = beyond_surface.copy(deep=True)
    other["delta_aic_fem_minus_eq3"].attrs["missing_reason"] = "no comparison: a reason of its own"
    lines = fem_vs_model.annotation(fem_vs_model.figure_data([other], plotting).drawn["panels"][0], 40)
    assert _words(" ".join(lines)).count(why) == 1 and "AIC difference: no comparison: a reason of its own" in _words(" ".join(lines))


def test_fem_vs_model_makes_a_grid_past_three_sets_and_refuses_none(fit_sets, beyond_surface):
    """Four sets: two rows of three panels, the fourth set alone in the second row (the rest hidden); no set: refused."""
    _, _, fitted = fit_sets
    sets = [ds.assign_attrs(dataset=f"set_{k}") for k, ds in enumerate([fitted, beyond_surface, fitted, beyond_surface])]
    data = fem_vs_model.figure_data(sets, plotting_of("fem_vs_model"))
    fig = fem_vs_model.plot(data, plotting_of("fem_vs_model"))
    shown = [ax for ax in fig.axes if ax.get_visible() and ax.axison]
    assert [ax.get_title(loc="right") for ax in shown] == [f"set_{k}" for k in range(4)]
    assert len({round(ax.get_position().y0, 6) for ax in shown}) == 2 and len(fig.axes) == 12
    style.plt.close(fig)
    with pytest.raises(ValueError, match="plotting.fem_vs_model.datasets"):
        fem_vs_model.figure_data([], plotting_of("fem_vs_model"))
