"""The family of seed drops (the inset of the paper's Fig. 3): Young-Laplace profiles, Eq. 5."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib import colors

from . import style


def draw_family(ax, shapes: xr.Dataset, cmap, norm, scale_bar: bool = True) -> None:
    """Draw each profile, mirrored about the axis, coloured by h0/l_c, on the film line z = 0."""
    for h0 in shapes.h0_over_lc.values:
        d = shapes.sel(h0_over_lc=h0)
        r, z = d.r.values, d.z.values
        ax.plot(np.concatenate([-r[::-1], r]), np.concatenate([z[::-1], z]), color=cmap(norm(h0)), lw=1.0)
    r_max = float(shapes.r.max())
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_aspect("equal")
    ax.set_xlim(-1.05 * r_max, 1.05 * r_max)
    if scale_bar:
        x0 = -r_max
        y0 = 0.85 * float(shapes.z.max())
        ax.plot([x0, x0 + 1.0], [y0, y0], color="k", lw=2)
        ax.text(x0 + 0.5, y0 * 1.04, r"$\ell_c$", ha="center", va="bottom")


def plot(shapes: xr.Dataset, plotting: dict):
    """Figure of the stable drop family, with a colour bar of h0/l_c and a scale bar of l_c."""
    fig, ax = style.figure(plotting, aspect=0.5)
    cmap = style.plt.get_cmap(plotting["colormap"])
    h0 = shapes.h0_over_lc.values
    norm = colors.Normalize(vmin=0.0, vmax=float(h0.max()))
    draw_family(ax, shapes, cmap, norm)
    ax.set_xlabel(r"$r/\ell_c$")
    ax.set_ylabel(r"$z/\ell_c$ (height above film)")
    limit = shapes.attrs.get("stability_limit_h0_over_lc")
    title = "Stable pendant drops (Eq. 5)"
    if limit is not None:
        title += rf", limit $h_0 = {limit:.3f}\,\ell_c$"
    ax.set_title(title)
    sm = style.plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, label=r"$h_0/\ell_c$", shrink=0.8)
    return fig


def figure_data(shapes: xr.Dataset):
    """The numbers drawn, as a table: one row per profile point and drop."""
    return shapes[["r", "z"]].to_dataframe().reset_index()
