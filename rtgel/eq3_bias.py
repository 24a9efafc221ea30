"""How far Eq. 3 can be trusted for G (beyond the paper): patterns drawn from the FEM surface, fitted both ways.

Hair patterns are drawn as the paper's are (drops from the initial log-normal, cut at the stability
limit, Eq. 4) but stretched by the FEM surface lambda(h0/l_c, alpha) instead of Eq. 3, at alpha~ on a
grid from ``alpha_tilde_min`` to the largest alpha~ the surface covers for every drop below the cut
(``SurfaceTransform.max_alpha_tilde``: the grid grows by itself when the FEM reaches further). Each
pattern is fitted through the workflow's one fitting path, ``rtgel.fits.fit_pattern``, with Eq. 3
(the configured beta) and with the FEM surface, mu and sigma held at the values the drops were drawn
with, so that the study measures the transform's error alone (docs/physics.md#trust-in-eq-3).

At fixed process numbers G = rho g_eff l_c / alpha~, so G_fit/G_true = alpha~_true/alpha~_fit, and the
interval of alpha~ maps onto that of the ratio with its ends swapped.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from . import stats
from .datasets import MISSING_REASON
from .fits import fit_pattern, select_beta
from .ranges import level_text

#: The two fits of every pattern: the key of ``PatternFit.fits`` and its label.
FITS = {"eq3": "Eq. 3", "fem": "FEM surface"}
#: The tolerances on G_fit/G_true whose crossings the dataset records.
TOLERANCES = (0.05, 0.10)
#: The grid's last point sits this fraction inside the surface's end: at the end itself the FEM fit's interval
#: stops at the truth (its upper end is the end of the surface) and half its estimates press against it.
END_MARGIN = 0.02
#: Value of ``covered_<key>`` where the fit has no estimate (flag -1).
NO_ESTIMATE = -1
_NO_ESTIMATE_REASON = {
    "eq3": "Eq. 3 found no estimate within fit.alpha_tilde_bounds",
    "fem": "the FEM-surface estimate pressed against the surface's end (the pattern needs the surface beyond its valid points)",
}

#: Where the FEM fit's interval ends: not always a likelihood crossing.
_CUT_AT_END = {"fem": "; where it equals the global attribute alpha_tilde_end the interval is cut at the surface's end, not a likelihood crossing"}


@dataclass(frozen=True)
class BiasStudy:
    """The study's grid and draws (config section eq3_bias).

    sample_sizes: hairs per pattern (the paper's n = 380 and a larger one); n_alpha_tilde: grid points
    from alpha_tilde_min to the surface's end; seeds: patterns per (n, alpha~); seed: the root of every
    pattern's generator, ``default_rng([seed, n, i_alpha, i_seed])``, so a pattern's drops depend on its
    own indices only, not on the other sizes.
    """

    sample_sizes: tuple[int, ...] = (380, 3040)
    n_alpha_tilde: int = 5
    alpha_tilde_min: float = 1.0
    seeds: int = 3
    seed: int = 20261216

    @classmethod
    def from_config(cls, section: dict) -> "BiasStudy":
        return cls(sample_sizes=tuple(int(n) for n in section["n"]), n_alpha_tilde=int(section["n_alpha_tilde"]),
                   alpha_tilde_min=float(section["alpha_tilde_min"]), seeds=int(section["seeds"]), seed=int(section["seed"]))


def surface_end(surface: stats.SurfaceTransform, cut) -> float:
    """The largest alpha~ at which every drop below the cut stays within the FEM curves' valid points."""
    return float(surface.max_alpha_tilde(cut))


def study_options(synthetic: dict, fit: dict, shapes: xr.Dataset, beta: xr.Dataset) -> dict:
    """The keyword arguments of ``eq3_bias`` from the config sections synthetic and fit and the shapes and beta datasets.

    The hairs are drawn from synthetic.initial's log-normal (mu, sigma, held fixed in the fits) with
    synthetic.cut_at_stability_limit's cut, which the fits use too; Eq. 3 gets the G fits' beta
    (fit.beta_source); the fits take fit.model and its settings; the paper's patterns are synthetic.patterns.
    """
    cut = float(shapes.attrs["stability_limit_h0_over_lc"]) if synthetic["cut_at_stability_limit"] else None
    b, note = select_beta(beta, fit["beta_source"], fit["beta_value"])
    options = dict(model=fit["model"], level=fit["ci_level"], bounds=tuple(fit["alpha_tilde_bounds"]), measurement_error=fit["measurement_error"],
                   contamination=fit["contamination"], error_floor=fit["measurement_error_floor"], fem_extrapolate=fit["fem_extrapolate"])
    return dict(beta=b, beta_note=note, mu=synthetic["initial"]["mu"], sigma=synthetic["initial"]["sigma"], cut=cut, fit_options=options,
                patterns={name: p["alpha_tilde"] for name, p in synthetic["patterns"].items()})


def alpha_tilde_grid(surface: stats.SurfaceTransform, cut, study: BiasStudy) -> np.ndarray:
    """alpha~ from study.alpha_tilde_min to END_MARGIN inside the end of the surface (``surface_end``)."""
    end = surface_end(surface, cut)
    if not end > study.alpha_tilde_min:
        raise ValueError(f"eq3_bias.alpha_tilde_min = {study.alpha_tilde_min:g} is not below the FEM surface's end, alpha~ = {end:.4g} "
                         "(the largest alpha~ at which every drop below the cut stays within the FEM curves' valid points)")
    return np.linspace(study.alpha_tilde_min, max(end * (1 - END_MARGIN), study.alpha_tilde_min), study.n_alpha_tilde)


def _fit_arrays(shape):
    return {f"{v}_{key}": np.full(shape, np.nan) for key in FITS for v in ("alpha_tilde", "alpha_tilde_low", "alpha_tilde_high")}


def draw_and_fit(fem: xr.Dataset, study: BiasStudy, *, beta, mu, sigma, cut, fit_options: dict, truth=None):
    """Every pattern of the study drawn and fitted: (alpha~ grid, the surface's end, {name: array over (n, alpha~, seed)}).

    truth: the transform the hairs are drawn with, the FEM surface of `fem` by default (a test draws from
    Eq. 3 to check the fits against a known truth); the grid ends where the FEM surface does either way.
    fit_options: the keyword arguments of ``fit_pattern`` besides the pattern's own (model, level, bounds,
    measurement_error, contamination, error_floor, fem_extrapolate).
    """
    surface = stats.SurfaceTransform(*stats.fem_stretch_table(fem))
    truth = surface if truth is None else truth
    grid = alpha_tilde_grid(surface, cut, study)
    out = _fit_arrays((len(study.sample_sizes), grid.size, study.seeds))
    for i, n in enumerate(study.sample_sizes):
        for j, a in enumerate(grid):
            hairs = stats.HairDistribution(a, mu=mu, sigma=sigma, cut=cut, transform=truth)
            for s in range(study.seeds):
                y = hairs.rvs(n, np.random.default_rng([study.seed, n, j, s]))
                pf = fit_pattern(y, beta, 1.0, mu=mu, sigma=sigma, cut=cut, fem=fem, **fit_options)
                for key in FITS:
                    f = pf.fits[key]
                    for v, value in (("alpha_tilde", f.alpha_tilde), ("alpha_tilde_low", f.ci_low), ("alpha_tilde_high", f.ci_high)):
                        out[f"{v}_{key}"][i, j, s] = value
    return grid, surface_end(surface, cut), out


def tolerance_crossings(alpha_tilde, ratio, tol):
    """alpha~ where |ratio - 1| crosses tol, linearly interpolated between grid points (NaN ratios skipped)."""
    ok = np.isfinite(ratio)
    a, d = np.asarray(alpha_tilde)[ok], np.abs(np.asarray(ratio)[ok] - 1.0) - tol
    k = np.nonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)[0]
    return a[k] + (a[k + 1] - a[k]) * d[k] / (d[k] - d[k + 1])


