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
#: Foot radius (l_c) of the stable family's drops (rtgel.pendant, Eq. 5) at h0 (l_c), rounded down (the tests
#: check them): it falls from the flat drop's 3.8317 as h0 grows, and the curve is concave, so that the
#: straight line between two of these lies below it (foot_radius_bound).
FOOT_RADII = ((0.01, 3.8316), (0.125, 3.8297), (0.25, 3.8240), (0.375, 3.8144), (0.5, 3.8009), (0.625, 3.7835),
              (0.75, 3.7622), (0.875, 3.7368), (1.0, 3.7073), (1.125, 3.6736), (1.25, 3.6357), (1.375, 3.5933),
              (1.5, 3.5463), (1.625, 3.4947), (1.75, 3.4381), (1.875, 3.3763), (2.0, 3.3091), (2.125, 3.2362),
              (2.1528, 3.2192))
#: The defaults of rtgel.fem3d.wedge.WedgeSpec the estimate uses (the tests check they agree; netgen
#: is not imported at start-up).
WEDGE_SPEC_DEFAULTS = {"h_drop_rel": 0.1, "h_min": 0.025, "h_max": 0.15, "h_core_rel": 0.5, "core_r": 0.35,
                       "core_z": 0.4, "h_film": 0.2, "order": 2}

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
#: Vertices and edges per triangle of the cells' meshes (0.64-0.66 and 1.64-1.65 measured at h0 = 0.5, 1,
#: 2): a large mesh has 1/2 and 3/2 (Euler's V - E + F = 1, each inner edge shared by two triangles), the
#: cell's boundary adds the rest. With them the dofs per triangle follow from the polynomial orders.
VERTICES_PER_TRIANGLE = 0.66
EDGES_PER_TRIANGLE = 1.66
#: Vertices, edges and faces per tetrahedron of the wedge's default meshes (0.28-0.29, 1.48-1.52 and
#: 2.20-2.23 measured at h0 = 1, 2; a large mesh has about 1/6, 7/6 and 2).
VERTICES_PER_TET, EDGES_PER_TET, FACES_PER_TET = 0.30, 1.52, 2.23
#: The locally incompressible elements' (displacement order, bubble order, discontinuous pressure order),
#: rtgel.fem.neohooke.BUBBLE_ELEMENTS (the tests check they agree; neohooke imports scipy): each is
#: defined for its displacement order only, which fem.mesh.order must be.
BUBBLE_ELEMENTS = {"p2bubble_p1disc": (2, 3, 1), "p3bubble_p2disc": (3, 4, 2)}
#: A job's own Snakemake process, which a SLURM job's memory limit counts beside the FEM's
#: (benchmarks/slurm_resources.md: about 130 MB).
JOB_PROCESS_BYTES = 130e6
#: A FEM job asks for this times its estimate: fem_job_bytes fits its uniform-refinement measurements to
#: 3%, and a curve refined inside the continuation peaked 8% above it (970 MB at 118.7k dofs).
FEM_MEMORY_MARGIN = 1.25
#: Least memory (MB) a FEM job asks for: what every FEM rule asked before the estimate, 2-3 times the
#: default mesh's peak.
MIN_FEM_JOB_MB = 1000
#: Most dofs of one 3D wedge (about 35k at the defaults; at 93.7k dofs, about 16000 tetrahedra of order 2,
#: one factorisation takes 87 s and a curve 750 s of CPU, docs/physics.md#the-hexagonal-cell-in-3d; the
#: limit allows 2.5 times that, 40000 tetrahedra of order 2).
MAX_FEM3D_DOFS = 235_000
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
#: Most sensitivity variants: each is a FEM family (sensitivity.h0_over_lc jobs), and each adds about 0.07 s
#: to every start-up (its fem section checked as the main one): 100 keep that under 10 s.
MAX_VARIANTS = 100
#: Most entries of experiments, synthetic.patterns and measurements: each names jobs and outputs, and
#: the rules' input functions walk them at every start-up (12000 experiments and patterns took 187 s): 500
#: keep that under 10 s.
MAX_ENTRIES = 500
#: CPU time (s) of one pattern of the eq3_bias study, its two fits: STUDY_PATTERN_S plus STUDY_HAIR_S per
#: hair (measured on Eq. 3 surfaces: 0.37, 0.29, 0.61 and 4.05 s at 380, 3040, 24320 and 194560 hairs; the
#: shipped study took ~0.45 s per pattern at 380).
STUDY_PATTERN_S = 0.45
STUDY_HAIR_S = 2.1e-5
#: Most CPU time (s) of the eq3_bias study: 75 minutes (10000 patterns of the paper's 380 hairs).
MAX_STUDY_CPU_S = 4500


