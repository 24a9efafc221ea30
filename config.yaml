# rtgel configuration: every physical, numerical and plotting parameter of the workflow.
# Units are in the key names (SI unless the key says rpm, mm ...); lengths without a unit are in
# units of the capillary length l_c. Validated against workflow/schemas/config.schema.yaml before
# any job runs.

# Melt properties (paper, Materials and Methods).
melts:
  VPS-8:
    gamma_N_per_m: 0.021
    rho_kg_per_m3: 1070.0
  PDMS:
    gamma_N_per_m: 0.021
    rho_kg_per_m3: 1030.0

# Cylinder radii used in the paper (m).
cylinders_R_m: [0.0636, 0.0381]

# Spin-coating experiments of the paper. omega2_rpm is the speed of the stretching step.
experiments:
  fig1_vps8:
    melt: VPS-8
    R_m: 0.0636
    omega1_rpm: 400.0
    omega2_rpm: 1000.0
  # Fig. 2 (PDMS, R = 6.36 cm). The paper does not give Omega1 for this run: 400 rpm is illustrative.
  fig2_pdms:
    melt: PDMS
    R_m: 0.0636
    omega1_rpm: 400.0
  # Fig. 4B-D (VPS-8, R = 63.6 mm, Omega1 = 400 rpm). The paper reports alpha~ and the fitted G of these
  # patterns, not Omega2, so omega2_rpm is left out here: the fit rules derive it from synthetic.patterns
  # below through alpha~ = rho g_eff l_c / G (params.omega2_for_alpha_tilde): 644.9, 813.6, 1332.5 rpm.
  # If an omega2_rpm is written here it must agree with that pattern's alpha~ and G.
  fig4b_vps8:
    melt: VPS-8
    R_m: 0.0636
    omega1_rpm: 400.0
  fig4c_vps8:
    melt: VPS-8
    R_m: 0.0636
    omega1_rpm: 400.0
  fig4d_vps8:
    melt: VPS-8
    R_m: 0.0636
    omega1_rpm: 400.0

# Liquid Rayleigh-Taylor instability (Fig. S2 analogue): thin-film growth time and wavelength.
instability:
  viscosity_Pa_s: 1.0          # initial melt viscosity eta (paper: ~1 Pa s)
  coating_thickness_m: 0.001   # initial coating thickness delta0 (paper: ~1 mm)
  omega1_rpm_range: [100.0, 1000.0]   # Omega1 range of the Fig. S2 analogue
  n_omega1: 50

# Seed drops: Young-Laplace pendant drops on the stable branch (paper Eq. 5).
shapes:
  h0_over_lc: [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.1]
  include_stability_limit: true   # add the drop at the volume maximum (h0 ~ 2.15 l_c) to the family
  n_profile_points: 201           # points of each resampled profile, apex to foot
  rtol: 1.0e-10                   # ODE tolerance of the shape integration

# Synthetic data sets (no measurement of the paper is public). Generated from the paper's parameters
# into results/synthetic/synthetic_*.csv, labelled synthetic in their names and metadata.
synthetic:
  seed: 20210301                  # fixed seed: the same sets on every run
  hair_model: eq3                 # what stretches the patterns' drops into hairs: eq3 (Eq. 3 with beta, as the paper)
                                  # or fem (the FEM surface of results/fem/lambda_alpha.nc, within its valid points)
  beta: 0.29                      # beta the hairs are stretched with (Eq. 2, the paper's value; hair_model eq3)
  cut_at_stability_limit: true    # drops above the stability limit (shapes: h0 ~ 2.15 l_c) drip
  initial:                        # Fig. 4A: n = 754 VPS-8 drops at Omega1 = 400 rpm
    n: 754
    mu: 0.034
    sigma: 0.36
  patterns:                       # Fig. 4B-D; keys are experiments above; hairs from Eq. 3
    fig4b_vps8: {alpha_tilde: 1.93, G_Pa: 41.5, n: 380}
    fig4c_vps8: {alpha_tilde: 6.36, G_Pa: 24.7, n: 380}
    fig4d_vps8: {alpha_tilde: 9.21, G_Pa: 54.9, n: 380}

# How far Eq. 3 can be trusted for G (beyond the paper; rule eq3_bias, figure eq3_bias, run when fit.use_fem):
# patterns drawn from the FEM surface (synthetic.initial's log-normal and cut), fitted with Eq. 3 and with the
# FEM surface (fit.model and its settings; mu, sigma held at their true values), docs/physics.md#trust-in-eq-3.
eq3_bias:
  n: [380, 3040]                  # hairs per pattern: the paper's n and a larger one
  alpha_tilde_min: 1.0            # the alpha~ grid runs from here to just inside the FEM surface's end
  n_alpha_tilde: 5                # grid points
  seeds: 3                        # patterns per (n, alpha~); the study's CPU time is ~0.45 s per pattern
  seed: 20261216                  # root of every pattern's generator

