"""`python -m rtgel fit-drops FILE.csv` and `python -m rtgel predict`: G from individual drops, and process design.

fit-drops: G (Pa) with its profile-likelihood interval from drops measured before and after the speed-up
(paper Figs. 2B-C and 3: "we rely on the FEM simulations to determine the shear modulus"), against the FEM
surface lambda(h0/l_c, alpha) of the workflow (results/fem/lambda_alpha.nc) or Eq. 3 (--model eq3).
predict: l_c, the pattern wavelength, g_eff, alpha~ and the hair heights of a process (Eq. 4), or the Omega2
that reaches a target alpha~ or median hair height. Process defaults are the paper's (VPS-8, R = 63.6 mm,
Omega1 = 400 rpm).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings
from pathlib import Path

import numpy as np
import yaml

from .. import calibration, model, params, stats
from ..config_values import check_config_size, read_config_file
from ..measurements import require_regular_file
from ..ranges import DENSITY, SURFACE_TENSION, level_percent
from .fit import DEFAULTS, GAMMA_HELP, capillary_length_m, check_process
from .options import (acceleration, beta_exponent, alpha_tilde, capillary_length_mm, cut, density, height_mm, level, log_median, log_sd,
                      modulus, named_by, radius, relative_error, speed, surface_tension)

DEFAULT_FEM = "results/fem/lambda_alpha.nc"
DEFAULT_SHAPES = "results/shapes/shapes.nc"
MAKE_FEM = "snakemake results/fem/lambda_alpha.nc"


def register(subparsers):
    _register_fit_drops(subparsers)
    _register_predict(subparsers)


def _process_options(p, omega2_help, rho_default=DEFAULTS["rho"]):
    g = p.add_argument_group("process (SI, rpm)")
    rho_help = "melt density (kg/m^3)" if rho_default is not None else f"melt density (kg/m^3; default {DEFAULTS['rho']:g}, the paper's VPS-8)"
    g.add_argument("--rho", type=density, default=rho_default, help=rho_help)
    g.add_argument("--gamma", type=surface_tension, default=None, help=GAMMA_HELP)
    g.add_argument("--R", type=radius, default=DEFAULTS["R"], help="cylinder radius (m)")
    g.add_argument("--omega1", type=speed, default=DEFAULTS["omega1"], help="speed of the instability step (rpm)")
    g.add_argument("--omega2", type=speed, default=None, help=omega2_help)
    return g


def _register_fit_drops(subparsers):
    p = subparsers.add_parser("fit-drops", help="fit G to individual drops before/after the speed-up (FEM surface)",
                              description=__doc__, formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("file", help="CSV: h0_mm,h_mm (or h0_over_lc,h_over_lc, um, m); optional drop, omega2_rpm, h0_err_mm, h_err_mm")
    g = _process_options(p, "speed of the stretching step (rpm), unless the file has omega2_rpm")
    g.add_argument("--lc-mm", type=capillary_length_mm, default=None, help="capillary length l_c (mm), instead of rho, gamma, R, omega1")
    g.add_argument("--g-eff", type=acceleration, default=None, help="acceleration jump g_eff (m/s^2), instead of R, omega1, omega2")
    m = p.add_argument_group("model")
    m.add_argument("--model", choices=("fem", "eq3"), default="fem", help="FEM surface, or Eq. 3 with beta from the shapes")
    m.add_argument("--fem", default=None, help=f"FEM family dataset (default {DEFAULT_FEM}; made by `{MAKE_FEM}`)")
    m.add_argument("--shapes", default=None, help=f"--model eq3: dataset with beta(h0/l_c) (default {DEFAULT_SHAPES}, else the FEM dataset)")
    m.add_argument("--rel-err", type=relative_error, default=calibration.DEFAULT_REL_ERR,
                   help="sd of h0 and h relative to the value, where the file has no h0_err_*/h_err_* columns")
    m.add_argument("--level", type=level, default=0.95, help="confidence level of the interval")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(func=run_fit_drops)


def _register_predict(subparsers):
    p = subparsers.add_parser("predict", help="hair heights of a process from G, or the Omega2 of a target",
                              description=__doc__, formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--G", type=modulus, required=True, help="shear modulus of the gelled melt (Pa)")
    p.add_argument("--melt", default=None, help="melt of config.yaml's melts (sets --rho, --gamma); default the paper's VPS-8")
    p.add_argument("--config", default="config.yaml", help="config file whose melts --melt names")
    # --rho has no default here: given beside --melt it would be dropped unseen (_melt refuses the pair)
    _process_options(p, "speed of the stretching step (rpm); or give a target", rho_default=None)
    t = p.add_mutually_exclusive_group()
    t.add_argument("--target-alpha-tilde", type=alpha_tilde, default=None, help="find the Omega2 giving this alpha~")
    t.add_argument("--target-median-h-mm", type=height_mm, default=None, help="find the Omega2 giving this median hair height (mm)")
    p.add_argument("--model", choices=("fem", "eq3"), default=None, help="model of the inverse design (default fem if its dataset exists)")
    p.add_argument("--fem", default=None, help=f"FEM family dataset (default {DEFAULT_FEM})")
    p.add_argument("--beta", type=beta_exponent, default=model.PAPER_BETA, help="beta of Eq. 3")
    p.add_argument("--mu", type=log_median, default=stats.PAPER_MU, help="mu of the initial log-normal of h0/l_c (Fig. 4A)")
    p.add_argument("--sigma", type=log_sd, default=stats.PAPER_SIGMA, help="sigma of the initial log-normal")
    p.add_argument("--cut", type=cut, default=stats.DEFAULT_CUT, help="stability limit h0/l_c cutting the log-normal")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(func=run_predict)


def _fem_surface(path, required=True):
    """The FEM surface of --fem or the workflow's dataset; a ValueError naming the command that makes it."""
    p = Path(path or DEFAULT_FEM)
    if not p.exists():
        if not required:
            return None
        raise ValueError(f"no FEM dataset at {p}: make it with `{MAKE_FEM}` (or pass --fem FILE, or use --model eq3)")
    _require_regular(p, "--fem" if path else "the default --fem", "FEM dataset")
    return calibration.FemSurface.from_file(p)


