"""Fig. 3: stretch against dimensionless gravity for the family of drops.

Rule figure_lambda_alpha, config key plotting.lambda_alpha. FEM curves lambda(alpha)
(results/fem/lambda_alpha.nc, rtgel.fem.curves), one per seed drop, coloured by h0/l_c, drawn only
where the points are valid (docs/physics.md#range-of-validity), each with a cross where its root's
mean stress passes the cavitation limit 5G/2 (alpha_cavitation); points on a branch reached after
a load maximum drawn as open markers; Eq. 3 with beta from the shape (the
reference drop h0 = l_c) dashed, its second-order expansion dotted; the shape family as an inset with
a scale bar of l_c (results/shapes/shapes.nc, drawn by rtgel.plotting.shape_family); measured drops
as markers with error bars when a measurement file is given (config figures.lambda_alpha.measured), and
the declared stretched-drop sets at their fitted G (results/fits/G_drops_<name>.nc, rule fit_G_drops:
alpha = rho g_eff h0 / G, lambda = h/h0), their G and interval in the key.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from .. import model
from . import common, style
from .common import FigureData
from .shape_family import draw_family, profiles


def reference_beta(fem: xr.Dataset, h0_ref: float = 1.0) -> tuple[float, float]:
    """(h0, beta) of the drop closest to h0_ref: beta from the shape (Eq. 2)."""
    k = int(np.argmin(abs(fem.h0_over_lc.values - h0_ref)))
    return float(fem.h0_over_lc.values[k]), float(fem.beta.values[k])


def read_measured(path) -> pd.DataFrame:
    """Measured drops: CSV with columns h0_over_lc, alpha, lambda (optional alpha_err, lambda_err,
    experiment); '#' starts a comment."""
    return common.read_measured("lambda_alpha", path)


def drop_fit_points(fit: xr.Dataset) -> tuple[str, pd.DataFrame]:
    """(key label with G and its interval, the used rows' h0_over_lc, alpha, lambda and their sds) of a drop fit."""
    a = fit.attrs
    rows = fit[["h0_over_lc", "alpha", "alpha_err", "lambda", "lambda_err", "used"]].to_dataframe()
    synthetic = " (synthetic)" if str(a.get("synthetic", "")).lower() == "true" else ""
    label = rf"{a['dataset']}{synthetic}: $G = {a['G_Pa']:.3g}$ Pa [{a['G_low_Pa']:.3g}, {a['G_high_Pa']:.3g}]"
    return label, rows[rows.used == 1].drop(columns="used").reset_index(drop=True)


def figure_data(fem: xr.Dataset, shapes: xr.Dataset | None, measured: pd.DataFrame | None, plotting: dict,
                drop_fits=()) -> FigureData:
    """lambda and status per drop and alpha, with Eq. 3 at each drop's beta (table). Drawn:
    past_limit_point (row by row with the table), the Eq. 3 curve and its expansion at the reference
    beta (alpha_grid, eq3, expansion, beta), the drops' alpha_cavitation (cavitation), the shape profiles (None without
    shapes), the measured points and the stretched-drop fits (drop_fits: their datasets; drawn as
    (label, points) pairs)."""
    columns = ["stretch", "status", "past_limit_point"] + (["valid"] if "valid" in fem else [])
    curves = fem[columns].to_dataframe().reset_index()
    table = curves.drop(columns="past_limit_point")
    if "valid" not in table:  # a dataset from before validity tracking: every converged point counts
        table["valid"] = 1
    beta_of = dict(zip(fem.h0_over_lc.values, fem.beta.values))
    table["eq3_stretch"] = [float(model.stretch(a, beta_of[h])) for a, h in zip(table.alpha, table.h0_over_lc)]
    alpha_max = fem.alpha.values.max()
    grid = np.linspace(0.0, float(alpha_max), 200)
    _, beta = reference_beta(fem)
    drawn = {
        "past_limit_point": curves.past_limit_point.values == 1,
        "alpha_grid": grid,
        "eq3": model.stretch(grid, beta),
        "expansion": model.stretch_expansion(grid, beta),
        "beta": beta,
        "shapes": None if shapes is None else profiles(shapes),
        "measured": measured,
        "drop_fits": [drop_fit_points(f) for f in drop_fits],
        "cavitation": _cavitation_points(fem),
    }
    return FigureData(table, drawn)


def _cavitation_points(fem: xr.Dataset) -> pd.DataFrame:
    """(h0_over_lc, alpha_cavitation, stretch there) of the drops whose root passes 5G/2 (none in older datasets)."""
    if "alpha_cavitation" not in fem:
        return pd.DataFrame(columns=["h0_over_lc", "alpha", "stretch"])
    rows = []
    for h in fem.h0_over_lc.values:
        a = float(fem.alpha_cavitation.sel(h0_over_lc=h))
        curve = fem.stretch.sel(h0_over_lc=h)
        ok = np.isfinite(curve.values)
        if np.isfinite(a) and ok.any():
            rows.append((float(h), a, float(np.interp(a, fem.alpha.values[ok], curve.values[ok]))))
    return pd.DataFrame(rows, columns=["h0_over_lc", "alpha", "stretch"])


def _draw_measured(ax, measured: pd.DataFrame, cmap, norm) -> None:
    """Measured drops with their error bars, one marker per experiment, filled by h0/l_c."""
    groups = measured.groupby("experiment", sort=False) if "experiment" in measured else [("measured", measured)]
    for j, (label, m) in enumerate(groups):
        ax.errorbar(
            m["alpha"], m["lambda"], xerr=m.get("alpha_err"), yerr=m.get("lambda_err"), ls="none",
            marker="osD^v"[j % 5], ms=3.5, mfc="none", mew=0.7, color="0.2", elinewidth=0.5, label=str(label),
        )
    ax.scatter(measured["alpha"], measured["lambda"], c=measured["h0_over_lc"], cmap=cmap, norm=norm, s=6, zorder=3)


def _draw_drop_fits(ax, drop_fits, cmap, norm) -> None:
    """Each stretched-drop set at its fitted G: markers with error bars, the set's G in the key."""
    for j, (label, m) in enumerate(drop_fits):
        ax.errorbar(m["alpha"], m["lambda"], xerr=m["alpha_err"], yerr=m["lambda_err"], ls="none", marker="Dso^v"[j % 5],
                    ms=3.0, mfc="none", mew=0.6, color="0.35", elinewidth=0.4, label=label)
        ax.scatter(m["alpha"], m["lambda"], c=m["h0_over_lc"], cmap=cmap, norm=norm, s=5, zorder=3)


def plot(data: FigureData, plotting: dict):
    """One axes: the FEM curves, Eq. 3 and its expansion, the measured drops, the seed-drop inset."""
    t, drawn = data.table, data.drawn
    fig, ax = style.figure(plotting, aspect=0.8)
    h0 = pd.unique(t.h0_over_lc)
    cmap, norm = style.h0_colours(plotting, h0.max())
    for h in h0:
        rows = (t.h0_over_lc == h).values
        alpha, lam = t.alpha.values[rows], t.stretch.values[rows]
        c = cmap(norm(h))
        ok = (t.status.values[rows] == 0) & (t.valid.values[rows] == 1)
        ax.plot(alpha[ok], lam[ok], color=c, lw=1.0)
        past = drawn["past_limit_point"][rows] & (t.valid.values[rows] == 1)
        if past.any():
            ax.plot(alpha[past], lam[past], ls="none", marker="o", ms=2, mfc="none", mec=c, mew=0.6)
    cav = drawn["cavitation"]
    if len(cav):
        ax.scatter(cav.alpha, cav.stretch, c=cav.h0_over_lc, cmap=cmap, norm=norm, marker="x", s=12, lw=0.8, zorder=3)
        ax.scatter([], [], c="0.3", marker="x", s=12, lw=0.8, label=r"root at $\sigma_m = 5G/2$")
    a, alpha_max = drawn["alpha_grid"], float(t.alpha.max())
    ax.plot(a, drawn["eq3"], "k--", lw=0.9, label=rf"Eq. 3, $\beta = {drawn['beta']:.3f}$")
    ax.plot(a, drawn["expansion"], "k:", lw=0.9, label="2nd order")
    shown = np.isfinite(t.stretch.values) & (t.valid.values == 1)
    # the axes end a little beyond the last valid FEM point: the model curves alone say nothing more
    x_max = min(alpha_max, float(np.ceil(t.alpha.values[shown].max())) + 1.0) if shown.any() else alpha_max
    top = float(np.nanmax(t.stretch.values[shown])) if shown.any() else 2.0
    ax.set_ylim(0.9, 1.05 * max(top, float(np.interp(x_max, a, drawn["eq3"]))))
    ax.set_xlim(0.0, x_max)
    ax.set_xlabel(r"$\alpha = \rho g_\mathrm{eff} h_0 / G$")
    ax.set_ylabel(r"$\lambda = h / h_0$")
    measured = drawn["measured"]
    if measured is not None and len(measured):
        _draw_measured(ax, measured, cmap, norm)
    _draw_drop_fits(ax, drawn.get("drop_fits", ()), cmap, norm)
    ax.plot([], [], color=cmap(norm(float(h0[len(h0) // 2]))), lw=1.0, label="FEM")
    ax.legend(loc="upper left", frameon=False)
    style.h0_colorbar(fig, ax, cmap, norm)
    if drawn["shapes"] is not None:
        w = float(plotting.get("inset_width", 0.42))
        inset = ax.inset_axes([0.98 - w, 0.04, w, 0.55 * w])
        draw_family(inset, drawn["shapes"], cmap, norm, scale_bar=True)
        inset.axis("off")
        inset.set_title("seed drops", fontsize=6.5, pad=1)
    return fig