def seed_summary(alpha_tilde, fit):
    """Per (n, alpha~): the mean and sd over seeds of G_fit/G_true, coverage, fits found, for one fit's arrays."""
    truth = np.asarray(alpha_tilde)[None, :, None]
    a, lo, hi = fit
    ratio = truth / a
    fitted = np.isfinite(a)
    count = fitted.sum(axis=2)
    covered = np.where(fitted, (lo <= truth) & (truth <= hi), False)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(count > 0, np.nansum(ratio, axis=2) / np.maximum(count, 1), np.nan)
        sd = np.where(count > 1, np.sqrt(np.nansum((ratio - mean[..., None]) ** 2, axis=2) / np.maximum(count - 1, 1)), np.nan)
        coverage = np.where(count > 0, covered.sum(axis=2) / np.maximum(count, 1), np.nan)
    flag = np.where(fitted, covered.astype(np.int8), np.int8(NO_ESTIMATE)).astype(np.int8)
    return {"ratio": ratio, "ratio_low": truth / hi, "ratio_high": truth / lo, "covered": flag, "mean": mean, "sd": sd, "coverage": coverage, "count": count}


def _var(dims, values, units, long_name, missing=None, **attrs):
    """A dataset variable; `missing` says in words why it holds NaN where it does (rtgel.datasets.MISSING_REASON)."""
    return (dims, values, {"units": units, "long_name": long_name, **attrs, **({MISSING_REASON: missing} if missing else {})})


