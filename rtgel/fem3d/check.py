"""lambda_hex(alpha) against lambda_axi(alpha): what the circular cell costs (paper Figs. 2-3).

For each drop: the axisymmetric curve (rtgel.fem.curves.solve_drop, Taylor-Hood on its default mesh),
and the 3D wedge (rtgel.fem3d.model) with the hexagon's edge and, as the verification on a mesh of
the same resolution, with the circle. The hexagon against the circle isolates the cell's shape (the
meshes share their drop and core sizes, so their discretisation errors cancel); the circle against
the axisymmetric curve is the 3D model's own error. The film's uneven deflection is u_z of the film
surface at the hexagon's corner against its edge midpoint, and just outside the foot at 30 against
0 degrees. The hexagon's deformed surface with 2W/G at the largest alpha goes along for the figure.
All three curves take the same elastic law (rtgel.fem.material; the workflow's fem3d.material, or
fem.material where that is absent: rtgel.config.fem3d_material_section), so the check is of the
axisymmetric model under the law it runs.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from rtgel.datasets import MISSING_REASON
from rtgel.fem.continuation import STATUS_FLAG_MEANINGS, continuation
from rtgel.fem.curves import STRETCH_DEFINITION, solve_drop
from rtgel.fem.material import Material
from rtgel.fem.newton import DIRECT_SOLVERS

from .model import WEDGE_NEWTON, WedgeCell
from .wedge import OUTER_KINDS, build_wedge

log = logging.getLogger(__name__)

#: The film points whose u_z is recorded along the hexagon's curve (WedgeCell.displacement_at).
FILM_POINTS = ("edge", "corner", "foot_0", "foot_30")


def wedge_curve(r, z, outer, alphas, spec=None, newton=None, settings=None, film_height=None, material=None):
    """The wedge's curve through `alphas`, the film's u_z at FILM_POINTS, the surface at the last alpha;
    `material` the elastic law (rtgel.fem.material; None: neo-Hookean)."""
    import ngsolve as ng

    kw = {} if film_height is None else {"film_height": film_height}
    wedge = build_wedge(r, z, outer, spec=spec, **kw)
    problem = WedgeCell(wedge, newton, material=material)
    film = np.full((len(FILM_POINTS), len(alphas)), np.nan)
    surface = {}

    def on_save(pb, alpha):
        k = int(np.argmin(abs(np.asarray(alphas) - alpha)))
        film[:, k] = [pb.displacement_at(name)[2] for name in FILM_POINTS]
        surface.update(deformed_surface(pb), alpha=alpha)

    t0, c0 = time.perf_counter(), time.process_time()
    with ng.TaskManager():
        curve = continuation(problem, alphas, settings, save_alphas=alphas, on_save=on_save)
    log.info("%s wedge (%s), h0/l_c = %.6g: %d dofs, %s; %d factorisations, %.1f s wall, %.1f s CPU",
             outer, problem.material.name, problem.h0, problem.fes.ndof, curve.message, curve.factorisations,
             time.perf_counter() - t0, time.process_time() - c0)
    return curve, problem, film, surface


def deformed_surface(problem):
    """Vertices of the wedge's boundary triangles, deformed, with 2W/G there (a P1 interpolant)."""
    import ngsolve as ng

    mesh = problem.cell.mesh
    tris = np.array([[v.nr for v in el.vertices] for el in mesh.Elements(ng.BND)], dtype=np.int64)
    used = np.unique(tris)
    p1 = ng.GridFunction(ng.H1(mesh, order=1))
    p1.Set(problem.energy_density_2W())
    ref = np.array([v.point for v in mesh.vertices])[used]
    u = np.stack([c.vec.FV().NumPy()[: mesh.nv][used] for c in problem.u.components], axis=1)
    renumber = np.full(mesh.nv, -1, np.int64)
    renumber[used] = np.arange(len(used))
    return dict(xyz=ref + u, two_w=p1.vec.FV().NumPy()[: mesh.nv][used].copy(), triangles=renumber[tris])