def _require_regular(path, option, what):
    """A ValueError naming `option` when `path` exists but is no regular file (a FIFO, a device, a
    folder: rtgel.measurements.require_regular_file, by stat, without opening it)."""
    with named_by(option):
        require_regular_file(path, what)


def _surface(args):
    """The model's surface: the FEM family's, or Eq. 3 with beta(h0/l_c) of --shapes (which must then be
    readable: never passed over for another file), else of the first of the default shapes and the FEM datasets found."""
    if args.model == "fem":
        return _fem_surface(args.fem)
    if args.shapes is not None:
        _require_regular(args.shapes, "--shapes", "shapes dataset")
        return calibration.Eq3Surface.from_file(args.shapes)
    for candidate in (DEFAULT_SHAPES, args.fem, DEFAULT_FEM):
        if candidate and Path(candidate).is_file():
            return calibration.Eq3Surface.from_file(candidate)
    raise ValueError(f"--model eq3 needs beta(h0/l_c) of the shapes: none at {DEFAULT_SHAPES}; make it with "
                     "`snakemake results/shapes/shapes.nc` or pass --shapes FILE")


def _g_eff(args, drops):
    """g_eff (m/s^2): --g-eff, or per row from the file's omega2_rpm, or from --omega2."""
    if args.omega2 is not None and drops.omega2_rpm is not None:
        raise ValueError(f"{drops.path} has omega2_rpm per row: leave out --omega2 (the column would win over it)")
    if args.g_eff is None:
        if drops.omega2_rpm is None and args.omega2 is None:
            raise ValueError("the acceleration jump needs --omega2, an omega2_rpm column or --g-eff")
        return calibration.row_g_eff(drops, args.R, args.omega1, args.omega2)
    if drops.omega2_rpm is not None:
        raise ValueError(f"{drops.path} has omega2_rpm per row: leave out --g-eff (or drop the column)")
    return args.g_eff


