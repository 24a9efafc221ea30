"""The hydrostatic tension at the hair's root against alpha, beside the paper's voids (Materials and Methods).

Rule figure_mean_stress, config key plotting.mean_stress. From results/fem/lambda_alpha.nc
(rtgel.fem.curves): per drop the largest mean stress sigma_m = tr(sigma)/3 in units of G (it sits
at the root, on the bonded film near the axis), solid where the point is valid and thin dashed
beyond (docs/physics.md#range-of-validity); the neo-Hookean cavitation limit 5G/2 (Ball 1982) and
the alpha ~ 8 from which the paper sees voids at the hairs' roots.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from . import style
from .common import FigureData

#: Where the paper first sees voids at the hairs' roots (Materials and Methods).
PAPER_VOIDS_ALPHA = 8.0

#: The table's columns, named with their scale (the dataset's sigma_m is in G, its place in l_c).
TABLE_COLUMNS = {"sigma_m_max": "sigma_m_max_over_G", "sigma_m_r": "sigma_m_r_over_lc", "sigma_m_z": "sigma_m_z_over_lc"}


def figure_data(fem: xr.Dataset, plotting: dict) -> FigureData:
    """sigma_m_max, its place and the validity per drop and alpha (table); drawn: each drop's
    alpha_cavitation and the cavitation stress of the dataset."""
    table = fem[["sigma_m_max", "sigma_m_r", "sigma_m_z", "valid", "status"]].to_dataframe().reset_index()
    table = table.rename(columns=TABLE_COLUMNS)
    drawn = {
        "alpha_cavitation": dict(zip(fem.h0_over_lc.values.tolist(), fem.alpha_cavitation.values.tolist())),
        "cavitation_stress": float(fem.attrs.get("cavitation_stress_G", 2.5)),
    }
    return FigureData(table, drawn)


def plot(data: FigureData, plotting: dict):
    """One axes, sigma_m over alpha: a line per drop coloured by h0/l_c, the 5G/2 line, alpha = 8."""
    t, drawn = data.table, data.drawn
    fig, ax = style.figure(plotting, aspect=0.75)
    h0 = pd.unique(t.h0_over_lc)
    cmap, norm = style.h0_colours(plotting, h0.max())
    for h in h0:
        d = t[(t.h0_over_lc == h) & (t.status == 0)]
        c = cmap(norm(h))
        valid = d.valid.values == 1
        # the dashed part starts at the last valid point, so that one invalid point still shows
        beyond = ~valid | np.append(~valid[1:], False)
        ax.plot(d.alpha.values, np.where(valid, d.sigma_m_max_over_G.values, np.nan), color=c, lw=1.0)
        ax.plot(d.alpha.values, np.where(beyond, d.sigma_m_max_over_G.values, np.nan), color=c, lw=0.6, ls="--")
    s_cav = drawn["cavitation_stress"]
    ax.axhline(s_cav, color="k", lw=0.8, ls=":", label=rf"cavitation limit $\sigma_m = {s_cav:g}\,G$")
    ax.axvline(PAPER_VOIDS_ALPHA, color="0.5", lw=0.8, ls="-.", label=r"voids seen at the root (paper)")
    a_cav = np.array([a for a in drawn["alpha_cavitation"].values() if np.isfinite(a)])
    if a_cav.size:
        ax.axvspan(a_cav.min(), a_cav.max(), color="0.85", lw=0, zorder=0, label=r"$\alpha_\mathrm{cav}$ of the drops")
    solved = t.status.values == 0
    x_max = float(np.ceil(t.alpha.values[solved].max())) + 1.0 if solved.any() else float(t.alpha.max())
    ax.set_xlim(0.0, min(x_max, float(t.alpha.max())))
    ax.set_ylim(0.0, None)
    ax.set_xlabel(r"$\alpha = \rho g_\mathrm{eff} h_0 / G$")
    ax.set_ylabel(r"largest mean stress $\sigma_m / G$")
    ax.plot([], [], color="0.3", lw=1.0, label="FEM, valid")
    ax.plot([], [], color="0.3", lw=0.6, ls="--", label="FEM, not valid")
    ax.legend(loc="upper left", frameon=False)
    style.h0_colorbar(fig, ax, cmap, norm)
    return fig
