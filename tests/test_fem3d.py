"""The 3D wedge of the hexagonal cell (rtgel.fem3d): geometry, constraints, and the axisymmetric limit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import run_snakemake
from rtgel.fem.cell import CELL_RADIUS, FILM_HEIGHT
from rtgel.pendant import pendant_drop

#: A coarse wedge (about 8k dofs, seconds per curve) for the tests; the default mesh is 4x finer.
COARSE = dict(h_drop_rel=0.2, h_min=0.05, h_max=0.3, h_film=0.4)


@pytest.fixture(scope="module")
def drop():
    return pendant_drop(1.0, 101)


def _spec():
    from rtgel.fem3d.wedge import WedgeSpec

    return WedgeSpec(**COARSE)


@pytest.mark.slow
@pytest.mark.parametrize("outer", ["hexagon", "circle"])
def test_wedge_volume_is_a_twelfth_of_the_cell(drop, outer):
    """Reference: elementary geometry. The wedge is 1/12 of the cell: the film (the hexagon of
    apothem a, area 2 sqrt(3) a^2, or the circle, pi a^2, times the film height) plus the drop
    (its volume from the Young-Laplace integration, rtgel.pendant). The mesh's volume (curved P2
    elements) agrees to the profile spline's accuracy; every named wall is present."""
    import ngsolve as ng

    from rtgel.fem3d.wedge import build_wedge

    wedge = build_wedge(drop.r, drop.z, outer, spec=_spec())
    a = CELL_RADIUS
    area = 2 * math.sqrt(3) * a * a if outer == "hexagon" else math.pi * a * a
    expected = (area * FILM_HEIGHT + drop.volume) / 12
    assert ng.Integrate(ng.CF(1.0) * ng.dx, wedge.mesh) == pytest.approx(expected, rel=2e-4)
    assert {"base", "sym0", "sym30", "outer", "surface"} <= set(wedge.mesh.GetBoundaries())


@pytest.fixture(scope="module")
def circle_curve(drop):
    """The circle wedge's curve to alpha = 2 on the coarse mesh, with its problem."""
    from rtgel.fem.continuation import continuation
    from rtgel.fem3d.model import WedgeCell
    from rtgel.fem3d.wedge import build_wedge

    problem = WedgeCell(build_wedge(drop.r, drop.z, "circle", spec=_spec()))
    return continuation(problem, [0.0, 1.0, 2.0]), problem


@pytest.mark.slow
def test_circle_wedge_reproduces_the_axisymmetric_stretch(drop, circle_curve):
    """Reference: the axisymmetric model (rtgel.fem, Taylor-Hood, its default mesh), which solves the
    same problem in the circular cell exactly by symmetry. The coarse wedge's discretisation error
    measured 1.1e-4 at alpha = 2 (and 4e-5 at alpha = 6 on the default wedge mesh); the tolerance 5e-4
    leaves room for meshing differences, while a lost wall constraint changes lambda by percents."""
    from rtgel.fem.curves import solve_drop

    curve, _ = circle_curve
    axi = solve_drop(drop.r, drop.z, [0.0, 1.0, 2.0], element="taylor_hood")
    assert curve.message == "all requested alphas reached"
    np.testing.assert_allclose(curve.array("stretch"), axi.stretch.values, rtol=5e-4)
    assert curve.array("stretch")[-1] > 1.15  # the load did stretch the drop


@pytest.mark.slow
@pytest.mark.parametrize("law, parameter", [("mooney_rivlin", {"c2_ratio": 0.2}), ("gent", {"J_m": 20.0})])
def test_circle_wedge_reproduces_the_axisymmetric_stretch_of_each_law(drop, circle_curve, law, parameter):
    """Reference: the axisymmetric model under the same law (rtgel.fem.material), whose invariants come
    from the hoop stretch where the wedge's come from the 3D gradient. As for the neo-Hookean law the
    coarse wedge agrees to 5e-4 at alpha <= 2, while the law moves lambda(2) away from the
    neo-Hookean wedge's by more than that (axisymmetric, measured: Mooney-Rivlin c2_ratio = 0.2
    +0.44%, Gent J_m = 20 -0.075%)."""
    from rtgel.fem.continuation import continuation
    from rtgel.fem.curves import solve_drop
    from rtgel.fem.material import Material
    from rtgel.fem3d.model import WedgeCell
    from rtgel.fem3d.wedge import build_wedge

    material = Material(law, **parameter)
    curve = continuation(WedgeCell(build_wedge(drop.r, drop.z, "circle", spec=_spec()), material=material), [0.0, 1.0, 2.0])
    axi = solve_drop(drop.r, drop.z, [0.0, 1.0, 2.0], element="taylor_hood", material=material)
    assert curve.message == "all requested alphas reached" and axi.attrs["material_law"] == law
    np.testing.assert_allclose(curve.array("stretch"), axi.stretch.values, rtol=5e-4)
    neo_hookean = circle_curve[0].array("stretch")[-1]
    assert abs(curve.array("stretch")[-1] / neo_hookean - 1) > 5e-4