def drop_check(r, z, alphas, spec=None, newton=None, settings=None, film_height=None, material=None):
    """One drop's lambda_axi, lambda_circle, lambda_hex over `alphas`, with the film's deflection; the
    wedges and their axisymmetric reference under the same elastic law `material` (None: neo-Hookean)."""
    alphas = np.asarray(alphas, float)
    axi = solve_drop(r, z, alphas, newton=newton, settings=settings, film_height=film_height, element="taylor_hood",
                     material=material)
    out = {"stretch_axi": axi.stretch.values, "status_axi": axi.status.values, "n_dofs_axi": int(axi.n_dofs),
           "formulation_axi": axi.attrs["formulation"]}
    for outer in OUTER_KINDS:
        curve, problem, film, surface = wedge_curve(r, z, outer, alphas, spec, newton, settings, film_height, material)
        out[f"stretch_{outer}"] = curve.array("stretch")
        out[f"status_{outer}"] = curve.array("status")
        out[f"volume_change_{outer}"] = curve.array("volume_change")
        out[f"n_dofs_{outer}"] = problem.fes.ndof
        out[f"factorisations_{outer}"] = curve.factorisations
        out[f"wall_slip_{outer}"] = problem.wall_normal_displacement()
        if outer == "hexagon":
            out["film"], out["surface"] = film, surface
    return out


def _pad(a, n, fill):
    return np.concatenate([a, np.full((n - len(a),) + a.shape[1:], fill, dtype=a.dtype)])


