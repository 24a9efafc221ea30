"""Every figure through Snakemake on a tiny config: files, PNG sizes, and figure data against the datasets.

One workflow run renders all figures; each figure's CSV (written beside it) is checked against the
datasets it was drawn from and, where there is one, against an independent computation (SciPy's
log-normal, the pendant-drop solver, Eq. 1 from the process parameters).
"""

from __future__ import annotations

import re
import struct

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps

from conftest import run_snakemake, tiny_config
from rtgel import params, pendant, stats
from rtgel.datasets import read_dataset

pytestmark = [pytest.mark.workflow, pytest.mark.slow]

#: Figure name -> its width in journal columns (style.figure's width_columns).
WIDTH_COLUMNS = {
    "shape_family": 1.0,
    "instability": 2.0,
    "lambda_alpha": 1.0,
    "mean_stress": 1.0,
    "drop_to_hair": 1.0,
    "stretching": 2.0,
    "hairs": 2.0 / 1.3,
    "evolution": 1.0,
    "fem_vs_model": 2.0,
    "eq3_bias": 1.0,
}


def figures_config():
    """The tiny config with the figure runs and synthetic sets cut down too (a few seconds each)."""
    cfg = tiny_config()
    cfg["synthetic"]["initial"]["n"] = 300
    for pat in cfg["synthetic"]["patterns"].values():
        pat["n"] = 150
    cfg["figures"]["drop_to_hair"].update(h0_over_lc=[0.7, 1.2], n_load=2)
    cfg["figures"]["stretching"].update(omega_steps_rpm=[700.0, 1000.0], h0_over_lc=[0.8, 1.5], n_omega=4, measured="data/fig2_measured.csv")
    cfg["plotting"]["evolution"].update(n_curves=4, n_curve_points=120)
    cfg["plotting"]["hairs"]["n_curve_points"] = 120
    cfg["plotting"]["stretching"]["shown_h0_over_lc"] = 1.5
    return cfg


def png_size(path):
    """(width, height) in pixels from the PNG header."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR", path
    return struct.unpack(">II", data[16:24])


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    """One run of `snakemake figures` on the tiny config; returns (folder, config)."""
    tmp = tmp_path_factory.mktemp("figures")
    cfg = figures_config()
    (tmp / "data").mkdir()
    pd.DataFrame({"drop": ["a", "a", "b"], "omega_rpm": [700.0, 1000.0, 700.0], "h_mm": [0.4, 0.5, 0.6]}).to_csv(tmp / "data/fig2_measured.csv", index=False)
    run_snakemake(tmp, cfg, "figures")
    return tmp, cfg


def test_every_figure_is_a_pdf_and_a_png_of_the_expected_width(rendered):
    tmp, cfg = rendered
    dpi, width_in = cfg["plotting"]["dpi"], cfg["plotting"]["column_width_in"]
    for name, cols in WIDTH_COLUMNS.items():
        pdf = tmp / f"results/figures/{name}.pdf"
        assert pdf.read_bytes()[:5] == b"%PDF-", name
        assert pdf.read_bytes().rstrip().endswith(b"%%EOF"), name
        w, h = png_size(tmp / f"results/figures/{name}.png")
        assert w == pytest.approx(cols * width_in * dpi, abs=2), name
        assert 0.2 * w < h < 1.5 * w, name
        assert (tmp / f"results/figures/{name}.csv").stat().st_size > 0, name


def test_fig4_histograms_and_curves_are_the_fit_datasets(rendered):
    """Reference: the histogram recomputed from the stored heights, the stored fitted density, and
    SciPy's log-normal (s = sigma, scale = e^mu) renormalised below the cut for the dashed curve."""
    tmp, cfg = rendered
    fig = pd.read_csv(tmp / "results/figures/hairs.csv")
    ini = read_dataset(tmp / "results/fits/initial_synthetic_initial.nc")
    a = fig[(fig.panel == "A") & (fig.curve == "lognormal")]
    mu, sigma, cut = float(ini.mu), float(ini.sigma), float(ini.attrs["cut_h0_over_lc"])
    ref = sps.lognorm(s=sigma, scale=np.exp(mu))
    expect = np.where(a.height_over_lc <= cut, ref.pdf(a.height_over_lc) / ref.cdf(cut), 0.0)
    assert np.allclose(a.pdf_of_height_over_lc, expect, rtol=1e-6, atol=1e-9)
    for letter, name in zip("BCD", cfg["synthetic"]["patterns"]):
        ds = read_dataset(tmp / f"results/fits/G_synthetic_{name}.nc")
        t = fig[fig.panel == letter]
        assert set(t.dataset) == {f"synthetic_{name}"}
        hist = t[t.curve == "histogram"]
        y = ds.h_over_lc.values
        dens, edges = np.histogram(y, bins=np.linspace(0, 1.02 * y.max(), cfg["plotting"]["hairs"]["bins"] + 1), density=True)
        assert np.allclose(hist.pdf_of_height_over_lc, dens) and np.allclose(hist.height_over_lc, 0.5 * (edges[1:] + edges[:-1]))
        model = t[t.curve == "model"]
        assert np.allclose(model.height_over_lc, ds.y_over_lc) and np.allclose(model.pdf_of_height_over_lc, ds.pdf_eq3, equal_nan=True)