@pytest.mark.slow
def test_check_under_another_law_set_in_the_config_agrees_with_the_axisymmetric_model_under_it(tiny):
    """Reference: the hexagonal cell's axisymmetry (docs/physics.md#the-hexagonal-cell-in-3d: the hexagon
    changes lambda by < 0.01% up to alpha = 6, so lambda_hex = lambda_axi to the 3D model's own error),
    under the Mooney-Rivlin law c2_ratio = 0.2 set as fem3d.material and taken the rule's way
    (rtgel.config.fem3d_params, fem3d_check_settings, check_dataset). On the coarse wedge at alpha <= 2,
    |lambda_hex / lambda_axi - 1| measured 3.4e-4 (hexagon - circle 2.1e-4, circle - axisymmetric
    1.2e-4), within the tolerance 5e-4 of the neo-Hookean check above; the law moves lambda_axi(2) from
    the neo-Hookean model's by +0.44%, so a wedge or a reference left neo-Hookean fails."""
    from rtgel.config import fem3d_check_settings, fem3d_params
    from rtgel.config_values import apply_schema
    from rtgel.fem.curves import alpha_grid, solve_drop
    from rtgel.fem3d.check import check_dataset

    tiny["fem3d"].update(h0_over_lc=[1.0], alpha_max=2.0, alpha_step=1.0, mesh=dict(COARSE),
                         material={"law": "mooney_rivlin", "c2_ratio": 0.2})
    apply_schema(tiny)
    cfg, shapes = fem3d_params(tiny), tiny["shapes"]
    drops = []
    for h0 in cfg["h0_over_lc"]:  # as scripts/fem3d_axisymmetry.py
        drop = pendant_drop(h0, shapes["n_profile_points"], shapes["rtol"])
        drops.append((float(h0), drop.r, drop.z))
    ds = check_dataset(drops, alpha_grid(cfg["alpha_max"], cfg["alpha_step"]), **fem3d_check_settings(cfg))
    assert ds.attrs["material_law"] == "mooney_rivlin" and ds.attrs["material_c2_ratio"] == 0.2  # the value as written
    assert "Mooney-Rivlin" in ds.attrs["formulation"] and "Mooney-Rivlin" in ds.attrs["formulation_axi"]
    assert np.all(ds.status_hexagon.values == 0) and np.all(ds.status_axi.values == 0)
    np.testing.assert_allclose(ds.stretch_hex.values, ds.stretch_axi.values, rtol=5e-4)
    _, r, z = drops[0]
    neo_hookean = solve_drop(r, z, ds.alpha.values, element="taylor_hood", film_height=cfg["film_height"])
    assert ds.stretch_axi.values[0, -1] / neo_hookean.stretch.values[-1] - 1 > 3e-3


@pytest.mark.slow
def test_walls_hold_and_volume_is_conserved(circle_curve):
    """Reference: the boundary conditions and incompressibility. The symmetry walls' normal
    displacement is the penalty's slip, traction / 1e7 (below 1e-5 l_c at alpha = 2, against a tip
    displacement of 0.17 l_c); the cell's volume is conserved, integral of (det F - 1) ~ 0 (the mixed
    form tests det F = 1 against the continuous pressures, so the total holds to solver tolerance)."""
    curve, problem = circle_curve
    assert problem.tip_displacement() > 0.1
    assert problem.wall_normal_displacement() < 1e-5
    assert np.max(np.abs(curve.array("volume_change"))) < 1e-7


@pytest.mark.workflow
@pytest.mark.slow
def test_rule_writes_the_check_and_its_figure(tmp_path, tiny):
    """Reference: the dataset contract (rtgel.datasets.check_metadata: units and long names) and the
    identity relative_difference = stretch_hex / stretch_axi - 1; the job log has one line per alpha
    step of each of its three curves; without fem3d.material the check runs fem.material's law (the
    shipped neo-Hookean one) and says so."""
    from rtgel.datasets import check_metadata, read_dataset

    run_snakemake(tmp_path, tiny, "results/figures/axisymmetry_check.png")
    ds = read_dataset(tmp_path / "results/fem3d/lambda_alpha_hex.nc")
    check_metadata(ds)
    assert ds.stretch_hex.dims == ("h0_over_lc", "alpha")
    np.testing.assert_allclose(ds.relative_difference, ds.stretch_hex / ds.stretch_axi - 1)
    assert np.all(ds.stretch_hex.values[:, -1] > 1.0)
    assert "material" not in tiny["fem3d"] and ds.attrs["material_law"] == tiny["fem"]["material"]["law"] == "neo_hookean"
    log = (tmp_path / "results/logs/fem3d_axisymmetry.log").read_text()
    assert log.count("alpha 1: lambda") == 3
    assert (tmp_path / "results/figures/axisymmetry_check.csv").stat().st_size > 0