def _fit_variables(key, alpha_tilde, out, level):
    """One fit's variables: per pattern (alpha~, its interval, G_fit/G_true and its interval, covered) and over seeds."""
    label, P, S = FITS[key], ("n_hairs", "alpha_tilde", "seed"), ("n_hairs", "alpha_tilde")
    nan = f"NaN where covered_{key} is {NO_ESTIMATE}: {_NO_ESTIMATE_REASON[key]}"
    fit = [out[f"{v}_{key}"] for v in ("alpha_tilde", "alpha_tilde_low", "alpha_tilde_high")]
    s = seed_summary(alpha_tilde, fit)
    return {
        f"alpha_tilde_fit_{key}": _var(P, fit[0], "1", f"fitted alpha~ ({label})", missing=nan),
        f"alpha_tilde_fit_{key}_low": _var(P, fit[1], "1", f"{level_text(level)} interval of alpha~, low ({label})", missing=nan),
        f"alpha_tilde_fit_{key}_high": _var(P, fit[2], "1", f"{level_text(level)} interval of alpha~, high ({label})", missing=nan + _CUT_AT_END.get(key, "")),
        f"G_fit_over_G_true_{key}": _var(P, s["ratio"], "1", f"G_fit / G_true = alpha~_true / alpha~_fit ({label})", missing=nan),
        f"G_fit_over_G_true_{key}_low": _var(P, s["ratio_low"], "1", f"{level_text(level)} interval of G_fit / G_true, low ({label})", missing=nan),
        f"G_fit_over_G_true_{key}_high": _var(P, s["ratio_high"], "1", f"{level_text(level)} interval of G_fit / G_true, high ({label})", missing=nan),
        f"covered_{key}": _var(P, s["covered"], "1", f"whether the {level_text(level)} interval covers the true alpha~ ({label})",
                               flag_values=np.array([NO_ESTIMATE, 0, 1], np.int8), flag_meanings="no_estimate not_covered covered",
                               comment=f"no_estimate: {_NO_ESTIMATE_REASON[key]}"),
        f"G_fit_over_G_true_{key}_mean": _var(S, s["mean"], "1", f"mean over seeds of G_fit / G_true ({label})",
                                              comment=f"over the seeds with an estimate (n_fitted_{key})", missing="NaN where no seed has an estimate"),
        f"G_fit_over_G_true_{key}_sd": _var(S, s["sd"], "1", f"standard deviation over seeds of G_fit / G_true ({label})",
                                            missing=f"NaN where fewer than two seeds have an estimate (n_fitted_{key})"),
        f"coverage_{key}": _var(S, s["coverage"], "1", f"fraction of the {level_text(level)} intervals covering the truth ({label})",
                                comment=f"over the seeds with an estimate (n_fitted_{key})", missing="NaN where no seed has an estimate"),
        f"n_fitted_{key}": _var(S, s["count"].astype(np.int32), "1", f"seeds with an estimate ({label})"),
    }


def _crossings(alpha_tilde, mean, sample_sizes):
    """alpha~ where Eq. 3's mean G_fit/G_true crosses each tolerance, over (n_hairs, tolerance, crossing), NaN-padded."""
    found = [[tolerance_crossings(alpha_tilde, mean[i], tol) for tol in TOLERANCES] for i in range(len(sample_sizes))]
    width = max([1] + [c.size for row in found for c in row])
    table = np.full((len(sample_sizes), len(TOLERANCES), width), np.nan)
    for i, row in enumerate(found):
        for t, c in enumerate(row):
            table[i, t, : c.size] = c
    return table


