"""Beyond the paper: the hair distributions of the stretched patterns (Figs. 4B-D) fitted with Eq. 3 and with the FEM.

One panel per hair set, side by side (three to a row): the two maximum-likelihood fits of rule fit_G
(Eq. 4 with the closed-form stretch of Eq. 3, and with the FEM stretch surface lambda(h0/l_c, alpha))
over the histogram of the hair heights, with the initial log-normal dashed; under it each fit's alpha~
[interval] and G, and the AIC difference. A fit without an estimate (typically the FEM surface for a
pattern whose drops need it beyond its valid points) is said so in the words the fit dataset stores
beside its NaN (the variable's missing_reason attribute, rtgel.fits, as summary.csv words it).

Rule figure_fem_vs_model, config key plotting.fem_vs_model (its `datasets` lists the hair sets, one panel
each); run only when config fit.use_fem is true. Reads results/fits/G_<set>.nc only.
"""

from __future__ import annotations

import re
import textwrap

import numpy as np
import pandas as pd
import xarray as xr

from ..datasets import MISSING_REASON
from . import style
from .common import FigureData, dataset_label, fit_initial_density, histogram

FITS = {"eq3": ("Eq. 3", "C3", "-"), "fem": ("FEM surface", "C0", "-")}

#: Panels in a row; more hair sets make a grid.
PER_ROW = 3
#: Size (pt) and line spacing of the annotation under each panel.
TEXT_PT, LINE_SPACING = 6.0, 1.3


def _reason(ds: xr.Dataset, name: str) -> str:
    """Why variable `name` of a fit dataset holds no number, in the dataset's own words (rtgel.fits
    writes them beside every NaN; a dataset from elsewhere may not)."""
    reason = ds[name].attrs.get(MISSING_REASON) if name in ds else None
    return str(reason) if reason else f"no estimate ({name} is NaN; the dataset gives no reason)"


def _fit_of(ds: xr.Dataset, key: str) -> dict:
    """One fit's drawn numbers: alpha~, its interval and G (G: NaN where the process gives no g_eff),
    or the reason the fit has none."""
    a, lo, hi = (float(ds[f"alpha_tilde_{key}{s}"]) for s in ("", "_low", "_high"))
    if not (np.isfinite(a) and np.isfinite(ds[f"pdf_{key}"].values).any()):
        return {"reason": _reason(ds, f"alpha_tilde_{key}")}
    return {"alpha_tilde": (a, lo, hi), "G": float(ds[f"G_{key}"]) if f"G_{key}" in ds else np.nan}


def _panel(ds: xr.Dataset, plotting: dict):
    """(table rows, drawn) of one hair set."""
    name = ds.attrs.get("dataset", "")
    centres, dens, _ = histogram(ds["h_over_lc"].values, plotting["bins"])
    grid = ds["y_over_lc"].values
    curves = [("histogram", centres, dens), ("lognormal", grid, fit_initial_density(ds, grid))]
    fits = {}
    for key in FITS:
        if f"pdf_{key}" in ds:
            curves.append((f"model_{key}", grid, ds[f"pdf_{key}"].values))
            fits[key] = _fit_of(ds, key)
    rows = [pd.DataFrame({"dataset": name, "curve": c, "h_over_lc": np.asarray(x, float), "pdf_of_h_over_lc": np.asarray(y, float)})
            for c, x, y in curves]
    if "delta_aic_fem_minus_eq3" not in ds:
        delta_aic = None
    else:
        d = float(ds["delta_aic_fem_minus_eq3"])
        delta_aic = d if np.isfinite(d) else _reason(ds, "delta_aic_fem_minus_eq3")
    return rows, {"dataset": name, "title": dataset_label(ds), "fits": fits, "delta_aic": delta_aic}


def figure_data(hair_sets: list[xr.Dataset], plotting: dict) -> FigureData:
    """Histogram, initial log-normal and each fitted model's density of every hair set, in the order given
    (table: dataset, curve, h_over_lc, pdf_of_h_over_lc). Drawn: panels, one dict per set with its dataset,
    title (the set's label), fits ({key: {alpha_tilde: (value, low, high), G} or {reason}}) and delta_aic
    (the FEM minus Eq. 3 AIC; the dataset's reason in words where it is NaN; None without a FEM fit)."""
    if not hair_sets:
        raise ValueError("fem_vs_model: no hair set to draw (config plotting.fem_vs_model.datasets)")
    rows, panels = [], []
    for ds in hair_sets:
        r, drawn = _panel(ds, plotting)
        rows += r
        panels.append(drawn)
    return FigureData(pd.concat(rows, ignore_index=True), {"panels": panels})


def _wrapped(text: str, width_chars: int) -> list[str]:
    """Dataset words as literal lines of at most `width_chars` (a '$' would start matplotlib's mathtext),
    broken at spaces only (so FEM-surface and h0/l_c stay whole) and never inside a pair such as the
    "1.25: 10.5" of a reach per drop (a no-break space there, which textwrap does not break at)."""
    text = re.sub(r"(?<=\d): (?=\d)", ":\u00a0", text.replace("$", r"\$"))
    return textwrap.wrap(text, width_chars, subsequent_indent="  ", break_on_hyphens=False)


