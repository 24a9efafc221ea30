"""No config can exhaust the machine, and every section is checked like the best-checked one.

Start-up refuses, by dotted key and with its estimate, every job larger than its limit
(rtgel.config_limits); `fem3d`, `figures`, `archive` and `plotting` get the range, stable-family,
grid and duplicate checks of `shapes` and `fem`; names that become file names a safe character set
and a length; colours and colormaps are matplotlib's; a config's error text is bounded
(rtgel.config_values). The estimates are checked against the meshes netgen makes, and the constants
they use against the library they stand for.
"""

import copy
import json
import os
import subprocess
import sys
import textwrap
from collections import OrderedDict
from pathlib import Path

import pytest
import yaml

from conftest import run_snakemake
from test_bad_input_config import edited, refusal, start_up, tiny_config
from rtgel import config_limits
from rtgel.config import check_config
from rtgel.config_values import MAX_QUOTED, apply_schema, check_values, key_path


def _get(cfg, path):
    for key in path:
        cfg = cfg[key]
    return cfg


def _set(cfg, path, value):
    node = cfg
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return cfg


# ------------------------------------------------------------------ principle 3: job sizes


@pytest.mark.parametrize("edit, words", [
    # the probes
    (lambda c: c["fem"]["mesh"].update(maxh_rel=1e-4, maxh_max=1e-4, maxh_min=1e-4), ["fem.mesh", "triangles", "30000"]),
    (lambda c: c["fem"].update(alpha_max=1e9, alpha_step=1.0, save_alpha=[]), ["fem.alpha_max", "fem.alpha_step", "1e+09"]),
    (lambda c: c["fem"].update(alpha_max=2e8, alpha_step=1.0, save_alpha=[]), ["fem.alpha_max", "2e+08"]),
    (lambda c: c["plotting"].update(dpi=2400, column_width_in=20.0), ["plotting.dpi", "pixels"]),
    # the same principle over every size a config sets
    (lambda c: c["fem3d"].update(mesh={"h_drop_rel": 1e-3, "h_min": 1e-3, "h_max": 1e-3}), ["fem3d.mesh", "tetrahedra"]),
    (lambda c: c["fem3d"].update(alpha_max=1e6, alpha_step=1.0), ["fem3d.alpha_max", "fem3d.alpha_step"]),
    (lambda c: c["fem"]["mesh"].update(root_zone_r=0.5, root_zone_z=0.5, refine_root_zone=1e-3, root_zone_hmin=0.0),
     ["fem.mesh", "triangles"]),
    (lambda c: c["synthetic"]["initial"].update(n=10**9), ["synthetic.initial.n", "synthetic drops"]),
    (lambda c: c["synthetic"]["patterns"]["fig4b_vps8"].update(n=10**9), ["synthetic.patterns.fig4b_vps8.n"]),
    (lambda c: c["shapes"].update(n_profile_points=10**9), ["shapes.n_profile_points"]),
    (lambda c: c["instability"].update(n_omega1=10**9), ["instability.n_omega1"]),
    (lambda c: c["figures"]["drop_to_hair"].update(n_load=10**7), ["figures.drop_to_hair.n_load"]),
    (lambda c: c["figures"]["stretching"].update(n_omega=10**7), ["figures.stretching.n_omega"]),
    (lambda c: c["plotting"]["hairs"].update(n_curve_points=10**9), ["plotting.hairs.n_curve_points"]),
    (lambda c: c["plotting"]["evolution"].update(n_curves=10**8), ["plotting.evolution.n_curves"]),
    (lambda c: c["shapes"].update(h0_over_lc=[0.01 + 0.002 * i for i in range(500)]), ["shapes.h0_over_lc", "FEM job"]),
    # the refinement inside the continuation grows the mesh up to about four times fem.adapt.max_dofs
    (lambda c: c["fem"]["adapt"].update(max_dofs=10**7), ["fem.adapt.max_dofs", "dofs", "600000", "GiB"]),
    (lambda c: c["fem"]["adapt"].update(max_dofs=150_001), ["fem.adapt.max_dofs", "dofs"]),
])
def test_a_job_too_large_for_the_machine_is_refused_by_key_with_its_estimate(edit, words):
    """Before: 1e-4 meshes ran out of memory (std::bad_alloc at 4 GB), alpha_max 1e9 gave a MemoryError
    naming no key, 2e8 took 3.3 GB in the dry run, dpi 100000 killed the figure job."""
    cfg = tiny_config()
    edit(cfg)
    msg = refusal(cfg)
    assert all(w in msg for w in words) and "about" in msg, msg


