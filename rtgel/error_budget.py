"""The error budget of G (beyond the paper): how far each modelling choice under a hair pattern's fit moves G.

G = rho g_eff l_c / alpha~ of one stretched pattern (Eq. 4, ``rtgel.fits.fit_pattern``) rests on choices the
paper fixes without a word: the neo-Hookean law, the film under the drops, the cell radius, beta of Eq. 3,
Eq. 3 itself. Each entry of the budget refits the pattern with one choice changed, everything else (the
heights, the initial drops, the hair model and its settings) as the fit_G rule has it:

* ``variant``: the FEM surface (``stats.SurfaceTransform``) of a sensitivity variant
  (results/sensitivity/lambda_alpha_<variant>.nc), against the default law's surface on the same drops
  (the main family restricted to sensitivity.h0_over_lc), so that the subset's own interpolation across
  h0 cancels and only the variant's physics is left; its source is what the variant overrides
  (``fem.film_height``, ``fem.cell_radius``, ``fem.material``, ...);
* ``beta``: Eq. 3 with beta from the other source (the shapes' centroid, Eq. 2, or the FEM's least
  squares), against Eq. 3 with the configured beta;
* ``eq3_vs_fem``: Eq. 3 against the FEM surface of the whole main family;
* ``statistical``: the profile-likelihood interval (fit.ci_level) of the reference fit, the FEM-surface
  fit where the surface reaches the pattern, else Eq. 3's.

Every entry says dG/G = G_entry / G_reference - 1 (percent) as a low and a high end (equal for a single
refit; the interval's ends for ``statistical``), and whether its FEM fits used only valid points. An entry
without a number (a surface that does not reach the pattern, an answer a search bound set) says why in
words, and holds NaN. docs/physics.md#error-budget.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .estimates import withhold
from .fits import fit_pattern, no_result_reason, select_beta
from .ranges import level_percent

#: The beta sources an entry can refit Eq. 3 with (fit.beta_source; 'value' has no alternative of its own).
BETA_SOURCES = ("shapes", "fem")

#: only_valid_points: whether the entry's FEM fits used only valid points of their surfaces.
POINTS_NOT_APPLICABLE, POINTS_CONTINUED, POINTS_VALID = -1, 0, 1
POINTS_MEANINGS = {POINTS_NOT_APPLICABLE: "not_applicable_eq3_only", POINTS_CONTINUED: "continued_beyond_valid_points",
                   POINTS_VALID: "valid_points_only"}


@dataclass
class Entry:
    """One line of a pattern's budget: G under one changed choice against G under the reference choice."""

    pattern: str
    source: str  # what was changed: statistical, beta, eq3_vs_fem, fem.film_height, fem.material, ...
    entry: str  # which change: the variant's name, beta_fem, eq3, statistical
    G_Pa: float
    G_reference_Pa: float
    delta_low_percent: float
    delta_high_percent: float
    only_valid_points: int
    note: str

    def row(self) -> dict:
        """The entry as a row of error_budget.csv (`valid`: POINTS_MEANINGS' word for only_valid_points)."""
        return {"dataset": self.pattern, "source": self.source, "entry": self.entry, "G_Pa": self.G_Pa,
                "G_reference_Pa": self.G_reference_Pa, "delta_G_low_percent": self.delta_low_percent,
                "delta_G_high_percent": self.delta_high_percent, "valid": POINTS_MEANINGS[self.only_valid_points],
                "note": self.note}


def restrict_family(fem, h0_over_lc):
    """The FEM family dataset on the drops `h0_over_lc` only (each one of its drops, matched to 1e-9 l_c:
    the sensitivity drops are drops of shapes.h0_over_lc, written to the datasets as the same floats)."""
    h0 = np.asarray(fem["h0_over_lc"].values, float)
    index = []
    for x in h0_over_lc:
        hit = np.flatnonzero(np.abs(h0 - float(x)) <= 1e-9)
        if hit.size != 1:
            raise ValueError(f"sensitivity.h0_over_lc: drop {x} is not one of the FEM family's drops {h0.tolist()}")
        index.append(int(hit[0]))
    return fem.isel(h0_over_lc=sorted(index))


