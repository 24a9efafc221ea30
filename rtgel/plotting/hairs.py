"""Fig. 4A-D: distributions of the initial drop heights h0/l_c and of the hair heights h/l_c.

Panel A: histogram of the drops with the fitted (truncated) log-normal LN(mu, sigma), dashed.
Panels B, C, ...: one per stretched pattern, histogram of h/l_c, the initial fit dashed and the
fitted model of Eq. 4 (Eq. 3 transform) solid, annotated with the fitted G (and its interval) and
alpha~. With the robust model (the dataset's attribute model; docs/physics.md, "Observed heights") the curve
is the fitted density of the observed heights, and the hairs its contamination component claims (variable
flagged_eq3: posterior > 0.5) are marked by red ticks under the histogram.

Rule figure_hairs, config key plotting.hairs. Reads the fit datasets only (rules fit_initial and
fit_G, rtgel.fits: results/fits/initial_<set>.nc, G_<set>.nc).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from .. import stats
from . import style
from .common import FigureData, dataset_label, fit_initial_density, histogram, stored_cut

LETTERS = "ABCDEFGHIJKLMNOP"


def initial_curve(initial: xr.Dataset, x):
    """The fitted truncated log-normal density of h0/l_c (paper: dashed curve of Fig. 4A)."""
    return stats.TruncatedLogNormal(float(initial["mu"]), float(initial["sigma"]), stored_cut(initial)).pdf(x)


def _initial_text(initial: xr.Dataset) -> str:
    mu, sigma = float(initial["mu"]), float(initial["sigma"])
    return "\n".join([rf"$\mu = {mu:.3f}$", rf"$\sigma = {sigma:.3f}$", f"n = {initial.sizes['sample']}"])


def _fit_text(ds: xr.Dataset) -> str:
    G, lo, hi = (float(ds[k]) for k in ("G_eq3", "G_eq3_low", "G_eq3_high"))
    a = float(ds["alpha_tilde_eq3"])
    lines = [rf"$G = {G:.1f}$ Pa", rf"CI [{lo:.1f}, {hi:.1f}] Pa", rf"$\tilde\alpha = {a:.2f}$", f"n = {ds.sizes['sample']}"]
    if "flagged_eq3" in ds:
        lines.append(rf"$\sigma_m = {float(ds['measurement_error_eq3']):.3f}$, {int(ds['flagged_eq3'].sum())} flagged")
    return "\n".join(lines)


def flagged_heights(ds: xr.Dataset) -> np.ndarray:
    """Heights h/l_c of the hairs the robust fit's contamination claims (none for the exact model)."""
    if "flagged_eq3" not in ds:
        return np.array([])
    return np.asarray(ds["h_over_lc"].values, float)[np.asarray(ds["flagged_eq3"].values) == 1]


def figure_data(initial: xr.Dataset, hairs: list[xr.Dataset], plotting: dict) -> FigureData:
    """Every curve drawn, as a long table: panel, dataset, curve (histogram/lognormal/model/flagged: the flagged
    hairs' heights at density 0), height_over_lc, pdf_of_height_over_lc.
    Drawn: panels, one (title, annotation) per panel A, B, ..."""
    rows = []

    def add(panel, name, curve, x, y):
        rows.append(pd.DataFrame({"panel": panel, "dataset": name, "curve": curve, "height_over_lc": np.asarray(x, float), "pdf_of_height_over_lc": np.asarray(y, float)}))

    centres, dens, upper = histogram(initial["h0_over_lc"].values, plotting["bins"])
    name = initial.attrs.get("dataset", "initial")
    add("A", name, "histogram", centres, dens)
    grid = np.linspace(1e-3, upper, plotting["n_curve_points"])
    add("A", name, "lognormal", grid, initial_curve(initial, grid))
    panels = [(dataset_label(initial), _initial_text(initial))]
    for letter, ds in zip(LETTERS[1:], hairs):
        centres, dens, upper = histogram(ds["h_over_lc"].values, plotting["bins"])
        name = ds.attrs["dataset"]
        add(letter, name, "histogram", centres, dens)
        grid = np.linspace(1e-3, upper, plotting["n_curve_points"])
        add(letter, name, "lognormal", grid, fit_initial_density(ds, grid))
        add(letter, name, "model", ds["y_over_lc"].values, ds["pdf_eq3"].values)
        flagged = flagged_heights(ds)
        add(letter, name, "flagged", flagged, np.zeros(flagged.size))
        panels.append((dataset_label(ds), _fit_text(ds)))
    return FigureData(pd.concat(rows, ignore_index=True), {"panels": panels})


def _draw_panel(ax, t: pd.DataFrame, letter: str, title: str, text: str) -> None:
    """One panel: histogram, initial fit dashed, the model of Eq. 4 (panels B, ...) solid."""
    h = t[t.curve == "histogram"]
    w = float(h.height_over_lc.iloc[1] - h.height_over_lc.iloc[0]) if len(h) > 1 else 0.1
    ax.bar(h.height_over_lc, h.pdf_of_height_over_lc, width=w, color="0.7", edgecolor="white", lw=0.3, label="heights (histogram)")
    ln = t[t.curve == "lognormal"]
    ax.plot(ln.height_over_lc, ln.pdf_of_height_over_lc, "k--", lw=1.0, label=r"initial fit $\mathcal{LN}_{\mu,\sigma}$")
    if letter == "A":
        ax.set_xlabel(r"$h_0/\ell_c$")
    else:
        m = t[t.curve == "model"]
        ax.plot(m.height_over_lc, m.pdf_of_height_over_lc, color="C3", lw=1.3, label="model (Eq. 4)")
        f = t[t.curve == "flagged"]
        if len(f):
            ax.plot(f.height_over_lc, f.pdf_of_height_over_lc, ls="none", marker="|", ms=9, mew=1.2, color="red", clip_on=False, label="flagged hair (contamination posterior > 0.5)")
        ax.set_xlabel(r"$h/\ell_c$")
    ax.text(0.97, 0.95, text, transform=ax.transAxes, ha="right", va="top", fontsize=7, linespacing=1.3)
    ax.set_title(title, fontsize=7, loc="right")
    ax.set_xlim(0.0, max(float(h.height_over_lc.max() + w), float(t.height_over_lc[t.curve == "flagged"].max() + w) if (t.curve == "flagged").any() else 0.0))
    ax.set_ylim(0.0, None)
    ax.set_ylabel("probability density")
    style.panel_label(ax, letter)


def plot(data: FigureData, plotting: dict):
    """Panels A (drops) and B, C, ... (one per hair pattern) on a grid two panels wide."""
    table, panels = data.table, data.drawn["panels"]
    n = len(panels)
    ncols = 2
    nrows = (n + ncols - 1) // ncols
    fig, axes = style.figure(plotting, aspect=0.36 * nrows + 0.05, width_columns=2.0 / 1.3, nrows=nrows, ncols=ncols, squeeze=False)
    axes = axes.ravel()
    for k, ax in enumerate(axes):
        if k >= n:
            ax.set_visible(False)
            continue
        letter = LETTERS[k]
        _draw_panel(ax, table[table.panel == letter], letter, *panels[k])
    legend = {}  # every label once, from whichever panel draws it (the flagged ticks may be in one panel only)
    for ax in axes[:n]:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            legend.setdefault(label, handle)
    fig.legend(list(legend.values()), list(legend), loc="outside upper center", ncols=3, frameon=False)
    return fig
