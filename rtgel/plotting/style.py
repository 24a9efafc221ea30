"""The one style shared by every figure: sizes for a journal column, fonts, colour maps, saving."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from ..datasets import atomic_path  # noqa: E402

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


def save(fig, pdf_path, png_path, dpi: int) -> None:
    """Write the figure as PDF and PNG, each atomically, without timestamps, then close it."""
    with atomic_path(pdf_path) as tmp:
        fig.savefig(tmp, format="pdf", metadata={"CreationDate": None, "ModDate": None})
    with atomic_path(png_path) as tmp:
        fig.savefig(tmp, format="png", dpi=dpi, metadata={"Software": None})
    plt.close(fig)


def panel_label(ax, letter: str) -> None:
    """The panel's letter (A, B, ...) in bold at its top-left corner, outside the axes."""
    ax.text(-0.02, 1.02, letter, transform=ax.transAxes, ha="right", va="bottom", fontweight="bold", fontsize=9)

