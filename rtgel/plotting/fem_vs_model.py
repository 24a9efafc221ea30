"""Beyond the paper: the hair distribution of one pattern (Fig. 4D) fitted with Eq. 3 and with the FEM.

The two maximum-likelihood fits of rule fit_G (Eq. 4 with the closed-form stretch of Eq. 3, and with
the FEM stretch surface lambda(h0/l_c, alpha)), over the histogram of the hair heights, with the
initial log-normal dashed; each fit's alpha~ and G, and the AIC difference. Reads G_<set>.nc only.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from . import style
from .fig4_hairs import _bins, _label, hair_initial_curve

FITS = {"eq3": ("Eq. 3", "C3", "-"), "fem": ("FEM surface", "C0", "-")}


def figure_data(ds: xr.Dataset, plotting: dict) -> pd.DataFrame:
    y = ds["h_over_lc"].values
    edges = _bins(y, plotting["bins"])
    dens, _ = np.histogram(y, bins=edges, density=True)
    rows = [pd.DataFrame({"curve": "histogram", "x": 0.5 * (edges[1:] + edges[:-1]), "y": dens})]
    grid = ds["y_over_lc"].values
    rows.append(pd.DataFrame({"curve": "lognormal", "x": grid, "y": hair_initial_curve(ds, grid)}))
    for key in FITS:
        if f"pdf_{key}" in ds:
            rows.append(pd.DataFrame({"curve": f"model_{key}", "x": grid, "y": ds[f"pdf_{key}"].values}))
    return pd.concat(rows, ignore_index=True)


def plot(ds: xr.Dataset, plotting: dict):
    table = figure_data(ds, plotting)
    fig, ax = style.figure(plotting, aspect=0.75)
    h = table[table.curve == "histogram"]
    w = float(h.x.iloc[1] - h.x.iloc[0])
    ax.bar(h.x, h.y, width=w, color="0.75", edgecolor="white", lw=0.3, label="heights (histogram)")
    ln = table[table.curve == "lognormal"]
    ax.plot(ln.x, ln.y, "k--", lw=1.0, label=r"initial fit $\mathcal{LN}_{\mu,\sigma}$")
    lines = []
    for key, (label, color, ls) in FITS.items():
        m = table[table.curve == f"model_{key}"]
        if m.empty:
            continue
        a, lo, hi = (float(ds[f"alpha_tilde_{key}{s}"]) for s in ("", "_low", "_high"))
        if not np.isfinite(a) or not np.isfinite(m.y).any():
            # the FEM curves stop (converged alpha) before the stretch the largest hair needs
            lines.append(f"{label}: no fit (the FEM curves do not reach\nthe stretch of the largest hair; fit.fem_extrapolate)")
            continue
        ax.plot(m.x, m.y, color=color, ls=ls, lw=1.3, label=f"Eq. 4 with {label}")
        G = float(ds[f"G_{key}"]) if f"G_{key}" in ds else np.nan
        lines.append(rf"{label}: $\tilde\alpha = {a:.2f}$ [{lo:.2f}, {hi:.2f}], $G = {G:.1f}$ Pa")
    if "delta_aic_fem_minus_eq3" not in ds:
        lines.append("no FEM fit in this dataset (fit.use_fem false)")
    elif np.isfinite(float(ds["delta_aic_fem_minus_eq3"])):
        lines.append(rf"$\Delta$AIC (FEM $-$ Eq. 3) $= {float(ds['delta_aic_fem_minus_eq3']):.1f}$")
    ax.text(0.97, 0.62, "\n".join(lines), transform=ax.transAxes, ha="right", va="top", fontsize=6.5, linespacing=1.4)
    ax.set_xlabel(r"$h/\ell_c$")
    ax.set_ylabel("probability density")
    ax.set_xlim(0.0, float(h.x.max() + w))
    ax.set_ylim(0.0, None)
    ax.set_title(_label(ds), fontsize=7, loc="right")
    ax.legend(frameon=False, loc="upper right", fontsize=6.5)
    return fig