def shown(number) -> str:
    """A number to three digits, whatever its size: an int beyond the floats (a count of 400 digits) by its
    power of ten."""
    try:
        return f"{float(number):.3g}"
    except OverflowError:
        return f"{'-' if number < 0 else ''}1e+{int(abs(number).bit_length() * math.log10(2))}"


def _refuse(key, what, estimate, limit, why):
    raise ValueError(f"config: {key} asks for {what} of about {shown(estimate)}, more than the limit {limit:g} ({why})")


def _per_element(extent, h, dim) -> float:
    """extent / h^dim, the elements of size h in a region of that length, area or volume, without overflow:
    0 where h^dim is beyond the floats (h larger than any region), inf where it underflows to 0."""
    if extent == 0:
        return 0.0
    try:
        return extent / h**dim
    except OverflowError:
        return 0.0
    except ZeroDivisionError:
        return math.inf


def h1_per_entity(order) -> tuple:
    """Dofs of the scalar H1 space of `order` (NGSolve's hierarchical basis) on each vertex, edge, face
    (triangle) and cell (tetrahedron): 1, k - 1, (k - 1)(k - 2)/2, (k - 1)(k - 2)(k - 3)/6."""
    k = order
    return 1, k - 1, (k - 1) * (k - 2) / 2, (k - 1) * (k - 2) * (k - 3) / 6


def dofs_per_triangle(element, order) -> float:
    """Dofs per triangle of the mixed element (fem.element) of displacement order `order`, u and p together
    (rtgel.fem.neohooke.mixed_space): Taylor-Hood P_k^2 x P_(k-1), or P_k^2 with bubbles of their order inside
    x discontinuous P of its order, counted over the cells' VERTICES_PER_TRIANGLE and EDGES_PER_TRIANGLE."""
    v, e = VERTICES_PER_TRIANGLE, EDGES_PER_TRIANGLE

    def h1(k, inner=None):
        n_v, n_e, n_f, _ = h1_per_entity(k)
        return n_v * v + n_e * e + (h1_per_entity(inner)[2] if inner else n_f)

    if element in BUBBLE_ELEMENTS:
        _, bubble, pressure = BUBBLE_ELEMENTS[element]
        return 2 * h1(order, bubble) + (pressure + 1) * (pressure + 2) / 2
    return 2 * h1(order) + h1(order - 1)


def dofs_per_tet(order) -> float:
    """Dofs per tetrahedron of the 3D check's Taylor-Hood P_k^3 x P_(k-1) (rtgel.fem3d.model), counted over
    the wedges' VERTICES_PER_TET, EDGES_PER_TET and FACES_PER_TET."""
    def h1(k):
        n_v, n_e, n_f, n_c = h1_per_entity(k)
        return n_v * VERTICES_PER_TET + n_e * EDGES_PER_TET + n_f * FACES_PER_TET + n_c

    return 3 * h1(order) + h1(order - 1)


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
    n = _per_element(DROP_AREA_PER_H0 * h0, h_drop, 2) + _per_element(radius * film_height, h_film, 2)
    zone_r, zone_z = mesh.get("root_zone_r", 0.0), mesh.get("root_zone_z", 0.0)
    if zone_r > 0 and zone_z > 0 and mesh.get("refine_root_zone", 1.0) < 1:
        h_zone = max(mesh["refine_root_zone"] * h_drop, mesh.get("root_zone_hmin", 0.0))
        n += _per_element(zone_r * h0 * (zone_z * h0 + film_height), h_zone, 2)
    base_r, base_h = mesh.get("base_zone_r", 0.0), mesh.get("base_zone_h", 0.0)
    if base_r > 0 and base_h > 0:
        n += _per_element(base_r * (mesh.get("base_zone_z", 0.0) + film_height), base_h, 2)
    return TRIANGLES_PER_AREA * n


