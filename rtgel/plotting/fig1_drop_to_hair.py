"""Fig. 1A analogue: side views of computed seed drops and of the hairs they become, at true scale.

Top: the Young-Laplace drops (Eq. 5) after the instability step at Omega1, side by side at the
pattern's wavelength 2 pi sqrt(2) l_c. Bottom: the same drops after the jump to Omega2, the FEM
free surface (neo-Hookean, G from a Fig. 4 fit). Lengths in mm; a scale bar in mm. Reads the dataset
of rule fem_figure_drop_to_hair (rtgel.fem.figure_drops.stretched_drops).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from ..instability import fastest_wavelength
from . import style


def _outline(r, z):
    """A closed side-view outline from a half profile (tip to outer edge), mirrored about the axis."""
    return np.concatenate([-r[::-1], r]), np.concatenate([z[::-1], z])


def figure_data(ds: xr.Dataset) -> pd.DataFrame:
    """The outlines drawn (mm): state (drop/hair), h0/l_c, x offset, r, z; and each drop's h0, h in mm."""
    lc_mm = 1e3 * float(ds.attrs["lc_m"])
    wavelength = float(fastest_wavelength(lc_mm))
    rows = []
    for k, h0 in enumerate(ds["h0_over_lc"].values):
        d = ds.isel(h0_over_lc=k)
        ok = d["status"].values == 0
        h_mm = float(d["h_mm"].values[ok][-1]) if ok[-1] else np.nan
        r = d["surface_r_ref"].values
        keep = np.isfinite(r)
        rows.append(pd.DataFrame({"state": "drop", "h0_over_lc": h0, "x0_mm": k * wavelength, "r_mm": r[keep] * lc_mm, "z_mm": d["surface_z_ref"].values[keep] * lc_mm, "h_mm": float(d["h0_mm"])}))
        rs, zs = d["surface_r"].isel(saved=-1).values, d["surface_z"].isel(saved=-1).values
        keep = np.isfinite(rs) & np.isfinite(zs)
        rows.append(pd.DataFrame({"state": "hair", "h0_over_lc": h0, "x0_mm": k * wavelength, "r_mm": rs[keep] * lc_mm, "z_mm": zs[keep] * lc_mm, "h_mm": h_mm}))
    return pd.concat(rows, ignore_index=True)


def plot(ds: xr.Dataset, plotting: dict):
    table = figure_data(ds)
    lc_mm = 1e3 * float(ds.attrs["lc_m"])
    wavelength = float(fastest_wavelength(lc_mm))
    n = ds.sizes["h0_over_lc"]
    top = float(table.z_mm.max())
    fig, (ax_d, ax_h) = style.figure(plotting, aspect=0.62, nrows=2, sharex=True, sharey=True)
    fill = plotting.get("fill_color", "#8fb3d9")
    for ax, state in ((ax_d, "drop"), (ax_h, "hair")):
        for h0, t in table[table.state == state].groupby("h0_over_lc", sort=True):
            # the surface out to half the wavelength, so neighbouring cells meet
            t = t[t.r_mm <= 0.5 * wavelength]
            x, z = _outline(t.r_mm.values, t.z_mm.values)
            x0 = float(t.x0_mm.iloc[0])
            ax.fill_between(x0 + x, -0.05 * top, z, color=fill, lw=0)
            ax.plot(x0 + x, z, color="k", lw=0.6)
            ax.text(x0, float(t.z_mm.max()) + 0.04 * top, f"{float(t.h_mm.iloc[0]):.2f} mm", ha="center", va="bottom", fontsize=6.5)
        ax.set_aspect("equal")
        ax.axis("off")
    ax_d.set_xlim(-0.5 * wavelength, (n - 0.5) * wavelength)
    ax_d.set_ylim(-0.08 * top, 1.15 * top)
    bar = float(plotting.get("scale_bar_mm", 1.0))
    xb = -0.45 * wavelength
    ax_h.plot([xb, xb + bar], [0.85 * top, 0.85 * top], color="k", lw=2)
    ax_h.text(xb + 0.5 * bar, 0.88 * top, f"{bar:g} mm", ha="center", va="bottom", fontsize=7)
    a = ds.attrs
    ax_d.set_title(rf"drops after $\Omega_1 = {float(a['omega1_rpm']):g}$ rpm ({a.get('melt', '')}, $\ell_c = {lc_mm:.2f}$ mm)", fontsize=7)
    ax_h.set_title(rf"hairs after $\Omega_2 = {float(a['omega2_rpm']):g}$ rpm (FEM, $G = {float(a['G_Pa']):.1f}$ Pa, $\tilde\alpha = {float(a['alpha_tilde']):.2f}$)", fontsize=7)
    src = a.get("G_source", "")
    note = "numbers: drop heights" + (f"; G from {src}" if src else "")
    ax_h.text(1.0, -0.02, note, transform=ax_h.transAxes, ha="right", va="top", fontsize=6, color="0.3")
    style.panel_label(ax_d, "A")
    return fig