def test_fig4f_starts_from_the_initial_distribution(rendered):
    """At alpha~ = 0 Eq. 4 is the initial truncated log-normal (SciPy reference), of unit mass."""
    tmp, cfg = rendered
    fig = pd.read_csv(tmp / "results/figures/evolution.csv")
    assert fig.alpha_tilde.nunique() == cfg["plotting"]["evolution"]["n_curves"]
    ini = read_dataset(tmp / "results/fits/initial_synthetic_initial.nc")
    zero = fig[fig.alpha_tilde == 0.0]  # exact by construction: the grid starts at 0, written and read as text "0"
    ref = sps.lognorm(s=float(ini.sigma), scale=np.exp(float(ini.mu)))
    cut = float(ini.attrs["cut_h0_over_lc"])
    assert np.allclose(zero.pdf_of_h_over_lc, np.where(zero.h_over_lc <= cut, ref.pdf(zero.h_over_lc) / ref.cdf(cut), 0.0), rtol=1e-6, atol=1e-9)
    beta = read_dataset(tmp / "results/fits/beta.nc")
    assert np.allclose(fig.beta, float(beta.beta_shapes_ref))  # config: fit.beta_source = shapes


def test_fig1a_drops_and_hairs_from_the_fitted_G(rendered):
    """Reference: the pendant-drop solver for the drawn drops; Eq. 1 with the fitted G for the loads."""
    tmp, cfg = rendered
    fig = pd.read_csv(tmp / "results/figures/drop_to_hair.csv")
    ds = read_dataset(tmp / "results/fem/figures/drop_to_hair.nc")
    fcfg = cfg["figures"]["drop_to_hair"]
    fit = read_dataset(tmp / f"results/fits/G_{fcfg['G_from']}.nc")
    G = float(fit[f"G_{fcfg['G_fit']}"])
    exp = dict(cfg["experiments"][fcfg["experiment"]], **cfg["melts"]["VPS-8"])
    lc = params.capillary_length(exp["gamma_N_per_m"], exp["rho_kg_per_m3"], exp["R_m"], exp["omega1_rpm"])
    g = params.acceleration_jump(exp["R_m"], exp["omega1_rpm"], exp["omega2_rpm"])
    assert float(ds.attrs["G_Pa"]) == pytest.approx(G)
    for k, h0 in enumerate(fcfg["h0_over_lc"]):
        d = ds.isel(h0_over_lc=k)
        assert float(d.alpha_saved[-1]) == pytest.approx(params.alpha(exp["rho_kg_per_m3"], g, h0 * lc, G), rel=1e-9)
        drop = pendant.pendant_drop(h0, n_points=cfg["shapes"]["n_profile_points"])
        t = fig[(fig.state == "drop") & np.isclose(fig.h0_over_lc, h0)]
        n = drop.r.size
        assert np.allclose(t.r_mm.values[:n], drop.r * lc * 1e3, atol=1e-9)
        assert np.allclose(t.z_mm.values[:n], drop.z * lc * 1e3, atol=1e-9)
        hair = fig[(fig.state == "hair") & np.isclose(fig.h0_over_lc, h0)]
        assert hair.h_mm.iloc[0] == pytest.approx(float(d.stretch[-1]) * h0 * lc * 1e3)
        assert hair.z_mm.max() > t.z_mm.max()  # the hair is taller than its drop


