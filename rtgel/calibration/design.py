"""Process design from G: the hair pattern a process gives (Eq. 4), and the Omega2 that gives a target.

Forward (``predict``): l_c and g_eff of the process (Eq. 1), the pattern wavelength 2 pi sqrt(2) l_c, alpha~
and the hair heights of the truncated log-normal drops (Fig. 4) through Eq. 3 and through the FEM surface
(Fig. 3), which is refused with the reason where alpha~ takes the largest drop beyond the FEM's stable reach.
Inverse (``omega2_for_target``): the Omega2 of a target alpha~ or median hair height.
"""

from __future__ import annotations

import numpy as np
from scipy import optimize

from .. import instability, model, params, stats
from ..ranges import ACCELERATION, ALPHA_TILDE, SPEED
from .surface import Eq3Surface


def hair_summary(alpha_tilde, surface, lc_m, mu=stats.PAPER_MU, sigma=stats.PAPER_SIGMA, cut=stats.DEFAULT_CUT):
    """Hair heights (mm) of Eq. 4 through a surface: mode, median, 5% and 95% quantiles, the largest (drop at the cut).

    None where alpha~ takes the largest drop beyond the surface's reach.
    """
    if alpha_tilde > surface.max_alpha_tilde(cut):
        return None
    dist = stats.HairDistribution(alpha_tilde, mu=mu, sigma=sigma, cut=cut, transform=surface)
    q = dist.ppf(np.array([0.05, 0.5, 0.95]))
    # the mode of P(y) = p(x) / f'(x), searched in x (f is increasing): log p(x) - log f'(x)
    xs = np.linspace(max(surface.h0_range[0], 0.05), cut, 400)
    dx = 1e-5
    fp = (surface.forward(xs + dx, alpha_tilde) - surface.forward(xs - dx, alpha_tilde)) / (2 * dx)
    x_mode = xs[int(np.argmax(dist.initial.logpdf(xs) - np.log(fp)))]
    mm = lc_m * 1e3
    out = {"mode_h_mm": float(surface.forward(np.array([x_mode]), alpha_tilde)[0] * mm), "median_h_mm": float(q[1] * mm),
           "q05_h_mm": float(q[0] * mm), "q95_h_mm": float(q[2] * mm), "max_h_mm": float(dist.support()[1] * mm)}
    return out if all(np.isfinite(v) and v > 0 for v in out.values()) else None


#: Fraction of the drops below the FEM family's smallest drop that a design may leave to its smallest (clamped).
UNCOVERED_FRACTION = 0.005


def coverage_problem(surface, cut, mu=stats.PAPER_MU, sigma=stats.PAPER_SIGMA):
    """Why the surface cannot give the heights of the drops LN(mu, sigma) up to the cut (None if it can): an FEM
    family whose largest drop lies below the cut, or whose smallest lies above the drops' 0.5% quantile, would
    stand in for the drops beyond it with its end member (the surface clamps heights to its range)."""
    if surface.name != "fem":  # Eq. 3 has a beta for every drop (the shapes' end one beyond them)
        return None
    low, top = surface.h0_range
    if top < cut * (1 - 1e-3):
        return (f"the FEM family's largest drop is h0/l_c = {top:.4g}, below the cut {cut:.5g}: it has no stretch for the "
                "larger drops of the pattern")
    q = float(stats.TruncatedLogNormal(mu, sigma, cut).ppf(UNCOVERED_FRACTION))
    if low > q:
        return (f"the FEM family's smallest drop is h0/l_c = {low:.4g}, above {q:.3g}, the {100 * UNCOVERED_FRACTION:g}% "
                "quantile of the drops: it has no stretch for the smaller drops of the pattern")
    return None


