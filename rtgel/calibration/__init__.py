"""G from individual stretched drops, and process design from G (paper Figs. 2B-C, 3; beyond the paper's Eq. 3).

Modules, one idea each: ``surface`` (the FEM stretch surface lambda(h0/l_c, alpha) interpolated across the
family, with the FEM's stable reach; Eq. 3 with each drop's beta), ``drops`` (files of drops measured before
and after each speed step), ``fit`` (G by maximum likelihood with errors in h0 and h, profile-likelihood
interval), ``results`` (the fit as a record, a dataset and summary rows), ``design`` (the hair pattern of a process, and the Omega2 of a target). The command line is
rtgel.cli.calibration (`fit-drops`, `predict`); the workflow's rule fit_G_drops calls ``fit_drops``.
"""

from .design import hair_summary, omega2_for_target, predict
from .drops import DEFAULT_REL_ERR, HEIGHT_PAIRS, Drops, read_drops
from .fit import ADMIT_SIGMA, OUTLIER_SIGMA, DropFit, fit_drops
from .results import drop_fit_dataset, fit_record, is_synthetic, row_g_eff, summary_rows
from .surface import Eq3Surface, FemSurface

__all__ = [
    "ADMIT_SIGMA",
    "DEFAULT_REL_ERR",
    "DropFit",
    "Drops",
    "Eq3Surface",
    "FemSurface",
    "HEIGHT_PAIRS",
    "OUTLIER_SIGMA",
    "drop_fit_dataset",
    "fit_drops",
    "fit_record",
    "hair_summary",
    "is_synthetic",
    "omega2_for_target",
    "predict",
    "read_drops",
    "row_g_eff",
    "summary_rows",
]
