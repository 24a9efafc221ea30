"""A drop fit as the results it leaves: the command's record, the workflow's dataset and summary rows.

The dataset (results/fits/G_drops_<name>.nc, rule fit_G_drops) holds every row of the file as Fig. 3 draws it:
h0/l_c, alpha = rho g_eff h0 / G at the fitted G, lambda = h/h0 with their sds, the standardised residuals and
whether the row was used; G and its interval are attributes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from .. import params
from ..ranges import level_percent
from .drops import Drops
from .fit import DropFit


def row_g_eff(drops: Drops, R_m, omega1_rpm, omega2_rpm=None):
    """g_eff (m/s^2) of every row: from the file's omega2_rpm column, else from omega2_rpm (Eq. 1)."""
    omega2 = drops.omega2_rpm if drops.omega2_rpm is not None else omega2_rpm
    if omega2 is None:
        raise ValueError(f"{drops.path}: the acceleration jump needs an omega2_rpm column or the experiment's omega2_rpm")
    return np.broadcast_to(np.asarray(params.acceleration_jump(R_m, omega1_rpm, omega2), float), drops.h0.shape)


def is_synthetic(path) -> bool:
    """A file whose first line says it is synthetic (data/README.md)."""
    with open(path, encoding="utf-8-sig") as f:
        return f.readline().lstrip("# ").upper().startswith("SYNTHETIC")


#: A drop fit whose chi2 is this improbable on its degrees of freedom (errors as given) is flagged: the drops
#: scatter more than their errors allow, and the interval, which takes those errors as given, is too narrow.
GOODNESS_P = 1e-3


def goodness_warning(fit: DropFit) -> str | None:
    """None where chi2 is plausible on its dof (p >= GOODNESS_P), else the warning in words."""
    from scipy import stats as sps

    if fit.dof < 1 or not np.isfinite(fit.chi2):
        return None
    p = float(sps.chi2.sf(fit.chi2, fit.dof))
    if p >= GOODNESS_P:
        return None
    return (f"chi2 = {fit.chi2:.4g} on {fit.dof} degrees of freedom (p = {p:.2g}): the drops scatter more than their errors "
            "(rel_err or the *_err columns) allow, or the model misses them; the interval takes those errors as given "
            "and is too narrow")


def fit_record(drops: Drops, fit: DropFit, lc_m, rho_kg_per_m3) -> dict:
    """The fit as plain values (the `fit-drops --json` object)."""
    return {"file": drops.path, "model": fit.model, "G_Pa": fit.G_Pa, "G_low_Pa": fit.G_low_Pa, "G_high_Pa": fit.G_high_Pa,
            "level": fit.level, "n_used": fit.n_used, "n_drops_used": fit.n_drops_used,
            "n_rows": int(drops.h0.size), "chi2": fit.chi2, "dof": fit.dof, "lc_mm": lc_m * 1e3, "rho_kg_per_m3": rho_kg_per_m3,
            "excluded": fit.excluded, "outliers": fit.outliers, "shortened_rows": fit.shortened_rows, "residuals": fit.residuals,
            "goodness_warning": goodness_warning(fit)}


def _per_row(drops: Drops, fit: DropFit, lc_m, rho, g_eff):
    """alpha at the fitted G, lambda, their sds, residuals and the used flag, one value per file row."""
    x, y, s0, s = drops.h0, drops.h, drops.h0_err, drops.h_err
    alpha = rho * g_eff * lc_m * x / fit.G_Pa
    lam = y / x
    res = {r["row"]: r for r in fit.residuals}
    rows = range(1, x.size + 1)
    h_res = np.array([res[k]["h_residual"] if k in res else np.nan for k in rows])
    h0_res = np.array([np.nan if k not in res or res[k]["h0_residual"] is None else res[k]["h0_residual"] for k in rows])
    used = np.array([k in res for k in rows], dtype=np.int8)
    return {"alpha": alpha, "alpha_err": alpha * s0 / x, "lambda": lam, "lambda_err": lam * np.hypot(s / y, s0 / x),
            "h_residual": h_res, "h0_residual": h0_res, "used": used}


