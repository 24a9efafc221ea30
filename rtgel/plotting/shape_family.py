"""The family of seed drops (the inset of the paper's Fig. 3): Young-Laplace profiles, Eq. 5.

Rule figure_shape_family, config key plotting.shape_family. Reads results/shapes/shapes.nc
(rtgel.pendant); draw_family also draws the inset of Fig. 3 (rtgel.plotting.lambda_alpha).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from . import style
from .common import FigureData


def profiles(shapes: xr.Dataset) -> pd.DataFrame:
    """The profiles as a table: one row per drop h0/l_c and profile point, with r and z (l_c)."""
    return shapes[["r", "z"]].to_dataframe().reset_index().rename(columns={"r": "r_over_lc", "z": "z_over_lc"})


def draw_family(ax, table: pd.DataFrame, cmap, norm, scale_bar: bool = True) -> None:
    """Draw each profile of `profiles`, mirrored about the axis, coloured by h0/l_c, on the film line z = 0."""
    for h0 in pd.unique(table.h0_over_lc):
        d = table[table.h0_over_lc == h0]
        r, z = d.r_over_lc.values, d.z_over_lc.values
        ax.plot(np.concatenate([-r[::-1], r]), np.concatenate([z[::-1], z]), color=cmap(norm(h0)), lw=1.0)
    r_max = float(table.r_over_lc.max())
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_aspect("equal")
    ax.set_xlim(-1.05 * r_max, 1.05 * r_max)
    if scale_bar:
        x0 = -r_max
        y0 = 0.85 * float(table.z_over_lc.max())
        ax.plot([x0, x0 + 1.0], [y0, y0], color="k", lw=2)
        ax.text(x0 + 0.5, y0 * 1.04, r"$\ell_c$", ha="center", va="bottom")


def figure_data(shapes: xr.Dataset, plotting: dict) -> FigureData:
    """The profiles (table) and the stability limit h0/l_c of the family (drawn: stability_limit)."""
    return FigureData(profiles(shapes), {"stability_limit": shapes.attrs.get("stability_limit_h0_over_lc")})


def plot(data: FigureData, plotting: dict):
    """Figure of the stable drop family, with a colour bar of h0/l_c and a scale bar of l_c."""
    fig, ax = style.figure(plotting, aspect=0.5)
    cmap, norm = style.h0_colours(plotting, data.table.h0_over_lc.max())
    draw_family(ax, data.table, cmap, norm)
    ax.set_xlabel(r"$r/\ell_c$")
    ax.set_ylabel(r"$z/\ell_c$ (height above film)")
    limit = data.drawn["stability_limit"]
    title = "Stable pendant drops (Eq. 5)"
    if limit is not None:
        title += rf", limit $h_0 = {limit:.3f}\,\ell_c$"
    ax.set_title(title)
    style.h0_colorbar(fig, ax, cmap, norm, shrink=0.8)
    return fig
