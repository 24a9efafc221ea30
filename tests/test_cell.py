"""The unit cell of the drop lattice (rtgel.fem.cell): geometry, boundaries, mesh."""

import numpy as np
import pytest

ng = pytest.importorskip("ngsolve")

from rtgel.fem.cell import CELL_RADIUS, FILM_HEIGHT, MeshSpec, cylinder_cell, drop_cell
from rtgel.pendant import pendant_drop

COARSE = MeshSpec(maxh_rel=0.3, maxh_max=0.4, refine_foot=0.5, refine_tip=0.5)


@pytest.fixture(scope="module")
def drop():
    return pendant_drop(1.0, n_points=101)


def test_cell_constants():
    """The paper's cell: film 0.05 l_c, radius pi sqrt(2) l_c (half the wavelength 2 pi sqrt(2) l_c)."""
    assert FILM_HEIGHT == 0.05  # exact by construction: the constant is the literal 0.05 (paper: 0.05 l_c)
    assert CELL_RADIUS == pytest.approx(np.pi * np.sqrt(2), rel=1e-15)


def test_named_boundaries_and_points(drop):
    """Every boundary carries one of the names the solver's boundary conditions refer to."""
    cell = drop_cell(drop, spec=COARSE)
    assert set(cell.mesh.GetBoundaries()) == {"base", "axis", "outer", "surface"}
    assert {"tip", "edge", "foot"} <= set(cell.mesh.GetBBoundaries())


def test_cell_volume_matches_the_shape_integration(drop):
    """The meshed (curved, order 2) cell's volume 2 pi * integral of r equals the drop volume of
    the independent ODE integration (rtgel.pendant) plus the film cylinder pi R^2 H."""
    cell = drop_cell(drop, spec=COARSE)
    volume = 2 * np.pi * ng.Integrate(ng.x * ng.dx, cell.mesh)
    expected = drop.volume + np.pi * CELL_RADIUS**2 * FILM_HEIGHT
    assert volume == pytest.approx(expected, rel=2e-5)


def test_boundary_lengths(drop):
    """Axis length h0 + film; base and outer side the cell radius and the film height."""
    mesh = drop_cell(drop, spec=COARSE).mesh
    length = lambda name: ng.Integrate(ng.CF(1) * ng.ds(name), mesh)
    assert length("axis") == pytest.approx(drop.h0 + FILM_HEIGHT, rel=1e-10)
    assert length("base") == pytest.approx(CELL_RADIUS, rel=1e-10)
    assert length("outer") == pytest.approx(FILM_HEIGHT, rel=1e-10)
    arc = drop.arc_length + (CELL_RADIUS - drop.r_foot)
    assert length("surface") == pytest.approx(arc, rel=1e-5)


def test_refinement_makes_finer_meshes(drop):
    """MeshSpec.refined divides the element size: more elements, same geometry."""
    n1 = drop_cell(drop, spec=COARSE).mesh.ne
    n2 = drop_cell(drop, spec=COARSE.refined(2)).mesh.ne
    assert n2 > 2 * n1


def test_foot_outside_the_cell_is_refused(drop):
    with pytest.raises(ValueError, match="foot radius"):
        drop_cell(drop, radius=0.5 * drop.r_foot, spec=COARSE)


def test_cylinder_cell():
    cell = cylinder_cell(0.1, 2.0, maxh=0.05)
    assert set(cell.mesh.GetBoundaries()) == {"base", "axis", "surface"}
    assert ng.Integrate(ng.x * ng.dx, cell.mesh) == pytest.approx(0.1**2 / 2 * 2.0, rel=1e-12)


def test_root_zone_refines_only_the_root(drop):
    """The root-zone size field adds elements inside r <= root_zone_r h0, z <= root_zone_z h0 and
    leaves the geometry alone: the cell volume still matches the independent ODE integration
    (rtgel.pendant) plus the film cylinder, as in test_cell_volume_matches_the_shape_integration."""
    import dataclasses

    zoned = dataclasses.replace(COARSE, root_zone_r=0.8, root_zone_z=0.3, refine_root_zone=0.25)
    plain, fine = drop_cell(drop, spec=COARSE).mesh, drop_cell(drop, spec=zoned).mesh

    def count_inside(mesh):
        n = 0
        for el in mesh.Elements(ng.VOL):
            c = np.mean([mesh.vertices[v.nr].point for v in el.vertices], axis=0)
            n += c[0] <= 0.8 * drop.h0 and c[1] <= 0.3 * drop.h0
        return n

    assert count_inside(fine) > 1.5 * count_inside(plain)
    volume = 2 * np.pi * ng.Integrate(ng.x * ng.dx, fine)
    assert volume == pytest.approx(drop.volume + np.pi * CELL_RADIUS**2 * FILM_HEIGHT, rel=2e-5)


def _edges_inside(mesh, r_max, z_max):
    """Longest edge of each element whose centroid lies in r <= r_max, z <= z_max, and of the others."""
    inside, outside = [], []
    for el in mesh.Elements(ng.VOL):
        p = np.array([mesh.vertices[v.nr].point for v in el.vertices])
        longest = max(np.linalg.norm(p[i] - p[j]) for i, j in ((0, 1), (1, 2), (2, 0)))
        c = p.mean(axis=0)
        (inside if c[0] <= r_max and c[1] <= z_max else outside).append(longest)
    return np.array(inside), np.array(outside)


def test_base_zone_meshes_the_film_under_the_hair_at_its_size(drop):
    """The base zone (sizes in l_c, not relative to h0) gives the film and the drop's base in
    r <= base_zone_r, z <= base_zone_z elements of about base_zone_h (netgen's restriction is the
    edge length it aims at: the median longest edge within 1.3 h, none beyond 2 h), while elsewhere
    the coarse spec's sizes stay; and it leaves the geometry alone: the cell volume still matches the independent ODE
    integration (rtgel.pendant) plus the film cylinder."""
    import dataclasses

    zoned = dataclasses.replace(COARSE, base_zone_r=1.0, base_zone_z=0.05, base_zone_h=0.02)
    fine = drop_cell(drop, spec=zoned).mesh
    inside, outside = _edges_inside(fine, 0.9, 0.04)
    plain_inside, _ = _edges_inside(drop_cell(drop, spec=COARSE).mesh, 0.9, 0.04)
    assert np.median(inside) <= 1.3 * 0.02 and inside.max() <= 2 * 0.02, (np.median(inside), inside.max())
    assert np.median(plain_inside) > 2 * 0.02  # the coarse spec alone does not mesh it that fine
    assert np.median(outside) > 3 * 0.02  # the zone is local
    volume = 2 * np.pi * ng.Integrate(ng.x * ng.dx, fine)
    assert volume == pytest.approx(drop.volume + np.pi * CELL_RADIUS**2 * FILM_HEIGHT, rel=2e-5)


def test_base_zone_off_leaves_the_mesh_as_it_was(drop):
    """base_zone_r = 0 (config.yaml's default) is the mesh without the zone, vertex for vertex."""
    import dataclasses

    off = dataclasses.replace(COARSE, base_zone_r=0.0, base_zone_z=0.05, base_zone_h=0.02)
    a, b = drop_cell(drop, spec=COARSE).mesh, drop_cell(drop, spec=off).mesh
    assert a.nv == b.nv and a.ne == b.ne
    pa = np.array([v.point for v in a.vertices])
    pb = np.array([v.point for v in b.vertices])
    # the same meshing call in one process; a tolerance all the same, far below any element size
    np.testing.assert_allclose(pa, pb, rtol=0, atol=1e-12)