def annotation(panel: dict, width_chars: int) -> list[str]:
    """The lines under one panel: each fit's alpha~ [interval] and G, or why it has none (wrapped to
    `width_chars`), then the AIC difference, or why there is none unless that only repeats a fit's reason."""
    lines = []
    for key, fit in panel["fits"].items():
        label = FITS[key][0]
        if "reason" in fit:
            # the reason is quoted whole; the fit's name goes before it unless it already names the fit
            named = label in fit["reason"] or label.replace(" ", "-") in fit["reason"]
            text = fit["reason"] if named else f"{label}: {fit['reason']}"
            lines += _wrapped(text, width_chars)
            continue
        a, lo, hi = fit["alpha_tilde"]
        line = rf"{label}: $\tilde\alpha = {a:.2f}$ [{lo:.2f}, {hi:.2f}]"
        if np.isfinite(fit["G"]):
            G = rf"$G = {fit['G']:.1f}$ Pa"
            # G on a line of its own where the whole would pass the width (the characters as printed)
            printed = len(f"{label}: a = {a:.2f} [{lo:.2f}, {hi:.2f}], G = {fit['G']:.1f} Pa")
            line = f"{line}, {G}" if printed <= width_chars else f"{line},\n  {G}"
        lines += line.split("\n")
    d = panel["delta_aic"]
    if d is None:
        lines.append("no FEM fit in this dataset (fit.use_fem false)")
    elif isinstance(d, str):
        # rtgel.fits words a missing comparison as "no comparison: <why>", the why of the fit it lacks
        why = d.split(": ", 1)[-1]
        if not any(why in fit.get("reason", "") for fit in panel["fits"].values()):
            lines += _wrapped(f"AIC difference: {d}", width_chars)
    else:
        lines.append(rf"$\Delta$AIC (FEM $-$ Eq. 3) $= {d:.1f}$")
    return lines


def _draw_histogram(ax, t: pd.DataFrame, title: str) -> None:
    """One panel's histogram, initial fit dashed and each fitted model with an estimate."""
    h = t[t.curve == "histogram"]
    w = float(h.h_over_lc.iloc[1] - h.h_over_lc.iloc[0])
    ax.bar(h.h_over_lc, h.pdf_of_h_over_lc, width=w, color="0.75", edgecolor="white", lw=0.3, label="heights (histogram)")
    ln = t[t.curve == "lognormal"]
    ax.plot(ln.h_over_lc, ln.pdf_of_h_over_lc, "k--", lw=1.0, label=r"initial fit $\mathcal{LN}_{\mu,\sigma}$")
    for key, (label, color, ls) in FITS.items():
        m = t[t.curve == f"model_{key}"]
        if np.isfinite(m.pdf_of_h_over_lc).any():
            ax.plot(m.h_over_lc, m.pdf_of_h_over_lc, color=color, ls=ls, lw=1.3, label=f"Eq. 4 with {label}")
    ax.set_xlabel(r"$h/\ell_c$")
    ax.set_xlim(0.0, float(h.h_over_lc.max() + w))
    ax.set_ylim(0.0, None)
    ax.set_title(title, fontsize=7, loc="right")


def plot(data: FigureData, plotting: dict):
    """One histogram per hair set, PER_ROW to a row, each with its annotation in the axes below it (so long
    reasons never cover the histogram); one legend for all."""
    table, panels = data.table, data.drawn["panels"]
    n = len(panels)
    ncols = min(n, PER_ROW)
    nrows = -(-n // ncols)
    width_in = 2.0 * plotting["column_width_in"]
    # the annotation's characters average about 0.55 em; the axes take ~85% of a panel's width
    width_chars = max(20, int(0.85 * width_in / ncols * 72.0 / (0.55 * TEXT_PT)))
    texts = [annotation(p, width_chars) for p in panels]
    hist_in = 0.75 * width_in / PER_ROW
    text_in = [max(len(t) for t in texts[r * ncols:(r + 1) * ncols]) * TEXT_PT * LINE_SPACING / 72.0 + 0.05 for r in range(nrows)]
    ratios = [x for r in range(nrows) for x in (hist_in, text_in[r])]
    # the layout puts each histogram's title, ticks and label (~0.6 in) and the legend above (~0.3 in)
    # outside the ratios; a taller figure only leaves room under the text
    height_in = sum(ratios) + 0.6 * nrows + 0.3
    fig, axes = style.figure(plotting, aspect=height_in / width_in, width_columns=2.0, nrows=2 * nrows, ncols=ncols, squeeze=False,
                             gridspec_kw={"height_ratios": ratios})
    for k in range(nrows * ncols):
        r, c = divmod(k, ncols)
        ax, below = axes[2 * r, c], axes[2 * r + 1, c]
        below.set_axis_off()
        if k >= n:
            ax.set_visible(False)
            continue
        _draw_histogram(ax, table[table.dataset == panels[k]["dataset"]], panels[k]["title"])
        note = below.text(0.0, 1.0, "\n".join(texts[k]), transform=below.transAxes, ha="left", va="top", fontsize=TEXT_PT, linespacing=LINE_SPACING)
        note.set_in_layout(False)  # sized for above (width_chars, text_in): else the layout narrows the panel to its width
        if c == 0:
            ax.set_ylabel("probability density")
    legend = {}  # every label once, from whichever panel draws it (a model without a fit draws no line)
    for ax in axes[0::2].ravel()[:n]:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            legend.setdefault(label, handle)
    fig.legend(list(legend.values()), list(legend), loc="outside upper center", ncols=4, frameon=False, fontsize=6.5)
    return fig
