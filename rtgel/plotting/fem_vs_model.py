"""Beyond the paper: the hair distribution of one pattern (Fig. 4B by default) fitted with Eq. 3 and with the FEM.

The two maximum-likelihood fits of rule fit_G (Eq. 4 with the closed-form stretch of Eq. 3, and with
the FEM stretch surface lambda(h0/l_c, alpha)), over the histogram of the hair heights, with the
initial log-normal dashed; each fit's alpha~ and G, and the AIC difference.

Rule figure_fem_vs_model, config key plotting.fem_vs_model (its `dataset` names the hair set); run
only when config fit.use_fem is true. Reads results/fits/G_<set>.nc only.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from . import style
from .common import FigureData, dataset_label, fit_initial_density, histogram

FITS = {"eq3": ("Eq. 3", "C3", "-"), "fem": ("FEM surface", "C0", "-")}


def figure_data(ds: xr.Dataset, plotting: dict) -> FigureData:
    """Histogram, initial log-normal and each fitted model's density (table: curve, h_over_lc, pdf_of_h_over_lc). Drawn:
    fits, (alpha~, its interval low, high, G) of each fit in the table; delta_aic, the FEM minus
    Eq. 3 AIC (None without a FEM fit); title, the set's label."""
    centres, dens, _ = histogram(ds["h_over_lc"].values, plotting["bins"])
    rows = [pd.DataFrame({"curve": "histogram", "h_over_lc": centres, "pdf_of_h_over_lc": dens})]
    grid = ds["y_over_lc"].values
    rows.append(pd.DataFrame({"curve": "lognormal", "h_over_lc": grid, "pdf_of_h_over_lc": fit_initial_density(ds, grid)}))
    fits = {}
    for key in FITS:
        if f"pdf_{key}" in ds:
            rows.append(pd.DataFrame({"curve": f"model_{key}", "h_over_lc": grid, "pdf_of_h_over_lc": ds[f"pdf_{key}"].values}))
            a, lo, hi = (float(ds[f"alpha_tilde_{key}{s}"]) for s in ("", "_low", "_high"))
            fits[key] = (a, lo, hi, float(ds[f"G_{key}"]) if f"G_{key}" in ds else np.nan)
    delta_aic = float(ds["delta_aic_fem_minus_eq3"]) if "delta_aic_fem_minus_eq3" in ds else None
    drawn = {"fits": fits, "delta_aic": delta_aic, "title": dataset_label(ds)}
    return FigureData(pd.concat(rows, ignore_index=True), drawn)


def _fit_lines(table: pd.DataFrame, drawn: dict, ax) -> list[str]:
    """Draw each fitted model; return the annotation, one line per fit and the AIC difference."""
    lines = []
    for key, (label, color, ls) in FITS.items():
        m = table[table.curve == f"model_{key}"]
        if m.empty:
            continue
        a, lo, hi, G = drawn["fits"][key]
        if not np.isfinite(a) or not np.isfinite(m.pdf_of_h_over_lc).any():
            # the FEM curves' valid points end before the stretch the pattern needs
            lines.append(f"{label}: no fit (the valid FEM points do not reach\nthe stretch this pattern needs; fit.fem_extrapolate)")
            continue
        ax.plot(m.h_over_lc, m.pdf_of_h_over_lc, color=color, ls=ls, lw=1.3, label=f"Eq. 4 with {label}")
        lines.append(rf"{label}: $\tilde\alpha = {a:.2f}$ [{lo:.2f}, {hi:.2f}], $G = {G:.1f}$ Pa")
    if drawn["delta_aic"] is None:
        lines.append("no FEM fit in this dataset (fit.use_fem false)")
    elif np.isfinite(drawn["delta_aic"]):
        lines.append(rf"$\Delta$AIC (FEM $-$ Eq. 3) $= {drawn['delta_aic']:.1f}$")
    return lines


def plot(data: FigureData, plotting: dict):
    """The histogram, the initial fit dashed, both fitted models and their annotation."""
    table = data.table
    fig, ax = style.figure(plotting, aspect=0.75)
    h = table[table.curve == "histogram"]
    w = float(h.h_over_lc.iloc[1] - h.h_over_lc.iloc[0])
    ax.bar(h.h_over_lc, h.pdf_of_h_over_lc, width=w, color="0.75", edgecolor="white", lw=0.3, label="heights (histogram)")
    ln = table[table.curve == "lognormal"]
    ax.plot(ln.h_over_lc, ln.pdf_of_h_over_lc, "k--", lw=1.0, label=r"initial fit $\mathcal{LN}_{\mu,\sigma}$")
    lines = _fit_lines(table, data.drawn, ax)
    ax.text(0.97, 0.62, "\n".join(lines), transform=ax.transAxes, ha="right", va="top", fontsize=6.5, linespacing=1.4)
    ax.set_xlabel(r"$h/\ell_c$")
    ax.set_ylabel("probability density")
    ax.set_xlim(0.0, float(h.h_over_lc.max() + w))
    ax.set_ylim(0.0, None)
    ax.set_title(data.drawn["title"], fontsize=7, loc="right")
    ax.legend(frameon=False, loc="upper right", fontsize=6.5)
    return fig