def fit_drops(args) -> dict:
    lc = capillary_length_m(args)
    drops = calibration.read_drops(args.file, lc_m=lc, rel_err=args.rel_err)
    with np.errstate(over="ignore"):  # an overflow is refused by name in check_process
        g_eff = _g_eff(args, drops)
    check_process(args, lc, float(np.max(g_eff)))
    fit = calibration.fit_drops(drops, _surface(args), lc, args.rho, g_eff, level=args.level)
    return calibration.fit_record(drops, fit, lc, args.rho)


def _fit_table(r) -> str:
    pct = level_percent(r['level'])
    lines = [f"{r['file']}: {r['n_used']} of {r['n_rows']} rows used ({r['n_drops_used']} drops), model {r['model']}, l_c = {r['lc_mm']:.4g} mm",
             f"G = {r['G_Pa']:.4g} Pa, {pct} interval [{r['G_low_Pa']:.4g}, {r['G_high_Pa']:.4g}] Pa (profile likelihood, errors in h0 and h)",
             f"chi2 = {r['chi2']:.4g} on {r['dof']} degrees of freedom"]
    for e in r["excluded"]:
        lines.append(f"left out: row {e['row']} ({e['drop']}): {e['reason']}")
    for o in r["outliers"]:
        lines.append(f"outlier (|r| > {calibration.OUTLIER_SIGMA:g}): row {o['row']} ({o['drop']}): h residual {o['h_residual']:.3g}"
                     + ("" if o["h0_residual"] is None else f", h0 residual {o['h0_residual']:.3g}"))
    if r["shortened_rows"]:
        lines.append(f"rows with h < h0 (a speed-up stretches drops: check them): {r['shortened_rows']}")
    if r["goodness_warning"]:
        lines.append(f"warning: {r['goodness_warning']}")
    return "\n".join(lines)


