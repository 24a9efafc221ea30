"""Fig. S2 analogue: wavelength and growth time of the liquid instability against Omega1 (Eq. 1).

Rule figure_instability, config key plotting.instability. Reads results/shapes/instability.nc
(rtgel.instability).
"""

from __future__ import annotations

import pandas as pd
import xarray as xr
from matplotlib import ticker

from . import style
from .common import FigureData


def figure_data(sweep: xr.Dataset, plotting: dict) -> FigureData:
    """Wavelength and growth time per melt, R and Omega1 (table); drawn: the viscosity and coating
    thickness of the growth time, when the sweep records them."""
    sweep = sweep.set_coords([n for n in ("melt_name",) if n in sweep.data_vars])  # rtgel.datasets reads it as a variable
    table = sweep[["wavelength", "growth_time"]].to_dataframe().reset_index()
    table = table.assign(melt=table.pop("melt_name"))[["melt", "R", "omega1", "wavelength", "growth_time"]]
    table.columns = ["melt", "R_m", "omega1_rpm", "wavelength_m", "growth_time_s"]
    drawn = {"viscosity_Pa_s": sweep.attrs.get("viscosity_Pa_s"), "coating_thickness_m": sweep.attrs.get("coating_thickness_m")}
    return FigureData(table, drawn)


def _log_axis(axis) -> None:
    """Ticks at 1, 2, 5 times the powers of ten, labelled plainly."""
    axis.set_major_locator(ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(ticker.FormatStrFormatter("%g"))
    axis.set_minor_formatter(ticker.NullFormatter())


def plot(data: FigureData, plotting: dict):
    """Two panels over Omega1: the drop spacing 2 pi sqrt(2) l_c (mm) and the growth time tau (s).

    One line per cylinder radius; melts by line style (their l_c differ only through the density).
    """
    table = data.table
    fig, (ax_w, ax_t) = style.figure(plotting, aspect=0.5, width_columns=2.0, ncols=2)
    colors = style.plt.get_cmap("tab10")
    styles = ["-", "--", ":", "-."]
    for i, melt in enumerate(pd.unique(table["melt"])):
        for j, R in enumerate(pd.unique(table.R_m)):
            d = table[(table["melt"] == melt) & (table.R_m == R)]
            label = f"{melt}, R = {1e3 * R:.1f} mm"
            kw = dict(color=colors(j), ls=styles[i % len(styles)], label=label)
            ax_w.plot(d.omega1_rpm.values, 1e3 * d.wavelength_m.values, **kw)
            ax_t.plot(d.omega1_rpm.values, d.growth_time_s.values, **kw)
    ax_w.set_xlabel(r"$\Omega_1$ (rpm)")
    ax_w.set_ylabel(r"wavelength $2\pi\sqrt{2}\,\ell_c$ (mm)")
    ax_t.set_xlabel(r"$\Omega_1$ (rpm)")
    ax_t.set_ylabel(r"growth time $\tau = 12\eta\ell_c^4/(\gamma\delta_0^3)$ (s)")
    for ax in (ax_w, ax_t):
        ax.set_xscale("log")
        ax.set_yscale("log")
        _log_axis(ax.xaxis)
    _log_axis(ax_w.yaxis)
    eta, delta0 = data.drawn["viscosity_Pa_s"], data.drawn["coating_thickness_m"]
    if eta is not None and delta0 is not None:
        ax_t.set_title(rf"$\eta = {eta:g}$ Pa s, $\delta_0 = {1e3 * delta0:g}$ mm")
    ax_w.legend(frameon=False)
    return fig