def drop_fit_dataset(name, drops: Drops, fit: DropFit, lc_m, rho_kg_per_m3, g_eff) -> xr.Dataset:
    """The fit_G_drops dataset: per row (h0, h, sds, omega2, alpha, lambda, residuals, used) and G as attributes."""
    v = _per_row(drops, fit, lc_m, rho_kg_per_m3, g_eff)
    one = {"units": "1"}
    data = {
        "drop": ("row", drops.drop.astype(str), {"units": "1", "long_name": "drop id"}),
        "h0_over_lc": ("row", drops.h0, {**one, "long_name": "initial drop height h0/l_c (measured)"}),
        "h_over_lc": ("row", drops.h, {**one, "long_name": "steady stretched height h/l_c (measured)"}),
        "h0_err_over_lc": ("row", drops.h0_err, {**one, "long_name": "sd of h0/l_c"}),
        "h_err_over_lc": ("row", drops.h_err, {**one, "long_name": "sd of h/l_c"}),
        "g_eff": ("row", np.asarray(g_eff, float), {"units": "m s-2", "long_name": "acceleration jump g_eff of the step"}),
        "alpha": ("row", v["alpha"], {**one, "long_name": "alpha = rho g_eff h0 / G at the fitted G (Eq. 1)"}),
        "alpha_err": ("row", v["alpha_err"], {**one, "long_name": "sd of alpha from h0's (G held at its estimate)"}),
        "lambda": ("row", v["lambda"], {**one, "long_name": "stretch lambda = h/h0 (measured)"}),
        "lambda_err": ("row", v["lambda_err"], {**one, "long_name": "sd of lambda from h0's and h's"}),
        "h_residual": ("row", v["h_residual"], {**one, "long_name": "standardised residual of h (NaN: row left out)"}),
        "h0_residual": ("row", v["h0_residual"], {**one, "long_name": "standardised residual of h0 (NaN: not counted)"}),
        "used": ("row", v["used"], {**one, "long_name": "1: row used in the fit, 0: left out (attribute excluded says why)"}),
    }
    if drops.omega2_rpm is not None:
        data["omega2_rpm"] = ("row", drops.omega2_rpm, {"units": "rpm", "long_name": "speed of the stretching step"})
    attrs = {"title": f"Elastic modulus G from the stretched drops of {name} (paper Figs. 2B-C, 3)",
             "source": "maximum likelihood of the measured heights against the FEM lambda(alpha) surface (rtgel.calibration)",
             "dataset": name, "model": fit.model, "G_Pa": fit.G_Pa, "G_low_Pa": fit.G_low_Pa, "G_high_Pa": fit.G_high_Pa,
             "level": fit.level, "n_used": fit.n_used,
             "n_drops_used": fit.n_drops_used, "chi2": fit.chi2, "dof": fit.dof, "lc_m": lc_m, "rho_kg_per_m3": rho_kg_per_m3,
             "excluded": "; ".join(f"row {e['row']} ({e['drop']}): {e['reason']}" for e in fit.excluded) or "none",
             "outliers": ", ".join(f"row {o['row']} ({o['drop']})" for o in fit.outliers) or "none",
             "shortened_rows": str(fit.shortened_rows), "goodness_of_fit": goodness_warning(fit) or f"chi2 plausible on its dof (p >= {GOODNESS_P:g})",
             "source_file": Path(drops.path).name,
             "synthetic": str(is_synthetic(drops.path)).lower()}
    coords = {"row": ("row", np.arange(1, drops.h0.size + 1), {"units": "1", "long_name": "data row of the file (from 1)"})}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def summary_rows(name, fit: DropFit) -> list[dict]:
    """The fit's rows of results/fits/summary.csv (dataset, fit, quantity, value, low, high, unit, note)."""
    note = f"individual drops, {fit.model} surface; profile likelihood {level_percent(fit.level)}, errors in h0 and h"
    return [
        {"dataset": name, "fit": f"drops_{fit.model}", "quantity": "G_Pa", "value": fit.G_Pa, "low": fit.G_low_Pa,
         "high": fit.G_high_Pa, "unit": "Pa", "note": note},
        {"dataset": name, "fit": f"drops_{fit.model}", "quantity": "n_used", "value": fit.n_used, "low": None, "high": None,
         "unit": "1", "note": f"rows used ({fit.n_drops_used} drops, {len(fit.excluded)} rows left out)"},
        {"dataset": name, "fit": f"drops_{fit.model}", "quantity": "chi2_per_dof", "value": fit.chi2 / max(fit.dof, 1),
         "low": None, "high": None, "unit": "1", "note": goodness_warning(fit) or f"chi2 = {fit.chi2:.4g} on {fit.dof} degrees of freedom"},
    ]