class PatternBudget:
    """The budget of one hair pattern: ``entries()`` refits it under every choice.

    y: the hair heights h/l_c; lc_m, g_eff, rho: the process numbers (G needs g_eff); options: fit_pattern's
    keyword arguments except fem (mu, sigma, drops, cut, level, bounds, model and its settings), as the
    fit_G rule builds them (``rtgel.fits.fit_options``); beta_ds: the fit_beta dataset, beta_source and
    beta_value as fit.beta_source and fit.beta_value; fem: the main FEM family (None: no FEM entries).
    """

    def __init__(self, name, y, lc_m, g_eff_m_per_s2, rho_kg_per_m3, options, beta_ds, beta_source, beta_value, fem=None):
        self.name, self.y = name, np.asarray(y, float)
        self.process = (lc_m, g_eff_m_per_s2, rho_kg_per_m3)
        self.options = dict(options)
        self.beta_ds, self.beta_source, self.beta_value = beta_ds, beta_source, beta_value
        self.beta, _ = select_beta(beta_ds, beta_source, beta_value)
        self.fem = fem
        # the reference: Eq. 3 with the configured beta and the FEM surface of the whole family, as fit_G fits them
        self.reference = self._fit(self.beta, fem)

    def _fit(self, beta, fem, with_eq3=True):
        return fit_pattern(self.y, beta, *self.process, fem=fem, with_eq3=with_eq3, **self.options)

    def _G(self, pf, key):
        """(G, G_low, G_high, reason): the fit's G and interval, or NaN with the reason in words."""
        fits, reasons = withhold(pf)
        # as the fit_G rule words it: a fit a search bound set is withheld for that; one without an estimate says why not
        reason = no_result_reason(fits, key, {k: v for k, v in reasons.items() if pf.fitted(k)})
        if reason:
            return np.nan, np.nan, np.nan, reason
        return (*fits.shear_modulus(key), None)

    def _points(self, pf, key="fem"):
        """POINTS_VALID when the fit's whole interval lies within its surface's valid points."""
        surface, f = pf.transforms[key], pf.fits[key]
        return POINTS_VALID if f.ci_high <= surface.max_alpha_tilde(pf.cut) else POINTS_CONTINUED

    def _shift(self, source, entry, G, G_ref, points, reason, ref_reason=None, note=""):
        if reason or ref_reason:
            why = f"no result: {reason}" if reason else f"no reference: {ref_reason}"
            return Entry(self.name, source, entry, G, G_ref, np.nan, np.nan, points, why)
        d = 100.0 * (G / G_ref - 1.0)
        return Entry(self.name, source, entry, G, G_ref, d, d, points, note)

    def statistical(self) -> Entry:
        """The reference fit's own interval: the FEM surface's where it reaches the pattern, else Eq. 3's."""
        key = "fem" if "fem" in self.reference.fits and not self._G(self.reference, "fem")[3] else "eq3"
        G, low, high, reason = self._G(self.reference, key)
        points = self._points(self.reference) if key == "fem" else POINTS_NOT_APPLICABLE
        level = level_percent(self.reference.level)
        label = "FEM surface" if key == "fem" else "Eq. 3"
        if reason:
            return Entry(self.name, "statistical", "statistical", G, G, np.nan, np.nan, points, f"no result: {reason}")
        return Entry(self.name, "statistical", "statistical", G, G, 100.0 * (low / G - 1.0), 100.0 * (high / G - 1.0), points,
                     f"the {level} profile-likelihood interval of the {label} fit")

    def eq3_vs_fem(self) -> Entry:
        """Eq. 3 (configured beta) against the FEM surface of the whole family."""
        G, *_, reason = self._G(self.reference, "eq3")
        G_ref, *_, ref_reason = self._G(self.reference, "fem")
        return self._shift("eq3_vs_fem", "eq3", G, G_ref, self._points(self.reference) if not ref_reason else POINTS_NOT_APPLICABLE,
                           reason, ref_reason, "Eq. 3 against the FEM surface")

    def beta_entries(self) -> list[Entry]:
        """Eq. 3 with beta from each other source against Eq. 3 with the configured beta."""
        G_ref, *_, ref_reason = self._G(self.reference, "eq3")
        out = []
        for source in BETA_SOURCES:
            if source == self.beta_source:
                continue
            try:
                beta, note = select_beta(self.beta_ds, source, self.beta_value)
            except ValueError as exc:  # no FEM beta (fit.use_fem false, or too few FEM points)
                out.append(Entry(self.name, "beta", f"beta_{source}", np.nan, G_ref, np.nan, np.nan, POINTS_NOT_APPLICABLE, f"no result: {exc}"))
                continue
            G, *_, reason = self._G(self._fit(beta, None), "eq3")
            out.append(self._shift("beta", f"beta_{source}", G, G_ref, POINTS_NOT_APPLICABLE, reason, ref_reason,
                                   f"beta {beta:.4g} ({note}) against {self.beta:.4g} ({self.beta_source})"))
        return out

    def variant_entries(self, variants, h0_over_lc) -> list[Entry]:
        """The FEM surface of each variant (name, source, dataset) against the default law's on the same drops."""
        if self.fem is None or not variants:
            return []
        baseline = self._fit(self.beta, restrict_family(self.fem, h0_over_lc), with_eq3=False)
        G_ref, *_, ref_reason = self._G(baseline, "fem")
        out = []
        for name, source, ds in variants:
            pf = self._fit(self.beta, ds, with_eq3=False)
            G, *_, reason = self._G(pf, "fem")
            points = min(self._points(pf), self._points(baseline)) if not (reason or ref_reason) else POINTS_NOT_APPLICABLE
            out.append(self._shift(source, name, G, G_ref, points, reason, ref_reason,
                                   f"the variant's FEM surface against the default's on the drops h0/l_c {list(map(float, h0_over_lc))}"))
        return out

    def entries(self, variants=(), h0_over_lc=()) -> list[Entry]:
        """Every entry: the statistical interval, beta, Eq. 3 against the FEM surface, and the variants."""
        out = [self.statistical(), *self.beta_entries()]
        if self.fem is not None:
            out.append(self.eq3_vs_fem())
        return out + self.variant_entries(variants, h0_over_lc)


