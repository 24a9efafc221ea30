"""Beyond the paper: how far Eq. 3 can be trusted for G, from hair patterns drawn with the FEM surface.

Rule figure_eq3_bias, config key plotting.eq3_bias (none of its own); run only when config fit.use_fem
is true. Reads results/fits/eq3_bias.nc only (rtgel.eq3_bias). Top: G_fit/G_true against the true
alpha~ for the Eq. 3 and the FEM-surface fits, the mean over seeds with +-1 sd, one line style per
number of hairs, the +-5% and +-10% bands; bottom: the fraction of intervals that cover the truth,
with the nominal level. Both mark the paper's three patterns and the end of the FEM surface.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from ..ranges import level_text
from . import style
from .common import FigureData

FITS = {"eq3": ("Eq. 3", "C3"), "fem": ("FEM surface", "C0")}
LINESTYLES = ("-", "--", ":", "-.")


def figure_data(ds: xr.Dataset, plotting: dict) -> FigureData:
    """Per fit, number of hairs and alpha~: mean and sd of G_fit/G_true over seeds, coverage, fits found
    (table). Drawn: the paper's patterns {name: alpha~}, the surface's end, the level, the tolerances."""
    rows = []
    for key in FITS:
        for i, n in enumerate(ds.n_hairs.values):
            rows.append(pd.DataFrame({
                "fit": key, "n_hairs": int(n), "alpha_tilde": ds.alpha_tilde.values,
                "G_fit_over_G_true_mean": ds[f"G_fit_over_G_true_{key}_mean"].values[i],
                "G_fit_over_G_true_sd": ds[f"G_fit_over_G_true_{key}_sd"].values[i],
                "coverage_fraction": ds[f"coverage_{key}"].values[i],
                "n_fitted": ds[f"n_fitted_{key}"].values[i],
            }))
    names = [str(p) for p in ds.paper_pattern_name.values]
    drawn = {
        "patterns": dict(zip(names, ds.paper_pattern_alpha_tilde.values.tolist())),
        "end": float(ds.attrs["alpha_tilde_end"]), "level": float(ds.attrs["ci_level"]),
        "tolerances": ds.tolerance.values.tolist(), "seeds": int(ds.attrs["seeds"]), "model": ds.attrs["model"],
    }
    return FigureData(pd.concat(rows, ignore_index=True), drawn)


def _pattern_label(name: str) -> str:
    """'fig4b_vps8' -> '4B' (the paper's panel), other names as they are."""
    head = name.split("_")[0]
    return head[3:].upper() if head.startswith("fig") else name


def _marks(ax, drawn, labels: bool):
    """The paper's patterns (dotted, labelled on top) and the FEM surface's end (dashed)."""
    for name, a in drawn["patterns"].items():
        ax.axvline(a, color="0.4", lw=0.7, ls=":")
        if labels:
            ax.text(a, 1.0, _pattern_label(name), transform=ax.get_xaxis_transform(), ha="center", va="bottom", fontsize=6.5)
    ax.axvline(drawn["end"], color="k", lw=0.8, ls="--")
    if labels:
        ax.text(drawn["end"], 0.02, " end of the\n FEM surface", transform=ax.get_xaxis_transform(), ha="left", va="bottom", fontsize=5.5)


def plot(data: FigureData, plotting: dict):
    """Two stacked axes sharing alpha~: G_fit/G_true (mean +- sd) and the coverage of the intervals."""
    t, drawn = data.table, data.drawn
    fig, (top, bottom) = style.figure(plotting, aspect=1.15, nrows=2, sharex=True, gridspec_kw={"height_ratios": [2.2, 1.0]})
    for tol, shade in zip(sorted(drawn["tolerances"], reverse=True), ("0.93", "0.85")):
        top.axhspan(1 - tol, 1 + tol, color=shade, lw=0, zorder=0, label=rf"$\pm{tol:.0%}$".replace("%", r"\%"))
    top.axhline(1.0, color="k", lw=0.5)
    bottom.axhline(drawn["level"], color="k", lw=0.5, label=f"nominal {level_text(drawn['level'])}")
    for key, (label, colour) in FITS.items():
        for n, ls in zip(pd.unique(t.n_hairs), LINESTYLES):
            d = t[(t.fit == key) & (t.n_hairs == n)]
            m, s = d.G_fit_over_G_true_mean.values, d.G_fit_over_G_true_sd.values
            top.plot(d.alpha_tilde, m, color=colour, ls=ls, marker="o", ms=2.5, label=f"{label}, n = {n}")
            top.fill_between(d.alpha_tilde, m - np.nan_to_num(s), m + np.nan_to_num(s), color=colour, alpha=0.15, lw=0)
            bottom.plot(d.alpha_tilde, d.coverage_fraction, color=colour, ls=ls, marker="o", ms=2.5)
    _marks(top, drawn, labels=True)
    _marks(bottom, drawn, labels=False)
    top.set_ylabel(r"$G_\mathrm{fit}/G_\mathrm{true}$ (mean $\pm$ sd)")
    top.legend(frameon=False, fontsize=5.5, loc="upper right")
    bottom.set_ylabel(f"coverage\n({drawn['seeds']} seeds)")
    bottom.set_ylim(-0.05, 1.05)
    bottom.set_xlabel(r"true $\tilde\alpha$ (hairs drawn with the FEM surface)")
    bottom.set_xlim(0.0, 1.05 * max([drawn["end"], *drawn["patterns"].values()]))
    bottom.legend(frameon=False, fontsize=5.5, loc="lower left")
    return fig
