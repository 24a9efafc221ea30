"""The workflow end to end on a tiny config, in a temporary folder."""

import numpy as np
import pytest

from conftest import run_snakemake
from rtgel import pendant
from rtgel.datasets import read_dataset

pytestmark = [pytest.mark.workflow, pytest.mark.slow]


def test_figures_from_scratch_then_nothing_to_do(tmp_path, tiny):
    """`snakemake figures` builds the shape dataset and figure; a second run has nothing to do."""
    run_snakemake(tmp_path, tiny, "figures")
    shapes = read_dataset(tmp_path / "results/shapes/shapes.nc")
    assert list(shapes.h0_over_lc.values) == pytest.approx(tiny["shapes"]["h0_over_lc"])
    # the stored drop is the library's drop: an independent recomputation
    drop = pendant.pendant_drop(1.0, n_points=tiny["shapes"]["n_profile_points"])
    assert np.allclose(shapes.z.sel(h0_over_lc=1.0, method="nearest"), drop.z, atol=1e-9)
    assert shapes.attrs["generating_rule"] == "shapes"
    for ext, magic in (("pdf", b"%PDF"), ("png", b"\x89PNG")):
        path = tmp_path / f"results/figures/shape_family.{ext}"
        assert path.read_bytes()[:4] == magic
    again = run_snakemake(tmp_path, tiny, "-n", "figures")
    assert "Nothing to be done" in again.stdout + again.stderr
