"""Fig. 4A-D: distributions of the initial drop heights h0/l_c and of the hair heights h/l_c.

Panel A: histogram of the drops with the fitted (truncated) log-normal LN(mu, sigma), dashed.
Panels B, C, ...: one per stretched pattern, histogram of h/l_c, the initial fit dashed and the
fitted model of Eq. 4 (Eq. 3 transform) solid, annotated with the fitted G (and its interval) and
alpha~. Reads the fit datasets only (rtgel.fits: initial_<set>.nc, G_<set>.nc).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from .. import stats
from . import style

LETTERS = "ABCDEFGHIJKLMNOP"


def _cut(ds):
    c = ds.attrs.get("cut_h0_over_lc", "none")
    return None if c in (None, "none") else float(c)


def _bins(values, n_bins):
    """n_bins equal bins from 0 to just past the largest value (each panel its own width)."""
    return np.linspace(0.0, 1.02 * float(np.max(values)), n_bins + 1)


def _label(ds):
    name = ds.attrs.get("dataset", "")
    synthetic = str(ds.attrs.get("synthetic", "")).lower() == "true" or name.startswith("synthetic_")
    short = name[len("synthetic_"):] if name.startswith("synthetic_") else name
    return f"{short} (synthetic)" if synthetic else short


def initial_curve(initial: xr.Dataset, x):
    """The fitted truncated log-normal density of h0/l_c (paper: dashed curve of Fig. 4A)."""
    return stats.TruncatedLogNormal(float(initial["mu"]), float(initial["sigma"]), _cut(initial)).pdf(x)


def hair_initial_curve(hairs: xr.Dataset, x):
    """The initial distribution the pattern's fit used (mu, sigma, cut of the G fit), dashed in B-D."""
    return stats.TruncatedLogNormal(float(hairs.attrs["mu"]), float(hairs.attrs["sigma"]), _cut(hairs)).pdf(x)


def figure_data(initial: xr.Dataset, hairs: list[xr.Dataset], plotting: dict) -> pd.DataFrame:
    """Every number drawn, as a long table: panel, dataset, curve (histogram/lognormal/model), x, y."""
    width = plotting["bins"]
    rows = []

    def add(panel, name, curve, x, y):
        rows.append(pd.DataFrame({"panel": panel, "dataset": name, "curve": curve, "x": np.asarray(x, float), "y": np.asarray(y, float)}))

    x0 = initial["h0_over_lc"].values
    edges = _bins(x0, width)
    dens, _ = np.histogram(x0, bins=edges, density=True)
    name = initial.attrs.get("dataset", "initial")
    add("A", name, "histogram", 0.5 * (edges[1:] + edges[:-1]), dens)
    grid = np.linspace(1e-3, edges[-1], plotting["n_curve_points"])
    add("A", name, "lognormal", grid, initial_curve(initial, grid))
    for letter, ds in zip(LETTERS[1:], hairs):
        y = ds["h_over_lc"].values
        edges = _bins(y, width)
        dens, _ = np.histogram(y, bins=edges, density=True)
        name = ds.attrs["dataset"]
        add(letter, name, "histogram", 0.5 * (edges[1:] + edges[:-1]), dens)
        grid = np.linspace(1e-3, edges[-1], plotting["n_curve_points"])
        add(letter, name, "lognormal", grid, hair_initial_curve(ds, grid))
        add(letter, name, "model", ds["y_over_lc"].values, ds["pdf_eq3"].values)
    return pd.concat(rows, ignore_index=True)


def _annotation(ds):
    G, lo, hi = (float(ds[k]) for k in ("G_eq3", "G_eq3_low", "G_eq3_high"))
    a = float(ds["alpha_tilde_eq3"])
    return "\n".join(
        [
            rf"$G = {G:.1f}$ Pa",
            rf"CI [{lo:.1f}, {hi:.1f}] Pa",
            rf"$\tilde\alpha = {a:.2f}$",
            f"n = {ds.sizes['sample']}",
        ]
    )


def plot(initial: xr.Dataset, hairs: list[xr.Dataset], plotting: dict):
    """Panels A (drops) and B, C, ... (one per hair pattern) on a grid two panels wide."""
    table = figure_data(initial, hairs, plotting)
    n = 1 + len(hairs)
    ncols = 2
    nrows = (n + ncols - 1) // ncols
    fig, axes = style.figure(plotting, aspect=0.36 * nrows + 0.05, width_columns=2.0 / 1.3, nrows=nrows, ncols=ncols, squeeze=False)
    axes = axes.ravel()
    color_data = "0.7"
    for k, ax in enumerate(axes):
        if k >= n:
            ax.set_visible(False)
            continue
        letter = LETTERS[k]
        t = table[table.panel == letter]
        h = t[t.curve == "histogram"]
        w = float(h.x.iloc[1] - h.x.iloc[0]) if len(h) > 1 else 0.1
        ax.bar(h.x, h.y, width=w, color=color_data, edgecolor="white", lw=0.3, label="heights (histogram)")
        ln = t[t.curve == "lognormal"]
        ax.plot(ln.x, ln.y, "k--", lw=1.0, label=r"initial fit $\mathcal{LN}_{\mu,\sigma}$")
        if k == 0:
            ds = initial
            ax.set_xlabel(r"$h_0/\ell_c$")
            mu, sigma = float(initial["mu"]), float(initial["sigma"])
            text = "\n".join([rf"$\mu = {mu:.3f}$", rf"$\sigma = {sigma:.3f}$", f"n = {initial.sizes['sample']}"])
        else:
            ds = hairs[k - 1]
            m = t[t.curve == "model"]
            ax.plot(m.x, m.y, color="C3", lw=1.3, label="model (Eq. 4)")
            ax.set_xlabel(r"$h/\ell_c$")
            text = _annotation(ds)
        ax.text(0.97, 0.95, text, transform=ax.transAxes, ha="right", va="top", fontsize=7, linespacing=1.3)
        ax.set_title(_label(ds), fontsize=7, loc="right")
        ax.set_xlim(0.0, float(h.x.max() + w))
        ax.set_ylim(0.0, None)
        ax.set_ylabel("probability density")
        style.panel_label(ax, letter)
    handles, labels = axes[1 if n > 1 else 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside upper center", ncols=3, frameon=False)
    return fig
