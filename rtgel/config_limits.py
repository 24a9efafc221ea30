"""The size of every job a config asks for, estimated at start-up and refused beyond a limit.

The schema bounds each value on its own; what exhausts the machine is their combination: mesh sizes
that give 10^9 elements, an alpha grid of 10^9 points, a figure of 10^11 pixels. Every check here
estimates the size of the job from the config alone (no mesh is built, no shape solved; cheap enough
to run on every invocation), and refuses it by its dotted key, with the estimate and the limit, as a
ValueError starting with ``config:`` like the other start-up checks (rtgel.config,
rtgel.config_values). The limits and the measurements behind the estimates are in
docs/design.md#job-sizes.
"""

from __future__ import annotations

import math

#: Largest drop of the stable family (l_c): the stability limit (docs/physics.md).
STABILITY_LIMIT_H0 = 2.1528
#: Unit-cell radius (l_c) when fem.cell_radius is not set: pi sqrt(2) (rtgel.fem.cell.CELL_RADIUS).
DEFAULT_CELL_RADIUS = math.pi * math.sqrt(2.0)
#: Triangles per area / h^2 of the netgen meshes of the cell (measured 2.2-2.5 on fine meshes of
#: h0 = 0.25, 1, 2.1, where the estimate matters; 3-4 on coarse ones; docs/design.md#job-sizes).
TRIANGLES_PER_AREA = 2.5
#: The drop's (r, z) cross-section is at most this times h0 (l_c^2): 1.9 h0 at h0 = 0.25, 1.6 at 2.1.
DROP_AREA_PER_H0 = 2.0
#: Tetrahedra per volume / h^3 of the wedge's meshes, fitted to netgen's: 6069 (estimate 8690) at
#: the defaults for h0 = 1, 5062 (6000) for h0 = 2; 23270 (25270) and 16216 (20130) at h_drop_rel
#: 0.07, h_min 0.02, h_max 0.1, h_film 0.15 (docs/design.md#job-sizes).
TETRAHEDRA_PER_VOLUME = 4.2
#: The 3D wedge is 30 degrees of the cell: its volume is 1/12 of the revolved (r, z) region's.
WEDGE_FRACTION = 1.0 / 12.0
#: Foot radius of the flattest drop (l_c): the first zero of J1, 3.8317 (the limit h0 -> 0 of Eq. 5).
MAX_FOOT_RADIUS = 3.8317
#: The defaults of rtgel.fem3d.wedge.WedgeSpec the estimate uses (the tests check they agree; netgen
#: is not imported at start-up).
WEDGE_SPEC_DEFAULTS = {"h_drop_rel": 0.1, "h_min": 0.025, "h_max": 0.15, "h_core_rel": 0.5, "core_r": 0.35,
                       "core_z": 0.4, "h_film": 0.2}

#: Most elements of one axisymmetric FEM job: its peak memory was 250 MB at 523 elements (the default
#: mesh, h0 = 2.1), 340 MB at 3208 and 1820 MB at 19853 (about 90 kB per element on fine meshes).
MAX_FEM_ELEMENTS = 30_000
#: Memory per element of an axisymmetric FEM job on fine meshes (the slope above).
FEM_BYTES_PER_ELEMENT = 90e3
#: One refinement inside the continuation (rtgel.fem.adapt.refine_mesh) splits a triangle into at most
#: four, so a curve that refines only while its mesh has fewer than fem.adapt.max_dofs dofs ends with
#: fewer than this many times them (tests/test_config_limits.py refines the cell to check it).
REFINEMENT_GROWTH = 4
#: Most dofs of the final mesh of one axisymmetric FEM job (fem_job_bytes: about 6.7 GB).
MAX_FEM_DOFS = 600_000
#: The defaults of rtgel.fem.adapt.AdaptSettings the estimate uses (the tests check they agree).
ADAPT_DEFAULTS = {"enabled": True, "max_refinements": 12, "max_dofs": 12000}
#: Degrees of freedom per triangle of each mixed element (fem.element), u and p together, on the cells'
#: meshes of h0 = 0.5, 1, 2 (5.2-5.3, 9.6 and 19.8-19.9 measured).
DOFS_PER_TRIANGLE = {"taylor_hood": 5.3, "p2bubble_p1disc": 9.7, "p3bubble_p2disc": 20.0}
#: A job's own Snakemake process, which a SLURM job's memory limit counts beside the FEM's
#: (benchmarks/slurm_resources.md: about 130 MB).
JOB_PROCESS_BYTES = 130e6
#: A FEM job asks for this times its estimate: fem_job_bytes fits its uniform-refinement measurements to
#: 3%, and a curve refined inside the continuation peaked 8% above it (970 MB at 118.7k dofs).
FEM_MEMORY_MARGIN = 1.25
#: Least memory (MB) a FEM job asks for: what every FEM rule asked before the estimate, 2-3 times the
#: default mesh's peak.
MIN_FEM_JOB_MB = 1000
#: Most tetrahedra of one 3D wedge (6069 at the defaults; at about 16000, 93.7k dofs, one factorisation
#: takes 87 s and a curve 750 s of CPU, docs/physics.md#the-hexagonal-cell-in-3d; the limit allows 2.5 times that).
MAX_FEM3D_ELEMENTS = 40_000
#: Most requested load points of one FEM curve (each is a converged continuation point).
MAX_LOAD_POINTS = 2_000
#: Most requested load points of one 3D curve (a 3D point costs about 100 times a 2D one).
MAX_LOAD_POINTS_3D = 200
#: Most pixels of one figure (RGBA, 4 bytes each: 200 MB), the widest figure two columns square.
MAX_FIGURE_PIXELS = 50_000_000
#: Most points of any sampled curve, histogram bins or profile (arrays the jobs allocate at once).
MAX_SAMPLES = 100_000
#: Most drops or hairs of one synthetic set (each fit evaluates every height per likelihood call).
MAX_HEIGHTS = 1_000_000
#: Most drops of one FEM family or figure (one FEM job or run each).
MAX_DROPS = 200
#: Most patterns of the eq3_bias study (two fits of ~0.45 s each: about 75 minutes of CPU at the limit).
MAX_STUDY_PATTERNS = 10_000