def check_dataset(drops, alphas, spec=None, newton=None, settings=None, film_height=None, material=None):
    """The dataset over h0_over_lc and alpha; `drops` are (h0, r, z) with profiles tip to foot;
    `material` the elastic law of the wedges and of their axisymmetric reference (rtgel.fem.material;
    None: neo-Hookean), named in the dataset's material attributes."""
    import xarray as xr

    material = material or Material()
    drops = sorted(drops, key=lambda d: d[0])
    runs = [drop_check(r, z, alphas, spec, newton, settings, film_height, material) for _, r, z in drops]
    h0 = np.array([d[0] for d in drops], float)
    D, one, lc = ("h0_over_lc", "alpha"), "1", "in units of the capillary length l_c"

    def stack(key):
        return np.stack([run[key] for run in runs])

    hexa, circ, axi = stack("stretch_hexagon"), stack("stretch_circle"), stack("stretch_axi")
    status_attrs = {"units": one, "flag_values": np.array([0, 1, 2], np.int8), "flag_meanings": STATUS_FLAG_MEANINGS}
    data = {
        "stretch_hex": (D, hexa, {"units": one, "long_name": "stretch lambda of the hexagonal cell (3D wedge)", "definition": STRETCH_DEFINITION}),
        "stretch_axi": (D, axi, {"units": one, "long_name": "stretch lambda of the axisymmetric (circular) cell", "definition": STRETCH_DEFINITION}),
        "stretch_circle": (D, circ, {"units": one, "long_name": "stretch lambda of the circular cell by the 3D wedge (verification)"}),
        "relative_difference": (D, hexa / axi - 1, {"units": one, "long_name": "lambda_hex / lambda_axi - 1"}),
        "relative_difference_hex_circle": (D, hexa / circ - 1, {"units": one, "long_name": "lambda_hex / lambda_circle - 1 (3D wedges on meshes of the same resolution)"}),
        "relative_error_circle": (D, circ / axi - 1, {"units": one, "long_name": "lambda_circle / lambda_axi - 1 (the 3D model's discretisation error)"}),
    }
    for kind in ("axi", "hexagon", "circle"):
        data[f"status_{kind}"] = (D, stack(f"status_{kind}").astype(np.int8), {**status_attrs, "long_name": f"solution status of the {kind} curve"})
    for kind in ("hexagon", "circle"):
        data[f"volume_change_{kind}"] = (D, stack(f"volume_change_{kind}"), {"units": one, "long_name": f"relative volume change of the {kind} wedge, integral of (det F - 1) / volume"})
        data[f"n_dofs_{kind}"] = ("h0_over_lc", stack(f"n_dofs_{kind}").astype(np.int32), {"units": one, "long_name": f"degrees of freedom of the {kind} wedge (P2/P1)"})
        data[f"factorisations_{kind}"] = ("h0_over_lc", stack(f"factorisations_{kind}").astype(np.int32), {"units": one, "long_name": f"Jacobian factorisations of the {kind} curve"})
        data[f"wall_slip_{kind}"] = ("h0_over_lc", stack(f"wall_slip_{kind}"), {"units": one, "comment": lc, "long_name": f"largest normal displacement on the symmetry walls of the {kind} wedge at the last alpha"})
    data["n_dofs_axi"] = ("h0_over_lc", stack("n_dofs_axi").astype(np.int32), {"units": one, "long_name": "degrees of freedom of the axisymmetric cell"})
    film = stack("film")
    names = {"edge": "the edge midpoint (r = a)", "corner": "the hexagon's corner", "foot_0": "r = 1.05 r_foot at 0 degrees (towards the edge midpoint)", "foot_30": "r = 1.05 r_foot at 30 degrees (towards the corner)"}
    for i, key in enumerate(FILM_POINTS):
        data[f"film_uz_{key}"] = (D, film[:, i], {"units": one, "comment": lc, "long_name": f"u_z of the film surface of the hexagonal cell at {names[key]}"})
    for name, kinds in ANCILLARY_STATUS.items():  # a NaN on the alpha grid: the status of its curves says why
        data[name][2]["ancillary_variables"] = " ".join(f"status_{k}" for k in kinds)
    data.update(_surface_variables(runs))
    coords = {
        "h0_over_lc": ("h0_over_lc", h0, {"units": one, "long_name": "drop height h0 / l_c"}),
        "alpha": ("alpha", alphas, {"units": one, "long_name": "alpha = rho g_eff h0 / G (Eq. 1)"}),
    }
    attrs = {
        "title": "3D check of the axisymmetric cell: lambda(alpha) of the hexagonal unit cell of the drop lattice against the circular one",
        "source": f"NGSolve 3D incompressible {material.name} Taylor-Hood P2/P1 on the 30-degree wedge of the hexagonal cell, "
                  "and the axisymmetric model (rtgel.fem) with Taylor-Hood on its default mesh",
        "formulation": f"3D incompressible {material.name}, Taylor-Hood P2/P1, wall normals held by a penalty, "
                       f"Newton + {DIRECT_SOLVERS[(newton or WEDGE_NEWTON).direct_solver]}",
        "formulation_axi": runs[0]["formulation_axi"],
        **material.attrs(),
        "stretch_definition": STRETCH_DEFINITION,
        "length_unit": "capillary length l_c",
        "stress_unit": "shear modulus G",
        "cell_apothem_lc": float(np.pi * np.sqrt(2.0)),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


#: The curves each per-alpha value is made of, whose status flags say why it is NaN where it is.
ANCILLARY_STATUS = {
    "stretch_hex": ("hexagon",), "stretch_axi": ("axi",), "stretch_circle": ("circle",),
    "relative_difference": ("hexagon", "axi"), "relative_difference_hex_circle": ("hexagon", "circle"),
    "relative_error_circle": ("circle", "axi"), "volume_change_hexagon": ("hexagon",), "volume_change_circle": ("circle",),
    **{f"film_uz_{key}": ("hexagon",) for key in FILM_POINTS},
}


def _surface_variables(runs):
    """The hexagon wedge's deformed boundary at its last solved alpha, padded over the drops."""
    nv = max(len(run["surface"].get("xyz", ())) for run in runs)
    nt = max(len(run["surface"].get("triangles", ())) for run in runs)
    xyz = np.stack([_pad(np.asarray(run["surface"].get("xyz", np.zeros((0, 3)))), nv, np.nan) for run in runs])
    two_w = np.stack([_pad(np.asarray(run["surface"].get("two_w", np.zeros(0))), nv, np.nan) for run in runs])
    tris = np.stack([_pad(np.asarray(run["surface"].get("triangles", np.zeros((0, 3), np.int64))), nt, -1) for run in runs])
    alpha = np.array([run["surface"].get("alpha", np.nan) for run in runs])
    one, lc = "1", "in units of the capillary length l_c"
    V, T = ("h0_over_lc", "surface_vertex"), ("h0_over_lc", "surface_triangle", "corner")
    pad = {MISSING_REASON: "NaN beyond this drop's boundary vertices: padding (the drops' meshes differ in size)"}
    out = {f"surface_{c}": (V, xyz[..., i], {"units": one, "comment": lc, "long_name": f"deformed {c} of the hexagonal wedge's boundary vertex at alpha_surface", **pad}) for i, c in enumerate("xyz")}
    out["surface_two_w"] = (V, two_w, {"units": one, "long_name": "strain-energy density 2W/G at the boundary vertex (P1 interpolant)", "coordinates": "surface_x surface_y surface_z", **pad})
    out["surface_triangles"] = (T, tris.astype(np.int32), {"units": one, "long_name": "boundary triangles as surface_vertex indices (-1: padding)", "_FillValue": np.int32(-1), MISSING_REASON: "-1: padding beyond this drop's boundary triangles"})
    out["alpha_surface"] = ("h0_over_lc", alpha, {"units": one, "long_name": "alpha of the saved deformed surface (the largest solved)"})
    return out
