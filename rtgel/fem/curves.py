"""lambda(alpha) of one drop as a dataset, and the family's dataset (paper Figs. 2-3).

solve_drop meshes a drop's unit cell (rtgel.fem.cell), follows the load (rtgel.fem.continuation)
and writes the curve with its diagnostics and the deformed fields at a few alphas (Fig. 2B);
collect_curves stacks the per-drop datasets over h0/l_c (Fig. 3). Lengths in l_c, stresses in G;
the status codes are those of the curve points (rtgel.fem.continuation).
"""

from __future__ import annotations

import numpy as np

from .adapt import AdaptSettings, Refiner
from .cell import CELL_RADIUS, FILM_HEIGHT, build_cell
from .continuation import (  # noqa: F401  (the datasets' status codes, importable from here)
    STATUS_CONVERGED,
    STATUS_FLAG_MEANINGS,
    STATUS_NOT_REACHED,
    STATUS_PAST_LIMIT,
    ContinuationSettings,
    continuation,
)
from .material import Material
from .neohooke import SIGMA_M_ROUNDOFF, AxisPenalty, NeoHookeanCell
from .validity import STOP_REASONS
from .newton import DIRECT_SOLVERS, NewtonSettings

#: How lambda is defined, written into the datasets.
STRETCH_DEFINITION = (
    "lambda = h / h0 with h = h0 + u_z(tip) - u_z(film surface at the cell's outer side): the deformed "
    "height of the tip above the film around the drop"
)


def alpha_grid(alpha_max: float, alpha_step: float) -> np.ndarray:
    """The requested alphas 0, step, ..., alpha_max (alpha_max included)."""
    n = int(round(alpha_max / alpha_step))
    if n < 1 or abs(n * alpha_step - alpha_max) > 1e-9 * max(1.0, alpha_max):
        raise ValueError(f"alpha_max = {alpha_max} must be a positive multiple of alpha_step = {alpha_step}")
    return np.round(np.arange(n + 1) * alpha_step, 12)


def _surface_reference_points(cell, n_film: int = 21):
    """Reference free-surface points: the drop profile tip to foot, then the film to the edge."""
    film_r = np.linspace(cell.r_foot, cell.radius, n_film)[1:]
    r = np.concatenate([cell.profile_r, film_r])
    z = np.concatenate([cell.profile_z, np.zeros_like(film_r)])
    # inward normals of the surface traversed tip -> edge (the material lies to its right)
    tr, tz = np.gradient(r), np.gradient(z)
    norm = np.hypot(tr, tz)
    normal = np.stack([tz / norm, -tr / norm], axis=1)
    return r, z, normal


