"""The error budget of G (rtgel.error_budget) against the fitted modulus's exact symmetries.

The independent facts: the hair-height likelihood (paper Eq. 4) sees alpha~ only through the stretch
law, so
- a surface whose lambda(h0, alpha) is the default's at alpha / s (a solid s times stiffer in the body
  force's units) is fitted with alpha~ s times larger: G/G_reference = 1/s exactly;
- Eq. 3 sees beta and alpha~ only as the product beta alpha~ (lambda = f(beta alpha), Eq. 3): the fit with
  beta' gives G/G_reference = beta'/beta exactly.
Both hold to the fits' own optimisation tolerance (1e-4 relative here: the profile search's xtol), not
to the last bit. A surface that stops short of the pattern gives no number, with the reason in words.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from rtgel import model, stats
from rtgel.datasets import read_dataset, write_dataset
from rtgel.error_budget import POINTS_VALID, PatternBudget, budget_dataset, tornado_bars
from rtgel.fem.continuation import STATUS_CONVERGED

BETA = 0.29
CUT = 2.15
FAMILY = [0.25, 0.5, 1.0, 1.5, 2.0, 2.2]
SUBSET = [0.5, 1.0, 2.0]
#: the fits' relative tolerance on alpha~ (bounded search of the profile likelihood)
FIT_RTOL = 1e-4


def family(h0=FAMILY, alpha_max=25.0, alpha_scale=1.0, valid_to=np.inf):
    """An FEM-family dataset whose curves are Eq. 3 with BETA, on alpha = alpha_scale * (0, 0.25, ..., alpha_max),
    every point converged, valid up to alpha <= valid_to (in the unscaled alpha)."""
    a = np.arange(0.0, alpha_max + 1e-9, 0.25)
    lam = np.tile(model.stretch(a, BETA), (len(h0), 1))
    valid = np.tile((a <= valid_to).astype(np.int8), (len(h0), 1))
    dims = ("h0_over_lc", "alpha")
    return xr.Dataset(
        {"stretch": (dims, lam), "status": (dims, np.full(lam.shape, STATUS_CONVERGED, np.int8)), "valid": (dims, valid)},
        coords={"h0_over_lc": np.asarray(h0, float), "alpha": alpha_scale * a},
    )


def beta_dataset(beta_fem):
    scalar = lambda v: ((), np.float64(v))  # noqa: E731
    return xr.Dataset({"beta_shapes_ref": scalar(BETA), "beta_fem_ref": scalar(beta_fem), "reference_h0_over_lc": scalar(0.9)},
                      attrs={"reference_drop": "mode", "alpha_range": [0.0, 6.0]})


@pytest.fixture(scope="module")
def heights():
    """380 hairs (the paper's n) of a pattern at alpha~ = 2 drawn with Eq. 3 (beta 0.29) from the paper's log-normal."""
    rng = np.random.default_rng(7)
    d = stats.HairDistribution(2.0, mu=stats.PAPER_MU, sigma=stats.PAPER_SIGMA, cut=CUT, transform=stats.Eq3Transform(BETA))
    return d.rvs(380, rng)


def budget(heights, beta_fem=0.25, fem=None):
    options = dict(mu=stats.PAPER_MU, sigma=stats.PAPER_SIGMA, drops=None, cut=CUT, fem_extrapolate=None, level=0.95,
                   bounds=(1e-3, 60.0), model="robust", measurement_error=None, contamination=0.01, error_floor=0.03)
    return PatternBudget("synthetic_test", heights, 1e-3, 50.0, 1000.0, options, beta_dataset(beta_fem), "shapes", 0.29,
                         family() if fem is None else fem)


def test_a_surface_stiffer_in_alpha_moves_G_by_its_scale_and_the_default_by_nothing(heights):
    """Scale symmetry of Eq. 4: lambda_v(alpha) = lambda(alpha / s) gives G_v / G = 1/s; the default's own
    surface as a variant gives dG/G = 0 (the same fit, exact by construction)."""
    b = budget(heights)
    s = 1.25
    variants = [("stiff", "fem.material", family(SUBSET, alpha_scale=s)), ("same", "fem.film_height", family(SUBSET))]
    stiff, same = b.variant_entries(variants, SUBSET)
    assert stiff.delta_low_percent == stiff.delta_high_percent
    assert stiff.delta_low_percent == pytest.approx(100 * (1 / s - 1), abs=100 * FIT_RTOL)
    assert stiff.G_Pa * s == pytest.approx(stiff.G_reference_Pa, rel=FIT_RTOL)
    # the same surface refitted: zero but for the fit's last bits (new arrays may take other SIMD paths)
    assert same.delta_low_percent == pytest.approx(0.0, abs=1e-9)
    assert stiff.only_valid_points == same.only_valid_points == POINTS_VALID


def test_beta_enters_G_only_through_beta_times_alpha_tilde(heights):
    """Eq. 3's symmetry: G(beta') / G(beta) = beta' / beta."""
    (entry,) = budget(heights, beta_fem=0.25).beta_entries()
    assert entry.entry == "beta_fem" and entry.source == "beta"
    assert entry.delta_low_percent == pytest.approx(100 * (0.25 / BETA - 1), abs=100 * FIT_RTOL)