def _refuse(key, what, estimate, limit, why):
    raise ValueError(f"config: {key} asks for {what} of about {estimate:.3g}, more than the limit {limit:g} ({why})")


def load_points(alpha_max, alpha_step, key, limit) -> int:
    """Number of requested alphas 0, step, ..., alpha_max: refused by key when alpha_max is not a
    multiple of the step, or when there are more than `limit` (before any array is made)."""
    ratio = alpha_max / alpha_step
    if ratio > limit:
        _refuse(f"{key}.alpha_max, {key}.alpha_step", "an alpha grid with a number of points", ratio + 1, limit,
                "points of one curve, each a converged continuation step")
    n = int(round(ratio))
    if n < 1 or abs(n * alpha_step - alpha_max) > 1e-9 * max(1.0, alpha_max):
        raise ValueError(f"config: {key}.alpha_max = {alpha_max} must be a positive multiple of "
                         f"{key}.alpha_step = {alpha_step}")
    return n + 1


def cell_elements(mesh, h0, film_height, radius) -> float:
    """Estimated triangles of the axisymmetric cell of a drop h0 (rtgel.fem.cell.build_cell's sizes):
    the drop at its element size, the film at its own, the root zone and the base zone at theirs."""
    h_drop = min(mesh["maxh_max"], max(mesh["maxh_min"], mesh["maxh_rel"] * h0))
    h_film = min(h_drop, film_height / mesh["film_layers"])
    n = DROP_AREA_PER_H0 * h0 / h_drop**2 + radius * film_height / h_film**2
    zone_r, zone_z = mesh.get("root_zone_r", 0.0), mesh.get("root_zone_z", 0.0)
    if zone_r > 0 and zone_z > 0 and mesh.get("refine_root_zone", 1.0) < 1:
        h_zone = max(mesh["refine_root_zone"] * h_drop, mesh.get("root_zone_hmin", 0.0))
        n += zone_r * h0 * (zone_z * h0 + film_height) / h_zone**2
    base_r, base_h = mesh.get("base_zone_r", 0.0), mesh.get("base_zone_h", 0.0)
    if base_r > 0 and base_h > 0:
        n += base_r * (mesh.get("base_zone_z", 0.0) + film_height) / base_h**2
    return TRIANGLES_PER_AREA * n


def fem_job_bytes(dofs) -> float:
    """Peak memory (bytes) of an axisymmetric FEM job whose largest mesh has `dofs` degrees of freedom.

    Measured with SuperLU (rtgel.fem.newton), h0 = l_c refined uniformly: 230 MB at 4.4k dofs, 686 MB
    at 88.8k and 2091 MB at 247k (P2 + bubbles), 906 MB at 122k (P3 + bubbles); this fits them within 3%:
    the process's 230 MB plus 1.86 GB (dofs / 247k)^1.4, the factorisation's fill growing faster than
    the dofs."""
    return 230e6 + 1.86e9 * (dofs / 247e3) ** 1.4


