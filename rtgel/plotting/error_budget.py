"""Beyond the paper: the error budget of G, one tornado chart per hair pattern.

Rule figure_error_budget, config key plotting.error_budget (none of its own). Reads
results/sensitivity/error_budget.nc only (rtgel.error_budget). Per pattern, one bar per source of
dG/G = G/G_reference - 1 (percent), spanning 0 and every entry of its source (the film x 1/2 and x 2 in
one bar), largest first; the statistical interval is its own bar, in grey. Sources without a number for
a pattern (its FEM surface does not reach it) are named under its chart.
"""

from __future__ import annotations

import textwrap

import numpy as np
import pandas as pd
import xarray as xr

from ..error_budget import Entry, tornado_bars
from . import style
from .common import FigureData
from .eq3_bias import _pattern_label

STATISTICAL = "statistical"


def figure_data(ds: xr.Dataset, plotting: dict) -> FigureData:
    """The bars of every pattern, largest first (table: dataset, source, low and high percent). Drawn:
    per pattern, the sources that have no number."""
    rows, missing = [], {}
    for i, pattern in enumerate(ds.pattern_name.values):
        one = ds.isel(pattern=i)
        entries = [Entry(str(pattern), str(s), str(e), np.nan, np.nan, float(lo), float(hi), 0, "")
                   for s, e, lo, hi in zip(one.source.values, one.entry_name.values, one.delta_G_low_percent.values, one.delta_G_high_percent.values)]
        bars = tornado_bars(entries)
        rows += [{"dataset": str(pattern), "source": s, "delta_G_low_percent": lo, "delta_G_high_percent": hi} for s, lo, hi in bars]
        missing[str(pattern)] = sorted({e.source for e in entries} - {b[0] for b in bars})
    return FigureData(pd.DataFrame(rows, columns=["dataset", "source", "delta_G_low_percent", "delta_G_high_percent"]), {"missing": missing})


def label(pattern: str) -> str:
    """'synthetic_fig4b_vps8' -> '4B (synthetic)', a measurement's name as it is."""
    if pattern.startswith("synthetic_"):
        return f"{_pattern_label(pattern.removeprefix('synthetic_'))} (synthetic)"
    return _pattern_label(pattern)


def plot(data: FigureData, plotting: dict):
    """One horizontal tornado chart per pattern, stacked, sharing the dG/G axis."""
    t, missing = data.table, data.drawn["missing"]
    patterns = list(missing)
    heights = [max(1, (t.dataset == p).sum()) + 0.8 for p in patterns]
    fig, axes = style.figure(plotting, aspect=0.075 * sum(heights) + 0.15, nrows=len(patterns), sharex=True,
                             gridspec_kw={"height_ratios": heights}, squeeze=False)
    for ax, pattern in zip(axes[:, 0], patterns):
        d = t[t.dataset == pattern].reset_index(drop=True)
        y = np.arange(len(d))[::-1]
        colours = ["0.6" if s == STATISTICAL else "C0" for s in d.source]
        ax.barh(y, d.delta_G_high_percent - d.delta_G_low_percent, left=d.delta_G_low_percent, color=colours, height=0.7)
        ax.set_yticks(y, [("statistical interval" if s == STATISTICAL else s) for s in d.source], fontsize=6)
        ax.axvline(0.0, color="k", lw=0.6)
        # the sources without a number under the pattern's name, clear of the bars
        note = "\n" + textwrap.fill("no number: " + ", ".join(missing[pattern]), 48) if missing[pattern] else ""
        ax.set_title(label(pattern) + note, loc="left", fontsize=6.5)
        if not len(d):
            ax.set_yticks([])
    # limits by hand: a bar's base is a sticky edge, which margins do not pass
    low, high = min(0.0, t.delta_G_low_percent.min()), max(0.0, t.delta_G_high_percent.max())
    pad = 0.05 * ((high - low) or 1.0)
    axes[-1, 0].set_xlim(low - pad, high + pad)
    axes[-1, 0].set_xlabel(r"$\Delta G/G$ (%)")
    return fig
