"""The sensitivity stage (workflow/rules/sensitivity.smk): the FEM family under variants of `fem`.

The variants' settings are the main `fem` section with overrides merged in (rtgel.config.variant_fem),
checked at start-up as the main section is; the stage writes one family dataset per variant with the
main family's variables (validity, stop reasons) and says which variant and law made it.
"""

from __future__ import annotations

import copy

import pytest

from conftest import run_snakemake
from conftest import tiny_config as _tiny_config
from rtgel.config import check_config, sensitivity_keys, sensitivity_variants, variant_fem
from rtgel.config_values import apply_schema


def _variants(*variants):
    cfg = _tiny_config()
    cfg["sensitivity"]["variants"] = list(variants)
    return cfg


def start_up(cfg):
    """What the Snakefile does with a config before any job: the schema with defaults, the cross-checks."""
    apply_schema(cfg)
    check_config(cfg)


def test_overrides_merge_key_by_key_and_a_law_replaces_the_whole_material():
    """A mesh override keeps the other mesh sizes; another law does not inherit the old law's
    parameter (a Mooney-Rivlin variant of a Gent main section has no J_m); the main section is
    left as it was."""
    cfg = _variants({"name": "fine", "fem": {"mesh": {"maxh_rel": 0.1}}},
                    {"name": "mr", "fem": {"material": {"law": "mooney_rivlin", "c2_ratio": 0.2}}})
    cfg["fem"]["material"] = {"law": "gent", "J_m": 20.0}
    before = copy.deepcopy(cfg["fem"])
    fine = variant_fem(cfg, "fine")
    assert fine["mesh"] == {**before["mesh"], "maxh_rel": 0.1}
    assert variant_fem(cfg, "mr")["material"] == {"law": "mooney_rivlin", "c2_ratio": 0.2}
    assert cfg["fem"] == before
    assert sensitivity_variants(cfg) == ["fine", "mr"] and sensitivity_keys(cfg) == ["h1"]
    start_up(cfg)


def test_the_shipped_variants_pass_start_up():
    """The shipped config's variants (film x 1/2 and x 2, cell radius x 0.9 and x 1.25, Gent J_m = 20 and
    50, Mooney-Rivlin c2_ratio = 0.2) pass the checks of the main section."""
    from conftest import load_config

    cfg = load_config()
    start_up(cfg)
    assert len(sensitivity_variants(cfg)) == 7


@pytest.mark.parametrize("edit, words", [
    (lambda c: c["sensitivity"].update(variants=[{"name": "a", "fem": {"film_height": -1.0}}]),
     ["sensitivity.variants[0].fem.film_height", "refused"]),
    (lambda c: c["sensitivity"].update(variants=[{"name": "a", "fem": {"material": {"law": "gent"}}}]),
     ["sensitivity.variants[0] (a)", "fem.material.J_m is required"]),
    (lambda c: c["sensitivity"].update(variants=[{"name": "a", "fem": {"alpha_step": 0.3}}]),
     ["sensitivity.variants[0] (a)", "fem.alpha_max"]),
    (lambda c: c["sensitivity"].update(variants=[{"name": "a", "fem": {"threads": 2}}]),
     ["sensitivity.variants[0].fem", "threads"]),
    (lambda c: c["sensitivity"].update(variants=[{"name": "a", "fem": {"film_height": 0.1}}, {"name": "A", "fem": {"film_height": 0.2}}]),
     ["sensitivity.variants", "differ only in case"]),
    (lambda c: c["sensitivity"].update(variants=[{"name": "a/b", "fem": {"film_height": 0.1}}]),
     ["sensitivity.variants[0].name", "pattern"]),
    (lambda c: c["sensitivity"].update(h0_over_lc=[0.7]),
     ["sensitivity.h0_over_lc[0] = 0.7", "shapes.h0_over_lc"]),
    # names the error budget's own entries and the figure's default curve take
    (lambda c: c["sensitivity"].update(variants=[{"name": "Statistical", "fem": {"film_height": 0.1}}]),
     ["sensitivity.variants", "['Statistical']", "taken"]),
    (lambda c: c["sensitivity"].update(variants=[{"name": "default", "fem": {"film_height": 0.1}}]),
     ["sensitivity.variants", "['default']", "taken"]),
    (lambda c: c["plotting"].update(sensitivity={"h0_over_lc": 0.5}),
     ["plotting.sensitivity.h0_over_lc = 0.5", "sensitivity.h0_over_lc"]),
])
def test_bad_variants_are_refused_at_start_up_naming_the_key(edit, words):
    """A variant is checked as the main fem section is (schema, job sizes, cross-checks), named by
    its place in the list; its drops must be in the shape family."""
    cfg = _tiny_config()
    edit(cfg)
    with pytest.raises(ValueError) as info:
        start_up(cfg)
    assert all(w in str(info.value) for w in words), str(info.value)