def wedge_elements(mesh, h0, film_height, apothem) -> float:
    """Estimated tetrahedra of the 3D wedge of a drop h0 (rtgel.fem3d.wedge's sizes; `mesh` the
    overrides of WedgeSpec, its defaults otherwise): the drop, its core and the film, each volume
    (of the 30-degree wedge) over its element size cubed."""
    spec = {**WEDGE_SPEC_DEFAULTS, **mesh}
    h = min(spec["h_max"], max(spec["h_min"], spec["h_drop_rel"] * h0))
    drop = math.pi * MAX_FOOT_RADIUS**2 * h0 / 2  # at most half the cylinder over the widest foot
    core = math.pi * (spec["core_r"] * h0) ** 2 * (spec["core_z"] * h0 + film_height)
    film = math.pi * apothem**2 * film_height
    n = drop / h**3 + core / (spec["h_core_rel"] * h) ** 3 + film / spec["h_film"] ** 3
    return TETRAHEDRA_PER_VOLUME * WEDGE_FRACTION * n


def _largest_cell(cfg, fem):
    """(h0, estimated triangles) of the largest initial mesh of the FEM section `fem` over every drop of
    config `cfg` that is run with it (the family, the stability limit, the figures' drops)."""
    radius = fem.get("cell_radius", DEFAULT_CELL_RADIUS)
    drops = list(cfg["shapes"]["h0_over_lc"]) + list(cfg["figures"]["drop_to_hair"]["h0_over_lc"]) \
        + list(cfg["figures"]["stretching"]["h0_over_lc"])
    if cfg["shapes"]["include_stability_limit"]:
        drops.append(STABILITY_LIMIT_H0)
    return max(((h, cell_elements(fem["mesh"], h, fem["film_height"], radius)) for h in drops), key=lambda p: p[1])


def fem_job_dofs(cfg, fem=None, adapt=True) -> float:
    """The most dofs one FEM job of section `fem` (cfg["fem"] when None) can reach: its largest initial mesh,
    or, where it refines (`adapt` and fem.adapt on), REFINEMENT_GROWTH times fem.adapt.max_dofs, if more."""
    fem = cfg["fem"] if fem is None else fem
    dofs = _largest_cell(cfg, fem)[1] * DOFS_PER_TRIANGLE[fem["element"]]
    settings = {**ADAPT_DEFAULTS, **(fem.get("adapt") or {})}
    if adapt and settings["enabled"] and settings["max_refinements"] > 0:
        dofs = max(dofs, REFINEMENT_GROWTH * settings["max_dofs"])
    return dofs


def fem_job_mb(cfg, fem=None, adapt=True) -> int:
    """Memory (MB) one FEM job of section `fem` asks its executor for (the rules' mem_mb, which SLURM
    enforces): FEM_MEMORY_MARGIN times the estimate at its most dofs (fem_job_dofs, fem_job_bytes) plus
    the job's own Snakemake process, rounded up to 100 MB, and at least MIN_FEM_JOB_MB. `adapt`: False
    for the figures' runs, which never refine (rtgel.fem.figure_drops)."""
    estimate = FEM_MEMORY_MARGIN * (fem_job_bytes(fem_job_dofs(cfg, fem, adapt)) + JOB_PROCESS_BYTES) / 1e6
    return max(MIN_FEM_JOB_MB, 100 * math.ceil(estimate / 100))


def _check_fem(cfg):
    fem = cfg["fem"]
    load_points(fem["alpha_max"], fem["alpha_step"], "fem", MAX_LOAD_POINTS)
    h0, n = _largest_cell(cfg, fem)
    if n > MAX_FEM_ELEMENTS:
        _refuse("fem.mesh", f"a mesh (for the drop h0 = {h0:g} l_c) with a number of triangles", n, MAX_FEM_ELEMENTS,
                f"triangles of one FEM job, about {FEM_BYTES_PER_ELEMENT / 1e3:.0f} kB of memory each: "
                f"{n * FEM_BYTES_PER_ELEMENT / 2**30:.3g} GiB")
    adapt = {**ADAPT_DEFAULTS, **(fem.get("adapt") or {})}
    reach = REFINEMENT_GROWTH * adapt["max_dofs"]
    if adapt["enabled"] and adapt["max_refinements"] > 0 and reach > MAX_FEM_DOFS:
        _refuse("fem.adapt.max_dofs", "refined meshes with a number of dofs", reach, MAX_FEM_DOFS,
                f"a refinement begun below max_dofs at most quadruples the mesh; about "
                f"{fem_job_bytes(reach) / 2**30:.3g} GiB of memory for one FEM job")


