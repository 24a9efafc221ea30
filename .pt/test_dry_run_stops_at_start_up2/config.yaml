melts:
  VPS-8:
    gamma_N_per_m: 0.021
    rho_kg_per_m3: 1070.0
  PDMS:
    gamma_N_per_m: 0.021
    rho_kg_per_m3: 1030.0
cylinders_R_m:
- 0.0636
- 0.0381
experiments:
  fig1_vps8:
    melt: VPS-8
    R_m: 0.0636
    omega1_rpm: 400.0
    omega2_rpm: 1000.0
  fig2_pdms:
    melt: PDMS
    R_m: 0.0636
    omega1_rpm: 400.0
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
instability:
  viscosity_Pa_s: 1.0
  coating_thickness_m: 0.001
  omega1_rpm_range:
  - 100.0
  - 1000.0
  n_omega1: 5
shapes:
  h0_over_lc:
  - 0.5
  - 1.0
  include_stability_limit: false
  n_profile_points: 41
  rtol: 1.0e-10
synthetic:
  seed: 20210301
  hair_model: eq3
  beta: 0.29
  cut_at_stability_limit: true
  initial:
    n: 754
    mu: 0.034
    sigma: 0.36
  patterns:
    fig4b_vps8:
      alpha_tilde: 1.93
      G_Pa: 41.5
      n: 380
    fig4c_vps8:
      alpha_tilde: 6.36
      G_Pa: 24.7
      n: 380
    fig4d_vps8:
      alpha_tilde: 9.21
      G_Pa: 54.9
      n: 380
eq3_bias:
  n:
  - 100
  alpha_tilde_min: 0.3
  n_alpha_tilde: 2
  seeds: 1
  seed: 20261216
fit:
  initial: synthetic_initial
  cut_at_stability_limit: true
  beta_source: shapes
  beta_value: 0.29
  beta_reference_h0: mode
  use_fem: true
  fem_alpha_range:
  - 0.0
  - 2.0
  fem_extrapolate: none
  ci_level: 0.95
  alpha_tilde_bounds:
  - 60.0
  - 0.001
  model: robust
  measurement_error: null
  measurement_error_floor: 0.03
  contamination: 0.01
measurements: []
fem:
  film_height: 0.05
  mesh:
    maxh_rel: 0.3
    maxh_max: 0.4
    maxh_min: 0.05
    film_layers: 1
    refine_foot: 0.5
    refine_tip: 0.5
    refine_root: 1.0
    order: 2
    root_zone_r: 0.0
    root_zone_z: 0.0
    refine_root_zone: 1.0
    root_zone_hmin: 0.0
  element: p2bubble_p1disc
  condense: true
  alpha_max: 2.0
  alpha_step: 0.5
  save_alpha:
  - 2.0
  continuation: {}
  newton: {}
  adapt:
    enabled: true
    j_threshold: 1.25
    mark_threshold: 1.1
    resolve: transfer
    max_refinements: 12
    max_dofs: 12000
  axis_penalty:
    strength: 1.0
    width: 0.2
  threads: 1
fem3d:
  h0_over_lc:
  - 1.0
  alpha_max: 1.0
  alpha_step: 1.0
  film_height: 0.05
  mesh:
    h_drop_rel: 0.3
    h_min: 0.1
    h_max: 0.4
    h_film: 0.6
  threads: 1
figures:
  drop_to_hair:
    experiment: fig1_vps8
    G_from: synthetic_fig4b_vps8
    G_fit: eq3
    h0_over_lc:
    - 0.7
    - 1.0
    - 1.5
    n_load: 5
  stretching:
    experiment: fig2_pdms
    G_Pa: 224.0
    omega_steps_rpm:
    - 600.0
    - 800.0
    - 1000.0
    - 1200.0
    - 1400.0
    - 1600.0
    h0_over_lc:
    - 0.75
    - 1.25
    - 1.75
    - 2.1
    n_omega: 23
    measured: null
  lambda_alpha:
    measured: null
plotting:
  dpi: 60
  column_width_in: 3.42
  colormap: viridis
  hairs:
    bins: 30
    n_curve_points: 300
  evolution:
    alpha_tilde_max: 12.0
    n_curves: 25
    h_over_lc_max: 6.0
    n_curve_points: 300
  fem_vs_model:
    dataset: synthetic_fig4b_vps8
    bins: 30
  drop_to_hair:
    scale_bar_mm: 1.0
  lambda_alpha:
    inset_width: 0.42
  stretching:
    shown_h0_over_lc: 2.1
    drops_per_row: 3
    scale_bar_mm: 0.5
    energy_colormap: magma
  axisymmetry_check:
    energy_colormap: magma
archive:
  name: rtgel-results
  reference: null
  compare:
    rtol: 1.0e-06
    atol: 1.0e-10
    variables: {}
