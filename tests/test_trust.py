"""Every answer says how far to trust it: no search bound passed off as an estimate, no interval past its
bounds, every outlier named, every option of a fit in a range that means something.

References (independent of the fitting code): Eq. 3 only stretches (lambda >= 1), so hairs shorter than
their drops have no alpha~ > 0, and the best "estimate" can only be the lower search bound; a likelihood
that two hairs or five equal ones cannot make peaked leaves its interval to the bounds; G = rho g_eff
l_c / alpha~ must be a finite positive number; an interval is a subset of the set searched.
"""

from __future__ import annotations

import contextlib
import io
import json
import re

import numpy as np
import pytest

from conftest import ROOT
from rtgel import stats
from rtgel.cli import build_parser, main
from rtgel.estimates import estimate_problem, outliers, require_estimate, search_bounds
from rtgel.fits import MODELS, fit_pattern, pattern_tables
from rtgel.measurements import read_heights

EXAMPLE = str(ROOT / "data" / "example_hairs.csv")
DROPS = str(ROOT / "data" / "synthetic_drops_fig2_pdms.csv")
FEM = str(ROOT / "tests" / "data" / "calibration" / "lambda_alpha_default.nc")
LC_M = 0.4194e-3


def _short_hairs():
    return np.random.default_rng(1).uniform(0.2, 0.4, 50)


#: (patterns whose answer a search bound sets, the words of the refusal); beta / l_c enter as fit arguments
BOUND_SET = {
    "hairs shorter than the drops": (lambda: _short_hairs(), 0.29, "lower search bound"),
    "two hairs": (lambda: np.array([1.2, 1.5]), 0.29, "reaches the lower search bound"),
    "five equal hairs": (lambda: np.full(5, 1.3), 0.29, "reaches the lower search bound"),
    "beta 1e-308": (lambda: read_heights(EXAMPLE, lc_m=LC_M), 1e-308, "reaches the lower search bound"),
    "heights in um read as mm": (lambda: 1e3 * read_heights(EXAMPLE, lc_m=LC_M), 0.29, "upper search bound|fit no hair of the pattern"),
}


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("case", BOUND_SET, ids=list(BOUND_SET))
def test_an_answer_set_by_a_search_bound_is_refused(case, model):
    """Before: exit 0 with alpha~ = 0.001 [0.001, 0.1631] (the lower bound), G 2.629e+05 [1612, 2.629e+05] and no
    flag. Now refused, in the terms of the heights (their number, range and median beside the median drop)."""
    heights, beta, words = BOUND_SET[case]
    y = heights()
    pf = fit_pattern(y, beta, LC_M, 10.0, 1070.0, model=model)
    problem = estimate_problem(pf)
    assert problem is not None and "height" in problem
    if pf.fitted("eq3"):  # else Eq. 4 has no alpha~ at all within the bounds (its own refusal, older)
        assert re.search(words, problem)
    with pytest.raises(ValueError, match="hairs.csv: "):
        require_estimate(pf, "hairs.csv")


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("drops", [False, True], ids=["fixed", "joint"])
def test_an_interval_never_leaves_the_bounds_it_was_searched_in(model, drops):
    """fig4c's true alpha~ 6.36 searched in [0.5, 1] (before: alpha~ = 1 [0.333, 1], no note). Every end lies within
    the bounds, and the answer, pressed on the upper bound, is refused."""
    rng = np.random.default_rng(4)
    y = stats.HairDistribution(6.36, beta=0.29).rvs(120, rng)
    extra = {"drops": stats.TruncatedLogNormal(stats.PAPER_MU, stats.PAPER_SIGMA, stats.DEFAULT_CUT).rvs(200, rng)} if drops else {}
    pf = fit_pattern(y, 0.29, LC_M, 10.0, 1070.0, model=model, bounds=(0.5, 1.0), **extra)
    f = pf.fits["eq3"]
    if pf.fitted("eq3"):
        assert 0.5 <= f.ci_low <= f.alpha_tilde <= f.ci_high <= 1.0
    assert estimate_problem(pf) is not None