def tornado_bars(entries: list[Entry]) -> list[tuple[str, float, float]]:
    """(source, low, high) per source of one pattern's budget, largest |dG/G| first: each bar spans 0 and
    every entry of its source (a source with two variants, the film x 1/2 and x 2, spans both); sources
    without a number are left out."""
    bars = {}
    for e in entries:
        if np.isfinite(e.delta_low_percent):
            low, high = bars.get(e.source, (0.0, 0.0))
            bars[e.source] = (min(low, e.delta_low_percent), max(high, e.delta_high_percent))
    return sorted(((s, lo, hi) for s, (lo, hi) in bars.items()), key=lambda b: -max(abs(b[1]), abs(b[2])))


#: status of an entry in error_budget.nc (the words are in its note)
STATUS_MEANINGS = {0: "estimated", 1: "no_result", 2: "no_reference"}


def budget_dataset(table):
    """error_budget.nc from the rows of every pattern (error_budget.csv): variables over (pattern, entry), each
    entry's source beside it, the note in words, a status flag that says why a value is NaN."""
    import pandas as pd
    import xarray as xr

    t = pd.DataFrame(table)
    patterns = list(dict.fromkeys(t["dataset"]))
    entries = list(dict.fromkeys(t["entry"]))
    sources = t.drop_duplicates("entry").set_index("entry")["source"].reindex(entries)
    wide = t.set_index(["dataset", "entry"]).reindex(pd.MultiIndex.from_product([patterns, entries]))
    shape = (len(patterns), len(entries))

    def grid(column):
        return wide[column].to_numpy().reshape(shape)

    note = grid("note")
    missing = pd.isna(wide["note"]).to_numpy().reshape(shape)  # an entry a pattern does not have
    note = np.where(missing, "no entry for this pattern", note.astype(object)).astype(str)
    status = np.where(np.char.startswith(note, "no result"), 1, np.where(np.char.startswith(note, "no reference"), 2, 0))
    status = np.where(missing, 1, status).astype(np.int8)
    points = {word: flag for flag, word in POINTS_MEANINGS.items()}
    valid = np.array([points.get(w, POINTS_NOT_APPLICABLE) for w in wide["valid"].fillna("")], np.int8).reshape(shape)
    flags = {"ancillary_variables": "status"}
    dims = ("pattern", "entry")
    data = {
        "G_Pa": (dims, grid("G_Pa").astype(float), {"units": "Pa", "long_name": "shear modulus G fitted under the entry's choice", **flags}),
        "G_reference_Pa": (dims, grid("G_reference_Pa").astype(float), {"units": "Pa", "long_name": "G under the reference choice the entry is compared with", **flags}),
        "delta_G_low_percent": (dims, grid("delta_G_low_percent").astype(float), {"units": "percent", "long_name": "dG/G = G/G_reference - 1, low end", **flags}),
        "delta_G_high_percent": (dims, grid("delta_G_high_percent").astype(float), {"units": "percent", "long_name": "dG/G = G/G_reference - 1, high end", **flags}),
        "status": (dims, status, {"units": "1", "long_name": "whether the entry has a number", "flag_values": np.array(list(STATUS_MEANINGS), np.int8),
                                  "flag_meanings": " ".join(STATUS_MEANINGS.values())}),
        "valid_points": (dims, valid, {"units": "1", "long_name": "whether the entry's FEM fits used only valid points of their surfaces",
                                       "flag_values": np.array(list(POINTS_MEANINGS), np.int8), "flag_meanings": " ".join(POINTS_MEANINGS.values())}),
        "note": (dims, note.astype(object), {"units": "1", "long_name": "what the entry compares, or why it has no number"}),
    }
    # the labels as data variables along dimensions without coordinates (CF checkers refuse text-valued
    # coordinate variables), as the instability dataset's melt_name
    data.update({
        "pattern_name": ("pattern", np.array(patterns, dtype=object), {"units": "1", "long_name": "hair pattern (data set of the fit_G rule)"}),
        "entry_name": ("entry", np.array(entries, dtype=object), {"units": "1", "long_name": "the changed choice: a sensitivity variant, beta_<source>, eq3 or statistical"}),
        "source": ("entry", np.array(sources.to_numpy(), dtype=object), {"units": "1", "long_name": "what the entry changes (the tornado chart's bars)"}),
    })
    attrs = {"title": "Error budget of the shear modulus G of each hair pattern (beyond the paper)",
             "source": "refits of the hair-height likelihood (paper Eq. 4) under the sensitivity variants' FEM surfaces, the other beta "
                       "and Eq. 3 against the FEM surface (rtgel.error_budget, docs/physics.md#error-budget)"}
    if any(str(p).startswith("synthetic_") for p in patterns):
        attrs["synthetic"] = "true: the synthetic patterns are generated from the paper's parameters, not measured"
    return xr.Dataset(data, attrs=attrs)
