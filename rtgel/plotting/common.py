"""What two or more figures share: the figure's data, its table file, histograms and fit-set labels.

Every figure module has the same shape (docs/design.md): `figure_data(inputs..., plotting)` computes
the numbers the figure draws once, as a FigureData whose table is written beside the figure
(results/figures/<name>.csv), and `plot(data, plotting)` draws only from it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import xarray as xr

from .. import measured_points
from ..datasets import atomic_path


@dataclass(frozen=True)
class FigureData:
    """The numbers one figure draws.

    table: the long table written as the figure's CSV; drawn: the other numbers and labels drawn
    (annotations, titles, curves and meshes the table does not hold), named in each figure_data.
    """

    table: pd.DataFrame
    drawn: dict = field(default_factory=dict)


def table_to_csv(table: pd.DataFrame, path) -> None:
    """The figure's table as CSV with 8 significant digits (straight to `path`: callers write atomically)."""
    table.to_csv(path, index=False, float_format="%.8g")


def write_table(table: pd.DataFrame, path) -> None:
    """The figure's table as CSV, atomically."""
    with atomic_path(path) as tmp:
        table_to_csv(table, tmp)


def read_measured(figure, path) -> pd.DataFrame:
    """A CSV of measured points of `figure` ("lambda_alpha", "stretching") holding the columns it draws
    (rtgel.measured_points, which the start-up checks too), a speed alias read as omega_rpm; '#' starts a comment."""
    table = pd.read_csv(path, comment="#")
    if problem := measured_points.missing_message(figure, path, list(table.columns)):
        raise ValueError(problem)
    alias = measured_points.speed_column(table.columns) if figure == "stretching" else None
    return table.rename(columns={alias: "omega_rpm"}) if alias else table


def histogram(values, n_bins: int):
    """Centres, densities and upper edge of n_bins equal bins from 0 to just past the largest value
    (each panel its own width)."""
    edges = np.linspace(0.0, 1.02 * float(np.max(values)), n_bins + 1)
    dens, _ = np.histogram(values, bins=edges, density=True)
    return 0.5 * (edges[1:] + edges[:-1]), dens, edges[-1]


def stored_cut(ds: xr.Dataset):
    """The truncation h0/l_c of the initial log-normal a fit stored in its attrs (None: no cut)."""
    c = ds.attrs.get("cut_h0_over_lc", "none")
    return None if c in (None, "none") else float(c)


def fit_initial_density(hairs: xr.Dataset, x):
    """The initial distribution a hair set's G fit used (mu, sigma and cut of that fit, Eq. 4)."""
    # imported here: rtgel.stats pulls in scipy.stats (about 1 s of a figure job's start), which the
    # figures that draw no density do not need
    from .. import stats

    return stats.TruncatedLogNormal(float(hairs.attrs["mu"]), float(hairs.attrs["sigma"]), stored_cut(hairs)).pdf(x)


def dataset_label(ds: xr.Dataset) -> str:
    """A fit set's name for a panel title, marked when the set is synthetic."""
    name = ds.attrs.get("dataset", "")
    synthetic = str(ds.attrs.get("synthetic", "")).lower() == "true" or name.startswith("synthetic_")
    short = name[len("synthetic_"):] if name.startswith("synthetic_") else name
    return f"{short} (synthetic)" if synthetic else short