def solve_drop(
    r,
    z,
    alphas,
    save_alphas=(),
    spec=None,
    newton: NewtonSettings | None = None,
    settings: ContinuationSettings | None = None,
    film_height: float | None = None,
    radius: float | None = None,
    threads: int = 1,
    element: str = "taylor_hood",
    condense: bool = True,
    adapt: AdaptSettings | None = None,
    material: Material | None = None,
    axis_penalty: AxisPenalty | None = None,
):
    """lambda(alpha) of the drop with profile (r, z) (tip to foot, l_c) as an xarray Dataset.

    Builds the unit cell (rtgel.fem.cell), follows the load from alpha = 0 through `alphas`, and at
    the `save_alphas` records the deformed free surface, the deformed mesh and 2W/G (Fig. 2B).
    `film_height` and `radius` default to the paper's cell (FILM_HEIGHT, CELL_RADIUS);
    `threads` pins NGSolve's task manager to that many threads; `element` and `condense` choose the
    mixed element (rtgel.fem.neohooke.mixed_space); `adapt` the refinement inside the continuation
    (rtgel.fem.adapt; None: the mesh stays as built); `material` the elastic law (rtgel.fem.material;
    None: neo-Hookean), named in the dataset's material attributes; `axis_penalty` the consistent
    penalty on det F - 1 near the axis (rtgel.fem.neohooke.AxisPenalty; None: off). Fields and modes are reported at the first
    mesh's vertices, whatever the refinement.
    """
    import ngsolve as ng

    ng.SetNumThreads(int(threads))
    film_height = FILM_HEIGHT if film_height is None else film_height
    radius = CELL_RADIUS if radius is None else radius
    alphas = np.asarray(alphas, float)
    save_alphas = np.array(sorted(float(a) for a in save_alphas if np.any(np.isclose(alphas, a, atol=1e-12))))
    save_alphas = np.array([alphas[np.argmin(abs(alphas - a))] for a in save_alphas])
    with ng.TaskManager():
        cell = build_cell(r, z, film_height, radius, spec)
        problem = NeoHookeanCell(cell, newton, element, condense, material, axis_penalty)
        sr, sz, snormal = _surface_reference_points(cell)
        vr, vz, tris = problem.mesh_arrays()
        nsave = len(save_alphas)
        surf = np.full((3, nsave, len(sr)), np.nan)
        vert = np.full((3, nsave, len(vr)), np.nan)

        def on_save(pb, alpha):
            k = int(np.argmin(abs(save_alphas - alpha)))
            surf[:, k] = pb.fields(sr, sz, snormal)
            vert[:, k] = pb.fields(vr, vz)

        refiner = Refiner(adapt) if adapt is not None and adapt.enabled else None
        curve = continuation(problem, alphas, settings, save_alphas, on_save, refiner)
        ds = curve_dataset(curve, cell, problem, save_alphas, (sr, sz, surf), (vr, vz, tris, vert), spec, settings, newton)
        # the reasons for NaN and the integer sentinels, once every variable is there
        ds = declare_missing(ds.assign(refinement_variables(refiner, problem, len(tris))))
    # No timings in the dataset: identical inputs must give identical files (the job log has them).
    ds.attrs["adaptive_refinement"] = _adapt_description(adapt)
    return ds


