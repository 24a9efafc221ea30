"""Stretch against dimensionless gravity for the family of drops (a first rendering of Fig. 3).

FEM curves lambda(alpha) (results/fem/lambda_alpha.nc), one per seed drop, coloured by h0/l_c;
points on a branch reached after a load maximum drawn as open markers; Eq. 3 with beta from the
shape (the reference drop h0 = l_c) dashed, its second-order expansion dotted.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr
from matplotlib import colors

from .. import model
from . import style

STATUS_PAST_LIMIT = 2


def reference_beta(fem: xr.Dataset, h0_ref: float = 1.0) -> tuple[float, float]:
    """(h0, beta) of the drop closest to h0_ref: beta from the shape (Eq. 2)."""
    k = int(np.argmin(abs(fem.h0_over_lc.values - h0_ref)))
    return float(fem.h0_over_lc.values[k]), float(fem.beta.values[k])


def plot(fem: xr.Dataset, plotting: dict):
    fig, ax = style.figure(plotting, aspect=0.8)
    cmap = style.plt.get_cmap(plotting["colormap"])
    h0 = fem.h0_over_lc.values
    norm = colors.Normalize(vmin=0.0, vmax=float(h0.max()))
    alpha = fem.alpha.values
    for k, h in enumerate(h0):
        lam = fem.stretch.values[k]
        status = fem.status.values[k]
        c = cmap(norm(h))
        ok = status == 0
        ax.plot(alpha[ok], lam[ok], color=c, lw=1.0)
        past = status == STATUS_PAST_LIMIT
        if past.any():
            ax.plot(alpha[past], lam[past], ls="none", marker="o", ms=2, mfc="none", mec=c, mew=0.6)
    a = np.linspace(0.0, float(alpha.max()), 200)
    h_ref, beta = reference_beta(fem)
    ax.plot(a, model.stretch(a, beta), "k--", lw=0.9, label=rf"Eq. 3, $\beta = {beta:.3f}$")
    ax.plot(a, model.stretch_expansion(a, beta), "k:", lw=0.9, label="2nd order")
    finite = np.isfinite(fem.stretch.values)
    top = float(np.nanmax(fem.stretch.values[finite])) if finite.any() else 2.0
    ax.set_ylim(0.9, 1.05 * max(top, float(model.stretch(alpha.max(), beta))))
    ax.set_xlim(0.0, float(alpha.max()))
    ax.set_xlabel(r"$\alpha = \rho g_\mathrm{eff} h_0 / G$")
    ax.set_ylabel(r"$\lambda = h / h_0$")
    ax.legend(loc="upper left", frameon=False)
    sm = style.plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, label=r"$h_0/\ell_c$")
    return fig


def figure_data(fem: xr.Dataset) -> pd.DataFrame:
    """The numbers drawn: lambda and status per drop and alpha, with Eq. 3 at each drop's beta."""
    df = fem[["stretch", "status"]].to_dataframe().reset_index()
    beta = dict(zip(fem.h0_over_lc.values, fem.beta.values))
    df["eq3_stretch"] = [float(model.stretch(a, beta[h])) for a, h in zip(df.alpha, df.h0_over_lc)]
    return df