def test_a_large_refinement_budget_passes_where_refinement_cannot_spend_it():
    """fem.adapt.max_dofs bounds what refinement can reach: with the refinement off, or no refinement
    allowed, the mesh stays as built and a large budget is no risk; the largest budget allowed passes."""
    for adapt in ({"enabled": False, "max_dofs": 10**7}, {"max_refinements": 0, "max_dofs": 10**7},
                  {"max_dofs": config_limits.MAX_FEM_DOFS // config_limits.REFINEMENT_GROWTH}):
        cfg = tiny_config()
        cfg["fem"]["adapt"].update(adapt)
        start_up(cfg)


def test_one_refinement_at_most_quadruples_the_cell():
    """The bound the refinement budget's check relies on (config_limits.REFINEMENT_GROWTH): one
    refinement (rtgel.fem.adapt.refine_mesh, NGSolve's bisection with its conforming closure) splits
    each triangle into at most four, whatever is marked: every element, half, a tenth, a few, three
    passes each; and the P2 dofs grow by less than the elements do."""
    import ngsolve as ng
    import numpy as np

    from rtgel.fem.adapt import refine_mesh
    from rtgel.fem.cell import CELL_RADIUS, FILM_HEIGHT, MeshSpec, build_cell
    from rtgel.pendant import pendant_drop

    drop, rng, growth = pendant_drop(1.0, 101), np.random.default_rng(7), []
    for fraction in (1.0, 0.5, 0.1, 0.02):
        mesh = build_cell(drop.r, drop.z, FILM_HEIGHT, CELL_RADIUS, MeshSpec(maxh_rel=0.3, maxh_max=0.4)).mesh
        for _ in range(3):
            elements, dofs = mesh.ne, ng.VectorH1(mesh, order=2).ndof
            refine_mesh(mesh, rng.random(elements) < fraction, 2)
            growth.append((mesh.ne / elements, ng.VectorH1(mesh, order=2).ndof / dofs))
    assert max(g for g, _ in growth) <= config_limits.REFINEMENT_GROWTH
    assert max(g for g, _ in growth) == config_limits.REFINEMENT_GROWTH  # all marked: the bound is reached
    assert all(d < config_limits.REFINEMENT_GROWTH for _, d in growth)


def test_the_checks_of_the_sizes_allow_the_shipped_and_a_fine_mesh():
    """The limits refuse only what exhausts the machine: the shipped config, and a mesh four times finer than
    the default (the convergence studies' finest, docs/physics.md), pass."""
    from conftest import load_config

    start_up(load_config())
    cfg = load_config()
    cfg["fem"]["mesh"].update(maxh_rel=0.15 / 4, maxh_max=0.25 / 4, maxh_min=0.05 / 4, film_layers=4)
    config_limits.check_job_sizes(cfg)


@pytest.mark.parametrize("spec, h0", [
    ({"maxh_rel": 0.05, "maxh_max": 0.05, "maxh_min": 0.02}, 1.0),
    ({"maxh_rel": 0.05, "maxh_max": 0.05, "maxh_min": 0.02}, 2.1),
    ({"maxh_rel": 0.04, "maxh_max": 0.04, "maxh_min": 0.02, "film_layers": 2}, 0.25),
    # configs/fem_reach.yaml's mesh with a base zone four times finer than it ships: the zone dominates
    ({"maxh_rel": 0.225, "maxh_max": 0.375, "maxh_min": 0.075, "base_zone_r": 1.5, "base_zone_z": 0.05,
      "base_zone_h": 0.025 / 4}, 1.0),
])
def test_the_mesh_estimate_is_within_a_factor_two_of_netgens_mesh(spec, h0):
    """Independent of the estimate: the triangles netgen actually makes for the drop's cell (rtgel.fem.cell)
    on meshes fine enough to matter. The estimate may err high (it refuses early), never far."""
    from rtgel import pendant
    from rtgel.fem.cell import CELL_RADIUS, FILM_HEIGHT, MeshSpec, drop_cell

    mesh = {**{k: v for k, v in vars(MeshSpec()).items()}, **spec}
    actual = drop_cell(pendant.pendant_drop(h0, 101), FILM_HEIGHT, CELL_RADIUS, MeshSpec(**mesh)).mesh.ne
    estimate = config_limits.cell_elements(mesh, h0, FILM_HEIGHT, CELL_RADIUS)
    assert 0.8 <= estimate / actual <= 2.0, (estimate, actual)


@pytest.mark.slow
def test_the_3d_estimate_is_within_a_factor_two_of_netgens_wedge():
    """Independent of the estimate: the tetrahedra of the default wedge netgen makes (rtgel.fem3d.wedge)."""
    from rtgel import pendant
    from rtgel.fem3d.wedge import WedgeSpec, build_wedge

    drop = pendant.pendant_drop(1.0, 101)
    actual = build_wedge(drop.r, drop.z, spec=WedgeSpec()).mesh.ne
    estimate = config_limits.wedge_elements({}, 1.0, 0.05, config_limits.DEFAULT_CELL_RADIUS)
    assert 0.8 <= estimate / actual <= 2.0, (estimate, actual)


def test_the_dofs_per_triangle_are_the_elements_own():
    """Independent of the estimate: NGSolve's mixed spaces (rtgel.fem.neohooke.mixed_space) on the cells of
    h0 = 0.5, 1 and 2 l_c have 0.95-1 times the dofs per triangle config_limits counts from the polynomial
    orders, for every element the schema allows at every order it takes (Taylor-Hood 2 to 5: 5.2 to 35 per
    triangle); the count may err high (it sizes a memory request and the dofs limit)."""
    from rtgel import pendant
    from rtgel.config_values import SCHEMA
    from rtgel.fem.cell import CELL_RADIUS, FILM_HEIGHT, MeshSpec, drop_cell
    from rtgel.fem.neohooke import BUBBLE_ELEMENTS, mixed_space

    schema = yaml.safe_load(SCHEMA.read_text())["properties"]["fem"]["properties"]
    orders = range(schema["mesh"]["properties"]["order"]["minimum"], schema["mesh"]["properties"]["order"]["maximum"] + 1)
    assert config_limits.BUBBLE_ELEMENTS == BUBBLE_ELEMENTS
    assert sorted(schema["element"]["enum"]) == sorted(["taylor_hood", *BUBBLE_ELEMENTS])
    for h0 in (0.5, 1.0, 2.0):
        for order in orders:
            mesh = drop_cell(pendant.pendant_drop(h0, 101), FILM_HEIGHT, CELL_RADIUS, MeshSpec(order=order)).mesh
            for element in schema["element"]["enum"]:
                if element in BUBBLE_ELEMENTS and BUBBLE_ELEMENTS[element][0] != order:
                    continue
                fes, _ = mixed_space(mesh, order, element, True)
                ratio = fes.ndof / mesh.ne / config_limits.dofs_per_triangle(element, order)
                assert 0.95 <= ratio <= 1.0, (h0, element, order, fes.ndof / mesh.ne)


def test_the_dofs_per_tetrahedron_are_the_3d_checks_own():
    """Independent of the estimate: the 3D check's Taylor-Hood space (rtgel.fem3d.model) on the default wedges
    of h0 = 1 and 2 l_c has 0.95-1 times the dofs per tetrahedron config_limits counts, at every order the
    schema takes (5.6 per tetrahedron at order 2, 43 at order 4)."""
    import ngsolve as ng

    from rtgel import pendant
    from rtgel.config_values import SCHEMA
    from rtgel.fem3d.wedge import WedgeSpec, build_wedge

    order = yaml.safe_load(SCHEMA.read_text())["properties"]["fem3d"]["properties"]["mesh"]["properties"]["order"]
    for h0 in (1.0, 2.0):
        drop = pendant.pendant_drop(h0, 101)
        mesh = build_wedge(drop.r, drop.z, spec=WedgeSpec()).mesh
        for k in range(order["minimum"], order["maximum"] + 1):
            ndof = (ng.VectorH1(mesh, order=k) * ng.H1(mesh, order=k - 1)).ndof
            assert 0.95 <= ndof / mesh.ne / config_limits.dofs_per_tet(k) <= 1.0, (h0, k, ndof / mesh.ne)


@pytest.mark.parametrize("edit, words", [
    # Taylor-Hood of order 5 has 35 dofs per triangle, not the 5.3 of order 2
    (lambda c: c["fem"].update(element="taylor_hood", mesh={**c["fem"]["mesh"], "order": 5, "maxh_rel": 0.015,
                                                             "maxh_max": 0.025, "maxh_min": 0.025}),
     ["fem.mesh.order", "dofs", "order 5", "600000"]),
    # order 4 has 43 dofs per tetrahedron, 7.5 times order 2's
    (lambda c: c["fem3d"]["mesh"].update(h_drop_rel=0.1, h_min=0.05, h_max=0.1, h_film=0.1, order=4),
     ["fem3d.mesh", "dofs", "order 4"]),
])
def test_a_mesh_of_a_high_order_is_sized_by_its_dofs(edit, words):
    """Before: the 2D estimate counted 5.3 dofs per triangle at any order, the 3D one tetrahedra alone: a
    mesh that passes at order 2 is refused at the order that makes its job too large, by the order's key."""
    cfg = tiny_config()
    edit(cfg)
    msg = refusal(cfg)
    assert all(w in msg for w in words), msg
    if "fem3d" not in msg:  # the same mesh at order 2 passes, and the memory request follows the order
        low = tiny_config()
        edit(low)
        low["fem"]["mesh"]["order"] = 2
        start_up(low)
        high = {**low, "fem": {**low["fem"], "mesh": {**low["fem"]["mesh"], "order": 3}}}
        assert config_limits.fem_job_mb(high) > config_limits.fem_job_mb(low)


def _fem_job_requests(cfg, tmp_path, target="figures"):
    """{rule: mem_mb} of the FEM jobs a dry run of `target` with `cfg` plans, as Snakemake prints them."""
    import re

    proc = run_snakemake(tmp_path, cfg, target, "-n")
    requests = {}
    for block in re.split(r"\n\s*\n", proc.stdout + proc.stderr):  # one block per planned job
        rule, mb = re.search(r"^(?:local)?rule (\w+):", block, re.M), re.search(r"mem_mb=(\d+)", block)
        if rule and "fem" in rule[1] and mb:
            requests.setdefault(rule[1], set()).add(int(mb[1]))
    assert requests, proc.stdout[-2000:]
    return requests


def test_a_fem_job_asks_for_the_memory_its_mesh_can_reach(tmp_path):
    """The FEM jobs' mem_mb (which SLURM enforces) follows the most dofs the config lets a mesh reach:
    the floor of 1000 MB for the tiny config; with fem.adapt.max_dofs 100000 the curves' jobs ask for
    fem_job_mb's estimate, above the 970 MB such a job peaked at (docs/design.md#job-sizes), while the
    figures' runs, which never refine, keep the floor; so does a sensitivity variant with that budget, beside
    one without it. The SLURM profile sets no mem_mb for the FEM rules,
    which would replace the estimate."""
    cfg = tiny_config()
    assert _fem_job_requests(cfg, tmp_path / "tiny") == {"fem": {1000}, "fem_figure_drop_to_hair": {1000}, "fem_figure_stretching": {1000}}
    cfg["fem"]["adapt"]["max_dofs"] = 100_000
    requests = _fem_job_requests(cfg, tmp_path / "budget")
    assert requests["fem"] == {config_limits.fem_job_mb(cfg)} and config_limits.fem_job_mb(cfg) > 970
    assert requests["fem_figure_stretching"] == {1000}
    # a sensitivity variant asks for its own mesh's memory, the others keep the main section's
    cfg = tiny_config()
    cfg["sensitivity"] = {"h0_over_lc": [1.0], "variants": [{"name": "budget", "fem": {"adapt": {"max_dofs": 100_000}}},
                                                            {"name": "film_half", "fem": {"film_height": 0.025}}]}
    assert _fem_job_requests(cfg, tmp_path / "variants", "sensitivity")["sensitivity_fem"] == {1000, requests["fem"].pop()}
    with open(Path(__file__).parents[1] / "profiles" / "slurm" / "config.yaml") as f:
        profile = yaml.safe_load(f)
    assert not any("mem_mb" in (profile["set-resources"].get(rule) or {}) for rule in ("fem", "sensitivity_fem", "fem_figure_drop_to_hair", "fem_figure_stretching"))


def test_the_memory_request_grows_with_the_mesh_the_config_allows():
    """Monotone in what sets the mesh: a larger refinement budget, a finer mesh, a higher order never ask
    for less; the request covers the measured peaks (docs/design.md#job-sizes: 527 MB for the
    fem_reach overlay, 970 MB with max_dofs 100000 over it, both 40000+ dofs of the order-3 element)."""
    from conftest import load_config, overlaid_config, ROOT

    cfg = load_config()
    budgets = [config_limits.fem_job_mb({**cfg, "fem": {**cfg["fem"], "adapt": {**cfg["fem"]["adapt"], "max_dofs": n}}})
               for n in (1000, 12000, 40000, 100000, 150000)]
    assert budgets == sorted(budgets) and budgets[0] == config_limits.MIN_FEM_JOB_MB
    fine = copy.deepcopy(cfg)
    fine["fem"]["mesh"].update(maxh_rel=0.15 / 4, maxh_max=0.25 / 4, maxh_min=0.05 / 4, film_layers=4)
    fine["fem"]["adapt"]["enabled"] = False
    assert config_limits.fem_job_mb(fine) > config_limits.fem_job_mb(fine, fem={**fine["fem"], "mesh": cfg["fem"]["mesh"]})
    assert config_limits.fem_job_mb(fine, fem={**fine["fem"], "element": "p3bubble_p2disc"}) > config_limits.fem_job_mb(fine)
    overlay = overlaid_config(ROOT / "configs" / "fem_reach.yaml")
    assert config_limits.fem_job_mb(overlay) >= 527 * config_limits.FEM_MEMORY_MARGIN
    overlay["fem"]["adapt"]["max_dofs"] = 100_000
    assert config_limits.fem_job_mb(overlay) >= 970 * config_limits.FEM_MEMORY_MARGIN


def test_the_estimates_constants_are_the_librarys():
    """The numbers rtgel.config_limits keeps (so that start-up imports neither netgen nor scipy) agree with
    the library: the WedgeSpec and AdaptSettings defaults, the cell radius pi sqrt(2), the stability limit of Eq. 5 (to the
    schema's four decimals) and the widest foot, the first zero of J1 (the flat-drop limit of Eq. 5)."""
    from scipy.special import jn_zeros

    from rtgel import pendant
    from rtgel.fem.adapt import AdaptSettings
    from rtgel.fem.cell import CELL_RADIUS
    from rtgel.fem3d.wedge import WedgeSpec

    assert {k: getattr(WedgeSpec(), k) for k in config_limits.WEDGE_SPEC_DEFAULTS} == config_limits.WEDGE_SPEC_DEFAULTS
    assert {k: getattr(AdaptSettings(), k) for k in config_limits.ADAPT_DEFAULTS} == config_limits.ADAPT_DEFAULTS
    assert config_limits.DEFAULT_CELL_RADIUS == pytest.approx(CELL_RADIUS, rel=1e-12)
    assert config_limits.STABILITY_LIMIT_H0 == pytest.approx(pendant.stability_limit().h0, abs=1e-4)
    assert config_limits.MAX_FOOT_RADIUS == pytest.approx(jn_zeros(1, 1)[0], abs=1e-4)
    assert pendant.pendant_drop(0.01, 51).r[-1] <= config_limits.MAX_FOOT_RADIUS + 1e-4


def test_a_drop_too_small_to_solve_is_refused_by_key():
    """Before: shapes.h0_over_lc [1e-9, ...] ended in a brentq traceback in the shapes job."""
    for path in [("shapes", "h0_over_lc"), ("fem3d", "h0_over_lc"), ("figures", "drop_to_hair", "h0_over_lc"),
                 ("figures", "stretching", "h0_over_lc")]:
        msg = refusal(edited(path, [1e-9, 1.0]))
        assert "0.01" in msg and path[-1] in msg, msg


def test_the_smallest_drop_allowed_is_solved():
    """The floor 0.01 l_c is one the shape integration (Eq. 5) reaches: its profile ends on the film."""
    from rtgel import pendant

    drop = pendant.pendant_drop(0.01, 51)
    assert drop.z[0] == pytest.approx(0.01, rel=1e-6) and abs(drop.z[-1]) < 1e-9


# ------------------------------------------------------------------ principle 3: a config's error text is bounded


ALIAS_BOMB = textwrap.dedent("""\
    a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
    b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]
    c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]
    d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]
    e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]
    f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]
    g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]
    """)


def test_a_yaml_alias_bomb_is_refused_in_few_words():
    """Before: refused, but with 19 MB of expanded config in the message. 10^7 values, counted up to the limit."""
    cfg = {**tiny_config(), "melts": {"x": {"gamma_N_per_m": yaml.safe_load(ALIAS_BOMB)["g"], "rho_kg_per_m3": 1.0}}}
    with pytest.raises(ValueError) as info:
        check_values(cfg)
    assert "more than 100000 values" in str(info.value) and len(str(info.value)) < 500


@pytest.mark.parametrize("path, value", [
    (("fit", "alpha_tilde_bounds"), [0.001 * (i + 1) for i in range(50000)][::-1]),
    (("experiments", "fig1_vps8", "melt"), ["VPS-8"] * 50000),
    (("archive", "name"), "x" * 50000),
])
def test_every_config_message_is_bounded_whatever_the_value(path, value):
    """A huge value in any key is named, and quoted in a few hundred characters at most."""
    msg = refusal(_set(tiny_config(), path, value))
    assert ".".join(map(str, path)) in msg and len(msg) < 4 * MAX_QUOTED + 300, msg[:1000]


@pytest.mark.slow
def test_the_workflow_refuses_an_alias_bomb_in_few_words(tmp_path):
    """The same at `snakemake -n`: the config file itself carries the bomb; the output stays small."""
    text = yaml.safe_dump(tiny_config(), sort_keys=False) + ALIAS_BOMB
    (tmp_path / "config.yaml").write_text(text)
    cmd = [sys.executable, "-m", "snakemake", "-n", "-s", str(run_snakemake.__globals__["SNAKEFILE"]), "-d", str(tmp_path),
           "--configfile", str(tmp_path / "config.yaml"), "--cores", "1"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "more than 100000 values" in out and len(out) < 20_000, out[-3000:]


# ------------------------------------------------------------------ principle 3: no FIFO or device as a data file


def _hairs(path, name="mine"):
    return {"name": name, "path": str(path), "kind": "hairs", "experiment": "fig1_vps8"}


def _refused_in_a_subprocess(cfg, tmp_path):
    """check_config in a child (so a reader that waits on a FIFO fails the test instead of hanging it)."""
    cfg_path = tmp_path / "cfg.yaml"
    cfg_path.write_text(yaml.safe_dump(cfg))
    code = "import sys, yaml; from rtgel.config import check_config; check_config(yaml.safe_load(open(sys.argv[1])))"
    proc = subprocess.run([sys.executable, "-c", code, str(cfg_path)], capture_output=True, text=True, timeout=60)
    assert proc.returncode != 0
    return proc.stderr.strip().splitlines()[-1]


def test_a_fifo_or_device_as_a_measurement_file_is_refused(tmp_path):
    """Before: read as a file (a FIFO waits for a writer for ever; /dev/zero never ends)."""
    fifo = tmp_path / "hairs.csv"
    os.mkfifo(fifo)
    cfg = tiny_config()
    cfg["measurements"] = [_hairs(fifo)]
    assert "is a FIFO (named pipe), not a regular file" in _refused_in_a_subprocess(cfg, tmp_path)
    cfg["measurements"] = [_hairs("/dev/zero")]
    assert "/dev/zero: is a character device" in _refused_in_a_subprocess(cfg, tmp_path)


def test_a_fifo_as_a_figures_measured_file_is_refused_by_key(tmp_path):
    fifo = tmp_path / "measured.csv"
    os.mkfifo(fifo)
    cfg = tiny_config()
    cfg["figures"]["lambda_alpha"]["measured"] = str(fifo)
    msg = _refused_in_a_subprocess(cfg, tmp_path)
    assert "figures.lambda_alpha.measured" in msg and "FIFO" in msg, msg


def test_a_measurement_file_of_too_many_heights_is_refused_by_name(tmp_path, monkeypatch):
    """The limit on the number of heights holds for declared files as for synthetic sets (lowered to 3 here)."""
    import rtgel.config

    monkeypatch.setattr(rtgel.config, "MAX_HEIGHTS", 3)
    path = tmp_path / "h.csv"
    path.write_text("h_over_lc\n1.0\n1.2\n1.4\n1.6\n")
    cfg = tiny_config()
    cfg["measurements"] = [_hairs(path)]
    msg = refusal(cfg)
    assert "measurements[mine]" in msg and "4 heights, more than the limit 3" in msg, msg


def test_a_measurement_file_too_large_is_refused_unread(tmp_path):
    """The size is read from stat, before any byte (a 256 MiB limit; here lowered to 10 bytes)."""
    from rtgel import measurements

    path = tmp_path / "h.csv"
    path.write_text("h_over_lc\n1.0\n1.2\n")
    with pytest.raises(measurements.MeasurementError, match="more than the 10"):
        measurements.require_regular_file(path, max_bytes=10)


# ------------------------------------------------------------------ principle 4: every section checked alike


@pytest.mark.parametrize("edit, words", [
    (lambda c: c["fem3d"].update(h0_over_lc=[1.0, 3.0]), ["fem3d.h0_over_lc[1]", "2.1528"]),
    (lambda c: c["fem3d"].update(h0_over_lc=[1.0, 1.0]), ["fem3d.h0_over_lc", "non-unique"]),
    (lambda c: c["fem3d"].update(alpha_max=8.5, alpha_step=1.0), ["fem3d.alpha_max", "multiple of", "fem3d.alpha_step"]),
    (lambda c: c["fem3d"].update(mesh={"h_min": 0.2, "h_max": 0.1}), ["fem3d.mesh.h_min", "fem3d.mesh.h_max"]),
    (lambda c: c["fem3d"].update(film_height=float("nan")), ["fem3d.film_height", "finite"]),
    (lambda c: c["figures"]["stretching"].update(h0_over_lc=[0.75, 2.5]), ["figures.stretching.h0_over_lc[1]", "2.1528"]),
    (lambda c: c["plotting"].update(colormap="no_such_map"), ["plotting.colormap", "'no_such_map'", "colormap"]),
    (lambda c: c["plotting"]["stretching"].update(energy_colormap="magmaa"), ["plotting.stretching.energy_colormap"]),
    (lambda c: c["plotting"]["axisymmetry_check"].update(energy_colormap="x"), ["plotting.axisymmetry_check.energy_colormap"]),
    (lambda c: c["plotting"]["drop_to_hair"].update(fill_color="not-a-colour"), ["plotting.drop_to_hair.fill_color", "colour"]),
    (lambda c: c["archive"]["compare"].update(rtol=1.0), ["archive.compare.rtol", "[0, 1)"]),
    (lambda c: c["fit"].update(ci_level=0.3), ["fit.ci_level", "[0.5, 1)"]),
    (lambda c: c["fit"].update(alpha_tilde_bounds=[1e-308, 60.0]), ["fit.alpha_tilde_bounds[0]", "1e-06"]),
    (lambda c: c["fit"].update(alpha_tilde_bounds=[0.001, 1e300]), ["fit.alpha_tilde_bounds[1]", "1000"]),
    (lambda c: c["measurements"].append({"name": "d", "path": "x.csv", "kind": "stretched_drops",
                                         "experiment": "fig2_pdms", "rel_err": 2.0}), ["measurements[0].rel_err", "[1e-6, 1)"]),
    (lambda c: c["fit"].update(beta_value=1.0), ["fit.beta_value", "(0, 1)"]),
    (lambda c: c["synthetic"].update(beta=1.0), ["synthetic.beta", "(0, 1)"]),
])
def test_every_section_gets_the_checks_of_the_best_checked(edit, words):
    """Before: fem3d h0 = 3.0 and an off-grid fem3d alpha_max passed the dry run and failed in the job;
    an invalid colormap or fill_color ended in a matplotlib traceback in the figure job."""
    cfg = tiny_config()
    edit(cfg)
    msg = refusal(cfg)
    assert all(w in msg for w in words), msg


def test_matplotlib_colours_and_colormaps_pass():
    cfg = tiny_config()
    cfg["plotting"].update(colormap="cividis")
    cfg["plotting"]["drop_to_hair"]["fill_color"] = "tab:blue"
    cfg["plotting"]["stretching"]["energy_colormap"] = "inferno"
    start_up(cfg)


NAME_KEYS = [
    ("archive.name", lambda c, v: c["archive"].update(name=v)),
    ("measurements[0].name", lambda c, v: c.update(measurements=[{**_hairs("h.csv"), "name": v}])),
    ("experiments", lambda c, v: c["experiments"].update({v: dict(c["experiments"]["fig1_vps8"])})),
    ("synthetic.patterns", lambda c, v: c["synthetic"]["patterns"].update({v: dict(c["synthetic"]["patterns"]["fig4b_vps8"])})),
]


@pytest.mark.parametrize("value", ["../up", "é", "x" * 300, "a/b", ".hidden"])
@pytest.mark.parametrize("key, edit", NAME_KEYS, ids=[k for k, _ in NAME_KEYS])
def test_a_name_that_becomes_a_path_is_refused_by_key(key, edit, value):
    """Before: `../` and `é` passed and failed as a MissingInputException naming a file; a 300-character
    archive.name ended in 'File name too long'."""
    cfg = tiny_config()
    edit(cfg, value)
    msg = refusal(cfg)
    assert key in msg and "64 characters" in msg, msg


def test_names_of_64_safe_characters_pass_the_name_check():
    cfg = tiny_config()
    cfg["archive"]["name"] = "A" * 64
    check_values(cfg)


def test_apply_schema_fills_the_defaults_as_snakemakes_validate():
    """The Snakefile's apply_schema replaces snakemake.utils.validate: the same defaults in the same places."""
    from snakemake.utils import validate

    from rtgel.config_values import SCHEMA

    ours, theirs = tiny_config(), tiny_config()
    for cfg in (ours, theirs):
        for key in ("element", "condense", "continuation", "newton"):
            cfg["fem"].pop(key, None)
    apply_schema(ours)
    validate(theirs, str(SCHEMA))
    assert ours == theirs and ours["fem"]["element"] == "taylor_hood" and ours["fem"]["continuation"] == {}


def test_the_colour_memo_skips_matplotlib_only_for_names_it_accepted(tmp_path):
    """The memo remembers what matplotlib accepted (and which matplotlib); a new name is checked again,
    so a bad one is refused even with a memo, and a good memo never hides a bad name."""
    from rtgel.config import check_colours

    memo = tmp_path / ".snakemake" / "colours.json"
    plotting = tiny_config()["plotting"]
    check_colours(plotting, memo)
    remembered = memo.read_text()
    assert '"colormap", "viridis"' in remembered and '"colormap", "magma"' in remembered
    plotting["colormap"] = "no_such_map"
    with pytest.raises(ValueError, match="plotting.colormap = 'no_such_map' is not a matplotlib colormap"):
        check_colours(plotting, memo)
    assert memo.read_text() == remembered


def test_a_remembered_start_up_does_not_import_matplotlib(tmp_path):
    """What the memo is for: the second start-up's checks leave matplotlib unimported (docs/design.md#start-up)."""
    code = textwrap.dedent("""\
        import sys, yaml
        sys.path.insert(0, sys.argv[2])
        from conftest import tiny_config
        from rtgel.config import check_config
        check_config(tiny_config(), colour_memo=sys.argv[1])
        print("matplotlib" in sys.modules)
        """)
    memo, tests = str(tmp_path / "memo.json"), str(Path(__file__).parent)
    first, second = (subprocess.run([sys.executable, "-c", code, memo, tests], capture_output=True, text=True, check=True)
                     for _ in range(2))
    assert (first.stdout.strip(), second.stdout.strip()) == ("True", "False"), second.stderr[-2000:]


# ------------------------------------------------------------------ the schema memo (start-up)


def _remembered_start_up(cfg, memo):
    """The Snakefile's start-up with its memos (both in the memo's folder)."""
    apply_schema(cfg, memo=memo)
    check_config(cfg, colour_memo=memo.with_name("colours.json"), schema_memo=memo)


def test_the_schema_memo_gives_exactly_the_config_a_full_check_gives(tmp_path):
    """Checked against the memo-less path: the remembered config (second start-up) has the repr of the
    one validated and filled in full (Snakemake compares params by repr, so any difference of type or
    key order would rerun jobs), and check_config accepts it."""
    memo = tmp_path / ".snakemake" / "schema.json"
    full, first, second = tiny_config(), tiny_config(), tiny_config()
    apply_schema(full)
    _remembered_start_up(first, memo)
    written = memo.read_text()
    _remembered_start_up(second, memo)
    assert repr(first) == repr(full) and repr(second) == repr(full)
    assert memo.read_text() == written  # a hit rewrites nothing


def test_a_remembered_start_up_does_not_import_jsonschema(tmp_path):
    """What the memo is for: the second start-up's schema checks leave jsonschema unimported."""
    code = textwrap.dedent("""\
        import sys
        from pathlib import Path
        sys.path.insert(0, sys.argv[2])
        from conftest import tiny_config
        from rtgel.config import check_config
        from rtgel.config_values import apply_schema
        cfg, memo = tiny_config(), Path(sys.argv[1])
        apply_schema(cfg, memo=memo)
        check_config(cfg, colour_memo=memo.with_name("colours.json"), schema_memo=memo)
        print("jsonschema" in sys.modules)
        """)
    memo, tests = str(tmp_path / "schema.json"), str(Path(__file__).parent)
    first, second = (subprocess.run([sys.executable, "-c", code, memo, tests], capture_output=True, text=True, check=True)
                     for _ in range(2))
    assert (first.stdout.strip(), second.stdout.strip()) == ("True", "False"), second.stderr[-2000:]


@pytest.mark.parametrize("edit", [
    lambda c: c["shapes"].update(n_profile_points=float(c["shapes"]["n_profile_points"])),  # integer as float
    lambda c: c["fit"].update(alpha_tilde_bounds=[1.0, 0.5]),                              # not increasing
    lambda c: c["archive"].update(name="../x"),                                            # pattern
    lambda c: c["fem"].update(no_such_key=1),                                              # additionalProperties
])
def test_the_schema_memo_never_hides_a_bad_config(tmp_path, edit):
    """A memo holding the good config does not let a changed, bad one through: refused with the message
    of the memo-less check (checked against it), and the memo still vouches only for the good one."""
    memo = tmp_path / "schema.json"
    _remembered_start_up(tiny_config(), memo)
    written = memo.read_text()
    bad = tiny_config()
    edit(bad)
    expected = refusal(copy.deepcopy(bad))
    with pytest.raises(ValueError) as info:
        _remembered_start_up(bad, memo)
    assert str(info.value) == expected
    assert memo.read_text() == written


@pytest.mark.parametrize("damage", [
    lambda text: text[: len(text) // 2],                                       # truncated
    lambda text: "[1, 2]",                                                     # not an object
    lambda text: text.replace('"validator": "', '"validator": "0'),            # another validator wrote it
    lambda text: json.dumps({**json.loads(text), "config": 5}),                # wrong shape
    lambda text: json.dumps({**json.loads(text), "config": "{}"}),             # its config edited
])
def test_a_damaged_or_foreign_schema_memo_is_a_full_check(tmp_path, damage):
    """A memo that is not this validator's, well formed, is a miss: the config is checked in full
    (the same result as without a memo) and the memo written again."""
    memo = tmp_path / "schema.json"
    _remembered_start_up(tiny_config(), memo)
    good = memo.read_text()
    memo.write_text(damage(good))
    cfg, full = tiny_config(), tiny_config()
    apply_schema(full)
    apply_schema(cfg, memo=memo)
    assert repr(cfg) == repr(full) and memo.read_text() == good


def test_a_config_json_would_not_give_back_is_not_remembered(tmp_path):
    """A config holding what JSON does not give back exactly (an OrderedDict, as Snakemake reads a JSON
    config file) is validated in full every time and never remembered, so its params keep their repr."""
    memo = tmp_path / "schema.json"
    for path in (("fem",), ("fem", "mesh")):
        cfg = tiny_config()
        _set(cfg, path, OrderedDict(_get(cfg, path)))
        apply_schema(cfg, memo=memo)
        assert not memo.exists()
        assert type(_get(cfg, path)) is OrderedDict


# ------------------------------------------------------------------ sizes and messages the checks above leave out


@pytest.mark.parametrize("edit, key", [
    # 10^9 hairs per pattern: the eq3_bias job asks numpy for 7.45 GiB (8 bytes a height) and dies with a
    # MemoryError that names no key; 10^9 seeds are 10^9 fits of ~0.45 s each (config.yaml's comment)
    (lambda c: c["eq3_bias"].update(n=[10**9]), "eq3_bias.n"),
    (lambda c: c["eq3_bias"].update(seeds=10**9), "eq3_bias.seeds"),
    (lambda c: c["eq3_bias"].update(n_alpha_tilde=10**9), "eq3_bias.n_alpha_tilde"),
])
def test_the_eq3_bias_study_s_size_is_refused_by_key(edit, key):
    """The study's patterns (n hairs each, n_alpha_tilde x seeds of them per n) set its job's memory and time
    as synthetic.patterns.<name>.n sets synthetic_data's: refused at start-up by the key, with the estimate."""
    cfg = tiny_config()
    edit(cfg)
    msg = refusal(cfg)
    assert key in msg and "about" in msg, msg[:1000]


@pytest.mark.parametrize("path", [
    ("plotting", "colormap"),
    ("plotting", "drop_to_hair", "fill_color"),
    ("figures", "drop_to_hair", "G_from"),
    ("fit", "initial"),
    ("figures", "stretching", "experiment"),
    ("experiments", "fig1_vps8", "melt"),
])
def test_every_cross_check_message_is_bounded_whatever_the_value(path):
    """As test_every_config_message_is_bounded_whatever_the_value, for the checks after the schema (colours,
    colormaps and cross-references): a 50000-character string is named by its key and quoted shortened."""
    msg = refusal(_set(tiny_config(), path, "x" * 50000))
    assert ".".join(path) in msg and len(msg) < 4 * MAX_QUOTED + 300, (len(msg), msg[:300])


@pytest.mark.parametrize("key, value", [("rho_kg_per_m3", 1e308), ("gamma_N_per_m", 1e-308)])
def test_a_melt_property_out_of_any_real_process_is_refused_by_key(key, value):
    """The CLI refuses --rho 1e308 and --gamma 1e-308 (rtgel.ranges: [1, 1e5] kg/m^3, [1e-4, 10] N/m); the same
    values in a melt enter every fit of its experiments (l_c, g_eff) and must stop the start-up, not the fit_G job."""
    cfg = tiny_config()
    cfg["melts"]["VPS-8"][key] = value
    msg = refusal(cfg)
    assert f"melts.VPS-8.{key}" in msg, msg[:1000]


# ------------------------------------------------------------------ a tester's defects of the start-up checks


def _variant(fem):
    """The tiny config with one sensitivity variant overriding `fem`."""
    cfg = tiny_config()
    cfg["sensitivity"]["variants"] = [{"name": "probe", "fem": fem}]
    return cfg


@pytest.mark.parametrize("order", [3, 4, 5])
def test_a_bubble_element_of_another_order_is_refused_by_key(order):
    """Before: p2bubble_p1disc at fem.mesh.order 3-5 passed, and every FEM job failed in mixed_space; each
    bubble element (config_limits.BUBBLE_ELEMENTS, rtgel.fem.neohooke's) has one order, in fem and in every
    sensitivity variant."""
    cfg = tiny_config()
    cfg["fem"].update(element="p2bubble_p1disc")
    cfg["fem"]["mesh"]["order"] = order
    msg = refusal(cfg)
    assert "fem.mesh.order" in msg and "p2bubble_p1disc" in msg and "must be 2" in msg, msg
    msg = refusal(_variant({"element": "p2bubble_p1disc", "mesh": {"order": order}}))
    assert "sensitivity.variants[0] (probe)" in msg and "must be 2" in msg, msg
    msg = refusal(_variant({"element": "p3bubble_p2disc", "mesh": {"order": 2 if order == 3 else order}}))
    assert "sensitivity.variants[0] (probe)" in msg and "must be 3" in msg, msg


def _no_crash(cfg):
    """start_up(cfg) passes or refuses with a keyed message (no OverflowError, ZeroDivisionError, ...): the
    message, or None."""
    try:
        start_up(cfg)
    except ValueError as exc:
        assert str(exc).startswith("config: ") and len(str(exc)) < 1000, str(exc)[:1000]
        return str(exc)
    return None


@pytest.mark.parametrize("edit", [
    lambda c: c["fem"]["mesh"].update(maxh_min=1.0e200, maxh_max=1.0e200),
    lambda c: c["fem"]["mesh"].update(maxh_min=1.0e-300, maxh_max=1.0e-300, maxh_rel=1.0e-300),
    lambda c: c["fem3d"]["mesh"].update(h_min=1e120, h_max=1e120),
    lambda c: c["fem3d"]["mesh"].update(h_film=1e120),
    lambda c: c["fem3d"]["mesh"].update(core_r=1e200),
    lambda c: c["fem3d"]["mesh"].update(h_min=1e-300, h_max=1e-300, h_film=1e-300),
    lambda c: c["fem"]["mesh"].update(base_zone_r=1e200, base_zone_h=1e-300),
    lambda c: c["sensitivity"].update(variants=[{"name": "probe", "fem": {"mesh": {"maxh_min": 1e-300, "maxh_max": 1e-300}}}]),
    lambda c: c["sensitivity"].update(variants=[{"name": "probe", "fem": {"mesh": {"maxh_min": 1e200, "maxh_max": 1e200}}}]),
])
def test_no_size_estimate_crashes_on_a_huge_or_tiny_number(edit):
    """Before: maxh 1e200 and the wedge's h 1e120 ended in an OverflowError of the estimate (h**2, h**3) naming
    no key. Every estimate guards its overflow: such a config passes or is refused by key."""
    cfg = tiny_config()
    edit(cfg)
    _no_crash(cfg)


@pytest.mark.parametrize("path", [
    ("shapes", "n_profile_points"), ("eq3_bias", "n", 0), ("eq3_bias", "n_alpha_tilde"), ("fem", "adapt", "max_dofs"),
    ("fem", "alpha_max"), ("synthetic", "initial", "n"),
])
def test_an_integer_beyond_the_floats_is_refused_by_key(path):
    """Before: a 400-digit integer crashed the size checks (formatting it with :.3g); every check computes with
    floats, so it is refused as no finite number, by key, in few words."""
    msg = _no_crash(_set(tiny_config(), path, 10**400))
    assert msg is not None and key_path(path) in msg and "finite" in msg and "401 digits" in msg, msg


def test_an_integer_beyond_the_floats_in_a_variant_is_refused_by_key():
    msg = _no_crash(_variant({"alpha_max": 10**400}))
    assert msg is not None and "sensitivity.variants[0].fem.alpha_max" in msg, msg


def test_the_size_messages_show_any_number():
    assert config_limits.shown(10**400) == "1e+400" and config_limits.shown(2.5e7) == "2.5e+07"
    assert config_limits.shown(-(10**400)) == "-1e+400"


@pytest.mark.parametrize("radius", [3.0, 3.7])
def test_a_cell_narrower_than_a_drops_foot_is_refused_by_key(radius):
    """Before: fem.cell_radius inside the drops' feet passed and every FEM job failed in cell_geometry ('the
    foot radius ... must lie inside the cell radius'); a variant's radius is checked against its drops
    (sensitivity.h0_over_lc: 1 l_c, foot 3.707 l_c)."""
    cfg = tiny_config()
    cfg["fem"]["cell_radius"] = radius
    msg = refusal(cfg)
    assert "fem.cell_radius" in msg and "foot" in msg, msg
    msg = refusal(_variant({"cell_radius": radius}))
    assert "sensitivity.variants[0] (probe)" in msg and "fem.cell_radius" in msg, msg


def test_a_cell_just_wider_than_the_feet_passes():
    """The variant's drops only: h0 = 1 l_c has its foot at 3.7074 l_c, the family's 0.5 at 3.80."""
    start_up(_variant({"cell_radius": 3.71}))


def test_the_foot_radii_are_the_drops_and_their_bound_lies_below():
    """config_limits.FOOT_RADII against rtgel.pendant (Eq. 5), rounded down to 1e-4, and foot_radius_bound
    below every drop's foot between them, within 2e-3 (the curve is concave)."""
    import numpy as np

    from rtgel import pendant

    for h0, r in config_limits.FOOT_RADII:
        assert 0 <= pendant.pendant_drop(h0, 51).r[-1] - r < 1e-4, h0
    for h0 in np.linspace(0.01, config_limits.STABILITY_LIMIT_H0, 60):
        foot = pendant.pendant_drop(float(h0), 51).r[-1]
        assert 0 <= foot - config_limits.foot_radius_bound(float(h0)) < 2e-3, h0


@pytest.mark.parametrize("path", [
    ("fem", "mesh", "refine_tip"), ("fem", "mesh", "refine_foot"), ("fem", "mesh", "refine_root"),
    ("fem", "mesh", "refine_root_zone"), ("fem3d", "mesh", "h_core_rel"), ("fem3d", "mesh", "h_foot_rel"),
])
def test_every_mesh_refinement_has_a_floor(path):
    """Before: fem.mesh.refine_tip 1e-12 passed and build_cell did not finish in 60 s; every relative element size
    has the same floor, a thousandth of the drop's (1e-3 to 1e-5 mesh in 0.1 s)."""
    msg = refusal(_set(tiny_config(), path, 1e-12))
    assert key_path(path) in msg and "0.001" in msg, msg


@pytest.mark.parametrize("edit, key", [
    (lambda c: c["plotting"].update(column_width_in=0.001), "plotting.column_width_in"),
    (lambda c: c["plotting"].update(dpi=100000, column_width_in=1.0), "plotting.dpi"),
    (lambda c: c["plotting"].update(dpi=10**10), "plotting.dpi"),
])
def test_a_figure_size_that_means_nothing_is_refused_by_key(edit, key):
    """Before: a width of 0.001 in ('cannot write empty image'), dpi 100000 at 0.01 in (a MemoryError drawing
    the text) and dpi 1e10 passed: dpi in [50, 2400], a column 1 to 20 inches wide."""
    cfg = tiny_config()
    edit(cfg)
    msg = refusal(cfg)
    assert key in msg and "refused" in msg, msg


@pytest.mark.parametrize("path, value, key", [
    (("instability", "coating_thickness_m"), 1e200, "instability.coating_thickness_m"),
    (("instability", "coating_thickness_m"), 1e-300, "instability.coating_thickness_m"),
    (("instability", "viscosity_Pa_s"), 1e200, "instability.viscosity_Pa_s"),
    (("instability", "viscosity_Pa_s"), 1e-300, "instability.viscosity_Pa_s"),
    (("instability", "omega1_rpm_range"), [1e-300, 1e300], "instability.omega1_rpm_range[0]"),
    (("instability", "omega1_rpm_range"), [100.0, 1e300], "instability.omega1_rpm_range[1]"),
    (("experiments", "fig1_vps8", "omega1_rpm"), 1e-300, "experiments.fig1_vps8.omega1_rpm"),
])
def test_the_instability_sweep_s_values_have_physical_ranges(path, value, key):
    """Before: a thickness or viscosity of 1e200 and speeds of 1e-300 to 1e300 rpm passed (OverflowError or inf
    in the sweep); the speeds take rtgel.ranges.SPEED, and their acceleration on every cylinder
    rtgel.ranges.ACCELERATION, as the experiments' do."""
    msg = refusal(edited(path, value))
    assert key in msg and ("refused" in msg or "must be" in msg), msg


@pytest.mark.parametrize("path, value, key", [
    (("synthetic", "patterns", "fig4b_vps8", "G_Pa"), 1e-300, "synthetic.patterns.fig4b_vps8.G_Pa"),
    (("synthetic", "patterns", "fig4b_vps8", "G_Pa"), 1e300, "synthetic.patterns.fig4b_vps8.G_Pa"),
    (("figures", "stretching", "G_Pa"), 1e-300, "figures.stretching.G_Pa"),
    (("figures", "stretching", "omega_steps_rpm"), [1e300], "figures.stretching.omega_steps_rpm[0]"),
])
def test_shear_moduli_and_speeds_take_the_command_line_s_ranges(path, value, key):
    """Before: G of 1e-300 Pa (omega2 below omega1) or 1e300 Pa (7.9e151 rpm) and a speed step of 1e300 rpm
    passed; G takes rtgel.ranges.MODULUS, the range of the command line's --G, speeds rtgel.ranges.SPEED."""
    msg = refusal(edited(path, value))
    assert key in msg and "must be a number in" in msg, msg


def test_a_pattern_s_derived_speed_is_a_speed_up_within_range():
    """G and alpha~ in their ranges can still give an omega2 beyond any spin coater: refused by the pattern."""
    cfg = tiny_config()
    cfg["synthetic"]["patterns"]["fig4b_vps8"].update(G_Pa=1e12, alpha_tilde=50.0)
    msg = refusal(cfg)
    assert "synthetic.patterns.fig4b_vps8" in msg and "omega2_rpm" in msg and "[0, 1e+06]" in msg.replace("(0", "[0"), msg


def test_the_config_s_modulus_is_the_command_line_s():
    """rtgel.ranges.MODULUS refuses what the CLI's --G (rtgel.cli.options.modulus) refuses."""
    import argparse

    from rtgel.cli.options import modulus
    from rtgel.ranges import MODULUS

    for value in (1e-7, 1e-6, 1.0, 1e12, 1.1e12):
        try:
            modulus(str(value))
            cli = True
        except argparse.ArgumentTypeError:
            cli = False
        assert cli == (MODULUS.problem(value) is None), value


def test_a_cross_reference_message_lists_a_bounded_number_of_candidates():
    """Before: 30000 melts made the message of one unknown melt 6 MB; the candidates are cut to the first 10."""
    cfg = tiny_config()
    cfg["melts"].update({f"melt_{i:05d}_" + "x" * 50: {"gamma_N_per_m": 0.021, "rho_kg_per_m3": 1000.0} for i in range(3000)})
    cfg["experiments"]["fig1_vps8"]["melt"] = "nope"
    msg = refusal(cfg)
    assert "experiments.fig1_vps8.melt" in msg and "... 2992 more" in msg and len(msg) < 2000, msg[:3000]


@pytest.mark.parametrize("edit, key", [
    (lambda c: c["fit"].update(beta_source="fem", fem_alpha_range=[50.0, 60.0]), "fit.fem_alpha_range"),
    (lambda c: c["fit"].update(beta_source="fem", fem_alpha_range=[0.0, 0.0]), "fit.fem_alpha_range"),
    (lambda c: c["eq3_bias"].update(alpha_tilde_min=49.0), "eq3_bias.alpha_tilde_min"),
    (lambda c: c["eq3_bias"].update(alpha_tilde_min=2.0 / 2.1528), "eq3_bias.alpha_tilde_min"),
])
def test_a_fem_fit_without_fem_points_is_refused_by_key(edit, key):
    """Before: fit_G failed after the FEM stage (too few converged FEM points) when fit.fem_alpha_range held
    none of the FEM's alphas, and eq3_bias when its alpha~ grid began beyond the surface's end (at most
    fem.alpha_max / 2.1528, here 2 / 2.1528)."""
    cfg = tiny_config()
    edit(cfg)
    msg = refusal(cfg)
    assert key in msg, msg


def test_fem_fits_with_fem_points_pass():
    """The range touching the grid at one alpha passes; without fit.use_fem, or with the surface extrapolated by
    Eq. 3 (fit.fem_extrapolate eq3), the study's grid has no end to exceed."""
    cfg = tiny_config()
    cfg["fit"].update(beta_source="fem", fem_alpha_range=[2.0, 60.0])
    start_up(cfg)
    cfg = tiny_config()
    cfg["fit"]["fem_extrapolate"] = "eq3"
    cfg["eq3_bias"]["alpha_tilde_min"] = 49.0
    start_up(cfg)


def test_the_eq3_bias_study_s_time_grows_with_its_hairs():
    """Before: n [1000000] with 100 x 100 patterns passed (about a month of CPU): the estimate counts each
    pattern's hairs; the shipped study passes."""
    from conftest import load_config

    cfg = tiny_config()
    cfg["eq3_bias"].update(n=[1_000_000], n_alpha_tilde=100, seeds=100)
    msg = refusal(cfg)
    assert "eq3_bias.n" in msg and "CPU" in msg, msg
    config_limits.check_job_sizes(load_config())


def test_a_missing_measurement_file_is_named_by_its_entry(tmp_path):
    """Before: 'CSV file not found' named the file only; the message begins with the entry."""
    cfg = tiny_config()
    cfg["measurements"] = [_hairs(tmp_path / "nowhere.csv")]
    msg = refusal(cfg)
    assert msg.startswith("config: measurements[mine]: ") and "nowhere.csv" in msg, msg


def test_fit_initial_naming_a_hair_set_is_blamed_on_fit_initial(tmp_path):
    """Before: fit.initial = a hairs measurement was blamed on that measurement's initial set."""
    path = tmp_path / "h.csv"
    path.write_text("h_over_lc\n" + "".join(f"{1.0 + 0.05 * i}\n" for i in range(40)))
    cfg = tiny_config()
    cfg["measurements"] = [_hairs(path)]
    cfg["fit"]["initial"] = "mine"
    msg = refusal(cfg)
    assert msg.startswith("config: fit.initial 'mine' is not a drop set"), msg


@pytest.mark.parametrize("edit, key", [
    (lambda c: c["sensitivity"].update(variants=[{"name": f"v{i}", "fem": {"film_height": 0.05 + i * 1e-4}} for i in range(3000)]),
     "sensitivity.variants"),
    (lambda c: c["experiments"].update({f"e{i}": dict(c["experiments"]["fig1_vps8"]) for i in range(6000)}), "experiments"),
    (lambda c: c.update(measurements=[_hairs("h.csv", f"m{i}") for i in range(6000)]), "measurements"),
])
def test_the_number_of_entries_is_limited_and_checked_in_linear_time(edit, key):
    """Before: 3000 sensitivity variants took a 222 s dry run, 12000 experiments and patterns 187 s, and the
    name checks were quadratic: refused by key (config_limits.MAX_VARIANTS, MAX_ENTRIES) within seconds."""
    import time

    cfg = tiny_config()
    edit(cfg)
    start = time.process_time()
    msg = refusal(cfg)
    assert key in msg and "limit" in msg and time.process_time() - start < 10, msg


def test_the_name_checks_are_linear():
    """100000 names, one pair differing in case, found at once."""
    import time

    from rtgel.config import _repeated

    names = [f"n{i}" for i in range(100_000)] + ["N5"]
    start = time.process_time()
    assert _repeated(names, str.casefold) == ["N5", "n5"] and _repeated(names) == []
    assert time.process_time() - start < 1