# Maximum-likelihood fits (Eq. 4): beta, the initial log-normal and G per stretched pattern.
fit:
  initial: synthetic_initial      # drop set giving mu, sigma to the G fits: synthetic_initial, a measurement
                                  # of kind drops, or paper (mu = 0.034, sigma = 0.36)
  cut_at_stability_limit: true    # truncate the log-normal at the stability limit (docs/physics.md)
  beta_source: shapes             # beta of the G fits: shapes (centroid, Eq. 2), fem (least squares of
                                  # Eq. 3 to the FEM curves) or value (beta_value)
  beta_value: 0.29
  beta_reference_h0: mode         # the drop a single beta is read at: mode e^(mu - sigma^2) (most probable
                                  # drop), median e^mu, or lc (h0 = l_c, where alpha = alpha~)
  use_fem: true                   # read results/fem/lambda_alpha.nc: beta from FEM, FEM-surface fits and AIC
  fem_alpha_range: [0.0, 6.0]     # alpha range of the FEM beta fit (the paper: Eq. 3 holds up to ~8)
  fem_extrapolate: none           # beyond the FEM's converged alpha: none (no fit) or eq3 (continue with Eq. 3)
  ci_level: 0.95
  alpha_tilde_bounds: [0.001, 60.0]
  model: robust                   # robust: the likelihood of the observed heights (Eq. 4 with a measurement
                                  # error and a contamination, docs/physics.md#observed-heights); exact: Eq. 4
                                  # as the paper has it. Both are fitted; this one carries the plain names.
  measurement_error: null         # relative measurement error sigma_m (log-sd): null = estimated, or a number
  measurement_error_floor: 0.03   # smallest sigma_m when it is estimated
  contamination: 0.01             # contamination weight w, held fixed (null = estimated on [0, 0.2])

# Users' own height measurements, one CSV each (see data/README.md). Example entry:
#   - name: my_hairs              # used in results/fits/G_<name>.nc; must not start with synthetic_ or drops_
#     path: data/my_hairs.csv     # relative to the working folder
#     kind: hairs                 # hairs (stretched pattern: fit G), drops (initial pattern: fit mu, sigma) or
#                                 # stretched_drops (individual drops before/after the speed-up: G per drop file)
#     experiment: fig1_vps8       # process parameters (melt, R_m, omega1_rpm, omega2_rpm) from experiments
#     column: h_mm                # optional: h_over_lc or h_mm are found on their own
#     unit: mm                    # optional: lc, m, mm, um, when the column name does not say
measurements: []

