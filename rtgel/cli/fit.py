"""`python -m rtgel fit-hairs FILE.csv`: alpha~ and G of one hair pattern by maximum likelihood (Eq. 4).

No workflow needed. The process parameters give l_c and g_eff (or pass them directly); beta and the
initial mu, sigma default to the paper's values (beta = 0.29, Fig. 4A: mu = 0.034, sigma = 0.36); the
cut at the stability limit h0 = 2.1528 l_c is on by default.

With `--drops DROPS.csv` (the initial pattern's drop heights, column h0_over_lc or h0_mm) mu and sigma
are fitted jointly with alpha~ to the drops and the hairs, and the alpha~ interval is the profile-likelihood
one (mu, sigma re-maximised at each alpha~), so it carries their uncertainty. Without it, mu and sigma are
held fixed at --mu, --sigma (the paper's values by default) and taken as exact.

--model robust (the default) fits the likelihood of the observed heights: Eq. 4 with a relative measurement
error sigma_m (--measurement-error; estimated when not given) and a contamination of weight w
(--contamination), so that one long or torn hair cannot set the estimate (docs/physics.md, "Observed
heights"); --model exact fits Eq. 4 as the paper has it.
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np

from .. import model, params, stats
from ..estimates import outlier_text, outliers, require_estimate
from ..fits import HULL_NOTE, MODELS, PatternFit, fit_pattern, one_sided_note
from ..measurements import MIN_FIT_HEIGHTS, read_heights
from ..ranges import level_percent
from .options import (acceleration, beta_exponent, capillary_length_mm, cut, density, level, log_median, log_sd, named_by, number, radius, speed,
                      surface_tension)

# Paper defaults: VPS-8 on the R = 63.6 mm cylinder at Omega1 = 400 rpm (Materials and Methods, Fig. 4).
DEFAULTS = {"rho": 1070.0, "gamma": 0.021, "R": 0.0636, "omega1": 400.0}
#: --gamma enters l_c only, so it has no default in argparse: given beside --lc-mm it would be dropped unseen
GAMMA_HELP = f"surface tension (N/m; default {DEFAULTS['gamma']:g}, the paper's VPS-8)"


def register(subparsers):
    p = subparsers.add_parser(
        "fit-hairs",
        help="fit alpha~ and G to one pattern of hair heights",
        description=__doc__,
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    p.add_argument("file", help="CSV with one column h_over_lc or h_mm (or --column/--unit)")
    p.add_argument("--column", default=None, help="height column (default: h_over_lc or h_mm)")
    p.add_argument("--unit", default=None, help="unit of --column: lc, m, mm, um")
    g = p.add_argument_group("process (SI, rpm)")
    g.add_argument("--rho", type=density, default=DEFAULTS["rho"], help="melt density (kg/m^3)")
    g.add_argument("--gamma", type=surface_tension, default=None, help=GAMMA_HELP)
    g.add_argument("--R", type=radius, default=DEFAULTS["R"], help="cylinder radius (m)")
    g.add_argument("--omega1", type=speed, default=DEFAULTS["omega1"], help="speed of the instability step (rpm)")
    g.add_argument("--omega2", type=speed, default=None, help="speed of the stretching step (rpm); needed for G")
    g.add_argument("--lc-mm", type=capillary_length_mm, default=None, help="capillary length l_c (mm), instead of rho, gamma, R, omega1")
    g.add_argument("--g-eff", type=acceleration, default=None, help="acceleration jump g_eff (m/s^2), instead of R, omega1, omega2")
    m = p.add_argument_group("model")
    m.add_argument("--beta", type=beta_exponent, default=model.PAPER_BETA, help="beta of Eq. 2")
    m.add_argument("--drops", default=None, metavar="DROPS.csv",
                   help="initial-pattern drop heights (h0_over_lc or h0_mm): fit mu, sigma jointly with alpha~")
    m.add_argument("--drops-column", default=None, help="height column of --drops (default: h0_over_lc, h0_mm, ...)")
    m.add_argument("--drops-unit", default=None, help="unit of --drops-column: lc, m, mm, um")
    m.add_argument("--mu", type=log_median, default=None, help=f"mu of the initial log-normal, held fixed (default {stats.PAPER_MU}; not with --drops)")
    m.add_argument("--sigma", type=log_sd, default=None, help=f"sigma of the initial log-normal, held fixed (default {stats.PAPER_SIGMA}; not with --drops)")
    m.add_argument("--cut", type=cut, default=stats.DEFAULT_CUT, help="stability limit h0/l_c cutting the log-normal")
    m.add_argument("--no-cut", action="store_true", help="no cut (the paper's plain Eq. 4)")
    m.add_argument("--level", type=level, default=0.95, help="confidence level of the intervals")
    m.add_argument("--model", choices=MODELS, default="robust",
                   help="robust: Eq. 4 with measurement error and contamination (regular); exact: Eq. 4 as in the paper")
    m.add_argument("--measurement-error", type=number(1e-4, stats.ERROR_CAP, low_open=False), default=None,
                   help="relative measurement error sigma_m held fixed (robust model; default: estimated)")
    m.add_argument("--contamination", type=number(0, stats.CONTAMINATION_CAP, low_open=False, high_open=True), default=stats.DEFAULT_CONTAMINATION,
                   help="contamination weight w held fixed (robust model)")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(func=run)


def capillary_length_m(args) -> float:
    """l_c (m) from --lc-mm, or from --gamma (the paper's by default), --rho, --R and --omega1; --gamma beside
    --lc-mm is refused, since it would change nothing (--rho stays: G = rho g_eff l_c / alpha~ takes it)."""
    if args.lc_mm is not None:
        if args.gamma is not None:
            raise ValueError("pass --lc-mm or --gamma, not both: --gamma only sets the capillary length that --lc-mm gives")
        return args.lc_mm * 1e-3
    gamma = DEFAULTS["gamma"] if args.gamma is None else args.gamma
    return float(params.capillary_length(gamma, args.rho, args.R, args.omega1))


def _process(args):
    """(l_c in m or None, g_eff in m/s^2 or None); the options are finite and positive (rtgel.cli.options)."""
    lc = capillary_length_m(args)
    if args.g_eff is not None and args.omega2 is not None:
        raise ValueError("pass --g-eff or --omega2, not both: each sets the acceleration jump")
    if args.omega2 is not None and not args.omega2 > args.omega1:
        raise ValueError(f"--omega2 ({args.omega2:g} rpm) must exceed --omega1 ({args.omega1:g} rpm): the hairs form on a speed-up")
    if args.g_eff is not None:
        g = args.g_eff
    elif args.omega2 is not None:
        with np.errstate(over="ignore"):  # an overflow is refused by name below
            g = float(params.acceleration_jump(args.R, args.omega1, args.omega2))
    else:
        g = None
    return check_process(args, lc, g)


def check_process(args, lc, g):
    """(lc, g) when both are finite and positive, else a ValueError naming the options they come from:
    finite options can still overflow (--omega2 1e308 squared) or underflow (--lc-mm 1e-308 in metres)."""
    if not (math.isfinite(lc) and lc > 0):
        source = "--lc-mm" if args.lc_mm is not None else "--gamma, --rho, --R, --omega1"
        raise ValueError(f"the capillary length from {source} is {lc:g} m, not a positive finite length")
    if g is not None and not (math.isfinite(g) and g > 0):
        source = "--g-eff" if args.g_eff is not None else "--R, --omega1, --omega2"
        raise ValueError(f"the acceleration jump from {source} is {g:g} m/s^2, not a positive finite acceleration")
    return lc, g


def _fittable_drops(path, drops, cut):
    """The drops of --drops if a log-normal can be fitted to them (none above the cut, spread in height),
    else a ValueError naming the option and the file: both models fit mu, sigma to them."""
    try:
        stats.require_spread(np.log(stats.check_drops(drops, cut)))
    except ValueError as exc:
        raise ValueError(f"--drops {path}: {exc}") from None
    return drops


def fit_hairs(args) -> PatternFit:
    """The pattern of args.file fitted as the options say (joint with --drops, else mu, sigma fixed); a
    ValueError naming the file when the fit gives no usable alpha~ (rtgel.estimates)."""
    lc, g = _process(args)
    y = read_heights(args.file, column=args.column, unit=args.unit, lc_m=lc, min_count=MIN_FIT_HEIGHTS)
    cut = None if args.no_cut else args.cut
    model = dict(model=args.model, measurement_error=args.measurement_error, contamination=args.contamination)
    if args.drops is not None:
        if args.mu is not None or args.sigma is not None:
            raise ValueError("pass either --drops (mu, sigma fitted jointly) or --mu/--sigma (held fixed), not both")
        with named_by("--drops"):  # named by its option: the positional file is the hairs
            drops = read_heights(args.drops, column=args.drops_column, unit=args.drops_unit, lc_m=lc, min_count=MIN_FIT_HEIGHTS)
        drops = _fittable_drops(args.drops, drops, cut)
        pf = fit_pattern(y, args.beta, lc, g, args.rho, drops=drops, cut=cut, level=args.level, **model)
    else:
        mu = stats.PAPER_MU if args.mu is None else args.mu
        sigma = stats.PAPER_SIGMA if args.sigma is None else args.sigma
        pf = fit_pattern(y, args.beta, lc, g, args.rho, mu=mu, sigma=sigma, cut=cut, level=args.level, **model)
    require_estimate(pf, args.file)
    return pf


def _summary(args, pf: PatternFit) -> dict:
    """The numbers of the Eq. 3 fit, by name (the --json output). The robust model has no support edge and
    no KS test: those entries are NaN (null) for it."""
    fit = pf.fits["eq3"]
    exact_only = lambda name: getattr(fit, name, float("nan"))  # noqa: E731
    out = {
        "file": args.file,
        "n": fit.n,
        "method": fit.method,
        "drops_file": args.drops,
        "n_drops": fit.n_drops,
        "beta": pf.beta,
        "mu": fit.mu,
        "sigma": fit.sigma,
        "mu_se": fit.mu_se,
        "sigma_se": fit.sigma_se,
        "cut_h0_over_lc": pf.cut,
        "level": pf.level,
        "lc_mm": pf.lc_m * 1e3,
        "g_eff_m_per_s2": pf.g_eff_m_per_s2,
        "alpha_tilde": fit.alpha_tilde,
        "alpha_tilde_low": fit.ci_low,
        "alpha_tilde_high": fit.ci_high,
        "alpha_tilde_bias_corrected": fit.alpha_tilde_bc,
        "beta_alpha_tilde": pf.beta * fit.alpha_tilde,
        "ci_low_at_support_edge": fit.ci_low_at_edge,
        "estimate_at_support_edge": fit.mle_at_edge,
        "interval_one_sided": fit.interval_one_sided,
        "interval_disconnected": bool(getattr(fit, "ci_disconnected", False)),
        "alpha_tilde_min": exact_only("alpha_tilde_min"),
        "loglik": fit.loglik,
        "ks_statistic": exact_only("ks_statistic"),
        "ks_pvalue": exact_only("ks_pvalue"),
        "model": pf.model,
        "measurement_error": getattr(fit, "measurement_error", None),
        "contamination": getattr(fit, "contamination", None),
        "measurement_error_fixed": getattr(fit, "measurement_error_fixed", None),
    }
    out["outliers"] = outliers(pf)
    G = pf.shear_modulus("eq3")
    if G is not None:
        out.update(G_Pa=G[0], G_low_Pa=G[1], G_high_Pa=G[2], G_bias_corrected_Pa=pf.shear_modulus_bias_corrected("eq3"))
    return out


def _table(r, fit) -> str:
    """The --json numbers as a text table, with the one-sided wording of the fit."""
    pct = level_percent(r['level'])
    one_sided = r["interval_one_sided"]
    a_note = " (low end: support edge)" if r["ci_low_at_support_edge"] else ""
    if one_sided:
        a_note = " " + one_sided_note(fit, "alpha_tilde_interval")
    if r["interval_disconnected"]:
        a_note += " (hull: the Wilks set is more than one interval)"
    rows = [
        ("quantity", "estimate", f"{pct} interval"),
        ("alpha~", f"{r['alpha_tilde']:.4g}", f"[{r['alpha_tilde_low']:.4g}, {r['alpha_tilde_high']:.4g}]" + a_note),
    ]
    if "G_Pa" in r:
        if one_sided:
            rows.append(("G (Pa)", f"{r['G_Pa']:.4g}", f"[{r['G_low_Pa']:.4g}, {r['G_high_Pa']:.4g}] " + one_sided_note(fit, "G_interval")))
        else:
            rows.append(("G (Pa)", f"{r['G_Pa']:.4g}", f"[{r['G_low_Pa']:.4g}, {r['G_high_Pa']:.4g}]"))
    if r["model"] == "exact":  # the robust estimate has no support-edge bias to remove
        rows += [("alpha~ bias-corrected", f"{r['alpha_tilde_bias_corrected']:.4g}", "")]
        if "G_Pa" in r:
            rows.append(("G bias-corrected (Pa)", f"{r['G_bias_corrected_Pa']:.4g}", ""))
    rows.append(("beta alpha~", f"{r['beta_alpha_tilde']:.4g}", ""))
    if r["method"] == "joint":
        rows.append(("mu (joint)", f"{r['mu']:.4g}", f"+- {r['mu_se']:.2g} (se)"))
        rows.append(("sigma (joint)", f"{r['sigma']:.4g}", f"+- {r['sigma_se']:.2g} (se)"))
    w = [max(len(row[i]) for row in rows) for i in range(3)]
    ms = (f"mu, sigma fitted jointly with {r['n_drops']} drops of {r['drops_file']}" if r["method"] == "joint"
          else f"mu = {r['mu']:g}, sigma = {r['sigma']:g} (held fixed)")
    lines = [f"{r['file']}: n = {r['n']}, beta = {r['beta']:g}, {ms}, "
             f"cut = {r['cut_h0_over_lc'] if r['cut_h0_over_lc'] is None else format(r['cut_h0_over_lc'], '.5g')}, "
             f"l_c = {r['lc_mm']:.4g} mm" + ("" if r["g_eff_m_per_s2"] is None else f", g_eff = {r['g_eff_m_per_s2']:.5g} m/s^2")]
    for i, row in enumerate(rows):
        lines.append("  ".join(c.ljust(w[j]) for j, c in enumerate(row)).rstrip())
        if i == 0:
            lines.append("  ".join("-" * x for x in w))
    if one_sided:
        lines.append(one_sided_note(fit, "explanation"))
    joint = " (drops + hairs)" if r["method"] == "joint" else ""
    if r["model"] == "robust":
        how = "held fixed" if r["measurement_error_fixed"] else "estimated"
        lines.append(f"robust model: measurement error sigma_m = {r['measurement_error']:.3g} ({how}), contamination w = {r['contamination']:.3g}; "
                     f"log-likelihood {r['loglik']:.6g}{joint}")
    else:
        lines.append(f"KS statistic {r['ks_statistic']:.3g} (p = {r['ks_pvalue']:.3g}, optimistic: parameters fitted); log-likelihood {r['loglik']:.6g}{joint}")
    if r["interval_disconnected"]:
        lines.append(f"The {pct} interval of alpha~ (and so of G): {HULL_NOTE}.")
    if r["outliers"]:
        lines.append(f"outliers (contamination posterior > 0.5, data rows from 1): {outlier_text(r['outliers'])}")
    if "G_Pa" not in r:
        lines.append("G needs the acceleration jump: pass --omega2 or --g-eff")
    return "\n".join(lines)


def run(args) -> int:
    pf = fit_hairs(args)
    r = _summary(args, pf)
    if args.json:
        print(json.dumps({k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in r.items()}, indent=2))
    else:
        print(_table(r, pf.fits["eq3"]))
    return 0