def test_a_bound_set_answer_is_written_as_nan_with_its_reason():
    """The fit_G dataset and table: NaN alpha~ and G, the reason in words (attribute and row), no bound as a value."""
    pf = fit_pattern(_short_hairs(), 0.29, LC_M, 10.0, 1070.0)
    exact = fit_pattern(_short_hairs(), 0.29, LC_M, 10.0, 1070.0, model="exact")
    ds, rows = pattern_tables("short", pf, "value", compare=[exact])
    for v in ("alpha_tilde_eq3", "alpha_tilde_eq3_low", "alpha_tilde_eq3_high", "G_eq3", "G_eq3_high", "alpha_tilde_eq3_exact", "G_eq3_exact"):
        assert np.isnan(float(ds[v])), v
    assert "lower search bound" in ds.attrs["no_estimate_eq3"] and "lower search bound" in ds.attrs["no_estimate_eq3_exact"]
    values = [r for r in rows if r["quantity"] in ("alpha_tilde", "G")]
    assert values and all(np.isnan(r["value"]) and np.isnan(r["low"]) and np.isnan(r["high"]) for r in values)
    assert sum(r["quantity"] == "no_estimate" for r in rows) == 2


def test_search_bounds_of_the_fem_surface_end_at_its_reach():
    """The FEM surface's transform ends at its converged reach: that is the upper bound searched (and refused at)."""
    import xarray as xr

    pf = fit_pattern(read_heights(EXAMPLE, lc_m=LC_M), 0.29, LC_M, fem=xr.open_dataset(FEM))
    lo, hi = search_bounds(pf, "fem")
    assert lo == 1e-3 and hi == pytest.approx(pf.transforms["fem"].max_alpha_tilde(pf.cut), rel=1e-8) and hi < 60.0


# ------------------------------------------------------------------ outliers named by row and value


def _outlier_file(tmp_path):
    path = tmp_path / "outlier.csv"
    path.write_text(open(EXAMPLE).read() + "1000000\n")
    return str(path)