def predict(G_Pa, experiment: params.Experiment, fem=None, beta=model.PAPER_BETA, mu=stats.PAPER_MU,
            sigma=stats.PAPER_SIGMA, cut=stats.DEFAULT_CUT) -> dict:
    """Forward design: l_c, the pattern wavelength, g_eff, alpha~ and the hair heights (Eq. 3; the FEM surface
    where it reaches). The top-level heights are the FEM's where it reaches, else Eq. 3's (heights_model)."""
    lc, a_t = experiment.lc_m, experiment.alpha_tilde(G_Pa)
    eq3 = Eq3Surface.constant(beta, cut)
    out = {"G_Pa": float(G_Pa), "omega1_rpm": experiment.omega1_rpm, "omega2_rpm": experiment.omega2_rpm, "R_m": experiment.R_m,
           "lc_mm": lc * 1e3, "wavelength_mm": float(instability.fastest_wavelength(lc)) * 1e3,
           "g_eff_m_per_s2": experiment.g_eff_m_per_s2, "alpha_tilde": a_t, "beta": beta, "mu": mu, "sigma": sigma,
           "cut_h0_over_lc": cut, "eq3": hair_summary(a_t, eq3, lc, mu, sigma, cut)}
    if out["eq3"] is None or not all(np.isfinite(v) for v in (lc, a_t, out["g_eff_m_per_s2"], out["wavelength_mm"])):
        raise ValueError(f"no finite hair heights at alpha~ = {a_t:.4g} (G {G_Pa:g} Pa, g_eff {experiment.g_eff_m_per_s2:g} m/s^2, "
                         f"l_c {lc:g} m): the process or the drops' log-normal is out of any real range")
    if ALPHA_TILDE.problem(a_t) is not None:
        raise ValueError(f"alpha~ = rho g_eff l_c / G = {a_t:.4g} (G {G_Pa:g} Pa, g_eff {experiment.g_eff_m_per_s2:.4g} m/s^2, l_c "
                         f"{lc * 1e3:.4g} mm) is outside {ALPHA_TILDE.interval()}, the alpha~ of a design: no stretch model holds "
                         "there (the paper's hairs tear off near alpha = 20)")
    out.update(out["eq3"], heights_model="eq3")
    if fem is not None:
        out["fem_max_alpha_tilde"] = fem.max_alpha_tilde(cut)
        problem = coverage_problem(fem, cut, mu, sigma) or (fem.beyond_reach(a_t, cut) if a_t > fem.max_alpha_tilde(cut) else None)
        out["fem"] = None if problem else hair_summary(a_t, fem, lc, mu, sigma, cut)
        if out["fem"] is None:
            problem = problem or f"the FEM surface gives no finite hair heights at alpha~ = {a_t:.4g}"
            out["fem_note"] = problem + "; Eq. 3 only"
        else:
            out.update(out["fem"], heights_model="fem")
    return out


def _alpha_tilde_for_median(surface, lc_m, median_h_mm, reach, mu, sigma, cut):
    """The alpha~ whose median hair (the median drop's, f increasing) is median_h_mm; ValueError beyond the reach."""
    x_med = float(stats.TruncatedLogNormal(mu, sigma, cut).ppf(0.5))
    y = median_h_mm * 1e-3 / lc_m
    if y <= x_med:
        raise ValueError(f"a median hair of {median_h_mm:g} mm is not above the median drop ({x_med * lc_m * 1e3:.4g} mm): no speed-up gives it")
    top = min(reach, ALPHA_TILDE.high)
    y_top = float(surface.forward(np.array([x_med]), top)[0])
    if not y <= y_top:
        why = "the FEM's continuation stops beyond it" if reach < ALPHA_TILDE.high else "the largest alpha~ of a design"
        raise ValueError(f"a median hair of {median_h_mm:g} mm needs more than the {surface.name} model's reach alpha~ <= {top:.4g} "
                         f"(median {y_top * lc_m * 1e3:.4g} mm there): {why}")
    return optimize.brentq(lambda at: float(surface.forward(np.array([x_med]), at)[0]) - y, 0.0, top, xtol=1e-12)


def omega2_for_target(G_Pa, experiment: params.Experiment, surface, alpha_tilde=None, median_h_mm=None,
                      mu=stats.PAPER_MU, sigma=stats.PAPER_SIGMA, cut=stats.DEFAULT_CUT):
    """Inverse design: (Omega2 in rpm, alpha~) giving a target alpha~ or median hair height (mm) at G; a
    ValueError with the reason where the target is beyond the surface's reach."""
    reach = surface.max_alpha_tilde(cut)
    if problem := coverage_problem(surface, cut, mu, sigma):
        raise ValueError(problem)
    if median_h_mm is not None:
        alpha_tilde = _alpha_tilde_for_median(surface, experiment.lc_m, median_h_mm, reach, mu, sigma, cut)
    if alpha_tilde is None or not alpha_tilde > 0:
        raise ValueError(f"the target alpha~ must be positive, got {alpha_tilde}")
    if alpha_tilde > reach:
        raise ValueError(surface.beyond_reach(alpha_tilde, cut))
    e = experiment
    with np.errstate(over="ignore"):  # an overflow is refused below, as any speed out of range
        omega2 = float(params.omega2_for_alpha_tilde(e.gamma_N_per_m, e.rho_kg_per_m3, e.R_m, e.omega1_rpm, G_Pa, alpha_tilde))
        g_eff = float(params.acceleration_jump(e.R_m, e.omega1_rpm, omega2))
    if SPEED.problem(omega2) is not None or ACCELERATION.problem(g_eff) is not None:
        raise ValueError(f"alpha~ = {alpha_tilde:.4g} at G {G_Pa:g} Pa needs Omega2 = {omega2:.4g} rpm (g_eff {g_eff:.4g} m/s^2), outside "
                         f"the speeds {SPEED.interval()} rpm and accelerations {ACCELERATION.interval()} m/s^2 that --omega2 and --g-eff "
                         "accept: no spin coater reaches it")
    return omega2, float(alpha_tilde)
