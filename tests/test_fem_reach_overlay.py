"""configs/fem_reach.yaml, the overlay that takes the FEM to alpha = 20 (docs/physics.md#the-base-zone):
its discretisation (the order-3 element, the coarser drop mesh, the base zone) is mesh-converged where
the continuation starts. Its reach, cost and convergence along the whole curve are measured in the
docs (benchmarks/fem_reach.py), too long for the suite.

h0 = l_c, a short alpha grid without refinement, one thread.
"""

import pytest

ng = pytest.importorskip("ngsolve")

from conftest import ROOT, overlaid_config  # noqa: E402
from rtgel.config import solve_drop_settings  # noqa: E402
from rtgel.fem.curves import alpha_grid, solve_drop  # noqa: E402
from rtgel.pendant import pendant_drop  # noqa: E402

pytestmark = [pytest.mark.usefixtures("one_ngsolve_thread"), pytest.mark.slow]


def overlay_fem():
    """config.yaml's fem section with configs/fem_reach.yaml merged over it, as --configfile merges it."""
    return overlaid_config(ROOT / "configs" / "fem_reach.yaml")["fem"]


def test_the_overlay_is_mesh_converged_at_small_alpha():
    """Mesh convergence (independent of the overlay's own mesh): lambda(alpha = 2) on the overlay's mesh
    and on the same mesh with every element size halved (MeshSpec.refined(2), the base zone's too)
    agree to 2e-5 (measured at h0 = 1.5 l_c: 7e-6 at alpha = 4, 2.6e-5 at alpha = 8; at alpha = 2 the
    strain is smaller), where config.yaml's order-2 element on its own mesh is 1.5e-4 off at alpha = 4."""
    settings = solve_drop_settings(overlay_fem(), adapt=False)
    drop = pendant_drop(1.0, n_points=101)
    lam = []
    for spec in (settings["spec"], settings["spec"].refined(2)):
        ds = solve_drop(drop.r, drop.z, alpha_grid(2.0, 0.5), [], **{**settings, "spec": spec})
        assert int(ds.status.sel(alpha=2.0)) == 0, ds.attrs["message"]
        lam.append(float(ds.stretch.sel(alpha=2.0)))
    assert lam[0] == pytest.approx(lam[1], rel=2e-5), lam
    assert lam[0] > 1.05  # the drop is stretched: alpha = 2 is no trivial state