def test_fig2c_heights_are_the_fem_stretch_at_each_speed(rendered):
    """h (mm) = lambda h0 l_c, lambda from the FEM dataset at alpha = rho R (Omega^2 - Omega1^2) h0 / G."""
    tmp, cfg = rendered
    fig = pd.read_csv(tmp / "results/figures/stretching.csv")
    ds = read_dataset(tmp / "results/fem/figures/stretching.nc")
    fcfg = cfg["figures"]["stretching"]
    exp = dict(cfg["experiments"][fcfg["experiment"]], **cfg["melts"]["PDMS"])
    lc = params.capillary_length(exp["gamma_N_per_m"], exp["rho_kg_per_m3"], exp["R_m"], exp["omega1_rpm"])
    c = fig[fig.panel == "C"]
    for k, h0 in enumerate(fcfg["h0_over_lc"]):
        t = c[np.isclose(c.h0_over_lc, h0)]
        d = ds.isel(h0_over_lc=k)
        assert set(fcfg["omega_steps_rpm"]) <= set(np.round(t.omega_rpm, 9))
        assert np.allclose(t.h_mm, d.stretch.values * h0 * lc * 1e3)
        w = t.omega_rpm.values[1:]
        g = exp["R_m"] * (params.rpm_to_rad_per_s(w) ** 2 - params.rpm_to_rad_per_s(exp["omega1_rpm"]) ** 2)
        assert np.allclose(t.alpha.values[1:], exp["rho_kg_per_m3"] * g * h0 * lc / fcfg["G_Pa"])
        assert t.h_mm.iloc[0] == pytest.approx(h0 * lc * 1e3) and np.all(np.diff(t.h_mm) > 0)
    b = fig[fig.panel == "B"]
    assert list(b.omega_rpm) == fcfg["omega_steps_rpm"] and np.all(np.diff(b.max_two_w_over_G) > 0)


def test_fem_vs_model_has_a_panel_per_listed_set_with_its_two_fits(rendered):
    """Reference: each listed set's G dataset: the histogram recomputed from its stored heights, and the two
    fitted densities it stores; the table's rows name their set, in the order listed (Figs. 4B, 4C, 4D)."""
    tmp, cfg = rendered
    fig = pd.read_csv(tmp / "results/figures/fem_vs_model.csv")
    names = cfg["plotting"]["fem_vs_model"]["datasets"]
    assert names == [f"synthetic_{p}" for p in cfg["synthetic"]["patterns"]]
    assert list(dict.fromkeys(fig.dataset)) == names
    for name in names:
        ds = read_dataset(tmp / f"results/fits/G_{name}.nc")
        t = fig[fig.dataset == name]
        y = ds.h_over_lc.values
        dens, _ = np.histogram(y, bins=np.linspace(0, 1.02 * y.max(), cfg["plotting"]["fem_vs_model"]["bins"] + 1), density=True)
        assert np.allclose(t[t.curve == "histogram"].pdf_of_h_over_lc, dens), name  # 8 digits in the CSV
        for key in ("eq3", "fem"):
            m = t[t.curve == f"model_{key}"]
            assert np.allclose(m.h_over_lc, ds.y_over_lc) and np.allclose(m.pdf_of_h_over_lc, ds[f"pdf_{key}"], equal_nan=True), (name, key)


def test_fem_vs_model_panels_say_why_a_set_has_no_fem_fit(rendered, tmp_path):
    """figure_data recomputed from the listed G datasets gives the CSV the rule wrote, byte for byte, and its plot
    quotes, under each panel whose FEM-surface fit has no estimate, the reason the dataset stores beside that NaN
    (rtgel.fits), as the set's rows of summary.csv word it. On the tiny run's surface (alpha <= 2, alpha~ <= ~0.9) no pattern
    of Figs. 4B-D is reached, so every panel has one."""
    from rtgel.plotting import fem_vs_model
    from rtgel.plotting.common import write_table

    tmp, cfg = rendered
    plotting = {**{k: v for k, v in cfg["plotting"].items() if not isinstance(v, dict)}, **cfg["plotting"]["fem_vs_model"]}
    sets = [read_dataset(tmp / f"results/fits/G_{name}.nc") for name in plotting["datasets"]]
    data = fem_vs_model.figure_data(sets, plotting)
    write_table(data.table, tmp_path / "fem_vs_model.csv")
    assert (tmp_path / "fem_vs_model.csv").read_bytes() == (tmp / "results/figures/fem_vs_model.csv").read_bytes()
    fig = fem_vs_model.plot(data, plotting)
    notes = [" ".join(t.get_text().split()) for ax in fig.axes if not ax.axison for t in ax.texts]
    assert len(notes) == len(sets)
    for ds, note in zip(sets, notes):
        assert not np.isfinite(float(ds.alpha_tilde_fem)), ds.attrs["dataset"]
        reason = ds.alpha_tilde_fem.attrs["missing_reason"]
        assert reason.startswith("no FEM-surface fit:")
        assert " ".join(reason.split()) in note, note
        table = pd.read_csv(tmp / f"results/fits/G_{ds.attrs['dataset']}.csv")  # the set's rows of summary.csv
        rows = table[(table.fit == "fem") & (table.quantity == "alpha_tilde")]
        assert list(rows.note[rows.model == ds.attrs["model"]]) == [f"no result: {reason}"]