def _check_fem3d(cfg):
    fem3d = cfg["fem3d"]
    load_points(fem3d["alpha_max"], fem3d["alpha_step"], "fem3d", MAX_LOAD_POINTS_3D)
    n, h0 = max((wedge_elements(fem3d["mesh"], h, fem3d["film_height"], DEFAULT_CELL_RADIUS), h) for h in fem3d["h0_over_lc"])
    if n > MAX_FEM3D_ELEMENTS:
        _refuse("fem3d.mesh", f"a 3D mesh (for the drop h0 = {h0:g} l_c) with a number of tetrahedra", n,
                MAX_FEM3D_ELEMENTS, "tetrahedra of the 3D check: its memory and time grow faster than their number")


def _check_pixels(plotting):
    """The widest figure is two columns wide and at most as tall (rtgel.plotting: width_columns <= 2)."""
    side = 2.0 * plotting["column_width_in"] * plotting["dpi"]
    if side * side > MAX_FIGURE_PIXELS:
        _refuse("plotting.dpi, plotting.column_width_in", f"figures of up to {side:.0f} x {side:.0f} pixels, a number of pixels",
                side * side, MAX_FIGURE_PIXELS, "4 bytes each in the figure job's memory")


def _counts(cfg):
    """(dotted key, value, limit, what it counts) of every count that sets an array's or a job list's size."""
    figs, plotting = cfg["figures"], cfg["plotting"]
    yield "shapes.n_profile_points", cfg["shapes"]["n_profile_points"], MAX_SAMPLES, "points of each profile"
    for k, n in enumerate(cfg["eq3_bias"]["n"]):
        yield f"eq3_bias.n[{k}]", n, MAX_HEIGHTS, "hairs of each pattern of the study"
    yield "instability.n_omega1", cfg["instability"]["n_omega1"], MAX_SAMPLES, "speeds of the sweep"
    yield "synthetic.initial.n", cfg["synthetic"]["initial"]["n"], MAX_HEIGHTS, "synthetic drops"
    for name, pattern in cfg["synthetic"]["patterns"].items():
        yield f"synthetic.patterns.{name}.n", pattern["n"], MAX_HEIGHTS, "synthetic hairs"
    yield "figures.drop_to_hair.n_load", figs["drop_to_hair"]["n_load"], MAX_LOAD_POINTS, "load points of each drop"
    yield "figures.stretching.n_omega", figs["stretching"]["n_omega"], MAX_LOAD_POINTS, "speeds of each drop's FEM curve"
    for key, values in (("shapes.h0_over_lc", cfg["shapes"]["h0_over_lc"]), ("fem3d.h0_over_lc", cfg["fem3d"]["h0_over_lc"]),
                        ("figures.drop_to_hair.h0_over_lc", figs["drop_to_hair"]["h0_over_lc"]),
                        ("figures.stretching.h0_over_lc", figs["stretching"]["h0_over_lc"])):
        yield key, len(values), MAX_DROPS, "drops, one FEM job or run each"
    for section, settings in plotting.items():
        if isinstance(settings, dict):
            for k, v in settings.items():
                if k.startswith("n_") or k == "bins":
                    yield f"plotting.{section}.{k}", v, MAX_SAMPLES, "points or bins of a figure"


def _check_eq3_bias(study) -> None:
    """The eq3_bias study's patterns, len(n) x n_alpha_tilde x seeds, each fitted twice (~0.45 s of CPU in
    all, docs/physics.md#trust-in-eq-3): refused beyond MAX_STUDY_PATTERNS, naming the larger of the two
    counts a user sets (n_alpha_tilde or seeds)."""
    patterns = len(study["n"]) * study["n_alpha_tilde"] * study["seeds"]
    if patterns > MAX_STUDY_PATTERNS:
        key = "eq3_bias.seeds" if study["seeds"] >= study["n_alpha_tilde"] else "eq3_bias.n_alpha_tilde"
        _refuse(key, "a number of fitted patterns (len(n) x n_alpha_tilde x seeds)", patterns, MAX_STUDY_PATTERNS,
                "each is two fits of ~0.45 s of CPU")


def check_job_sizes(cfg) -> None:
    """ValueError naming the first key whose job would be larger than its limit, with the estimate."""
    for key, value, limit, what in _counts(cfg):
        if value > limit:
            _refuse(key, f"a number of {what}", value, limit, "a job's arrays or its list of jobs grow with it")
    _check_eq3_bias(cfg["eq3_bias"])
    _check_fem(cfg)
    _check_fem3d(cfg)
    _check_pixels(cfg["plotting"])
