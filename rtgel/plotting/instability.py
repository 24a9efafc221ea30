"""Fig. S2 analogue: wavelength and growth time of the liquid instability against Omega1."""

from __future__ import annotations

import xarray as xr
from matplotlib import ticker

from . import style


def plot(sweep: xr.Dataset, plotting: dict):
    """Two panels over Omega1: the drop spacing 2 pi sqrt(2) l_c (mm) and the growth time tau (s).

    One line per cylinder radius; melts by line style (their l_c differ only through the density).
    """
    fig, (ax_w, ax_t) = style.figure(plotting, aspect=0.5, width_columns=2.0, ncols=2)
    colors = style.plt.get_cmap("tab10")
    styles = ["-", "--", ":", "-."]
    for i, melt in enumerate(sweep.melt.values):
        for j, R in enumerate(sweep.R.values):
            d = sweep.sel(melt=melt, R=R)
            label = f"{melt}, R = {1e3 * R:.1f} mm"
            kw = dict(color=colors(j), ls=styles[i % len(styles)], label=label)
            ax_w.plot(d.omega1, 1e3 * d.wavelength, **kw)
            ax_t.plot(d.omega1, d.growth_time, **kw)
    ax_w.set_xlabel(r"$\Omega_1$ (rpm)")
    ax_w.set_ylabel(r"wavelength $2\pi\sqrt{2}\,\ell_c$ (mm)")
    ax_t.set_xlabel(r"$\Omega_1$ (rpm)")
    ax_t.set_ylabel(r"growth time $\tau = 12\eta\ell_c^4/(\gamma\delta_0^3)$ (s)")
    for ax in (ax_w, ax_t):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_major_locator(ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
        ax.xaxis.set_major_formatter(ticker.FormatStrFormatter("%g"))
        ax.xaxis.set_minor_formatter(ticker.NullFormatter())
    ax_w.yaxis.set_major_locator(ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
    ax_w.yaxis.set_major_formatter(ticker.FormatStrFormatter("%g"))
    ax_w.yaxis.set_minor_formatter(ticker.NullFormatter())
    eta = sweep.attrs.get("viscosity_Pa_s")
    delta0 = sweep.attrs.get("coating_thickness_m")
    if eta is not None and delta0 is not None:
        ax_t.set_title(rf"$\eta = {eta:g}$ Pa s, $\delta_0 = {1e3 * delta0:g}$ mm")
    ax_w.legend(frameon=False)
    return fig


def figure_data(sweep: xr.Dataset):
    """The numbers drawn, as a table."""
    return sweep[["wavelength", "growth_time"]].to_dataframe().reset_index()
