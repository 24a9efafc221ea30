"""Hair statistics (paper Fig. 4, Eq. 4): the seed drops, the drop-to-hair transform, the hair density,
the alpha~ fits with their edge-calibrated intervals, the robust fits of the observed heights, and beta.

Modules, one idea each: ``lognormal`` (the truncated log-normal of the drops and its log-likelihood),
``transforms`` (Eq. 3 and the FEM surface), ``hairs`` (the Eq. 4 density), ``intervals`` (profile
intervals at the moving support edge), ``alpha_fits`` (fixed and joint alpha~ fits, G), ``observed`` (the likelihood of observed heights: Eq. 4
with measurement error and contamination), ``maximise`` (projected Newton on a box), ``robust_fits``
(the regular alpha~ fits on it, fixed and joint, influence of the largest hairs), ``beta``.
The names below are the package's public interface. Lengths are in l_c throughout.
"""

from .alpha_fits import (
    AlphaTildeFit,
    JointLikelihood,
    fit_alpha_tilde,
    fit_alpha_tilde_joint,
    shear_modulus,
    shear_modulus_interval,
)
from .beta import beta_from_curve, interpolate_in_h0, reference_h0
from .hairs import HairDistribution, hair_loglike
from .intervals import edge_bias, edge_information_ratio, lr_threshold
from .observed import ERROR_CAP, ObservedHairLikelihood, default_contamination_range
from .robust_fits import (
    CONTAMINATION_CAP,
    DEFAULT_CONTAMINATION,
    DEFAULT_ERROR_FLOOR,
    Influence,
    RobustFit,
    contamination_posterior,
    fit_alpha_tilde_robust,
    fit_alpha_tilde_robust_joint,
    influence,
    profile_loglike,
    wilks_threshold,
)
from .lognormal import DEFAULT_CUT, PAPER_MU, PAPER_SIGMA, LogNormalFit, TruncatedLogNormal, check_drops, fit_initial, require_spread
from .transforms import Eq3Transform, SurfaceTransform, fem_stretch_table

__all__ = [
    "AlphaTildeFit",
    "CONTAMINATION_CAP",
    "DEFAULT_CONTAMINATION",
    "DEFAULT_CUT",
    "DEFAULT_ERROR_FLOOR",
    "ERROR_CAP",
    "Eq3Transform",
    "HairDistribution",
    "Influence",
    "JointLikelihood",
    "LogNormalFit",
    "ObservedHairLikelihood",
    "PAPER_MU",
    "PAPER_SIGMA",
    "RobustFit",
    "SurfaceTransform",
    "TruncatedLogNormal",
    "beta_from_curve",
    "check_drops",
    "contamination_posterior",
    "default_contamination_range",
    "edge_bias",
    "edge_information_ratio",
    "fem_stretch_table",
    "fit_alpha_tilde",
    "fit_alpha_tilde_joint",
    "fit_alpha_tilde_robust",
    "fit_alpha_tilde_robust_joint",
    "fit_initial",
    "hair_loglike",
    "influence",
    "interpolate_in_h0",
    "lr_threshold",
    "profile_loglike",
    "reference_h0",
    "require_spread",
    "shear_modulus",
    "shear_modulus_interval",
    "wilks_threshold",
]