def _trust_summary(alpha_tilde, mean, sample_sizes):
    """The crossings in words, per n and tolerance (a global attribute)."""
    parts = []
    for i, n in enumerate(sample_sizes):
        for tol in TOLERANCES:
            c = tolerance_crossings(alpha_tilde, mean[i], tol)
            inside = np.abs(mean[i] - 1.0) <= tol
            where = "crosses at alpha~ = " + ", ".join(f"{a:.3g}" for a in c) if c.size else "no crossing on the grid"
            parts.append(f"n = {n}, +-{tol:.0%}: {where} (within at {int(inside.sum())} of {inside.size} grid points)")
    return "; ".join(parts)


def bias_dataset(alpha_tilde, end, out, study: BiasStudy, *, level, beta, beta_note, mu, sigma, cut, model, patterns, truth_label):
    """The study as a CF dataset (results/fits/eq3_bias.nc). patterns: {name: alpha~} of the paper's patterns, to mark."""
    data = {}
    for key in FITS:
        data.update(_fit_variables(key, alpha_tilde, out, level))
    mean = data["G_fit_over_G_true_eq3_mean"][1]
    data["alpha_tilde_eq3_crosses_tolerance"] = _var(
        ("n_hairs", "tolerance", "crossing"), _crossings(alpha_tilde, mean, study.sample_sizes), "1",
        "alpha~ where |mean Eq. 3 G_fit / G_true - 1| crosses the tolerance",
        comment="linear interpolation between grid points", missing="NaN: no further crossing on the grid (padding)")
    names = list(patterns)
    data["paper_pattern_alpha_tilde"] = _var("pattern", np.array([patterns[p] for p in names], float), "1", "alpha~ of the paper's patterns (synthetic.patterns)")
    data["paper_pattern_name"] = _var("pattern", np.array(names, dtype=object), "1", "the paper's pattern (synthetic.patterns key)")
    coords = {
        "n_hairs": _var("n_hairs", np.array(study.sample_sizes, np.int32), "1", "hairs per pattern"),
        "alpha_tilde": _var("alpha_tilde", np.asarray(alpha_tilde, float), "1", "true alpha~ = rho g_eff l_c / G the pattern was drawn with"),
        "seed": _var("seed", np.arange(study.seeds, dtype=np.int32), "1", f"pattern index: generator default_rng([{study.seed}, n, alpha~ index, seed])"),
        "tolerance": _var("tolerance", np.array(TOLERANCES, float), "1", "relative tolerance on G_fit / G_true"),
        "crossing": _var("crossing", np.arange(data["alpha_tilde_eq3_crosses_tolerance"][1].shape[2], dtype=np.int32), "1", "crossing index, by increasing alpha~"),
        "pattern": _var("pattern", np.arange(len(names), dtype=np.int32), "1", "index of the paper's pattern"),
    }
    attrs = {
        "title": "How far Eq. 3 can be trusted for G: FEM-surface patterns fitted with Eq. 3 and with the FEM surface",
        "source": "draws of Eq. 4 with the FEM stretch surface, maximum likelihood with rtgel.fits.fit_pattern",
        "synthetic": "true", "truth_transform": truth_label, "model": model, "fit_method": "fixed: mu, sigma held at the generating values",
        "beta": float(beta), "beta_source": beta_note, "mu": float(mu), "sigma": float(sigma), "cut_h0_over_lc": "none" if cut is None else float(cut),
        "ci_level": float(level), "seed": np.int32(study.seed), "seeds": np.int32(study.seeds), "n_alpha_tilde": np.int32(study.n_alpha_tilde),
        "alpha_tilde_end": float(end), "alpha_tilde_end_note": "the FEM surface's end: the largest alpha~ at which every drop below the cut stays within "
                                                                 f"the FEM curves' valid points; the grid stops {END_MARGIN:.0%} inside it",
        "eq3_trust": _trust_summary(alpha_tilde, mean, study.sample_sizes),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def eq3_bias(fem: xr.Dataset, study: BiasStudy, *, beta, beta_note, mu, sigma, cut, fit_options: dict, patterns: dict, truth=None):
    """The study: draw, fit (``draw_and_fit``) and lay out (``bias_dataset``); truth None: the FEM surface."""
    grid, end, out = draw_and_fit(fem, study, beta=beta, mu=mu, sigma=sigma, cut=cut, fit_options=fit_options, truth=truth)
    label = "FEM surface" if truth is None else truth.describe()["transform"]
    return bias_dataset(grid, end, out, study, level=fit_options.get("level", 0.95), beta=beta, beta_note=beta_note, mu=mu, sigma=sigma, cut=cut,
                        model=fit_options.get("model", "robust"), patterns=patterns, truth_label=label)