def curve_dataset(curve, cell, problem, save_alphas, surface, vertices, spec, settings, newton):
    """The xarray Dataset of one drop's curve (see solve_drop); lengths in l_c, stresses in G."""
    import xarray as xr

    sr, (vr, _, tris, _) = surface[0], vertices
    h0 = curve.h0
    tracking = settings or ContinuationSettings()
    data = {**_point_variables(curve), **_field_variables(surface, vertices), **_summary_variables(curve, cell, problem)}
    mode = curve.unstable_mode if curve.unstable_mode is not None else np.full((len(vr), 2), np.nan)
    for k, axis in enumerate(("r", "z")):
        data[f"unstable_mode_{axis}"] = (("vertex",), np.asarray(mode)[:, k], {"units": "1", "long_name": f"{axis} component of the displacement mode where stability is lost (largest component 1; NaN: never)"})
    one = "1"
    coords = {
        "alpha": ("alpha", curve.alphas, {"units": one, "long_name": "alpha = rho g_eff h0 / G (Eq. 1)"}),
        "alpha_saved": ("alpha_saved", np.asarray(save_alphas, float), {"units": one, "long_name": "alpha at which fields are saved"}),
        "surface_point": ("surface_point", np.arange(len(sr)), {"units": one, "long_name": "free-surface point, tip (0) to foot, then film to the cell edge"}),
        "vertex": ("vertex", np.arange(len(vr)), {"units": one, "long_name": "mesh vertex"}),
        "triangle": ("triangle", np.arange(len(tris)), {"units": one, "long_name": "mesh triangle"}),
        "corner": ("corner", np.arange(3), {"units": one, "long_name": "triangle corner"}),
    }
    attrs = {
        "title": f"Axisymmetric FEM stretch curve lambda(alpha) of the seed drop h0/l_c = {h0:.6g} (paper Figs. 2-3)",
        "source": f"NGSolve axisymmetric incompressible {problem.material.name} finite elements with load continuation",
        "h0_over_lc": h0,
        "message": curve.message,
        "stop_reason": curve.stop_reason,
        "validity_rule": "valid: converged and every sampled det F in [1/%g, %g]" % (tracking.j_factor, tracking.j_factor),
        "cavitation_stress_G": tracking.cavitation_stress,
        "stretch_definition": STRETCH_DEFINITION,
        "length_unit": "capillary length l_c",
        "stress_unit": "shear modulus G",
        "film_height_lc": cell.film_height,
        "cell_radius_lc": cell.radius,
        "formulation": "axisymmetric incompressible %s, %s, Newton + %s" % (
            problem.material.name, problem.formulation_description, DIRECT_SOLVERS[problem.newton_settings.direct_solver]),
        **problem.material.attrs(),
        "continuation_steps": curve.steps,
        "continuation_failed_steps": curve.failed_steps,
        "continuation_tip_steps": curve.tip_steps,
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


#: Why a summary value of a curve is NaN, in words (rtgel.datasets.MISSING_REASON).
SUMMARY_MISSING = {
    "limit_alpha": "NaN: the curve passed no load maximum",
    "alpha_unstable": "NaN: no loss of stability found on the states checked",
    "critical_ratio": "NaN: the curve did not end where the solver could not continue from a stable state",
    "alpha_cavitation": "NaN: the largest mean stress stayed below the cavitation limit 5G/2",
    "cavitation_r": "NaN: the largest mean stress stayed below the cavitation limit 5G/2",
    "cavitation_z": "NaN: the largest mean stress stayed below the cavitation limit 5G/2",
    "unstable_mode_r": "NaN: no loss of stability found (alpha_unstable is NaN)",
    "unstable_mode_z": "NaN: no loss of stability found (alpha_unstable is NaN)",
}

#: The sentinel of the integer arrays, declared as their _FillValue, and what it means.
INTEGER_FILL = {
    "triangles": (-1, "padding beyond this mesh's triangles"),
    "negative_eigenvalues": (-1, "not checked at this alpha (the inertia is counted at every few points and at the end)"),
    "mesh_dofs": (-1, "not solved at this alpha (status)"),
    "mesh_refinements": (-1, "not solved at this alpha (status)"),
    "refinement_marked": (-1, "padding, the drop had fewer refinements"),
    "refinement_dofs": (-1, "padding, the drop had fewer refinements"),
    "refinement_elements": (-1, "padding, the drop had fewer refinements"),
    "refined_elements": (-1, "padding beyond the first mesh's triangles"),
}


def declare_missing(ds):
    """Say why every NaN of a curve dataset stands where it does, and declare the integer sentinels as
    _FillValue (docs/design.md#datasets): a per-alpha value refers to its `status` (not reached, past a
    load maximum), a saved field is NaN at a saved alpha the continuation did not reach, a summary value
    has its reason in SUMMARY_MISSING. Works on one curve and on the collected family."""
    from ..datasets import MISSING_REASON

    for name, var in ds.data_vars.items():
        if name in INTEGER_FILL:
            fill, meaning = INTEGER_FILL[name]
            var.attrs.update({"_FillValue": np.int32(fill), MISSING_REASON: f"{fill}: {meaning}"})
        elif var.dtype.kind != "f":
            continue
        elif name in SUMMARY_MISSING:
            var.attrs[MISSING_REASON] = SUMMARY_MISSING[name]
        elif "refinement" in var.dims:
            var.attrs[MISSING_REASON] = "NaN: padding, the drop had fewer refinements"
        elif "alpha" in var.dims:
            var.attrs["ancillary_variables"] = "status"
            if name in ("sigma_m_r", "sigma_m_z"):
                var.attrs[MISSING_REASON] = (f"NaN where the largest mean stress is zero to round-off (below "
                                             f"{SIGMA_M_ROUNDOFF:g} G: the stress-free state at alpha = 0), which "
                                             "has no place; elsewhere as status says")
        elif "alpha_saved" in var.dims:
            var.attrs[MISSING_REASON] = "NaN at a saved alpha the continuation did not reach (alpha_stop)"
    return ds


def _point_variables(curve):
    """The per-alpha variables: the stretch and displacements, status and solver diagnostics."""
    h0 = curve.h0
    status = curve.array("status").astype(np.int8)
    stretch = curve.array("stretch")
    A = ("alpha",)
    one = "1"
    return {
        "stretch": (A, stretch, {"units": one, "long_name": "stretch lambda = h / h0", "definition": STRETCH_DEFINITION}),
        "tip_height": (A, stretch * h0, {"units": "1", "comment": "in units of the capillary length l_c", "long_name": "deformed drop height h above the film at the cell edge"}),
        "tip_displacement": (A, curve.array("tip_displacement"), {"units": "1", "comment": "in units of the capillary length l_c", "long_name": "axial displacement u_z of the tip"}),
        "edge_displacement": (A, curve.array("edge_displacement"), {"units": "1", "comment": "in units of the capillary length l_c", "long_name": "axial displacement u_z of the film surface at the cell edge"}),
        "status": (A, status, {"units": one, "long_name": "solution status", "flag_values": np.array([0, 1, 2], np.int8), "flag_meanings": STATUS_FLAG_MEANINGS}),
        "past_limit_point": (A, (status == STATUS_PAST_LIMIT).astype(np.int8), {"units": one, "long_name": "1 where the point lies on the branch reached after a load maximum (snap-through)"}),
        "newton_iterations": (A, curve.array("newton_iterations").astype(np.int32), {"units": one, "long_name": "Newton iterations of the final solve at this alpha"}),
        "factorisations": (A, curve.array("factorisations").astype(np.int32), {"units": one, "long_name": "Jacobian factorisations of the final solve at this alpha"}),
        "residual": (A, curve.array("residual"), {"units": "1", "comment": "in units of G l_c^2 (shear modulus times capillary length squared)", "long_name": "max-norm of the final residual over free dofs"}),
        "volume_change": (A, curve.array("volume_change"), {"units": one, "long_name": "relative volume change of the cell, integral of (det F - 1) r / integral of r"}),
        **_validity_variables(curve),
    }


def _validity_variables(curve):
    """Per alpha: what the point is worth (rtgel.fem.validity; docs/physics.md#range-of-validity)."""
    A = ("alpha",)
    one = "1"
    lc = "in units of the capillary length l_c, reference configuration"
    return {
        "J_min": (A, curve.array("J_min"), {"units": one, "long_name": "smallest pointwise det F over the sample points of every element"}),
        "J_max": (A, curve.array("J_max"), {"units": one, "long_name": "largest pointwise det F over the sample points of every element"}),
        "J_mean_min": (A, curve.array("J_mean_min"), {"units": one, "long_name": "smallest element mean of det F (r-weighted)"}),
        "J_mean_max": (A, curve.array("J_mean_max"), {"units": one, "long_name": "largest element mean of det F (r-weighted)"}),
        "sigma_m_max": (A, curve.array("sigma_m_max"), {"units": one, "comment": "in units of the shear modulus G", "long_name": "largest mean stress tr(sigma)/3 (hydrostatic tension)"}),
        "sigma_m_r": (A, curve.array("sigma_m_r"), {"units": one, "comment": lc, "long_name": "radial coordinate of the largest mean stress"}),
        "sigma_m_z": (A, curve.array("sigma_m_z"), {"units": one, "comment": lc, "long_name": "axial coordinate of the largest mean stress (film surface at 0)"}),
        "negative_eigenvalues": (A, curve.array("negative_eigenvalues").astype(np.int32), {"units": one, "long_name": "negative eigenvalues of the tangent on the incompressibility constraint (0: stable; -1: not checked)"}),
        "valid": (A, curve.array("valid").astype(np.int8), {"units": one, "long_name": "1 where the point is converged and every sampled det F lies in [1/j_factor, j_factor]", "flag_values": np.array([0, 1], np.int8), "flag_meanings": "not_valid valid"}),
        "mesh_dofs": (A, curve.array("dofs").astype(np.int32), {"units": one, "long_name": "degrees of freedom of the mesh the point was solved on (-1: not solved)", "_FillValue": np.int32(-1)}),
        "mesh_refinements": (A, curve.array("refinements").astype(np.int32), {"units": one, "long_name": "refinements of the mesh before the point was solved (rtgel.fem.adapt; -1: not solved)", "_FillValue": np.int32(-1)}),
    }


def _field_variables(surface, vertices):
    """The deformed free surface and mesh with 2W/G at the saved alphas (Fig. 2B), and the mesh."""
    sr, sz, surf = surface
    vr, vz, tris, vert = vertices
    one = "1"
    return {
        "surface_r": (("alpha_saved", "surface_point"), surf[0], {"units": "1", "comment": "in units of the capillary length l_c", "long_name": "deformed radial coordinate of the free surface"}),
        "surface_z": (("alpha_saved", "surface_point"), surf[1], {"units": "1", "comment": "in units of the capillary length l_c", "long_name": "deformed axial coordinate of the free surface (film surface at 0 in the reference)"}),
        "surface_two_w": (("alpha_saved", "surface_point"), surf[2], {"units": one, "long_name": "strain-energy density 2W/G on the free surface", "coordinates": "surface_r surface_z"}),
        "surface_r_ref": (("surface_point",), sr, {"units": "1", "comment": "in units of the capillary length l_c", "long_name": "reference radial coordinate of the free-surface point"}),
        "surface_z_ref": (("surface_point",), sz, {"units": "1", "comment": "in units of the capillary length l_c", "long_name": "reference axial coordinate of the free-surface point"}),
        "vertex_r_ref": (("vertex",), vr, {"units": "1", "comment": "in units of the capillary length l_c", "long_name": "reference radial coordinate of the mesh vertex"}),
        "vertex_z_ref": (("vertex",), vz, {"units": "1", "comment": "in units of the capillary length l_c", "long_name": "reference axial coordinate of the mesh vertex"}),
        "vertex_r": (("alpha_saved", "vertex"), vert[0], {"units": "1", "comment": "in units of the capillary length l_c", "long_name": "deformed radial coordinate of the mesh vertex"}),
        "vertex_z": (("alpha_saved", "vertex"), vert[1], {"units": "1", "comment": "in units of the capillary length l_c", "long_name": "deformed axial coordinate of the mesh vertex"}),
        "vertex_two_w": (("alpha_saved", "vertex"), vert[2], {"units": one, "long_name": "strain-energy density 2W/G at the mesh vertex", "coordinates": "vertex_r vertex_z"}),
        "triangles": (("triangle", "corner"), tris.astype(np.int32), {"units": one, "long_name": "mesh triangles as vertex indices (-1: padding)"}),
    }


def _summary_variables(curve, cell, problem):
    """How far the curve got and how it ended; the discretisation's size."""
    one = "1"
    return {
        "max_alpha_reached": ((), curve.max_alpha_reached, {"units": one, "long_name": "largest requested alpha solved"}),
        "limit_alpha": ((), curve.limit_alpha, {"units": one, "long_name": "alpha at the first load maximum passed (NaN: none)"}),
        "alpha_valid_max": ((), curve.alpha_valid_max, {"units": one, "long_name": "last alpha of the leading run of valid points"}),
        "alpha_stop": ((), curve.alpha_stop, {"units": one, "long_name": "alpha where the honest curve ends (see stop_reason)"}),
        "alpha_cavitation": ((), curve.alpha_cavitation, {"units": one, "long_name": "first alpha where the largest mean stress exceeds the neo-Hookean cavitation limit 5G/2 (NaN: never)"}),
        "cavitation_r": ((), curve.cavitation_r, {"units": one, "comment": "in units of the capillary length l_c, reference configuration", "long_name": "radial coordinate where the cavitation limit is first exceeded"}),
        "cavitation_z": ((), curve.cavitation_z, {"units": one, "comment": "in units of the capillary length l_c, reference configuration", "long_name": "axial coordinate where the cavitation limit is first exceeded"}),
        "alpha_unstable": ((), curve.alpha_unstable, {"units": one, "long_name": "first alpha where the tangent on the constraint loses positive definiteness (NaN: never)", "method": curve.alpha_unstable_method or "none"}),
        "critical_ratio": ((), curve.critical_ratio, {"units": one, "long_name": "where the solver could not continue: lowest eigenvalue of the tangent on the constraint over its stress-free value (NaN: not such a stop)"}),
        "factorisations_total": ((), curve.factorisations, {"units": one, "long_name": "Jacobian factorisations over the whole continuation"}),
        "n_elements": ((), cell.mesh.ne, {"units": one, "long_name": "triangles of the final mesh"}),
        "n_dofs": ((), problem.fes.ndof, {"units": one, "long_name": "degrees of freedom of the final mesh (displacement and pressure)"}),
    }


def refinement_variables(refiner, problem, n_triangles):
    """Where and why the mesh was refined (rtgel.fem.adapt): one entry per refinement, and per triangle
    of the first mesh the elements of the final one inside it."""
    events = refiner.events if refiner is not None else []
    R = ("refinement",)
    one, lc = "1", "in units of the capillary length l_c, reference configuration"

    def column(name, dtype):
        return np.array([getattr(e, name) for e in events], dtype)

    inside = refiner.refined_elements(problem) if refiner is not None else np.ones(n_triangles, np.int32)
    return {
        "refinement_alpha": (R, column("alpha", float), {"units": one, "long_name": "alpha at which the mesh was refined (NaN: padding, the drop had fewer refinements)"}),
        "refinement_J_min": (R, column("J_min", float), {"units": one, "long_name": "smallest sampled det F that asked for the refinement (NaN: padding, the drop had fewer refinements)"}),
        "refinement_J_max": (R, column("J_max", float), {"units": one, "long_name": "largest sampled det F that asked for the refinement (NaN: padding, the drop had fewer refinements)"}),
        "refinement_r": (R, column("r", float), {"units": one, "comment": lc, "long_name": "radial coordinate of the element with the worst |log det F| at the refinement (NaN: padding, the drop had fewer refinements)"}),
        "refinement_z": (R, column("z", float), {"units": one, "comment": lc, "long_name": "axial coordinate of the element with the worst |log det F| at the refinement (NaN: padding, the drop had fewer refinements)"}),
        "refinement_marked": (R, column("marked", np.int32), {"units": one, "long_name": "elements marked for refinement, neighbours included (-1: padding, the drop had fewer refinements)", "_FillValue": np.int32(-1)}),
        "refinement_dofs": (R, column("dofs_after", np.int32), {"units": one, "long_name": "degrees of freedom after the refinement (-1: padding, the drop had fewer refinements)", "_FillValue": np.int32(-1)}),
        "refinement_elements": (R, column("elements_after", np.int32), {"units": one, "long_name": "mesh triangles after the refinement (-1: padding, the drop had fewer refinements)", "_FillValue": np.int32(-1)}),
        "refined_elements": (("triangle",), inside.astype(np.int32), {"units": one, "long_name": "elements of the final mesh inside this triangle of the first mesh (1: not refined; -1: padding)", "_FillValue": np.int32(-1)}),
        "n_refinements": ((), np.int32(len(events)), {"units": one, "long_name": "refinements of the mesh during the continuation"}),
    }


def _adapt_description(adapt) -> str:
    """The refinement settings in words, for the datasets' `adaptive_refinement` attribute."""
    if adapt is None or not adapt.enabled:
        return "off"
    return (f"where sampled det F leaves [1/{adapt.j_threshold:g}, {adapt.j_threshold:g}], with neighbours, at most "
            f"{adapt.max_refinements} refinements and {adapt.max_dofs} dofs (rtgel.fem.adapt)")


def _pad(a, n, axis, fill):
    if a.shape[axis] == n:
        return a
    shape = list(a.shape)
    shape[axis] = n - a.shape[axis]
    return np.concatenate([a, np.full(shape, fill, dtype=a.dtype)], axis=axis)


def collect_curves(curves, shapes=None):
    """One dataset over h0_over_lc from per-drop curve datasets (mesh arrays padded with NaN / -1).

    `shapes` (the shapes dataset) adds beta from the shape for Eq. 3 comparisons.
    """
    import xarray as xr

    curves = sorted(curves, key=lambda c: c.attrs["h0_over_lc"])
    h0 = np.array([c.attrs["h0_over_lc"] for c in curves])
    for c in curves[1:]:
        if not (np.array_equal(c.alpha.values, curves[0].alpha.values) and np.array_equal(c.alpha_saved.values, curves[0].alpha_saved.values)):
            raise ValueError("all curves must share the alpha grid and the saved alphas")
        if c.attrs.get("material") != curves[0].attrs.get("material"):
            raise ValueError(f"all curves must share the elastic law: {c.attrs.get('material')!r} against {curves[0].attrs.get('material')!r}")
    sizes = {d: max(c.sizes.get(d, 0) for c in curves) for d in ("vertex", "triangle", "surface_point", "refinement")}
    # at least one (padded) refinement entry: netCDF makes an empty dimension unlimited, which the classic
    # model (and nccopy -k classic) takes only as a variable's first dimension
    sizes["refinement"] = max(sizes["refinement"], 1)
    data = {}
    for name in curves[0].data_vars:
        v0 = curves[0][name]
        arrays = []
        for c in curves:
            a = c[name].values
            for d, n in sizes.items():
                if d in c[name].dims:
                    fill = -1 if np.issubdtype(a.dtype, np.integer) else np.nan
                    a = _pad(a, n, c[name].dims.index(d), fill)
            arrays.append(a)
        data[name] = (("h0_over_lc",) + v0.dims, np.stack(arrays), dict(v0.attrs))
    coords = {k: (v.dims, np.arange(sizes[k]) if k in sizes else v.values, dict(v.attrs)) for k, v in curves[0].coords.items()}
    coords["h0_over_lc"] = ("h0_over_lc", h0, {"units": "1", "long_name": "drop height h0 / l_c"})
    ds = xr.Dataset(data, coords=coords)
    ds["message"] = ("h0_over_lc", np.array([c.attrs["message"] for c in curves], dtype=object), {"units": "1", "long_name": "how the continuation ended"})
    ds["stop_reason"] = ("h0_over_lc", np.array([c.attrs["stop_reason"] for c in curves], dtype=object), {"units": "1", "long_name": "why the honest curve ends: " + ", ".join(STOP_REASONS) + " (docs/physics.md#range-of-validity)"})
    ds["n_vertices"] = ("h0_over_lc", np.array([c.sizes["vertex"] for c in curves], np.int32), {"units": "1", "long_name": "mesh vertices of this drop (the rest is padding)"})
    ds["n_triangles"] = ("h0_over_lc", np.array([c.sizes["triangle"] for c in curves], np.int32), {"units": "1", "long_name": "mesh triangles of this drop (the rest is padding)"})
    if shapes is not None:
        beta = np.array([float(shapes.beta.sel(h0_over_lc=h, method="nearest")) for h in h0])
        ds["beta"] = ("h0_over_lc", beta, {"units": "1", "long_name": "beta = z_c / h0 from the shape (Eq. 2)", "definition": shapes.attrs.get("beta_definition", "")})
    keep = ("source", "stretch_definition", "length_unit", "stress_unit", "film_height_lc", "cell_radius_lc", "formulation",
            "validity_rule", "cavitation_stress_G", "adaptive_refinement")
    ds.attrs.update({k: curves[0].attrs[k] for k in keep})
    ds.attrs.update({k: v for k, v in curves[0].attrs.items() if k.startswith("material")})
    ds.attrs["flag_meanings_status"] = STATUS_FLAG_MEANINGS
    ds.attrs["title"] = "Axisymmetric FEM stretch lambda(alpha) of the seed-drop family (paper Fig. 3)"
    return declare_padding(ds)


def declare_padding(ds):
    """Add to the missing_reason of every mesh array that the drops' meshes differ in size, so that
    the NaN past a drop's own vertices or surface points is padding."""
    from ..datasets import MISSING_REASON

    for var in ds.data_vars.values():
        if var.dtype.kind == "f" and ("vertex" in var.dims or "surface_point" in var.dims):
            own = "n_vertices" if "vertex" in var.dims else "surface points"
            pad = f"NaN beyond this drop's {own}: padding (the drops' meshes differ in size)"
            reason = var.attrs.get(MISSING_REASON)
            var.attrs[MISSING_REASON] = f"{reason}; {pad}" if reason else pad
    return ds
