"""Hair statistics (paper Fig. 4, Eq. 4): the seed drops, the drop-to-hair transform, the hair density,
the alpha~ fits with their edge-calibrated intervals, and beta.

Modules, one idea each: ``lognormal`` (the truncated log-normal of the drops and its log-likelihood),
``transforms`` (Eq. 3 and the FEM surface), ``hairs`` (the Eq. 4 density), ``intervals`` (profile
intervals at the moving support edge), ``alpha_fits`` (fixed and joint alpha~ fits, G), ``beta``.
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
from .lognormal import DEFAULT_CUT, PAPER_MU, PAPER_SIGMA, LogNormalFit, TruncatedLogNormal, fit_initial
from .transforms import Eq3Transform, SurfaceTransform, fem_stretch_table

__all__ = [
    "AlphaTildeFit",
    "DEFAULT_CUT",
    "Eq3Transform",
    "HairDistribution",
    "JointLikelihood",
    "LogNormalFit",
    "PAPER_MU",
    "PAPER_SIGMA",
    "SurfaceTransform",
    "TruncatedLogNormal",
    "beta_from_curve",
    "edge_bias",
    "edge_information_ratio",
    "fem_stretch_table",
    "fit_alpha_tilde",
    "fit_alpha_tilde_joint",
    "fit_initial",
    "hair_loglike",
    "interpolate_in_h0",
    "lr_threshold",
    "reference_h0",
    "shear_modulus",
    "shear_modulus_interval",
]