# Finite elements (paper Figs. 2-3): each seed drop on its film, axisymmetric incompressible
# neo-Hookean, stretched by the body force alpha = rho g_eff h0 / G (rtgel.fem).
# Lengths in l_c; alpha dimensionless. Start-up refuses a mesh estimated at more than 30000 triangles
# and an alpha grid of more than 2000 points (docs/design.md#job-sizes).
fem:
  film_height: 0.05                  # film below the drops (l_c), paper Materials and Methods
  mesh:
    maxh_rel: 0.15                   # element size in the drop, relative to h0
    maxh_max: 0.25                   # cap on any element size (l_c)
    maxh_min: 0.05                   # floor of the drop's element size (l_c)
    film_layers: 1                   # elements across the film
    refine_foot: 0.3                 # element size at the foot, relative to the drop's
    refine_tip: 0.5                  # element size at the tip, relative to the drop's
    refine_root: 1.0                 # element size at the root (axis on the bonded base), relative to the drop's
    order: 2                         # displacement order (pressure order - 1), geometry curving order
    # root zone r <= root_zone_r h0, z <= root_zone_z h0 (the hair's root above the bonded film, where the
    # strain concentrates at large alpha): elements of refine_root_zone times the drop's size (>= root_zone_hmin).
    # Off (0) by default: lambda is mesh-converged without it, and the valid range it adds costs more than it
    # gains (docs/physics.md#range-of-validity).
    root_zone_r: 0.0
    root_zone_z: 0.0
    refine_root_zone: 1.0
    root_zone_hmin: 0.0
    # base zone r <= base_zone_r, z <= base_zone_z (l_c, the film's surface at z = 0): the bonded film and the
    # drop's base under the hair, drawn into it at large alpha, meshed at base_zone_h (l_c). Off when left out
    # (as here); configs/fem_reach.yaml sets it (docs/physics.md#the-base-zone), e.g.
    #   base_zone_r: 1.5
    #   base_zone_z: 0.05
    #   base_zone_h: 0.025
  # Mixed element: p2bubble_p1disc (P2 + cubic bubbles / discontinuous P1, locally incompressible:
  # element-mean J = 1, where Taylor-Hood's spans [0.08, 2.8] at alpha = 10 for h0 = 1 l_c) or
  # taylor_hood (P2/P1), measured in docs/physics.md#incompressibility.
  element: p2bubble_p1disc
  condense: true                     # static condensation of p2bubble_p1disc's bubbles and linear pressures
  # Elastic law (rtgel.fem.material, docs/physics.md#material), G the small-strain shear modulus:
  # {law: neo_hookean}, the paper's W = (G/2)(I1 - 3); {law: mooney_rivlin, c2_ratio: 0.2},
  # W = C1 (I1 - 3) + C2 (I2 - 3) with G = 2 (C1 + C2) and c2_ratio = C2/(C1 + C2) in [0, 1);
  # {law: gent, J_m: 20}, W = -(G/2) J_m ln(1 - (I1 - 3)/J_m), stiffening towards I1 - 3 = J_m (> 0).
  material: {law: neo_hookean}
  alpha_max: 20.0                    # requested alphas 0, alpha_step, ..., alpha_max
  alpha_step: 0.25
  save_alpha: [2.0, 4.0, 6.0, 8.0, 10.0, 12.0]   # alphas at which the deformed mesh and 2W/G are saved
  # Solver settings: overrides of the defaults of rtgel.fem.newton.NewtonSettings and
  # rtgel.fem.continuation.ContinuationSettings, where each is documented (empty: the defaults),
  # the validity tracking's among them (docs/physics.md#range-of-validity): a point is valid where
  # every sampled det F lies in [1/j_factor, j_factor] (2), and a curve stops at its first point that
  # is not (stop_at_invalid: true). e.g. continuation: {stop_at_invalid: false}, newton: {max_iterations: 8}
  continuation: {}
  newton: {}
  # Refinement inside the continuation (rtgel.fem.adapt, docs/physics.md#adaptive-refinement): between
  # steps, once some element's sampled det F leaves [1/j_threshold, j_threshold] (inside the validity band),
  # the elements outside [1/mark_threshold, mark_threshold] and their neighbours are bisected, the state is
  # transferred exactly, and the refined mesh's equilibrium at the same alpha is found by Newton from the
  # transferred state (resolve: transfer; with axis_penalty off it finds states folded on the axis, so
  # retrace follows the path again from alpha = 0, at several times the cost).
  adapt:
    enabled: true
    j_threshold: 1.25
    mark_threshold: 1.1
    resolve: transfer
    max_refinements: 12                # per curve
    max_dofs: 12000                    # no refinement from this many degrees of freedom on
  # Consistent penalty (strength/2) integral of max(0, 1 - r/width) (det F - 1)^2 dr dz, not r-weighted
  # (rtgel.fem.neohooke.AxisPenalty, docs/physics.md#axis-penalty): near the axis the r-weighted energy and
  # constraint hardly see the elements, so without it a discrete state can fold there (det F < 0) at no cost.
  # strength in G l_c, width in l_c; strength 0 (or no axis_penalty): off.
  axis_penalty:
    strength: 1.0
    width: 0.2
  threads: 1                         # NGSolve threads per job (--cores 2 runs two drops at once)

# The 3D check of the axisymmetric cell (rtgel.fem3d, docs/physics.md#the-hexagonal-cell-in-3d): the
# 30-degree wedge of the hexagonal unit cell and of the circle, against the axisymmetric curve (Taylor-Hood
# on its default mesh), for a few drops. In `snakemake all` only (about 10 minutes of CPU).
fem3d:
  h0_over_lc: [1.0, 2.0]             # drops checked (Young-Laplace profiles, rtgel.pendant)
  alpha_max: 8.0                     # requested alphas 0, alpha_step, ..., alpha_max
  alpha_step: 1.0
  film_height: 0.05                  # film below the drops (l_c), as fem.film_height
  # Elastic law of the wedges and of their axisymmetric reference, in fem.material's form (e.g.
  # material: {law: gent, J_m: 20.0}). Absent (as here): fem.material's, the law the workflow runs the
  # axisymmetric model with, so the check is of that model, and a change of fem.material reruns it.
  mesh: {}                           # overrides of rtgel.fem3d.wedge.WedgeSpec (empty: its defaults, ~30k dofs)
  threads: 1                         # NGSolve threads

