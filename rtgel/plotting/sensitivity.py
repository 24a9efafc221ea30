"""Beyond the paper: lambda(alpha) of one drop under every sensitivity variant, against the default.

Rule figure_sensitivity, config key plotting.sensitivity (h0_over_lc: the drop, default h0 = l_c). Reads
results/fem/lambda_alpha.nc and results/sensitivity/lambda_alpha_<variant>.nc (rtgel.fem, rules
sensitivity_*). Top: lambda(alpha) over each curve's valid points (rtgel.stats.fem_stretch_table), the
default thick and black; bottom: each variant's lambda against the default's, in percent, where both
are valid. Each curve ends where its valid points end, and its legend says why (stop_reason at alpha_stop).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..stats import fem_stretch_table
from . import style
from .common import FigureData

DEFAULT = "default"


def _curve(ds, h0):
    """(alpha, lambda, why it ends) of the drop h0 on its valid points (NaN after the first point that is not);
    why: the curve's stop_reason at its alpha_stop (docs/physics.md#range-of-validity)."""
    heights, alpha, lam = fem_stretch_table(ds)
    hit = np.flatnonzero(np.abs(heights - h0) <= 1e-9)
    if hit.size != 1:
        raise ValueError(f"plotting.sensitivity.h0_over_lc: {h0} is not one of the drops {heights.tolist()} of {ds.attrs.get('title', 'a family')}")
    j = int(hit[0])
    why = f"{ds['stop_reason'].values[j]} at {float(ds['alpha_stop'].values[j]):g}" if "stop_reason" in ds else "end"
    return alpha, lam[j], why


def figure_data(fem, variants: dict, plotting: dict) -> FigureData:
    """Per curve (the default and each variant by name): alpha, lambda and its change against the default
    in percent (table). Drawn: the drop h0/l_c."""
    h0 = float(plotting.get("h0_over_lc", 1.0))
    alpha, base, why = _curve(fem, h0)
    rows = [pd.DataFrame({"curve": DEFAULT, "alpha": alpha, "stretch": base, "stretch_change_percent": 0.0 * base})]
    ends = {DEFAULT: why}
    for name, ds in variants.items():
        a, lam, ends[name] = _curve(ds, h0)
        ref = np.interp(a, alpha[np.isfinite(base)], base[np.isfinite(base)], left=np.nan, right=np.nan)
        rows.append(pd.DataFrame({"curve": name, "alpha": a, "stretch": lam, "stretch_change_percent": 100.0 * (lam / ref - 1.0)}))
    return FigureData(pd.concat(rows, ignore_index=True), {"h0_over_lc": h0, "ends": ends})


def plot(data: FigureData, plotting: dict):
    t = data.table
    fig, (top, bottom) = style.figure(plotting, aspect=1.2, nrows=2, sharex=True, gridspec_kw={"height_ratios": [2.0, 1.0]})
    for i, (name, d) in enumerate(t.groupby("curve", sort=False)):
        d = d[np.isfinite(d.stretch)]
        kw = dict(color="k", lw=1.6, zorder=3) if name == DEFAULT else dict(color=f"C{(i - 1) % 10}", lw=0.9)
        top.plot(d.alpha, d.stretch, label=f"{name} ({data.drawn['ends'][name]})", **kw)
        if name != DEFAULT:
            bottom.plot(d.alpha, d.stretch_change_percent, **kw)
    bottom.axhline(0.0, color="k", lw=0.6)
    top.set_ylabel(r"$\lambda = h/h_0$")
    top.set_title(rf"$h_0 = {data.drawn['h0_over_lc']:g}\,\ell_c$, valid points", loc="left", fontsize=7)
    top.legend(frameon=False, fontsize=5, loc="upper left")
    bottom.set_ylabel(r"$\lambda/\lambda_\mathrm{default} - 1$ (%)")
    bottom.set_xlabel(r"$\alpha$")
    return fig