def fem_job_bytes(dofs) -> float:
    """Peak memory (bytes) of an axisymmetric FEM job whose largest mesh has `dofs` degrees of freedom.

    Measured with SuperLU (rtgel.fem.newton), h0 = l_c refined uniformly: 230 MB at 4.4k dofs, 686 MB
    at 88.8k and 2091 MB at 247k (P2 + bubbles), 906 MB at 122k (P3 + bubbles); this fits them within 3%:
    the process's 230 MB plus 1.86 GB (dofs / 247k)^1.4, the factorisation's fill growing faster than
    the dofs."""
    try:
        return 230e6 + 1.86e9 * (dofs / 247e3) ** 1.4
    except OverflowError:  # dofs beyond any machine: no job asks for it (the limits refuse it first)
        return math.inf


def wedge_elements(mesh, h0, film_height, apothem) -> float:
    """Estimated tetrahedra of the 3D wedge of a drop h0 (rtgel.fem3d.wedge's sizes; `mesh` the
    overrides of WedgeSpec, its defaults otherwise): the drop, its core and the film, each volume
    (of the 30-degree wedge) over its element size cubed."""
    spec = {**WEDGE_SPEC_DEFAULTS, **mesh}
    h = min(spec["h_max"], max(spec["h_min"], spec["h_drop_rel"] * h0))
    drop = math.pi * MAX_FOOT_RADIUS * MAX_FOOT_RADIUS * h0 / 2  # at most half the cylinder over the widest foot
    core_r = spec["core_r"] * h0
    core = math.pi * core_r * core_r * (spec["core_z"] * h0 + film_height)
    film = math.pi * apothem * apothem * film_height
    n = _per_element(drop, h, 3) + _per_element(core, spec["h_core_rel"] * h, 3) + _per_element(film, spec["h_film"], 3)
    return TETRAHEDRA_PER_VOLUME * WEDGE_FRACTION * n


def foot_radius_bound(h0) -> float:
    """A lower bound of the foot radius (l_c) of the drop h0 of the stable family: FOOT_RADII interpolated
    linearly, below the concave curve (a cell no wider than it cannot hold the drop, rtgel.fem.cell)."""
    for (h_a, r_a), (h_b, r_b) in zip(FOOT_RADII, FOOT_RADII[1:]):
        if h0 <= h_b:
            return r_a + (r_b - r_a) * (max(h0, h_a) - h_a) / (h_b - h_a)
    return FOOT_RADII[-1][1]


def fem_drops(cfg) -> list:
    """Every drop (h0, l_c) the main FEM section runs: the family, the stability limit, the figures' drops."""
    drops = list(cfg["shapes"]["h0_over_lc"]) + list(cfg["figures"]["drop_to_hair"]["h0_over_lc"]) \
        + list(cfg["figures"]["stretching"]["h0_over_lc"])
    if cfg["shapes"]["include_stability_limit"]:
        drops.append(STABILITY_LIMIT_H0)
    return drops


def _largest_cell(cfg, fem):
    """(h0, estimated triangles) of the largest initial mesh of the FEM section `fem` over every drop of
    config `cfg` that is run with it (fem_drops)."""
    radius = fem.get("cell_radius", DEFAULT_CELL_RADIUS)
    return max(((h, cell_elements(fem["mesh"], h, fem["film_height"], radius)) for h in fem_drops(cfg)), key=lambda p: p[1])


def fem_job_dofs(cfg, fem=None, adapt=True) -> float:
    """The most dofs one FEM job of section `fem` (cfg["fem"] when None) can reach: its largest initial mesh,
    or, where it refines (`adapt` and fem.adapt on), REFINEMENT_GROWTH times fem.adapt.max_dofs, if more."""
    fem = cfg["fem"] if fem is None else fem
    dofs = _largest_cell(cfg, fem)[1] * dofs_per_triangle(fem.get("element", "taylor_hood"), fem["mesh"]["order"])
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
    # `not n <= limit`, here and below: an estimate of NaN is refused, not let through
    if not n <= MAX_FEM_ELEMENTS:
        _refuse("fem.mesh", f"a mesh (for the drop h0 = {h0:g} l_c) with a number of triangles", n, MAX_FEM_ELEMENTS,
                f"triangles of one FEM job, about {FEM_BYTES_PER_ELEMENT / 1e3:.0f} kB of memory each: "
                f"{shown(n * FEM_BYTES_PER_ELEMENT / 2**30)} GiB")
    dofs = fem_job_dofs(cfg, fem, adapt=False)
    if not dofs <= MAX_FEM_DOFS:
        _refuse("fem.mesh, fem.mesh.order", f"a mesh (for the drop h0 = {h0:g} l_c, {shown(n)} triangles of order "
                f"{fem['mesh']['order']}) with a number of dofs", dofs, MAX_FEM_DOFS,
                f"about {shown(fem_job_bytes(dofs) / 2**30)} GiB of memory for one FEM job")
    adapt = {**ADAPT_DEFAULTS, **(fem.get("adapt") or {})}
    reach = REFINEMENT_GROWTH * adapt["max_dofs"]
    if adapt["enabled"] and adapt["max_refinements"] > 0 and not reach <= MAX_FEM_DOFS:
        _refuse("fem.adapt.max_dofs", "refined meshes with a number of dofs", reach, MAX_FEM_DOFS,
                f"a refinement begun below max_dofs at most quadruples the mesh; about "
                f"{shown(fem_job_bytes(reach) / 2**30)} GiB of memory for one FEM job")


