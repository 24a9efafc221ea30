"""Fig. 3: stretch against dimensionless gravity for the family of drops.

FEM curves lambda(alpha) (results/fem/lambda_alpha.nc), one per seed drop, coloured by h0/l_c;
points on a branch reached after a load maximum drawn as open markers; Eq. 3 with beta from the
shape (the reference drop h0 = l_c) dashed, its second-order expansion dotted; the shape family as
an inset with a scale bar of l_c (results/shapes/shapes.nc); measured drops as markers with error
bars when a measurement file is given.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr
from matplotlib import colors

from .. import model
from . import style
from .shape_family import draw_family

MEASURED_COLUMNS = ("h0_over_lc", "alpha", "lambda")


def reference_beta(fem: xr.Dataset, h0_ref: float = 1.0) -> tuple[float, float]:
    """(h0, beta) of the drop closest to h0_ref: beta from the shape (Eq. 2)."""
    k = int(np.argmin(abs(fem.h0_over_lc.values - h0_ref)))
    return float(fem.h0_over_lc.values[k]), float(fem.beta.values[k])


def read_measured(path) -> pd.DataFrame:
    """Measured drops: CSV with columns h0_over_lc, alpha, lambda (optional alpha_err, lambda_err,
    experiment); '#' starts a comment."""
    table = pd.read_csv(path, comment="#")
    missing = [c for c in MEASURED_COLUMNS if c not in table.columns]
    if missing:
        raise ValueError(f"{path}: missing columns {missing} (needs {list(MEASURED_COLUMNS)})")
    return table


def plot(fem: xr.Dataset, plotting: dict, shapes: xr.Dataset | None = None, measured: pd.DataFrame | None = None):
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
        past = fem.past_limit_point.values[k] == 1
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
    if measured is not None and len(measured):
        groups = measured.groupby("experiment", sort=False) if "experiment" in measured else [("measured", measured)]
        for j, (label, m) in enumerate(groups):
            ax.errorbar(
                m["alpha"], m["lambda"], xerr=m.get("alpha_err"), yerr=m.get("lambda_err"), ls="none",
                marker="osD^v"[j % 5], ms=3.5, mfc="none", mew=0.7, color="0.2", elinewidth=0.5, label=str(label),
            )
        ax.scatter(measured["alpha"], measured["lambda"], c=measured["h0_over_lc"], cmap=cmap, norm=norm, s=6, zorder=3)
    ax.plot([], [], color=cmap(norm(float(h0[len(h0) // 2]))), lw=1.0, label="FEM")
    ax.legend(loc="upper left", frameon=False)
    sm = style.plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, label=r"$h_0/\ell_c$")
    if shapes is not None:
        w = float(plotting.get("inset_width", 0.42))
        inset = ax.inset_axes([0.98 - w, 0.04, w, 0.55 * w])
        draw_family(inset, shapes, cmap, norm, scale_bar=True)
        inset.axis("off")
        inset.set_title("seed drops", fontsize=6.5, pad=1)
    return fig


def figure_data(fem: xr.Dataset) -> pd.DataFrame:
    """The numbers drawn: lambda and status per drop and alpha, with Eq. 3 at each drop's beta."""
    df = fem[["stretch", "status"]].to_dataframe().reset_index()
    beta = dict(zip(fem.h0_over_lc.values, fem.beta.values))
    df["eq3_stretch"] = [float(model.stretch(a, beta[h])) for a, h in zip(df.alpha, df.h0_over_lc)]
    return df
