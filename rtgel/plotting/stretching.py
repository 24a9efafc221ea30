"""Fig. 2B-C: a drop stretched by successive acceleration steps, and the steady heights against Omega.

B: the FEM shape of one drop after each speed step, coloured by the neo-Hookean strain-energy density
2W/G on the deformed mesh, with the initial (Young-Laplace) profile in red. C: steady height h (mm)
against the speed Omega (rpm) for each drop (FEM, solid), the steps marked, measured points where a
measurement file is given (config figures.stretching.measured): one row per drop and speed step, as the
stretched-drop files of rtgel.calibration (drop, omega2_rpm or omega_rpm, h_mm or h_over_lc, optional h0_mm
or h0_over_lc drawn at Omega1).

Rule figure_stretching, config key plotting.stretching. Reads the dataset of rule
fem_figure_stretching (results/fem/figures/stretching.nc, rtgel.fem.figure_drops).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr
from matplotlib import colors
from matplotlib.tri import Triangulation

from . import common, style
from .common import FigureData

def read_measured(path) -> pd.DataFrame:
    """Measured steady heights, one row per drop and speed step: drop (a label), omega_rpm (or omega2_rpm),
    h_mm (or h_over_lc, converted in figure_data), optional h0_mm or h0_over_lc; '#' starts a comment
    (the columns: rtgel.measured_points, which the start-up checks too)."""
    return common.read_measured("stretching", path)


def _measured_mm(measured, lc_mm):
    """The measured heights in mm (a file in l_c units converted with the run's l_c)."""
    if measured is None:
        return None
    m = measured.copy()
    for short in ("h", "h0"):
        if f"{short}_mm" not in m and f"{short}_over_lc" in m:
            m[f"{short}_mm"] = m[f"{short}_over_lc"] * lc_mm
    return m


def _shown(ds, plotting):
    """Index of the drop drawn in panel B: the configured h0/l_c (nearest), default the largest."""
    h = plotting.get("shown_h0_over_lc")
    return int(ds.sizes["h0_over_lc"] - 1) if h is None else int(np.argmin(abs(ds["h0_over_lc"].values - float(h))))


def _mesh(d, lc_mm, s):
    """Deformed mesh of drop d at saved step s (mm), mirrored about the axis: x, y, triangles (those
    with a missing vertex dropped; missing vertices at 0) and 2W/G per vertex."""
    tri = d["triangles"].values
    tri = tri[(tri >= 0).all(axis=1)]
    r = d["vertex_r"].isel(saved=s).values
    z = d["vertex_z"].isel(saved=s).values
    w = d["vertex_two_w"].isel(saved=s).values
    n = r.size
    x = np.concatenate([r, -r]) * lc_mm
    y = np.concatenate([z, z]) * lc_mm
    t = np.concatenate([tri, tri[:, ::-1] + n])
    ok = np.isfinite(x) & np.isfinite(y)
    t = t[ok[t].all(axis=1)]
    return np.where(ok, x, 0.0), np.where(ok, y, 0.0), t, np.concatenate([w, w])


def _curves(ds) -> pd.DataFrame:
    """Panel C: the converged points of each drop's h(Omega) curve (with alpha)."""
    rows = []
    for k, h0 in enumerate(ds["h0_over_lc"].values):
        d = ds.isel(h0_over_lc=k)
        ok = d["status"].values == 0
        rows.append(pd.DataFrame({"panel": "C", "h0_over_lc": h0, "h0_mm": float(d["h0_mm"]), "omega_rpm": d["omega_rpm"].values[ok], "h_mm": d["h_mm"].values[ok], "alpha": d["alpha"].values[ok]}))
    return pd.concat(rows, ignore_index=True)


def figure_data(ds: xr.Dataset, measured: pd.DataFrame | None, plotting: dict) -> FigureData:
    """The curves of panel C (drop, h0, Omega, h) and the step points, plus panel B's maximum 2W/G
    (table). Drawn: panel B's drop (shown, its meshes per step, initial profile in mm, steps, the
    largest 2W/G, drop spacing and top of the surface in mm), every h0/l_c, the measured points and
    the run's G, R, Omega1 and melt."""
    lc_mm = 1e3 * float(ds.attrs["lc_m"])
    d = ds.isel(h0_over_lc=_shown(ds, plotting))
    top = np.nanmax(d["vertex_two_w"].values, axis=1)
    panel_b = pd.DataFrame({"panel": "B", "h0_over_lc": float(d["h0_over_lc"]), "h0_mm": float(d["h0_mm"]), "omega_rpm": d["omega_step_rpm"].values, "h_mm": np.nan, "alpha": d["alpha_saved"].values, "max_two_w_over_G": top})
    table = pd.concat([_curves(ds), panel_b], ignore_index=True)
    a = ds.attrs
    drawn = {
        "shown_h0_mm": float(d["h0_mm"]),
        "shown_h0_over_lc": float(d["h0_over_lc"]),
        "meshes": [_mesh(d, lc_mm, s) for s in range(ds.sizes["saved"])],
        "profile_mm": (d["profile_r"].values * lc_mm, d["profile_z"].values * lc_mm),
        "steps_rpm": d["omega_step_rpm"].values,
        "max_two_w": float(np.nanmax(d["vertex_two_w"].values)),
        "spacing_mm": 2.2 * float(np.max(d["profile_r"])) * lc_mm,
        "top_mm": float(np.nanmax(d["surface_z"].values)) * lc_mm,
        "h0_over_lc": ds["h0_over_lc"].values,
        "measured": _measured_mm(measured, lc_mm),
        "G_Pa": float(a["G_Pa"]),
        "R_m": float(a["R_m"]),
        "omega1_rpm": float(a["omega1_rpm"]),
        "melt": a.get("melt", ""),
    }
    return FigureData(table, drawn)


def _panel_b(ax_b, sub, d: dict, plotting: dict) -> None:
    """The shown drop after each step, a grid of drops_per_row, with the energy colour bar."""
    steps, spacing, top = d["steps_rpm"], d["spacing_mm"], d["top_mm"]
    cmap = style.plt.get_cmap(plotting.get("energy_colormap", "magma"))
    norm = colors.Normalize(0.0, d["max_two_w"])
    per_row = int(plotting.get("drops_per_row", 3))
    row_height = 1.1 * top + 0.25 * spacing
    r0, z0 = d["profile_mm"]
    n_rows = (len(steps) + per_row - 1) // per_row
    for s, (x, y, triangles, w) in enumerate(d["meshes"]):
        x0, y0 = (s % per_row) * spacing, -(s // per_row) * row_height
        tri = Triangulation(x, y, triangles)
        # only the drop and the film near it: hide triangles beyond half the spacing
        tri.set_mask(np.abs(tri.x[tri.triangles].mean(axis=1)) > 0.5 * spacing)
        tri.x = tri.x + x0
        tri.y = tri.y + y0
        ax_b.tripcolor(tri, w, shading="gouraud", cmap=cmap, norm=norm, rasterized=True)
        ax_b.plot(np.concatenate([x0 - r0[::-1], x0 + r0]), y0 + np.concatenate([z0[::-1], z0]), color="red", lw=0.8)
        ax_b.text(x0, y0 - 0.04 * spacing, rf"$\Omega = {steps[s]:g}$ rpm", ha="center", va="top", fontsize=7)
    ax_b.set_aspect("equal")
    ax_b.set_xlim(-0.5 * spacing, (per_row - 0.5) * spacing)
    ax_b.set_ylim(-(n_rows - 1) * row_height - 0.22 * spacing, 1.05 * top)
    ax_b.axis("off")
    bar = plotting.get("scale_bar_mm", 0.5)
    xb = -0.45 * spacing
    ax_b.plot([xb, xb], [0.5 * top, 0.5 * top + bar], color="k", lw=2)
    ax_b.text(xb + 0.03 * spacing, 0.5 * top + 0.5 * bar, f"{bar:g} mm", ha="left", va="center", fontsize=7)
    ax_b.set_title(rf"FEM, $h_0 = {d['shown_h0_mm']:.2f}$ mm ($h_0/\ell_c = {d['shown_h0_over_lc']:.2f}$); red: initial profile", fontsize=7)
    sm = style.plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    sub.colorbar(sm, ax=ax_b, label=r"$2W/G$", shrink=0.7, aspect=25, pad=0.02)
    style.panel_label(ax_b, "B")


def _panel_c(ax_c, table: pd.DataFrame, d: dict, plotting: dict) -> None:
    """h(Omega) of every drop, the steps marked, and the measured heights."""
    cmap_c = style.plt.get_cmap(plotting["colormap"])
    h0s = d["h0_over_lc"]
    hnorm = colors.Normalize(0.0, max(2.2, float(h0s.max())))
    for h0 in h0s:
        t = table[(table.panel == "C") & (table.h0_over_lc == h0)]
        c = cmap_c(hnorm(h0))
        ax_c.plot(t.omega_rpm, t.h_mm, color=c, label=rf"$h_0 = {float(t.h0_mm.iloc[0]):.2f}$ mm")
        on = t[np.isin(np.round(t.omega_rpm, 6), np.round(d["steps_rpm"], 6))]
        ax_c.plot(on.omega_rpm, on.h_mm, "o", color=c, ms=3, mfc="white", mew=0.9)
    measured = d["measured"]
    if measured is not None and len(measured):
        for j, (label, m) in enumerate(measured.groupby("drop", sort=False)):
            w, h = m.omega_rpm.values, m.h_mm.values
            if "h0_mm" in m:  # a multi-step file: the drop before the first step, at Omega1
                w, h = np.concatenate([[d["omega1_rpm"]], w]), np.concatenate([[float(m.h0_mm.iloc[0])], h])
            ax_c.plot(w, h, "s-", ms=3.5, lw=0.4, color="k", mfc="none", label="measured" if j == 0 else None)
    ax_c.set_xlabel(r"$\Omega$ (rpm)")
    ax_c.set_ylabel(r"steady height $h$ (mm)")
    ax_c.set_ylim(0.0, None)
    ax_c.legend(frameon=False, loc="upper left", title=f"FEM, G = {d['G_Pa']:g} Pa", title_fontsize=7)
    ax_c.set_title(rf"{d['melt']}, $R = {100 * d['R_m']:.2f}$ cm, $\Omega_1 = {d['omega1_rpm']:g}$ rpm", fontsize=7)
    style.panel_label(ax_c, "C")


def plot(data: FigureData, plotting: dict):
    """Panel B and panel C side by side, two journal columns wide."""
    style.apply(plotting)
    fig = style.plt.figure(figsize=(2.0 * plotting["column_width_in"], 0.4 * 2.0 * plotting["column_width_in"]))
    sub = fig.subfigures(1, 2, width_ratios=[1.3, 1.0])
    _panel_b(sub[0].subplots(), sub[0], data.drawn, plotting)
    _panel_c(sub[1].subplots(), data.table, data.drawn, plotting)
    return fig