def _finite(v):
    """JSON has no inf/NaN: null instead, in nested results too."""
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, dict):
        return {k: _finite(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_finite(x) for x in v]
    return v


def _print(r, as_json, table):
    if as_json:
        print(json.dumps(_finite(r), indent=2))
    else:
        print(table(r))


def run_fit_drops(args) -> int:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = fit_drops(args)
    for w in caught:
        print(f"warning: {w.message}", file=sys.stderr)
    _print(r, args.json, _fit_table)
    return 0


def _melt(args):
    """(rho, gamma): --rho/--gamma (the paper's VPS-8 where not given), or the properties of --melt in the
    config's melts, checked against the ranges --rho and --gamma take; --melt beside --rho or --gamma is
    refused, since one of them would be dropped."""
    if args.melt is None:
        return (DEFAULTS["rho"] if args.rho is None else args.rho), (DEFAULTS["gamma"] if args.gamma is None else args.gamma)
    if args.rho is not None or args.gamma is not None:
        raise ValueError(f"pass --melt or --rho/--gamma, not both: --melt {args.melt} sets the density and the surface tension")
    path = Path(args.config)
    if not path.exists():
        raise ValueError(f"--melt {args.melt} needs the config's melts: no {path} (pass --config or --rho/--gamma)")
    _require_regular(path, "--config", "config file")
    try:
        cfg = read_config_file(path)  # libyaml, at most MAX_CONFIG_BYTES, a key written twice refused
        check_config_size(cfg)  # a YAML alias bomb
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise ValueError(f"--melt {args.melt}: {path} is not readable YAML ({str(exc).splitlines()[0]})") from None
    except ValueError as exc:
        raise ValueError(f"--config {exc}") from None
    melts = cfg.get("melts") if isinstance(cfg, dict) else None
    if not isinstance(melts, dict):
        raise ValueError(f"--melt {args.melt}: {path} has no melts section")
    if args.melt not in melts:
        raise ValueError(f"unknown melt {args.melt!r}: {path} has {sorted(map(str, melts))}")
    melt = melts[args.melt]
    missing = [k for k in ("rho_kg_per_m3", "gamma_N_per_m") if not isinstance(melt, dict) or k not in melt]
    if missing:
        raise ValueError(f"--melt {args.melt}: {path}'s melts.{args.melt} has no {' or '.join(missing)}")
    key = f"--melt {args.melt}: {path}'s melts.{args.melt}"
    return DENSITY.require(melt["rho_kg_per_m3"], f"{key}.rho_kg_per_m3"), SURFACE_TENSION.require(melt["gamma_N_per_m"], f"{key}.gamma_N_per_m")


def predict(args) -> dict:
    rho, gamma = _melt(args)
    if args.omega2 is not None and not args.omega2 > args.omega1:
        raise ValueError(f"--omega2 ({args.omega2:g} rpm) must exceed --omega1 ({args.omega1:g} rpm): the hairs form on a speed-up")
    fem = _fem_surface(args.fem, required=args.model == "fem")
    base = params.Experiment(gamma, rho, args.R, args.omega1)
    dist = dict(mu=args.mu, sigma=args.sigma, cut=args.cut)
    omega2, target = args.omega2, None
    if args.target_alpha_tilde is not None or args.target_median_h_mm is not None:
        if args.omega2 is not None:
            raise ValueError("pass --omega2 or a target (--target-alpha-tilde, --target-median-h-mm), not both: the target sets Omega2")
        surface = fem if (fem is not None and args.model != "eq3") else calibration.Eq3Surface.constant(args.beta, args.cut)
        omega2, a_t = calibration.omega2_for_target(args.G, base, surface, args.target_alpha_tilde, args.target_median_h_mm, **dist)
        target = {"model": surface.name, "alpha_tilde": a_t, "median_h_mm": args.target_median_h_mm}
    elif omega2 is None:
        raise ValueError("give --omega2, or a target (--target-alpha-tilde or --target-median-h-mm)")
    exp = params.Experiment(gamma, rho, args.R, args.omega1, omega2)
    out = calibration.predict(args.G, exp, fem, beta=args.beta, **dist)
    out.update(melt=args.melt, rho_kg_per_m3=rho, gamma_N_per_m=gamma, target=target)
    if fem is None:
        out["fem_note"] = f"no FEM dataset ({args.fem or DEFAULT_FEM}): Eq. 3 only; make it with `{MAKE_FEM}`"
    return out


def _predict_table(r) -> str:
    lines = []
    if r["target"]:
        t = r["target"]
        what = f"median hair {t['median_h_mm']:g} mm" if t["median_h_mm"] is not None else f"alpha~ = {t['alpha_tilde']:.4g}"
        lines.append(f"target {what} ({t['model']}): Omega2 = {r['omega2_rpm']:.5g} rpm")
    lines += [f"G = {r['G_Pa']:g} Pa, R = {r['R_m']:g} m, Omega1 = {r['omega1_rpm']:g} rpm, Omega2 = {r['omega2_rpm']:.5g} rpm",
              f"l_c = {r['lc_mm']:.4g} mm, wavelength 2 pi sqrt(2) l_c = {r['wavelength_mm']:.4g} mm, g_eff = {r['g_eff_m_per_s2']:.5g} m/s^2, "
              f"alpha~ = {r['alpha_tilde']:.4g}",
              f"hair heights (mm), drops LN(mu = {r['mu']:g}, sigma = {r['sigma']:g}) cut at h0/l_c = {r['cut_h0_over_lc']:.5g}:",
              f"{'model':12s} {'mode':>8s} {'median':>8s} {'5%':>8s} {'95%':>8s} {'largest':>8s}"]
    for name in ("eq3", "fem"):
        s = r.get(name)
        if s:
            label = f"Eq. 3 b={r['beta']:g}" if name == "eq3" else "FEM"
            lines.append(f"{label:12s} " + " ".join(f"{s[k]:8.4g}" for k in ("mode_h_mm", "median_h_mm", "q05_h_mm", "q95_h_mm", "max_h_mm")))
    if r.get("fem_note"):
        lines.append(r["fem_note"])
    return "\n".join(lines)


def run_predict(args) -> int:
    _print(predict(args), args.json, _predict_table)
    return 0