def test_the_statistical_bar_is_the_reference_fits_interval_around_its_estimate(heights):
    """The FEM-surface fit's interval (the surface reaches the pattern), a low end below and a high end above G."""
    entry = budget(heights).statistical()
    assert entry.delta_low_percent < 0 < entry.delta_high_percent
    assert "FEM surface" in entry.note
    G, low, high = budget(heights).reference.shear_modulus("fem")
    assert entry.delta_low_percent == pytest.approx(100 * (low / G - 1), rel=1e-12)


def test_a_surface_that_stops_short_of_the_pattern_gives_no_number_and_says_why(heights):
    """Curves valid only to alpha = 1 cannot stretch the largest drops of an alpha~ = 2 pattern (alpha ~ 4)."""
    b = budget(heights)
    (short,) = b.variant_entries([("short", "fem.cell_radius", family(SUBSET, valid_to=1.0))], SUBSET)
    assert np.isnan(short.G_Pa) and np.isnan(short.delta_low_percent)
    assert short.note.startswith("no result: no FEM-surface fit: the pattern needs the FEM surface beyond its valid points")
    # the same with a main family that stops short: Eq. 3 is the statistical reference, and eq3_vs_fem has no reference
    b = budget(heights, fem=family(valid_to=1.0))
    assert "Eq. 3" in b.statistical().note and np.isfinite(b.statistical().delta_low_percent)
    assert b.eq3_vs_fem().note.startswith("no reference: no FEM-surface fit")


def test_tornado_bars_span_zero_and_every_entry_of_a_source_largest_first():
    """Bars: one per source, [min(0, lows), max(0, highs)], sorted by their largest |dG/G|; NaN entries left out."""
    from rtgel.error_budget import Entry

    def e(source, lo, hi):
        return Entry("p", source, source + str(lo), 1.0, 1.0, lo, hi, POINTS_VALID, "")

    bars = tornado_bars([e("film", -3.0, -3.0), e("film", 5.0, 5.0), e("statistical", -8.0, 9.0), e("beta", 2.0, 2.0), e("cell", np.nan, np.nan)])
    assert bars == [("statistical", -8.0, 9.0), ("film", -3.0, 5.0), ("beta", 0.0, 2.0)]


def test_the_budget_dataset_says_why_each_value_is_missing_and_reads_back(tmp_path, heights):
    """CF conventions of the project's datasets: NaN explained by a flag variable, text as characters."""
    b = budget(heights, fem=family(valid_to=1.0))
    rows = [e.row() for e in b.entries([("short", "fem.cell_radius", family(SUBSET, valid_to=1.0))], SUBSET)]
    rows += [dict(r, dataset="synthetic_other") for r in rows]
    ds = budget_dataset(rows)
    write_dataset(ds, tmp_path / "budget.nc", rule="test")
    back = read_dataset(tmp_path / "budget.nc")
    assert back.pattern_name.values.tolist() == ["synthetic_test", "synthetic_other"]
    assert back.entry_name.values.tolist() == ["statistical", "beta_fem", "eq3", "short"]
    status = back.status.values
    assert np.array_equal(np.isnan(back.delta_G_low_percent.values), status != 0)
    assert back.delta_G_low_percent.attrs["ancillary_variables"] == "status"
    assert str(back.note.values[0, 3]).startswith("no result")


@pytest.mark.parametrize("valid_to, refused", [(4.4, True), (4.6, True), (5.0, False)])
def test_a_variant_whose_interval_reaches_its_surface_s_end_gives_no_number_and_says_why(heights, valid_to, refused):
    """A variant surface that reaches the pattern's estimate but not its whole interval (curves valid to
    alpha = 4.4 or 4.6; the largest drops of this alpha~ = 2 pattern need about 4.3 at the estimate): the
    interval ends at the surface's reach, a search bound, so the entry has no number and its note says
    so in the terms of the heights. The variants are fitted without Eq. 3, whose fit the note's words
    took their median drop from (a KeyError that stopped `snakemake sensitivity`). Curves valid to
    alpha = 5 reach the whole interval: a number, and no reason."""
    (entry,) = budget(heights).variant_entries([("short", "fem.film_height", family(SUBSET, valid_to=valid_to))], SUBSET)
    if refused:
        assert np.isnan(entry.G_Pa) and np.isnan(entry.delta_low_percent)
        assert entry.note.startswith("no result:") and "interval of alpha~ reaches" in entry.note
        assert "heights from" in entry.note and "median drop" in entry.note
    else:
        assert np.isfinite(entry.G_Pa) and np.isfinite(entry.delta_low_percent) and not entry.note.startswith("no result")
