"""The measured points a figure draws beside the model (config.yaml figures.lambda_alpha.measured and
figures.stretching.measured): the columns each file needs, in one definition for the start-up check,
which reads the file's header (rtgel.config), and for the figure's reader (rtgel.plotting), so that a
file the start-up accepts is one the figure job can draw.
"""

from __future__ import annotations

#: Fig. 3: measured drops, h0/l_c, alpha and lambda (optional alpha_err, lambda_err, experiment).
LAMBDA_ALPHA_COLUMNS = ("h0_over_lc", "alpha", "lambda")
#: Fig. 2C: steady heights, one row per drop and speed step (optional h0_mm or h0_over_lc).
STRETCHING_COLUMNS = ("drop", "omega_rpm", "h_mm")
#: ... with h_over_lc in place of h_mm (converted with the run's l_c) ...
STRETCHING_COLUMNS_LC = ("drop", "omega_rpm", "h_over_lc")
#: ... and these speed columns in place of omega_rpm (a multi-step drop file, rtgel.calibration.drops).
SPEED_ALIASES = ("omega2_rpm",)


def speed_column(columns) -> str | None:
    """The column a stretching file's speeds are read from under the name omega_rpm (None: omega_rpm itself)."""
    if "omega_rpm" in columns:
        return None
    return next((alias for alias in SPEED_ALIASES if alias in columns), None)


def needed_columns(figure: str, columns) -> tuple[str, ...]:
    """The columns figure `figure` ("lambda_alpha" or "stretching") needs of a file whose header is `columns`,
    its speed alias read as omega_rpm."""
    if figure == "lambda_alpha":
        return LAMBDA_ALPHA_COLUMNS
    return STRETCHING_COLUMNS_LC if "h_mm" not in columns and "h_over_lc" in columns else STRETCHING_COLUMNS


def missing_columns(figure: str, columns) -> list[str]:
    """The needed columns (needed_columns) a file with header `columns` lacks."""
    alias = speed_column(columns) if figure == "stretching" else None
    present = set(columns) | ({"omega_rpm"} if alias else set())
    return [c for c in needed_columns(figure, columns) if c not in present]


def missing_message(figure: str, path, columns) -> str | None:
    """Why the file `path` with header `columns` cannot be drawn by the figure (its missing columns), or None."""
    missing = missing_columns(figure, columns)
    if not missing:
        return None
    needs = list(needed_columns(figure, columns))
    other = ", or omega2_rpm and h_over_lc" if figure == "stretching" else ""
    return f"{path}: missing columns {missing} (needs {needs}{other})"
