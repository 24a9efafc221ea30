"""The one style shared by every figure: sizes for a journal column, fonts, colour maps, saving."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from ..datasets import atomic_paths  # noqa: E402
from .common import table_to_csv  # noqa: E402

#: Matplotlib settings readable at the width of one journal column.
RC = {
    "font.size": 8,
    "axes.labelsize": 8,
    "axes.titlesize": 8,
    "legend.fontsize": 7,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "lines.linewidth": 1.2,
    "axes.linewidth": 0.6,
    "figure.constrained_layout.use": True,
    "savefig.bbox": "standard",
    "pdf.fonttype": 42,
    # Reproducible output: no creation date in the files.
    "svg.hashsalt": "rtgel",
}


def apply(plotting: dict | None = None) -> None:
    """Set the shared style; `plotting` is the config's plotting section."""
    plt.rcParams.update(RC)
    if plotting:
        plt.rcParams["image.cmap"] = plotting.get("colormap", "viridis")
        plt.rcParams["savefig.dpi"] = plotting.get("dpi", 200)


def figure(plotting: dict, aspect: float = 0.75, width_columns: float = 1.0, **kwargs):
    """A new figure `width_columns` journal columns wide with height = aspect * width."""
    apply(plotting)
    width = plotting["column_width_in"] * width_columns
    return plt.subplots(figsize=(width, aspect * width), **kwargs)


def save(fig, pdf_path, png_path, dpi: int, table=None, table_path=None) -> None:
    """Write the figure as PDF and PNG without timestamps, and its `table` (the figure's data) as CSV
    at `table_path`, then close it. All files are written under temporary names and renamed together
    at the end, so an interrupted job leaves no PDF without its PNG and table."""
    paths = [pdf_path, png_path] + ([table_path] if table is not None else [])
    with atomic_paths(*paths) as temporaries:
        fig.savefig(temporaries[0], format="pdf", metadata={"CreationDate": None, "ModDate": None})
        fig.savefig(temporaries[1], format="png", dpi=dpi, metadata={"Software": None})
        if table is not None:
            table_to_csv(table, temporaries[2])
    plt.close(fig)


def h0_colours(plotting: dict, h0_max: float):
    """(colormap, norm) of the figures coloured by the drop height h0/l_c, from 0 to h0_max."""
    from matplotlib import colors

    return plt.get_cmap(plotting["colormap"]), colors.Normalize(vmin=0.0, vmax=float(h0_max))


def h0_colorbar(fig, ax, cmap, norm, **kwargs) -> None:
    """The colour bar of h0/l_c beside `ax`."""
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, label=r"$h_0/\ell_c$", **kwargs)


def panel_label(ax, letter: str) -> None:
    """The panel's letter (A, B, ...) in bold at its top-left corner, outside the axes."""
    ax.text(-0.02, 1.02, letter, transform=ax.transAxes, ha="right", va="bottom", fontweight="bold", fontsize=9)

