"""The FEM stage of the workflow (rules fem, fem_collect, figure_lambda_alpha) on a tiny config."""

import numpy as np
import pytest

from conftest import run_snakemake
from rtgel.fem.curves import STATUS_CONVERGED, alpha_grid, solve_drop
from rtgel.config import shape_keys, solve_drop_settings
from rtgel import pendant
from rtgel.datasets import read_dataset

pytestmark = [pytest.mark.workflow, pytest.mark.slow]


def test_fem_stage(tmp_path, tiny):
    """One job per drop, then the family dataset and Fig. 3. The stored curve equals an
    independent library run on the same drop, and the dataset carries every diagnostic."""
    run_snakemake(tmp_path, tiny, "results/figures/lambda_alpha.png")
    keys = shape_keys(tiny["shapes"])
    for key in keys:
        assert (tmp_path / f"results/fem/curves/{key}.nc").exists()
    fem = read_dataset(tmp_path / "results/fem/lambda_alpha.nc")
    assert fem.attrs["generating_rule"] == "fem_collect"
    assert list(fem.h0_over_lc.values) == pytest.approx(sorted(tiny["shapes"]["h0_over_lc"]))
    cfg = tiny["fem"]
    alphas = alpha_grid(cfg["alpha_max"], cfg["alpha_step"])
    assert list(fem.alpha.values) == pytest.approx(list(alphas))
    for name in ("stretch", "tip_height", "status", "past_limit_point", "newton_iterations", "residual", "volume_change", "beta"):
        assert name in fem
    assert np.all(fem.status.values == STATUS_CONVERGED)
    assert np.all(np.abs(fem.volume_change.values) < 1e-8)
    assert fem.surface_r.dims == ("h0_over_lc", "alpha_saved", "surface_point")
    assert np.all(np.isfinite(fem.surface_two_w.values))
    # padding of the per-drop meshes: -1 triangles beyond each drop's own count
    for k, n in enumerate(fem.n_triangles.values):
        assert np.all(fem.triangles.values[k, :n] >= 0) and np.all(fem.triangles.values[k, n:] == -1)
    drop = pendant.pendant_drop(1.0, n_points=tiny["shapes"]["n_profile_points"])
    # every setting the job takes (scripts/fem_curve.py), so that the two runs solve the same problem
    ref = solve_drop(drop.r, drop.z, alphas, [], **solve_drop_settings(cfg))
    got = fem.stretch.sel(h0_over_lc=1.0, method="nearest").values
    assert np.allclose(got, ref.stretch.values, atol=1e-9)
    assert (tmp_path / "results/figures/lambda_alpha.pdf").read_bytes()[:4] == b"%PDF"
    again = run_snakemake(tmp_path, tiny, "-n", "results/fem/lambda_alpha.nc")
    assert "Nothing to be done" in again.stdout + again.stderr


def test_shape_keys():
    """Job keys are known before the shapes exist: one per configured height, 'limit' for the fold."""
    assert shape_keys({"h0_over_lc": [1.0, 0.5, 1.0], "include_stability_limit": True}) == ["h0.5", "h1", "limit"]
