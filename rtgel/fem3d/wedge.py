"""The 30-degree wedge of the hexagonal unit cell of the drop lattice, as a netgen.occ solid.

The drops sit on a triangular lattice of nearest-neighbour distance 2 pi sqrt(2) l_c (the liquid
instability's wavelength, paper Materials and Methods); the Wigner-Seitz cell of one drop is a
hexagon of apothem a = pi sqrt(2) l_c, which the axisymmetric model (rtgel.fem.cell) replaces by
the circle of radius a. The hexagon's mirror planes cut it into 12 wedges of 30 degrees between the
centre, an edge midpoint and a vertex; one wedge with zero normal displacement on its three side
planes is the whole cell (docs/physics.md#the-hexagonal-cell-in-3d).

Coordinates in l_c: z along the drop's axis (z = 0 the film surface, the tip at (0, 0, h0), the
bonded base at z = -film_height), the edge midpoint of the hexagon along +x at (a, 0, 0), its vertex at
(a, a tan 30, 0). The drop's (r, z) profile face is revolved about z over 30 degrees; for the
hexagon it is revolved out beyond the circumradius and cut by the edge plane x = a; for the
circle (the axisymmetric cell's wedge, the verification case) it ends at r = a. Film and drop are
one solid.

Named faces: ``base`` (bonded), ``sym0`` (the plane y = 0 through the edge midpoint), ``sym30`` (the
plane at 30 degrees through the vertex), ``outer`` (x = a for the hexagon, r = a for the circle),
``surface`` (free: film top and drop). Mesh sizes: ``h_drop`` in the drop, finer ``h_core`` in the
drop's core near the axis and the base (where lambda's accuracy is decided: the hair's root),
``h_foot`` along the foot circle, ``h_film`` on the film far from the drop.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from rtgel.fem.cell import CELL_RADIUS, FILM_HEIGHT

#: Outer boundaries of the wedge: the hexagon's edge plane or the axisymmetric cell's circle.
OUTER_KINDS = ("hexagon", "circle")
WEDGE_ANGLE_DEG = 30.0
_TAN30 = float(np.tan(np.radians(WEDGE_ANGLE_DEG)))


@dataclass(frozen=True)
class WedgeSpec:
    """Mesh resolution of the wedge (lengths in l_c unless relative to h0).

    h_drop_rel: element size in the drop relative to h0, clipped to [h_min, h_max];
    core_r, core_z: the core region r <= core_r h0, z <= core_z h0 (above the base) gets h_core_rel
    times the drop's size; h_foot_rel: size at the foot circle relative to the drop's; h_film: size
    of the film far from the drop; order: displacement order (pressure order - 1) and curving order.
    """

    h_drop_rel: float = 0.1
    h_min: float = 0.025
    h_max: float = 0.15
    h_core_rel: float = 0.5
    core_r: float = 0.35
    core_z: float = 0.4
    h_foot_rel: float = 0.5
    h_film: float = 0.2
    order: int = 2

    def refined(self, factor: float) -> "WedgeSpec":
        """The same spec with every element size divided by `factor` (the mesh check)."""
        d = asdict(self)
        for k in ("h_drop_rel", "h_min", "h_max", "h_film"):
            d[k] /= factor
        return WedgeSpec(**d)

    def h_drop(self, h0: float) -> float:
        return min(self.h_max, max(self.h_min, self.h_drop_rel * h0))


@dataclass
class Wedge:
    """A meshed wedge with its reference geometry (lengths in l_c)."""

    mesh: object
    outer: str
    h0: float
    film_height: float
    apothem: float
    r_foot: float
    spec: WedgeSpec

    @property
    def tip(self):
        return (0.0, 0.0, self.h0)

    @property
    def edge(self):
        """The film surface at the edge midpoint (r = a, the axisymmetric cell's `edge`)."""
        return (self.apothem, 0.0, 0.0)

    @property
    def corner(self):
        """The film surface at the wedge's 30-degree side: the hexagon's vertex, or r = a on the circle."""
        if self.outer == "hexagon":
            return (self.apothem, self.apothem * _TAN30, 0.0)
        return _polar(self.apothem, WEDGE_ANGLE_DEG)

    def foot(self, phi_deg: float):
        """The film surface just outside the foot (r = 1.05 r_foot) at the azimuth phi_deg."""
        return _polar(1.05 * self.r_foot, phi_deg)


def _polar(r, phi_deg):
    phi = np.radians(phi_deg)
    return (float(r * np.cos(phi)), float(r * np.sin(phi)), 0.0)


def _profile_face(r, z, film_height, r_out):
    """The (r, z) cell face in the plane y = 0: film out to r_out, drop profile (tip to foot)."""
    from netgen.occ import Face, Pnt, Segment, SplineApproximation, Wire

    H, h0, r_foot = film_height, float(z[0]), float(r[-1])
    profile = SplineApproximation([Pnt(float(a), 0, float(b)) for a, b in zip(r[::-1], z[::-1])], tol=1e-7)
    return Face(Wire([
        Segment(Pnt(0, 0, -H), Pnt(r_out, 0, -H)),
        Segment(Pnt(r_out, 0, -H), Pnt(r_out, 0, 0)),
        Segment(Pnt(r_out, 0, 0), Pnt(r_foot, 0, 0)),
        profile,
        Segment(Pnt(0, 0, h0), Pnt(0, 0, -H)),
    ]))


def _name_faces(solid, film_height):
    """Name the solid's faces by their centres (OCC keeps no names through revolve and cut)."""
    H = film_height
    for f in solid.faces:
        x, y, zc = f.center[0], f.center[1], f.center[2]
        if abs(zc + H) < 1e-9:
            f.name = "base"
        elif -H + 1e-9 < zc < -1e-9:
            f.name = "outer"
        elif abs(y) < 1e-9:
            f.name = "sym0"
        elif abs(y - _TAN30 * x) < 1e-7:
            f.name = "sym30"
        else:
            f.name = "surface"


def wedge_solid(r, z, outer="hexagon", film_height=FILM_HEIGHT, apothem=CELL_RADIUS):
    """The wedge as an OCC solid from a drop profile r, z ordered tip (r = 0) to foot (z = 0)."""
    from netgen.occ import Axis, Box, Pnt, Z

    if outer not in OUTER_KINDS:
        raise ValueError(f"unknown outer boundary {outer!r}: one of {OUTER_KINDS}")
    r, z = np.asarray(r, float), np.asarray(z, float)
    if not (r[0] == 0.0 and abs(z[-1]) < 1e-12 and 0 < r[-1] < apothem):
        raise ValueError("the profile must run from the tip on the axis to a foot inside the cell")
    circumradius = apothem / np.cos(np.radians(WEDGE_ANGLE_DEG))
    r_out = apothem if outer == "circle" else 1.05 * circumradius
    solid = _profile_face(r, z, film_height, r_out).Revolve(Axis((0, 0, 0), Z), WEDGE_ANGLE_DEG)
    if outer == "hexagon":
        top = float(z[0]) + 1.0
        solid = solid * Box(Pnt(-1, -1, -film_height - 1), Pnt(apothem, circumradius + 1, top))
    _name_faces(solid, film_height)
    return solid


def _meshing_parameters(h0, r_foot, film_height, spec: WedgeSpec):
    """Global size h_film; the drop, its core and the foot circle restricted to their sizes."""
    from netgen.meshing import MeshingParameters

    h = spec.h_drop(h0)
    mp = MeshingParameters(maxh=spec.h_film, grading=0.3)
    angles = np.radians(np.linspace(0.0, WEDGE_ANGLE_DEG, 4))

    def restrict_disc(rmax, zmin, zmax, size):
        # points on a polar grid at spacing `size` cover the region (the grading extends it)
        for rr in np.linspace(0.0, rmax, max(2, int(np.ceil(rmax / size)) + 1)):
            n_phi = max(2, int(np.ceil(rr * np.radians(WEDGE_ANGLE_DEG) / size)) + 1)
            for phi in np.linspace(0.0, np.radians(WEDGE_ANGLE_DEG), n_phi):
                for zz in np.linspace(zmin, zmax, max(2, int(np.ceil((zmax - zmin) / size)) + 1)):
                    mp.RestrictH(float(rr * np.cos(phi)), float(rr * np.sin(phi)), float(zz), float(size))

    restrict_disc(r_foot, 0.0, h0, h)
    restrict_disc(spec.core_r * h0, -film_height, spec.core_z * h0, spec.h_core_rel * h)
    foot = max(spec.h_foot_rel * h, film_height)
    for phi in angles:
        for dr in np.linspace(-2 * foot, 2 * foot, 5):
            rr = r_foot + dr
            mp.RestrictH(float(rr * np.cos(phi)), float(rr * np.sin(phi)), 0.0, float(foot))
    return mp


def build_wedge(r, z, outer="hexagon", film_height=FILM_HEIGHT, apothem=CELL_RADIUS, spec: WedgeSpec | None = None) -> Wedge:
    """Mesh the wedge of a drop profile (r, z tip to foot, l_c) with curved tetrahedra."""
    import ngsolve
    from netgen.occ import OCCGeometry

    spec = spec or WedgeSpec()
    solid = wedge_solid(r, z, outer, film_height, apothem)
    h0, r_foot = float(z[0]), float(r[-1])
    mesh = ngsolve.Mesh(OCCGeometry(solid).GenerateMesh(_meshing_parameters(h0, r_foot, film_height, spec)))
    mesh.Curve(spec.order)
    missing = {"base", "sym0", "sym30", "outer", "surface"} - set(mesh.GetBoundaries())
    if missing:
        raise RuntimeError(f"the wedge mesh lacks the boundaries {sorted(missing)}")
    return Wedge(mesh=mesh, outer=outer, h0=h0, film_height=film_height, apothem=apothem, r_foot=r_foot, spec=spec)