def _run(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code
    return code, out.getvalue(), err.getvalue()


def test_every_outlier_is_named_in_text_json_and_dataset(tmp_path):
    """The 1e6 mm hair (data row 41) is what the contamination is for: named by row and value in the text, the
    JSON and the fit_G dataset and table. Before: only a count (n_flagged) in the dataset, nothing in the CLI."""
    path = _outlier_file(tmp_path)
    code, text, _ = _run(["fit-hairs", path, "--omega2", "1000"])
    assert code == 0 and "row 41: 2.3845e+06 l_c (1e+06 mm" in text
    code, out, _ = _run(["fit-hairs", path, "--omega2", "1000", "--json"])
    (o,) = json.loads(out)["outliers"]
    assert o["row"] == 41 and o["h_mm"] == pytest.approx(1e6, rel=1e-9) and o["posterior"] > 0.5
    pf = fit_pattern(read_heights(path, lc_m=LC_M), 0.29, LC_M, 10.0, 1070.0)
    assert [x["row"] for x in outliers(pf)] == [41]
    ds, rows = pattern_tables("mine", pf, "value")
    assert "row 41" in ds["flagged_eq3"].attrs["outliers"] and int(ds["flagged_eq3"][40]) == 1
    assert any(r["quantity"] == "outlier_row_41" and "row 41" in r["note"] for r in rows)


def test_a_pattern_without_outliers_names_none(capsys):
    """Against false alarms: the shipped example has no height the robust model calls contamination."""
    code, out, _ = _run(["fit-hairs", EXAMPLE, "--omega2", "1000", "--json"])
    assert code == 0 and json.loads(out)["outliers"] == []


# ------------------------------------------------------------------ every option of every command in a range


#: Arguments that make each command run on small, shipped data, so that one option is the only change.
BASE = {
    "fit-hairs": [EXAMPLE, "--omega2", "1000"],
    "fit-drops": [DROPS, "--fem", FEM],
    "predict": ["--G", "40", "--omega2", "1000", "--fem", FEM],
    "fem-threshold": ["--kH", "2", "--maxh", "0.4", "--rtol", "1e-3"],
}
#: options whose value replaces another (the base's omega2 must go)
_REPLACES = {"--g-eff": "--omega2", "--target-alpha-tilde": "--omega2", "--target-median-h-mm": "--omega2"}


def _numeric_options():
    sub = next(a for a in build_parser()._actions if a.choices and "fit-hairs" in a.choices)
    for command in BASE:
        for action in sub.choices[command]._actions:
            if action.option_strings and action.type is not None and action.type is not str:
                yield command, action.option_strings[-1]


def _argv(command, option, value):
    argv = list(BASE[command])
    for drop in {option, _REPLACES.get(option)} - {None}:
        if drop in argv:
            i = argv.index(drop)
            del argv[i:i + 2]
    return [command, *argv, option, value]


@pytest.mark.slow
@pytest.mark.parametrize("command, option", list(_numeric_options()))
@pytest.mark.parametrize("value", ["1e-308", "1e308"])
def test_every_numeric_option_at_an_extreme_gives_a_named_refusal_or_a_finite_answer(command, option, value):
    """Principle over every numeric option of fit-hairs, fit-drops, predict and fem-threshold: a finite but absurd
    value (1e-308, 1e308) ends in exit 2 with a one-line message, or exit 0 with no inf or NaN in the answer;
    never a traceback. Before: IndexError (--rel-err 1e-308), OverflowError (--kH 1e-308), ZeroDivisionError
    (--maxh 1e-308), G inf (--omega2 1e308), an interval with a negative alpha~ (--level 1e-8)."""
    code, out, err = _run(_argv(command, option, value))
    assert code in (0, 2) and "Traceback" not in err, err[-2000:]
    if code == 0:
        assert "inf" not in out.lower() and "nan" not in out.lower(), out
    else:
        assert err.strip()


def test_a_height_beyond_any_hair_is_refused_with_its_row(tmp_path):
    """--lc-mm 1e-308 in a library call (l_c 1e-308 m): heights of 1e305 l_c, where Eq. 3's inverse overflows (before:
    a root finder's 'f(a) and f(b) must have different signs'). Refused by the reader, naming file and row."""
    from rtgel.measurements import MeasurementError

    with pytest.raises(MeasurementError, match=r"example_hairs\.csv, row 1 .*is above 1e\+09 l_c"):
        read_heights(EXAMPLE, lc_m=1e-308)


@pytest.mark.parametrize("argv, words", [
    (["fit-hairs", EXAMPLE, "--level", "1e-8"], "argument --level: must be a number in [0.5, 1)"),
    (["fit-hairs", EXAMPLE, "--omega2", "1e308"], "argument --omega2"),
    (["fit-hairs", EXAMPLE, "--lc-mm", "1e-308"], "argument --lc-mm"),
    (["fit-hairs", EXAMPLE, "--beta", "1"], "argument --beta"),
    (["fit-drops", DROPS, "--fem", FEM, "--rel-err", "1e-308"], "argument --rel-err"),
    (["fit-drops", DROPS, "--fem", FEM, "--rel-err", "2"], "argument --rel-err: must be a number in [1e-06, 1)"),
    (["fit-drops", DROPS, "--fem", FEM, "--omega2", "900"], "has omega2_rpm per row: leave out --omega2"),
    (["fem-threshold", "--kH", "1e-308"], "--kH must lie in [0.01, 500]"),
    (["fem-threshold", "--kH", "1e308"], "--kH must lie in [0.01, 500]"),
    (["fem-threshold", "--kH", "2", "--maxh", "1e-308"], "--maxh 1e-308 would mesh the cell with more than 1e308 dofs"),
    (["fem-threshold", "--kH", "2", "--maxh", "0.001"], "dofs, beyond the dense inertia count"),
    (["fem-threshold", "--kH", "2", "--rtol", "1e-300"], "--rtol must lie in [1e-10, 1)"),
])
def test_the_issues_options_are_refused_by_name(argv, words):
    """The issue's cases, each before any fit or mesh: exit 2 and the option named."""
    code, _, err = _run(argv)
    assert code == 2 and words in err and "Traceback" not in err


@pytest.mark.parametrize("members, words", [
    ([9], "needs at least two drops and two alphas"),
    ([7, 8, 9], "smallest drop is h0/l_c = 2, above 0.408, the 0.5% quantile of the drops"),
])
def test_an_fem_family_that_cannot_interpolate_or_misses_the_small_drops_is_refused(tmp_path, members, words):
    """One drop (before: IndexError traceback) or a family from h0/l_c = 2 up (before: the small drops took the
    stretch of the smallest member, a mode of 1.1 mm above a median of 0.49 mm). The reference: the drops'
    log-normal LN(0.034, 0.36) has its 0.5% quantile at 0.408 l_c."""
    import xarray as xr

    path = tmp_path / "family.nc"
    with xr.open_dataset(FEM) as ds:
        ds.isel(h0_over_lc=members).to_netcdf(path)
    code, _, err = _run(["predict", "--G", "24.7", "--target-alpha-tilde", "1.5", "--fem", str(path)])
    assert code == 2 and words in err and "Traceback" not in err


def test_an_fem_family_short_of_the_cut_gives_no_fem_heights(tmp_path):
    """predict with an FEM family whose largest drop is h0/l_c = 1 (below the cut 2.1528): the larger drops have
    no FEM stretch. Before: exit 0 with FEM heights of the clamped surface (or NaN), no note. Now the target is
    refused and the forward design says Eq. 3 only, with the reason."""
    import xarray as xr

    short = tmp_path / "short.nc"
    with xr.open_dataset(FEM) as ds:
        ds.isel(h0_over_lc=slice(0, 4)).to_netcdf(short)
    code, _, err = _run(["predict", "--G", "24.7", "--target-alpha-tilde", "1.5", "--fem", str(short)])
    assert code == 2 and "largest drop is h0/l_c = 1, below the cut" in err
    code, out, _ = _run(["predict", "--G", "24.7", "--omega2", "700", "--fem", str(short), "--json"])
    r = json.loads(out)
    assert code == 0 and r["fem"] is None and "below the cut" in r["fem_note"] and r["heights_model"] == "eq3"


@pytest.mark.slow
def test_workflow_refuses_the_bound_as_fig4c_s_answer(tmp_path):
    """fit.alpha_tilde_bounds [0.5, 1.0] on fig4c (true alpha~ 6.36). Before: exit 0 and alpha~ = 1 [0.333, 1] as the
    result, no note. Now the fit_G job fails with the reason in words, and no G dataset or table is left."""
    from conftest import run_snakemake, tiny_config

    cfg = tiny_config()
    cfg["fit"].update(use_fem=False, alpha_tilde_bounds=[0.5, 1.0])
    target = "results/fits/G_synthetic_fig4c_vps8.nc"
    proc = run_snakemake(tmp_path, cfg, target, check=False)
    logs = "".join(p.read_text() for p in (tmp_path / "results" / "logs").glob("fit_G*"))
    assert proc.returncode != 0 and not (tmp_path / target).exists()
    assert not (tmp_path / "results/fits/G_synthetic_fig4c_vps8.csv").exists()
    assert "upper search bound 1" in proc.stderr + proc.stdout + logs


# ------------------------------------------------------------------ an interval that is the hull of several


def _as_hull(pf):
    """pf with its Eq. 3 fit's interval flagged as the hull of a Wilks set of more than one interval."""
    import dataclasses

    return dataclasses.replace(pf, fits={**pf.fits, "eq3": dataclasses.replace(pf.fits["eq3"], ci_disconnected=True)})


def test_an_interval_that_is_a_hull_says_so_in_dataset_table_and_cli(monkeypatch):
    """Principle 1 (an answer says how far to trust it): a Wilks set of more than one interval
    (tests/test_fit_stability.py finds one on an analytic profile) is reported as a hull by the fit_G dataset
    (a 0/1 variable), the summary rows of alpha~ and G, and fit-hairs' text and JSON; one interval is not."""
    from rtgel.fits import HULL_NOTE
    from rtgel.stats import robust_fits

    pf = fit_pattern(read_heights(EXAMPLE, lc_m=LC_M), 0.29, LC_M, 10.0, 1070.0)
    for fit, flag in ((pf, 0), (_as_hull(pf), 1)):
        ds, rows = pattern_tables("mine", fit, "value")
        assert int(ds["alpha_tilde_eq3_interval_disconnected"]) == flag
        notes = [r["note"] for r in rows if r["fit"] == "eq3" and r["quantity"] in ("alpha_tilde", "G")]
        assert len(notes) == 2 and all((HULL_NOTE in n) == bool(flag) for n in notes), notes

    argv = ["fit-hairs", EXAMPLE, "--omega2", "1000"]
    code, text, _ = _run(argv)
    assert code == 0 and "hull" not in text and json.loads(_run(argv + ["--json"])[1])["interval_disconnected"] is False
    real = robust_fits._profile_interval
    monkeypatch.setattr(robust_fits, "_profile_interval", lambda *a: real(*a)[:2] + (True,))
    code, text, _ = _run(argv)
    assert code == 0 and HULL_NOTE in text and "(hull: the Wilks set is more than one interval)" in text
    assert json.loads(_run(argv + ["--json"])[1])["interval_disconnected"] is True


def test_a_withheld_fit_is_no_hull():
    """A fit withheld for its search bound has no interval, so its hull flag is 0 beside the NaN interval."""
    ds, _ = pattern_tables("short", _as_hull(fit_pattern(_short_hairs(), 0.29, LC_M, 10.0, 1070.0)), "value")
    assert np.isnan(float(ds["alpha_tilde_eq3_low"])) and int(ds["alpha_tilde_eq3_interval_disconnected"]) == 0


# ------------------------------------------------------------------ an estimate on a cliff of the likelihood


class _EndsBeforeItsReach(stats.Eq3Transform):
    """Eq. 3 that gives no density beyond alpha~ = end while claiming the whole range (max_alpha_tilde inf):
    the kind of defect a FEM surface with a curve cut short inside its stencil had, which put 4D's
    FEM-surface estimate on such a cliff (docs/physics.md#transform)."""

    def __init__(self, end):
        super().__init__(0.29)
        self.end = end

    def forward(self, x, alpha_tilde):
        return super().forward(x, alpha_tilde) if alpha_tilde <= self.end else np.full(np.shape(x), np.nan)

    def inverse(self, y, alpha_tilde, cut=None):
        if alpha_tilde > self.end:
            return np.full(np.shape(y), np.nan), np.full(np.shape(y), np.nan)
        return super().inverse(y, alpha_tilde, cut)


def _cliff_pattern(end):
    """380 hairs of Eq. 3 at alpha~ = 6 (the paper's log-normal and cut) fitted with _EndsBeforeItsReach(end)."""
    import dataclasses

    x = stats.TruncatedLogNormal(stats.PAPER_MU, stats.PAPER_SIGMA, stats.DEFAULT_CUT).rvs(380, np.random.default_rng(3))
    y = stats.Eq3Transform(0.29).forward(x, 6.0)
    pf = fit_pattern(y, 0.29, LC_M, 10.0, 1070.0)
    transform = _EndsBeforeItsReach(end)
    fit = stats.fit_alpha_tilde_robust(y, transform, mu=stats.PAPER_MU, sigma=stats.PAPER_SIGMA, cut=stats.DEFAULT_CUT, measurement_error=None)
    return dataclasses.replace(pf, fits={"eq3": fit}, transforms={"eq3": transform})


def test_an_estimate_on_a_cliff_of_the_likelihood_is_refused():
    """Principle 1: a model that stops giving the heights a density at alpha~ = 4, inside the search bounds,
    while the heights want 6, leaves the maximiser at 4.0000 with an interval ending there; that is the
    model's end, not the heights' answer (the log-likelihood falls by ~2000 just beyond it). Refused with
    the words, and written as NaN with them; the same transform ending at 8, beyond the maximum, is a
    regular fit (the probe reads a smooth maximum, ~1e-5 below it)."""
    pf = _cliff_pattern(4.0)
    assert pf.fits["eq3"].alpha_tilde == pytest.approx(4.0, rel=1e-4)  # what was reported as an estimate
    problem = estimate_problem(pf)
    assert problem and "cliff of the likelihood" in problem, problem
    ds, rows = pattern_tables("cliff", pf, "value")
    assert np.isnan(float(ds["alpha_tilde_eq3"])) and "cliff" in ds.attrs["no_estimate_eq3"]
    regular = _cliff_pattern(8.0)
    assert estimate_problem(regular) is None
    assert regular.fits["eq3"].ci_low < 6.0 < regular.fits["eq3"].ci_high
