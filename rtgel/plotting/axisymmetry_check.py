"""Beyond the paper: the 3D check of the axisymmetric cell behind Figs. 2-3.

(A) lambda(alpha) of the hexagonal unit cell of the drop lattice (3D wedge, solid) and of the
axisymmetric circular cell (dashed) for each drop; (B) their relative difference in percent, with
the hexagon against the 3D circle on a mesh of the same resolution and the 3D circle against the
axisymmetric curve (the 3D model's own error); (C) the deformed hexagonal wedge of the tallest drop at
its largest alpha (the drop and the film out to 1.6 foot radii), coloured by 2W/G.

Rule figure_axisymmetry_check, config key plotting.axisymmetry_check (energy_colormap). Reads
results/fem3d/lambda_alpha_hex.nc only (docs/physics.md#the-hexagonal-cell-in-3d).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from . import style
from .common import FigureData

#: Table curves: (dataset variable, scale to the drawn unit).
CURVES = {
    "stretch_hex": ("stretch_hex", 1.0),
    "stretch_axi": ("stretch_axi", 1.0),
    "difference_hex_axi_percent": ("relative_difference", 100.0),
    "difference_hex_circle_percent": ("relative_difference_hex_circle", 100.0),
    "error_circle_axi_percent": ("relative_error_circle", 100.0),
}


def figure_data(ds: xr.Dataset, plotting: dict) -> FigureData:
    """The curves over alpha for each drop (table: h0_over_lc, alpha and one column per curve, its unit in
    its name). Drawn: the
    deformed surface of the tallest drop (xyz, 2W/G, triangles), its h0 and alpha."""
    rows = []
    for h0 in ds.h0_over_lc.values:
        one = ds.sel(h0_over_lc=h0)
        curves = {curve: scale * one[var].values for curve, (var, scale) in CURVES.items()}
        rows.append(pd.DataFrame({"h0_over_lc": float(h0), "alpha": ds.alpha.values, **curves}))
    tall = ds.isel(h0_over_lc=-1)
    tris = tall.surface_triangles.values
    tris = tris[(tris >= 0).all(axis=1)]
    xyz = np.stack([tall[f"surface_{c}"].values for c in "xyz"], axis=1)
    drawn = {"xyz": xyz, "two_w": tall.surface_two_w.values, "triangles": tris,
             "h0": float(tall.h0_over_lc), "alpha": float(tall.alpha_surface)}
    return FigureData(pd.concat(rows, ignore_index=True), drawn)


def _curves(table, ax_a, ax_b) -> None:
    """Panels A and B: the stretch curves and the relative differences, one colour per drop."""
    drops = sorted(table.h0_over_lc.unique())
    for i, h0 in enumerate(drops):
        c = f"C{i}"
        t = table[table.h0_over_lc == h0]

        def line(name):
            return t.alpha.values, t[name].values

        ax_a.plot(*line("stretch_hex"), color=c, marker="o", ms=2.5, label=rf"hexagon, $h_0 = {h0:g}\,\ell_c$")
        ax_a.plot(*line("stretch_axi"), color=c, ls="--", lw=1.0, label="axisymmetric" if i == 0 else None)
        ax_b.plot(*line("difference_hex_axi_percent"), color=c, marker="o", ms=2.5, label="hexagon / axisymmetric" if i == 0 else None)
        ax_b.plot(*line("difference_hex_circle_percent"), color=c, ls="--", lw=1.0, label="hexagon / 3D circle" if i == 0 else None)
        ax_b.plot(*line("error_circle_axi_percent"), color=c, ls=":", lw=1.0, label="3D circle / axisymmetric" if i == 0 else None)
    ax_a.set_xlabel(r"$\alpha$")
    ax_a.set_ylabel(r"$\lambda = h/h_0$")
    ax_a.legend(frameon=False, fontsize=6)
    ax_b.axhline(0.0, color="0.6", lw=0.5)
    ax_b.set_xlabel(r"$\alpha$")
    ax_b.set_ylabel(r"$\lambda$ ratio $- 1$ (%)")
    ax_b.legend(frameon=False, fontsize=6)


def _wedge(drawn, fig, position, plotting) -> None:
    """Panel C: the deformed wedge's boundary triangles coloured by their mean 2W/G."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    ax = fig.add_subplot(position, projection="3d")
    xyz, tris = drawn["xyz"], drawn["triangles"]
    # the drop and the film around it: the far film is flat and would shrink the drop to a speck
    r = np.hypot(xyz[:, 0], xyz[:, 1])
    reach = 1.6 * np.nanmax(np.where(xyz[:, 2] > 0.02 * np.nanmax(xyz[:, 2]), r, np.nan))
    tris = tris[(r[tris] <= reach).all(axis=1)]
    w = np.nanmean(drawn["two_w"][tris], axis=1)
    cmap = style.plt.get_cmap(plotting.get("energy_colormap", "magma"))
    norm = style.plt.Normalize(0.0, float(np.nanmax(w)) if np.isfinite(w).any() else 1.0)
    ax.add_collection3d(Poly3DCollection(xyz[tris], facecolors=cmap(norm(w)), edgecolor="none", rasterized=True))
    shown = xyz[np.unique(tris)]
    lo, hi = np.nanmin(shown, axis=0), np.nanmax(shown, axis=0)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(hi - lo)
    ax.view_init(elev=25, azim=-105)
    ax.set_axis_off()
    ax.set_title(rf"hexagonal wedge, $h_0 = {drawn['h0']:g}\,\ell_c$, $\alpha = {drawn['alpha']:g}$", fontsize=7, x=0.6)
    sm = style.plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, label=r"$2W/G$", shrink=0.6, aspect=20, pad=0.0)


def plot(data: FigureData, plotting: dict):
    """Three panels: the curves, their differences, the deformed hexagonal wedge."""
    fig, axes = style.figure(plotting, aspect=0.45, width_columns=2.0, ncols=3)
    _curves(data.table, axes[0], axes[1])
    position = axes[2].get_subplotspec()
    axes[2].remove()
    _wedge(data.drawn, fig, position, plotting)
    style.panel_label(axes[0], "A")
    style.panel_label(axes[1], "B")
    fig.axes[2].text2D(-0.12, 1.0, "C", transform=fig.axes[2].transAxes, fontweight="bold", fontsize=9)
    return fig
