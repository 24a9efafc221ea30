archive:
  compare:
    atol: 1.0e-10
    rtol: 1.0e-06
    variables: {}
  name: rtgel-results
  reference: null
cylinders_R_m:
- 0.0636
- 0.0381
eq3_bias:
  alpha_tilde_min: 0.3
  n:
  - 100
  n_alpha_tilde: 2
  seed: 20261216
  seeds: 1
experiments:
  fig1_vps8:
    R_m: 0.0636
    melt: VPS-8
    omega1_rpm: 400.0
    omega2_rpm: 1000.0
  fig2_pdms:
    R_m: 0.0636
    melt: PDMS
    omega1_rpm: 400.0
  fig4b_vps8:
    R_m: 0.0636
    melt: VPS-8
    omega1_rpm: 400.0
  fig4c_vps8:
    R_m: 0.0636
    melt: VPS-8
    omega1_rpm: 400.0
  fig4d_vps8:
    R_m: 0.0636
    melt: VPS-8
    omega1_rpm: 400.0
fem:
  adapt:
    enabled: true
    j_threshold: 1.25
    mark_threshold: 1.1
    max_dofs: 12000
    max_refinements: 12
    resolve: transfer
  alpha_max: 2.0
  alpha_step: 0.5
  axis_penalty:
    strength: 1.0
    width: 0.2
  condense: true
  continuation: {}
  element: p2bubble_p1disc
  film_height: 0.05
  mesh:
    film_layers: 1
    maxh_max: 0.4
    maxh_min: 0.05
    maxh_rel: 0.3
    order: 2
    refine_foot: 0.5
    refine_root: 1.0
    refine_root_zone: 1.0
    refine_tip: 0.5
    root_zone_hmin: 0.0
    root_zone_r: 0.0
    root_zone_z: 0.0
  newton: {}
  save_alpha:
  - 2.0
  threads: 1
fem3d:
  alpha_max: 1.0
  alpha_step: 1.0
  film_height: 0.05
  h0_over_lc:
  - 1.0
  mesh:
    h_drop_rel: 0.3
    h_film: 0.6
    h_max: 0.4
    h_min: 0.1
  threads: 1
figures:
  drop_to_hair:
    G_fit: eq3
    G_from: synthetic_fig4b_vps8
    experiment: fig1_vps8
    h0_over_lc:
    - 0.7
    - 1.0
    - 1.5
    n_load: 5
  lambda_alpha:
    measured: /work/wt-reach/.pt/test_a_fifo_as_a_figures_measu0/measured.csv
  stretching:
    G_Pa: 224.0
    experiment: fig2_pdms
    h0_over_lc:
    - 0.75
    - 1.25
    - 1.75
    - 2.1
    measured: null
    n_omega: 23
    omega_steps_rpm:
    - 600.0
    - 800.0
    - 1000.0
    - 1200.0
    - 1400.0
    - 1600.0
fit:
  alpha_tilde_bounds:
  - 0.001
  - 60.0
  beta_reference_h0: mode
  beta_source: shapes
  beta_value: 0.29
  ci_level: 0.95
  contamination: 0.01
  cut_at_stability_limit: true
  fem_alpha_range:
  - 0.0
  - 2.0
  fem_extrapolate: none
  initial: synthetic_initial
  measurement_error: null
  measurement_error_floor: 0.03
  model: robust
  use_fem: true
instability:
  coating_thickness_m: 0.001
  n_omega1: 5
  omega1_rpm_range:
  - 100.0
  - 1000.0
  viscosity_Pa_s: 1.0
measurements: []
melts:
  PDMS:
    gamma_N_per_m: 0.021
    rho_kg_per_m3: 1030.0
  VPS-8:
    gamma_N_per_m: 0.021
    rho_kg_per_m3: 1070.0
plotting:
  axisymmetry_check:
    energy_colormap: magma
  colormap: viridis
  column_width_in: 3.42
  dpi: 60
  drop_to_hair:
    scale_bar_mm: 1.0
  evolution:
    alpha_tilde_max: 12.0
    h_over_lc_max: 6.0
    n_curve_points: 300
    n_curves: 25
  fem_vs_model:
    bins: 30
    dataset: synthetic_fig4b_vps8
  hairs:
    bins: 30
    n_curve_points: 300
  lambda_alpha:
    inset_width: 0.42
  stretching:
    drops_per_row: 3
    energy_colormap: magma
    scale_bar_mm: 0.5
    shown_h0_over_lc: 2.1
shapes:
  h0_over_lc:
  - 0.5
  - 1.0
  include_stability_limit: false
  n_profile_points: 41
  rtol: 1.0e-10
synthetic:
  beta: 0.29
  cut_at_stability_limit: true
  hair_model: eq3
  initial:
    mu: 0.034
    n: 754
    sigma: 0.36
  patterns:
    fig4b_vps8:
      G_Pa: 41.5
      alpha_tilde: 1.93
      n: 380
    fig4c_vps8:
      G_Pa: 24.7
      alpha_tilde: 6.36
      n: 380
    fig4d_vps8:
      G_Pa: 54.9
      alpha_tilde: 9.21
      n: 380
  seed: 20210301