def _check_fem3d(cfg):
    fem3d = cfg["fem3d"]
    load_points(fem3d["alpha_max"], fem3d["alpha_step"], "fem3d", MAX_LOAD_POINTS_3D)
    n, h0 = max((wedge_elements(fem3d["mesh"], h, fem3d["film_height"], DEFAULT_CELL_RADIUS), h) for h in fem3d["h0_over_lc"])
    order = fem3d["mesh"].get("order", WEDGE_SPEC_DEFAULTS["order"])
    dofs = n * dofs_per_tet(order)
    if not dofs <= MAX_FEM3D_DOFS:
        _refuse("fem3d.mesh", f"a 3D mesh (for the drop h0 = {h0:g} l_c, {shown(n)} tetrahedra of order {order}) with a "
                "number of dofs", dofs, MAX_FEM3D_DOFS, "dofs of the 3D check: its memory and time grow faster than their number")


def _check_pixels(plotting):
    """The widest figure is two columns wide and at most as tall (rtgel.plotting: width_columns <= 2)."""
    side = 2.0 * plotting["column_width_in"] * plotting["dpi"]
    if not side * side <= MAX_FIGURE_PIXELS:
        _refuse("plotting.dpi, plotting.column_width_in", f"figures of up to {side:.0f} x {side:.0f} pixels, a number of pixels",
                side * side, MAX_FIGURE_PIXELS, "4 bytes each in the figure job's memory")


def _counts(cfg):
    """(dotted key, value, limit, what it counts) of every count that sets an array's or a job list's size."""
    figs, plotting = cfg["figures"], cfg["plotting"]
    for key in ("experiments", "measurements"):
        yield key, len(cfg[key]), MAX_ENTRIES, "entries, each naming jobs the start-up plans"
    yield "synthetic.patterns", len(cfg["synthetic"]["patterns"]), MAX_ENTRIES, "patterns, each naming jobs the start-up plans"
    yield "sensitivity.variants", len(cfg.get("sensitivity", {}).get("variants", [])), MAX_VARIANTS, \
        "variants, each a FEM family checked at every start-up"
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
    """The eq3_bias study's CPU time, n_alpha_tilde x seeds patterns for each of its sample sizes n, each two
    fits whose time grows with its hairs (STUDY_PATTERN_S, STUDY_HAIR_S; docs/physics.md#trust-in-eq-3):
    refused beyond MAX_STUDY_CPU_S, naming the three keys that set it."""
    per_grid = sum(STUDY_PATTERN_S + STUDY_HAIR_S * n for n in study["n"])
    seconds = study["n_alpha_tilde"] * study["seeds"] * per_grid
    if not seconds <= MAX_STUDY_CPU_S:
        _refuse("eq3_bias.n, eq3_bias.n_alpha_tilde, eq3_bias.seeds", "a CPU time in seconds (n_alpha_tilde x seeds patterns "
                f"of each n, each {STUDY_PATTERN_S} s + {STUDY_HAIR_S:g} s per hair)", seconds, MAX_STUDY_CPU_S,
                f"{shown(seconds / 86400)} days of CPU")


def check_job_sizes(cfg) -> None:
    """ValueError naming the first key whose job would be larger than its limit, with the estimate."""
    for key, value, limit, what in _counts(cfg):
        if not value <= limit:
            _refuse(key, f"a number of {what}", value, limit, "a job's arrays or its list of jobs grow with it")
    _check_eq3_bias(cfg["eq3_bias"])
    _check_fem(cfg)
    _check_fem3d(cfg)
    _check_pixels(cfg["plotting"])
