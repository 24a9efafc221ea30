"""The axisymmetric unit cell of the drop lattice: one seed drop on its film (paper, Materials and Methods).

The paper's FEM geometry: the stress-free drop (Eq. 5 profile) sitting on a film of height 0.05 l_c,
out to the radius pi*sqrt(2) l_c (half the lattice wavelength 2 pi sqrt(2) l_c of the liquid
instability). Here it is built as a netgen.occ 2D face in the (r, z) half plane, lengths in l_c:

* r is the radial coordinate (the mesh's x), z the axial one (the mesh's y), z = 0 the film surface,
  the drop above it with its tip at (0, h0), the bonded base of the film at z = -film_height.
* Named boundaries: ``base`` (z = -film_height, bonded to the cylinder), ``axis`` (r = 0),
  ``outer`` (r = cell radius, symmetry with the neighbouring cells), ``surface`` (the free
  surface: the flat film top between the foot and the outer side plus the drop profile).
  Named points: ``tip`` (0, h0) and ``edge`` (cell radius, 0), where the stretch is read off.
* The profile is a smooth spline through the drop's points, so that curved (order > 1) elements
  follow it; the mesh is refined near the foot (strain concentrates where the profile meets the
  film) and near the tip, and the film gets at least ``film_layers`` elements across. Optionally a
  root zone (sizes relative to h0) and a base zone (the film and the drop's base under the hair, in
  l_c) get finer elements of their own.

Mesh sizes are relative: the element size in the drop is ``maxh_rel`` times the drop height h0
(capped by ``maxh_max``), so flat drops and tall drops get comparable resolution.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

#: Film height below the drops (l_c), from the paper's Materials and Methods.
FILM_HEIGHT = 0.05
#: Cell radius: half the lattice wavelength 2 pi sqrt(2) l_c of the liquid instability.
CELL_RADIUS = float(np.pi * np.sqrt(2.0))


@dataclass(frozen=True)
class MeshSpec:
    """Mesh resolution of the unit cell (lengths in l_c unless relative).

    maxh_rel: element size in the drop relative to h0, clipped to [maxh_min, maxh_max] (flat drops
    would otherwise get needlessly many elements along their wide, thin body);
    film_layers: elements across the film (sets the size on the film's edges);
    refine_foot, refine_tip, refine_root: size at the foot, the tip and the root (axis at the
    bonded base, where the stretched hair's weight concentrates) relative to the drop's element size;
    order: polynomial order of the displacement (pressure order - 1), also the geometry's curving order.
    """

    maxh_rel: float = 0.15
    maxh_max: float = 0.25
    maxh_min: float = 0.05
    film_layers: int = 1
    refine_foot: float = 0.3
    refine_tip: float = 0.5
    refine_root: float = 1.0
    order: int = 2
    #: the root zone, r <= root_zone_r * h0 and z <= root_zone_z * h0 above the bonded base (the
    #: hair's root, where the stretched drop's weight passes into the film and the strain
    #: concentrates at large alpha), gets elements of refine_root_zone times the drop's size,
    #: but never below root_zone_hmin (l_c); root_zone_r = 0 switches it off
    root_zone_r: float = 0.0
    root_zone_z: float = 0.0
    refine_root_zone: float = 1.0
    root_zone_hmin: float = 0.0
    #: the base zone, r <= base_zone_r and -film_height <= z <= base_zone_z (l_c, not relative to h0):
    #: the bonded film and the drop's base above it under the hair, where the film is drawn into the
    #: hair at large alpha with the bonded base held still (docs/physics.md#the-base-zone), gets
    #: elements of size base_zone_h (l_c); base_zone_r = 0 switches it off
    base_zone_r: float = 0.0
    base_zone_z: float = 0.0
    base_zone_h: float = 0.0

    def refined(self, factor: float) -> "MeshSpec":
        """The same spec with every element size divided by `factor` (for convergence studies)."""
        d = asdict(self)
        d["maxh_rel"] /= factor
        d["maxh_max"] /= factor
        d["maxh_min"] /= factor
        d["root_zone_hmin"] /= factor
        d["base_zone_h"] /= factor
        d["film_layers"] = max(1, int(round(self.film_layers * factor)))
        return MeshSpec(**d)


@dataclass
class Cell:
    """A meshed unit cell: the ngsolve mesh with its reference geometry (lengths in l_c)."""

    mesh: object
    h0: float
    film_height: float
    radius: float
    r_foot: float
    spec: MeshSpec
    profile_r: np.ndarray
    profile_z: np.ndarray

    @property
    def tip(self) -> tuple[float, float]:
        return (0.0, self.h0)

    @property
    def edge(self) -> tuple[float, float]:
        """The film surface at the outer side, the level the drop height is measured from."""
        return (self.radius, 0.0)


def cell_geometry(r, z, film_height=FILM_HEIGHT, radius=CELL_RADIUS, spec: MeshSpec | None = None):
    """The unit cell as a netgen OCCGeometry (dim 2) from a profile r, z ordered tip to foot.

    r[0] = 0, z[0] = h0 is the tip; r[-1] = r_foot, z[-1] = 0 is the foot on the film surface.
    """
    from netgen.occ import OCCGeometry, Face, Pnt, Segment, SplineApproximation, Wire

    spec = spec or MeshSpec()
    r = np.asarray(r, float)
    z = np.asarray(z, float)
    h0, r_foot = float(z[0]), float(r[-1])
    if not (r[0] == 0.0 and abs(z[-1]) < 1e-12):
        raise ValueError("the profile must run from the tip on the axis (r = 0) to the foot on the film (z = 0)")
    if not 0 < r_foot < radius:
        raise ValueError(f"the foot radius {r_foot} must lie inside the cell radius {radius}")
    h_drop = min(spec.maxh_max, max(spec.maxh_min, spec.maxh_rel * h0))
    h_film = min(h_drop, film_height / spec.film_layers)

    H = film_height
    base = Segment(Pnt(0, -H, 0), Pnt(radius, -H, 0))
    outer = Segment(Pnt(radius, -H, 0), Pnt(radius, 0, 0))
    film = Segment(Pnt(radius, 0, 0), Pnt(r_foot, 0, 0))
    profile = SplineApproximation([Pnt(float(a), float(b), 0) for a, b in zip(r[::-1], z[::-1])], tol=1e-7)
    axis = Segment(Pnt(0, h0, 0), Pnt(0, -H, 0))
    face = Face(Wire([base, outer, film, profile, axis]))
    # Names and sizes go on the face's own edges (the Wire copies its inputs), told apart by position.
    for e in face.edges:
        cx, cy = e.center[0], e.center[1]
        if abs(cy + H) < 1e-9:
            e.name, e.maxh = "base", h_film
        elif abs(cx - radius) < 1e-9:
            e.name, e.maxh = "outer", h_film
        elif abs(cx) < 1e-9:
            e.name, e.maxh = "axis", min(h_drop, max(h_film, 0.5 * h_drop))
        elif abs(cy) < 1e-9:
            e.name, e.maxh = "surface", h_film
        else:
            e.name, e.maxh = "surface", h_drop
    face.maxh = h_drop
    for v in face.vertices:
        p = v.p
        x, y = p[0], p[1]
        if abs(x) < 1e-12 and abs(y - h0) < 1e-12:
            v.name = "tip"
            v.maxh = spec.refine_tip * h_drop
        elif abs(x - r_foot) < 1e-12 and abs(y) < 1e-12:
            v.name = "foot"
            v.maxh = max(spec.refine_foot * h_drop, 0.5 * h_film)
        elif abs(x - radius) < 1e-12 and abs(y) < 1e-12:
            v.name = "edge"
        elif abs(x) < 1e-12 and abs(y + H) < 1e-12:
            # the hair's root: the whole drop's weight passes through the film under the axis
            v.name = "root"
            v.maxh = max(spec.refine_root * h_drop, h_film / 2)
    return OCCGeometry(face, dim=2), h_drop


def root_zone_size(h0, film_height, spec: MeshSpec):
    """(r_max, z_max, h) of the root zone's size restriction, or None when it is off."""
    if spec.root_zone_r <= 0 or spec.root_zone_z <= 0 or spec.refine_root_zone >= 1:
        return None
    h_drop = min(spec.maxh_max, max(spec.maxh_min, spec.maxh_rel * h0))
    h = max(spec.refine_root_zone * h_drop, spec.root_zone_hmin)
    return spec.root_zone_r * h0, spec.root_zone_z * h0, h


def base_zone_size(film_height, spec: MeshSpec):
    """(r_max, z_max, h) of the base zone's size restriction (l_c), or None when it is off."""
    if spec.base_zone_r <= 0 or spec.base_zone_h <= 0:
        return None
    return spec.base_zone_r, spec.base_zone_z, spec.base_zone_h


def meshing_parameters(h0, film_height, h_drop, spec: MeshSpec, grading=0.3):
    """Netgen meshing parameters: global size h_drop, and the local sizes of the root zone and the base zone."""
    from netgen.meshing import MeshingParameters

    mp = MeshingParameters(maxh=h_drop, grading=grading)
    for zone in (root_zone_size(h0, film_height, spec), base_zone_size(film_height, spec)):
        if zone is not None:
            r_max, z_max, h = zone
            # a grid of point restrictions at spacing h covers the rectangle (the grading extends it)
            for r in np.linspace(0.0, r_max, max(2, int(np.ceil(r_max / h)) + 1)):
                for z in np.linspace(-film_height, z_max, max(2, int(np.ceil((z_max + film_height) / h)) + 1)):
                    mp.RestrictH(float(r), float(z), 0.0, float(h))
    return mp


def build_cell(r, z, film_height=FILM_HEIGHT, radius=CELL_RADIUS, spec: MeshSpec | None = None) -> Cell:
    """Mesh the unit cell of a drop profile (r, z tip to foot, l_c) with curved elements."""
    import ngsolve

    spec = spec or MeshSpec()
    geo, h_drop = cell_geometry(r, z, film_height, radius, spec)
    mesh = ngsolve.Mesh(geo.GenerateMesh(meshing_parameters(float(z[0]), film_height, h_drop, spec)))
    mesh.Curve(spec.order)
    missing = {"base", "axis", "outer", "surface"} - set(mesh.GetBoundaries())
    if missing:
        raise RuntimeError(f"the cell mesh lacks the boundaries {sorted(missing)}")
    return Cell(
        mesh=mesh,
        h0=float(z[0]),
        film_height=film_height,
        radius=radius,
        r_foot=float(r[-1]),
        spec=spec,
        profile_r=np.asarray(r, float),
        profile_z=np.asarray(z, float),
    )


def drop_cell(drop, film_height=FILM_HEIGHT, radius=CELL_RADIUS, spec: MeshSpec | None = None) -> Cell:
    """The unit cell of a rtgel.pendant.PendantDrop."""
    return build_cell(drop.r, drop.z, film_height, radius, spec)


def cylinder_cell(radius: float, height: float, maxh: float, order: int = 2) -> Cell:
    """A solid cylinder (radius, height) bonded at its base z = 0: the verification case of a
    column hanging under its own weight. Boundaries: base (bonded), axis, surface (the free lateral
    side and top). Its 'tip' is the top centre; its 'edge' the base rim (u_z = 0 there), so the
    stretch is (height + u_z(top)) / height."""
    import ngsolve
    from netgen.occ import OCCGeometry, Rectangle, X, Y

    face = Rectangle(radius, height).Face()
    face.edges.Min(Y).name = "base"
    face.edges.Min(X).name = "axis"
    face.edges.Max(X).name = "surface"
    face.edges.Max(Y).name = "surface"
    spec = MeshSpec(maxh_rel=maxh / height, maxh_max=maxh, maxh_min=maxh, order=order)
    mesh = ngsolve.Mesh(OCCGeometry(face, dim=2).GenerateMesh(maxh=maxh))
    mesh.Curve(order)
    return Cell(
        mesh=mesh,
        h0=float(height),
        film_height=0.0,
        radius=float(radius),
        r_foot=float(radius),
        spec=spec,
        profile_r=np.array([0.0, radius]),
        profile_z=np.array([height, height]),
    )