@pytest.mark.workflow
@pytest.mark.slow
def test_the_stage_writes_each_variant_family_like_the_main_one(tmp_path, tiny):
    """Reference: the main family's dataset. The tiny Gent variant's family has the same variables
    (the validity and stop information among them), names its variant and law, and stretches the
    drop less than the neo-Hookean main family at the last alpha (Gent stiffens); `figures` plans no
    job of the stage."""
    from rtgel.datasets import read_dataset

    run_snakemake(tmp_path, tiny, "sensitivity", "results/fem/lambda_alpha.nc")
    main = read_dataset(tmp_path / "results/fem/lambda_alpha.nc")
    variant = read_dataset(tmp_path / "results/sensitivity/lambda_alpha_gent_20.nc")
    assert set(variant.data_vars) == set(main.data_vars)
    assert variant.attrs["sensitivity_variant"] == "gent_20" and variant.attrs["material_law"] == "gent"
    assert float(variant.attrs["material_J_m"]) == pytest.approx(20.0, rel=1e-12)  # the configured value, echoed
    # h0 as the shape integration found it: 1 to round-off
    assert "stop_reason" in variant and variant.h0_over_lc.values == pytest.approx([1.0], abs=1e-9)
    lam_main = float(main.stretch.sel(h0_over_lc=1.0, method="nearest").isel(alpha=-1))
    lam_gent = float(variant.stretch.isel(h0_over_lc=0, alpha=-1))
    assert 1.0 < lam_gent < lam_main
    dry = run_snakemake(tmp_path, tiny, "-n", "figures")
    assert "sensitivity" not in dry.stdout
    assert "error_budget" not in dry.stdout


@pytest.mark.workflow
@pytest.mark.slow
def test_the_stage_budgets_every_pattern_and_says_why_an_entry_has_no_number(tmp_path, tiny):
    """Every hair pattern gets every entry (the statistical interval, the other beta, Eq. 3 against the FEM
    surface, each variant). The tiny FEM surfaces (alpha <= 2) reach no pattern of the shipped config
    (alpha~ 1.93 and more: the largest drops need alpha ~ 4), so their entries have no number and say so,
    while the Eq. 3 entries have one: the statistical interval brackets 0, and beta moves G by
    beta_fem/beta_shapes - 1 (Eq. 3 sees only beta alpha~, tests/test_error_budget.py)."""
    import numpy as np
    import pandas as pd

    from rtgel.datasets import read_dataset

    run_snakemake(tmp_path, tiny, "sensitivity")
    table = pd.read_csv(tmp_path / "results/sensitivity/error_budget.csv")
    patterns = [f"synthetic_{p}" for p in tiny["synthetic"]["patterns"]]
    assert table.dataset.unique().tolist() == patterns
    for _, rows in table.groupby("dataset"):
        assert rows.entry.tolist() == ["statistical", "beta_fem", "eq3", "gent_20"]
        assert rows.source.tolist() == ["statistical", "beta", "eq3_vs_fem", "fem.material"]
    stat = table[table.entry == "statistical"]
    assert (stat.delta_G_low_percent < 0).all() and (stat.delta_G_high_percent > 0).all()
    assert stat.note.str.contains("Eq. 3 fit").all()
    beta = read_dataset(tmp_path / "results/fits/beta.nc")
    expected = 100 * (float(beta.beta_fem_ref) / float(beta.beta_shapes_ref) - 1)
    assert table[table.entry == "beta_fem"].delta_G_low_percent.to_numpy() == pytest.approx(expected, abs=0.05)
    fem_rows = table[table.entry.isin(["eq3", "gent_20"])]
    assert fem_rows.delta_G_low_percent.isna().all()
    assert fem_rows.note.str.match(r"no (result|reference): no FEM-surface fit: the pattern needs the FEM surface beyond").all()
    ds = read_dataset(tmp_path / "results/sensitivity/error_budget.nc")
    assert ds.pattern_name.values.tolist() == patterns
    assert np.array_equal(np.isnan(ds.delta_G_low_percent.values), ds.status.values != 0)  # a G without its reference has no dG/G
    curves = pd.read_csv(tmp_path / "results/figures/sensitivity.csv")
    assert curves.curve.unique().tolist() == ["default", "gent_20"]
    bars = pd.read_csv(tmp_path / "results/figures/error_budget.csv")
    assert set(bars.source) == {"statistical", "beta"}