def test_eq3_bias_figure_draws_the_study_and_the_study_ends_with_the_surface(rendered):
    """The figure's table is the dataset's means over seeds; the study's grid ends 2% inside the end of the
    FEM surface the run computed (recomputed here from lambda_alpha.nc), and every pattern is fitted
    both ways."""
    tmp, cfg = rendered
    fig = pd.read_csv(tmp / "results/figures/eq3_bias.csv")
    ds = read_dataset(tmp / "results/fits/eq3_bias.nc")
    for key in ("eq3", "fem"):
        t = fig[fig.fit == key]
        assert np.allclose(t.G_fit_over_G_true_mean, ds[f"G_fit_over_G_true_{key}_mean"].values.ravel(), equal_nan=True)
        assert list(t.alpha_tilde) == pytest.approx(list(ds.alpha_tilde.values) * ds.n_hairs.size)
    surface = stats.SurfaceTransform(*stats.fem_stretch_table(read_dataset(tmp / "results/fem/lambda_alpha.nc")))
    cut = float(read_dataset(tmp / "results/shapes/shapes.nc").attrs["stability_limit_h0_over_lc"])
    assert ds.alpha_tilde.values[-1] == pytest.approx(0.98 * surface.max_alpha_tilde(cut))
    assert ds.alpha_tilde.values[0] == cfg["eq3_bias"]["alpha_tilde_min"]
    assert ds["G_fit_over_G_true_eq3"].shape == (len(cfg["eq3_bias"]["n"]), cfg["eq3_bias"]["n_alpha_tilde"], cfg["eq3_bias"]["seeds"])


def test_a_plotting_change_reruns_only_that_figure(rendered):
    tmp, cfg = rendered
    cfg = dict(cfg, plotting=dict(cfg["plotting"], hairs=dict(cfg["plotting"]["hairs"], bins=12)))
    # params and inputs only: the code trigger would follow concurrent edits of the library in a checkout
    proc = run_snakemake(tmp, cfg, "-n", "figures", "--rerun-triggers", "params", "input", "mtime")
    out = proc.stdout + proc.stderr
    jobs = set(re.findall(r"^(\w+)\s+\d+$", out.split("Job stats:")[1], flags=re.M)) - {"total"}
    assert jobs == {"figure_hairs", "figures"}, out[-2000:]


def test_plot_draws_the_figure_data_the_rule_wrote(rendered, tmp_path):
    """figure_data recomputed from the datasets gives the CSV the rule wrote, byte for byte, and plot
    draws its curves: Fig. 4F's lines are the table's densities, Fig. 4B's solid line its model."""
    from rtgel.plotting import evolution, hairs
    from rtgel.plotting.common import write_table

    tmp, cfg = rendered
    shared = {k: v for k, v in cfg["plotting"].items() if not isinstance(v, dict)}
    initial = read_dataset(tmp / "results/fits/initial_synthetic_initial.nc")
    fit = cfg["fit"]
    ev_plotting, hr_plotting = ({**shared, **cfg["plotting"][name]} for name in ("evolution", "hairs"))
    ev = evolution.figure_data(initial, read_dataset(tmp / "results/fits/beta.nc"), fit["beta_source"], fit["beta_value"], ev_plotting)
    sets = [read_dataset(tmp / f"results/fits/G_synthetic_{name}.nc") for name in cfg["synthetic"]["patterns"]]
    hr = hairs.figure_data(initial, sets, hr_plotting)
    for name, data in (("evolution", ev), ("hairs", hr)):
        write_table(data.table, tmp_path / f"{name}.csv")
        assert (tmp_path / f"{name}.csv").read_bytes() == (tmp / f"results/figures/{name}.csv").read_bytes(), name
    lines = evolution.plot(ev, ev_plotting).axes[0].get_lines()
    curves = [d.pdf_of_h_over_lc.values for _, d in ev.table.groupby("alpha_tilde", sort=True)]
    assert len(lines) == len(curves) and all(np.array_equal(ln.get_ydata(), y, equal_nan=True) for ln, y in zip(lines, curves))
    model = hr.table[(hr.table.panel == "B") & (hr.table.curve == "model")]
    solid = [ln for ln in hairs.plot(hr, hr_plotting).axes[1].get_lines() if ln.get_linestyle() == "-"]
    assert len(solid) == 1 and np.array_equal(solid[0].get_ydata(), model.pdf_of_height_over_lc.values, equal_nan=True)
