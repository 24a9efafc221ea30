"""Fig. 4F: the predicted hair-height distribution of Eq. 4 as alpha~ grows (continuous colour map).

Rule figure_evolution, config key plotting.evolution. The initial log-normal (mu, sigma, cut at the
stability limit) comes from the initial fit dataset (results/fits/initial_<set>.nc) and beta from the
beta dataset (results/fits/beta.nc, the source the G fits use: config fit.beta_source); the curves
are Eq. 4 with the Eq. 3 transform, evaluated with rtgel.stats.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr
from matplotlib import colors

from .. import stats
from ..fits import select_beta
from . import style
from .common import FigureData, stored_cut


def figure_data(initial: xr.Dataset, beta_ds: xr.Dataset, beta_source: str, beta_value: float, plotting: dict) -> FigureData:
    """P(h/l_c) of Eq. 4 on a grid of h/l_c for each alpha~ of the colour scale: alpha_tilde,
    h_over_lc, pdf_of_h_over_lc, with the beta and the mu_log_h0_over_lc, sigma_log_h0_over_lc of the curves (table; nothing else drawn)."""
    beta, _ = select_beta(beta_ds, beta_source, beta_value)
    mu, sigma, cut = float(initial["mu"]), float(initial["sigma"]), stored_cut(initial)
    alphas = np.linspace(0.0, plotting["alpha_tilde_max"], plotting["n_curves"])
    y = np.linspace(1e-3, plotting["h_over_lc_max"], plotting["n_curve_points"])
    rows = []
    for a in alphas:
        pdf = stats.HairDistribution(a, beta=beta, mu=mu, sigma=sigma, cut=cut).pdf(y)
        rows.append(pd.DataFrame({"alpha_tilde": a, "h_over_lc": y, "pdf_of_h_over_lc": pdf, "beta": beta, "mu_log_h0_over_lc": mu, "sigma_log_h0_over_lc": sigma}))
    return FigureData(pd.concat(rows, ignore_index=True))


def plot(data: FigureData, plotting: dict):
    """One curve per alpha~, coloured by it, with the mu, sigma and beta they share."""
    table = data.table
    fig, ax = style.figure(plotting, aspect=0.7)
    cmap = style.plt.get_cmap(plotting.get("evolution_colormap", plotting["colormap"]))
    norm = colors.Normalize(vmin=0.0, vmax=plotting["alpha_tilde_max"])
    for a, d in table.groupby("alpha_tilde", sort=True):
        ax.plot(d.h_over_lc, d.pdf_of_h_over_lc, color=cmap(norm(a)), lw=0.9)
    ax.set_xlabel(r"$h/\ell_c$")
    ax.set_ylabel(r"$\mathcal{P}_{\tilde\alpha}(h/\ell_c)$ (Eq. 4)")
    ax.set_xlim(0.0, plotting["h_over_lc_max"])
    ax.set_ylim(0.0, None)
    beta, mu, sigma = (float(table[k].iloc[0]) for k in ("beta", "mu_log_h0_over_lc", "sigma_log_h0_over_lc"))
    ax.text(0.97, 0.95, rf"$\mu = {mu:.3f}$, $\sigma = {sigma:.3f}$" + "\n" + rf"$\beta = {beta:.3f}$", transform=ax.transAxes, ha="right", va="top", fontsize=7)
    sm = style.plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, label=r"$\tilde\alpha = \rho g_{\mathrm{eff}} \ell_c / G$")
    return fig
