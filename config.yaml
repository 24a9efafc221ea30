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

# Plot settings (changing them reruns only figures).
plotting:
  dpi: 200
  column_width_in: 3.42
  colormap: viridis