# The sensitivity of the FEM family to its modelling choices (rules/sensitivity.smk): the family of the
# drops h0_over_lc (each one of shapes.h0_over_lc) rerun under every variant, a name (it names the file
# results/sensitivity/lambda_alpha_<name>.nc) plus overrides of fem above (mappings merged key by key,
# material replaced whole). In `snakemake all`, not in `figures`.
sensitivity:
  h0_over_lc: [0.5, 1.0, 1.5, 2.0]
  variants:
    - {name: film_half, fem: {film_height: 0.025}}            # the film under the drops x 1/2
    - {name: film_double, fem: {film_height: 0.1}}            # x 2
    # cell radius pi sqrt(2) l_c x 0.9: x 0.8 (3.55 l_c) lies inside the feet of the drops h0 <= 1.25 l_c
    # (foot radii 3.6-3.8 l_c), whose cells could not be built
    - {name: cell_small, fem: {cell_radius: 3.9985946443425298}}
    - {name: cell_large, fem: {cell_radius: 5.553603672697958}}   # x 1.25
    - {name: gent_20, fem: {material: {law: gent, J_m: 20.0}}}
    - {name: gent_50, fem: {material: {law: gent, J_m: 50.0}}}
    - {name: mooney_rivlin_02, fem: {material: {law: mooney_rivlin, c2_ratio: 0.2}}}

# FEM runs of given drops for the figures (mesh and solver settings from fem above).
figures:
  drop_to_hair:                   # Fig. 1A analogue: drops at Omega1 and the hairs they become at Omega2
    experiment: fig1_vps8         # Omega1 = 400, Omega2 = 1000 rpm, VPS-8
    G_from: synthetic_fig4b_vps8  # hair set whose fitted G (results/fits/G_<set>.nc) stretches the drops
    G_fit: eq3                    # which fit of that set: eq3 or fem
    h0_over_lc: [0.7, 1.0, 1.5]   # drops drawn side by side at the wavelength 2 pi sqrt(2) l_c
    n_load: 5                     # requested alphas from 0 to each drop's alpha
  stretching:                     # Fig. 2B-C: successive acceleration steps
    experiment: fig2_pdms
    G_Pa: 224.0
    omega_steps_rpm: [600.0, 800.0, 1000.0, 1200.0, 1400.0, 1600.0]
    h0_over_lc: [0.75, 1.25, 1.75, 2.1]
    n_omega: 23                   # speeds of the h(Omega) curves, Omega1 to the last step
    measured: null                # optional CSV of measured steady heights: drop, omega_rpm, h_mm
  lambda_alpha:                   # Fig. 3
    measured: null                # optional CSV of measured drops: h0_over_lc, alpha, lambda (optional
                                  # alpha_err, lambda_err, experiment)

# Plot settings (changing them reruns only figures). The top-level keys are shared by every figure;
# each subsection belongs to one figure (changing it reruns only that figure). Colours and colormaps
# are matplotlib's; dpi and column_width_in give at most 5e7 pixels per figure (docs/design.md#job-sizes).
plotting:
  dpi: 200
  column_width_in: 3.42
  colormap: viridis
  hairs:                          # Fig. 4A-D
    bins: 30
    n_curve_points: 300
  evolution:                      # Fig. 4F
    alpha_tilde_max: 12.0
    n_curves: 25
    h_over_lc_max: 6.0
    n_curve_points: 300
  fem_vs_model:                   # Eq. 3 against the FEM surface, one panel per hair set (a set the FEM surface
                                  # does not reach says so in its panel, in the fit's words)
    datasets: [synthetic_fig4b_vps8, synthetic_fig4c_vps8, synthetic_fig4d_vps8]   # Figs. 4B, 4C, 4D
    bins: 30
  drop_to_hair:                   # Fig. 1A
    scale_bar_mm: 1.0
  lambda_alpha:                   # Fig. 3
    inset_width: 0.42             # inset (the shape family) as a fraction of the axes
  stretching:                     # Fig. 2B-C
    shown_h0_over_lc: 2.1         # the drop of panel B
    drops_per_row: 3
    scale_bar_mm: 0.5
    energy_colormap: magma
  axisymmetry_check:              # 3D check of the axisymmetric cell (snakemake all)
    energy_colormap: magma
  sensitivity:                    # lambda(alpha) under the sensitivity variants (snakemake sensitivity)
    h0_over_lc: 1.0               # the drop drawn, one of sensitivity.h0_over_lc

# Archive and comparison of result sets (`snakemake archive`, `snakemake compare_reference`,
# `python -m rtgel verify|compare`).
archive:
  name: rtgel-results           # results/archive/<name>.tar.gz (letters, digits, . _ -; at most 64 characters)
  reference: null               # an archive (.tar.gz) or results folder to compare against, relative to the working folder
  compare:                      # a value passes if |a - b| <= atol + rtol * max(|a|, |b|)
    rtol: 1.0e-6
    atol: 1.0e-10               # in the variable's own units
    variables: {}               # per-variable overrides, by name or dataset:name, e.g. {lambda: {rtol: 1.0e-3}}
