$schema: "https://json-schema.org/draft/2020-12/schema"
description: rtgel configuration (config.yaml). Units are in the key names.
type: object
additionalProperties: false
required: [melts, cylinders_R_m, experiments, instability, shapes, synthetic, eq3_bias, fit, measurements, plotting, archive, fem, figures]

# Beyond JSON Schema: `increasing: true` marks an array that must be strictly increasing (rtgel.config_values
# checks it, with integers that are ints and every number finite, which the schema's validator does not check).
$defs:
  positive:
    type: number
    exclusiveMinimum: 0
  # A drop of the stable family (Eq. 5): at least 0.01 l_c (below, the shape integration from the
  # apex fails and no mesh resolves the drop), at most the stability limit h0 = 2.1528 l_c.
  drop_height: {type: number, minimum: 0.01, maximum: 2.1528, description: "a drop height h0/l_c of the stable family, in [0.01, 2.1528]"}
  drop_heights: {type: array, minItems: 1, uniqueItems: true, items: {$ref: "#/$defs/drop_height"}}
  # A name that becomes part of a file name (results/fits/G_<name>.nc, results/archive/<name>.tar.gz):
  # ASCII letters, digits, _ and -, at most 64 characters.
  file_name:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_-]{0,63}$"
    description: "a name that becomes a file name: ASCII letters, digits, _ and -, starting with a letter or digit, at most 64 characters"
  fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "a number in (0, 1)"}
  # A local element size relative to the drop's (fem.mesh.refine_*, fem3d.mesh.h_*_rel): at most the drop's
  # size, at least a thousandth of it (netgen's grading reaches that in a few rings of elements; at 1e-12 the
  # mesh generator does not finish).
  refinement: {type: number, minimum: 1.0e-3, maximum: 1, description: "an element size relative to the drop's, in [0.001, 1]"}
  # An elastic law (rtgel.fem.material): fem.material, and fem3d.material of the 3D check.
  material:
    type: object
    additionalProperties: false
    required: [law]
    description: "elastic law (rtgel.fem.material); c2_ratio for mooney_rivlin only, J_m for gent only (checked in rtgel.config)"
    properties:
      law: {enum: [neo_hookean, mooney_rivlin, gent]}
      c2_ratio: {type: number, minimum: 0, exclusiveMaximum: 1, description: "Mooney-Rivlin C2/(C1 + C2), in [0, 1)"}
      J_m: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6, description: "Gent limit of I1 - 3, in (0, 1e6]: beyond, ln(1 - (I1 - 3)/J_m) loses its digits and the law is neo-Hookean to 1e-6"}

properties:
  melts:
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      additionalProperties: false
      required: [gamma_N_per_m, rho_kg_per_m3]
      properties:
        gamma_N_per_m: {$ref: "#/$defs/positive", description: surface tension (N/m)}
        rho_kg_per_m3: {$ref: "#/$defs/positive", description: density (kg/m^3)}

  cylinders_R_m:
    type: array
    minItems: 1
    uniqueItems: true
    items: {$ref: "#/$defs/positive"}

  experiments:
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/file_name"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [melt, R_m, omega1_rpm]
      properties:
        melt: {type: string}
        R_m: {$ref: "#/$defs/positive", description: cylinder radius (m)}
        omega1_rpm: {$ref: "#/$defs/positive", description: speed of the instability step (rpm)}
        omega2_rpm: {$ref: "#/$defs/positive", description: speed of the stretching step (rpm)}

  instability:
    type: object
    additionalProperties: false
    required: [viscosity_Pa_s, coating_thickness_m, omega1_rpm_range, n_omega1]
    properties:
      viscosity_Pa_s: {type: number, minimum: 1.0e-4, maximum: 1.0e+12, description: "melt viscosity (Pa s), in [1e-4, 1e12]: from a thin oil below water's to a gel near its gel point"}
      coating_thickness_m: {type: number, minimum: 1.0e-9, maximum: 0.1, description: "coating thickness (m), in [1e-9, 0.1]: from a molecular layer to 10 cm"}
      omega1_rpm_range:
        type: array
        minItems: 2
        maxItems: 2
        increasing: true
        description: "Omega1 range (rpm) of the sweep, each in rtgel.ranges.SPEED with an acceleration in rtgel.ranges.ACCELERATION on every cylinder (checked in rtgel.config)"
        items: {$ref: "#/$defs/positive"}
      n_omega1: {type: integer, minimum: 2}

  shapes:
    type: object
    additionalProperties: false
    required: [h0_over_lc, include_stability_limit, n_profile_points, rtol]
    properties:
      h0_over_lc: {$ref: "#/$defs/drop_heights"}
      include_stability_limit: {type: boolean}
      n_profile_points: {type: integer, minimum: 11}
      rtol: {type: number, exclusiveMinimum: 0, maximum: 1.0e-4}

  synthetic:
    type: object
    additionalProperties: false
    required: [seed, hair_model, beta, cut_at_stability_limit, initial, patterns]
    properties:
      seed: {type: integer, minimum: 0}
      hair_model: {enum: [eq3, fem]}
      beta: {$ref: "#/$defs/fraction", description: "beta of Eq. 2"}
      cut_at_stability_limit: {type: boolean}
      initial:
        type: object
        additionalProperties: false
        required: [n, mu, sigma]
        properties:
          n: {type: integer, minimum: 2}
          mu: {type: number, minimum: -2, maximum: 2}
          sigma: {type: number, exclusiveMinimum: 0, maximum: 2}
      patterns:
        type: object
        description: stretched patterns, keyed by an experiment name
        propertyNames: {$ref: "#/$defs/file_name"}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [alpha_tilde, G_Pa, n]
          properties:
            alpha_tilde: {type: number, exclusiveMinimum: 0, maximum: 50}
            G_Pa: {$ref: "#/$defs/positive"}
            n: {type: integer, minimum: 2}

  eq3_bias:
    type: object
    additionalProperties: false
    required: [n, alpha_tilde_min, n_alpha_tilde, seeds, seed]
    properties:
      n:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 20}
      alpha_tilde_min: {type: number, exclusiveMinimum: 0, maximum: 50}
      n_alpha_tilde: {type: integer, minimum: 2}
      seeds: {type: integer, minimum: 1}
      seed: {type: integer, minimum: 0}

  fit:
    type: object
    additionalProperties: false
    required: [initial, cut_at_stability_limit, beta_source, beta_value, beta_reference_h0, use_fem,
               fem_alpha_range, fem_extrapolate, ci_level, alpha_tilde_bounds, model, measurement_error,
               measurement_error_floor, contamination]
    properties:
      initial: {type: string, minLength: 1}
      cut_at_stability_limit: {type: boolean}
      beta_source: {enum: [shapes, fem, value]}
      beta_value: {$ref: "#/$defs/fraction", description: "beta of Eq. 2"}
      beta_reference_h0: {enum: [mode, median, lc]}
      use_fem: {type: boolean}
      fem_alpha_range:
        type: array
        minItems: 2
        maxItems: 2
        increasing: true
        items: {type: number, minimum: 0}
      fem_extrapolate: {enum: [none, eq3]}
      ci_level: {type: number, minimum: 0.5, exclusiveMaximum: 1, description: "confidence level of the intervals, in [0.5, 1)"}
      alpha_tilde_bounds:
        type: array
        minItems: 2
        maxItems: 2
        increasing: true
        items: {type: number, minimum: 1.0e-6, maximum: 1000, description: "a search bound of alpha~, in [1e-6, 1000] (Eq. 3 holds to alpha ~ 8)"}
      model: {enum: [robust, exact], description: "hair-fit model carrying the plain names (docs/physics.md#observed-heights)"}
      measurement_error:
        description: "relative measurement error sigma_m (log-sd): null (estimated on [measurement_error_floor, 0.3]) or a number in (0, 0.3]"
        oneOf:
          - {type: "null"}
          - {type: number, exclusiveMinimum: 0, maximum: 0.3}
      measurement_error_floor: {type: number, exclusiveMinimum: 0, maximum: 0.3}
      contamination:
        description: "contamination weight w: null (estimated on [0, 0.2]) or a number in [0, 0.2), held fixed"
        oneOf:
          - {type: "null"}
          - {type: number, minimum: 0, exclusiveMaximum: 0.2}

  measurements:
    type: array
    items:
      type: object
      additionalProperties: false
      required: [name, path, kind, experiment]
      properties:
        name:
          allOf:
            - {$ref: "#/$defs/file_name"}
            - {pattern: "^(?!synthetic_|drops_)", description: "not starting with synthetic_ or drops_ (the workflow's own sets)"}
        path: {type: string, minLength: 1}
        kind:
          enum: [hairs, drops, stretched_drops]
          description: "hairs: fit alpha~, G; drops: fit mu, sigma; stretched_drops: drops before/after each speed step, fit G (results/fits/G_drops_<name>.nc)"
        experiment: {type: string}
        column: {type: string, minLength: 1}
        unit: {type: string, description: "lc (h/l_c), m, mm or um"}
        initial: {type: string, description: drop set for mu, sigma (default fit.initial)}
        rel_err:
          type: number
          minimum: 1.0e-6
          exclusiveMaximum: 1
          description: "stretched_drops: sd of h0 and h relative to the value where the file has no error columns, in [1e-6, 1) as rtgel.ranges.RELATIVE_ERROR (default rtgel.calibration.DEFAULT_REL_ERR = 0.03)"

  fem:
    type: object
    additionalProperties: false
    required: [film_height, mesh, alpha_max, alpha_step, save_alpha, threads]
    properties:
      film_height: {$ref: "#/$defs/positive", description: film height below the drops (l_c)}
      cell_radius: {$ref: "#/$defs/positive", description: "unit-cell radius (l_c); default rtgel.fem.cell.CELL_RADIUS = pi sqrt(2), half the lattice wavelength"}
      mesh:
        type: object
        additionalProperties: false
        required: [maxh_rel, maxh_max, maxh_min, film_layers, refine_foot, refine_tip, refine_root, order]
        properties:
          maxh_rel: {$ref: "#/$defs/positive"}
          maxh_max: {$ref: "#/$defs/positive"}
          maxh_min: {$ref: "#/$defs/positive"}
          film_layers: {type: integer, minimum: 1}
          refine_foot: {$ref: "#/$defs/refinement"}
          refine_tip: {$ref: "#/$defs/refinement"}
          refine_root: {$ref: "#/$defs/refinement"}
          order: {type: integer, minimum: 2, maximum: 5}
          root_zone_r: {type: number, minimum: 0}
          root_zone_z: {type: number, minimum: 0}
          refine_root_zone: {$ref: "#/$defs/refinement"}
          root_zone_hmin: {type: number, minimum: 0}
          base_zone_r: {type: number, minimum: 0, description: "base zone's radius (l_c): the film and the drop's base under the hair get elements of base_zone_h; 0 switches it off"}
          base_zone_z: {type: number, minimum: 0, description: "base zone's top above the film's surface (l_c)"}
          base_zone_h: {type: number, minimum: 0, description: "element size in the base zone (l_c)"}
      element:
        enum: [taylor_hood, p2bubble_p1disc, p3bubble_p2disc]
        default: taylor_hood
        description: "mixed element (rtgel.fem.neohooke.mixed_space): Taylor-Hood P_k/P_(k-1), P2 + cubic bubbles / discontinuous P1 (fem.mesh.order 2) or P3 + quartic bubbles / discontinuous P2 (fem.mesh.order 3)"
      condense:
        type: boolean
        default: true
        description: static condensation of the element-local dofs (p2bubble_p1disc, p3bubble_p2disc; Taylor-Hood has none)
      material: {$ref: "#/$defs/material", default: {law: neo_hookean}}
      alpha_max: {$ref: "#/$defs/positive"}
      alpha_step: {$ref: "#/$defs/positive"}
      save_alpha:
        type: array
        uniqueItems: true
        items: {type: number, minimum: 0}
      continuation:
        type: object
        description: overrides of rtgel.fem.continuation.ContinuationSettings (empty - its defaults)
        default: {}
        additionalProperties: false
        properties:
          initial_step: {$ref: "#/$defs/positive"}
          max_step: {$ref: "#/$defs/positive"}
          grow: {type: number, minimum: 1}
          shrink: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          easy_iterations: {type: integer, minimum: 1}
          switch_slope: {$ref: "#/$defs/positive"}
          max_tip_step: {$ref: "#/$defs/positive"}
          max_lambda: {type: number, exclusiveMinimum: 1}
          max_steps: {type: integer, minimum: 1}
          control: {enum: [tip, work]}
          max_descent: {$ref: "#/$defs/positive"}
          track_validity: {type: boolean}
          j_factor: {type: number, exclusiveMinimum: 1, description: "valid points: every sampled det F in [1/j_factor, j_factor]"}
          stop_at_invalid: {type: boolean}
          cavitation_stress: {$ref: "#/$defs/positive"}
          stability_every: {type: integer, minimum: 1}
          stability_penalty: {$ref: "#/$defs/positive"}
          bisect_tolerance: {$ref: "#/$defs/positive"}
          critical_ratio: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      newton:
        type: object
        description: overrides of rtgel.fem.newton.NewtonSettings (empty - its defaults)
        default: {}
        additionalProperties: false
        properties:
          atol: {$ref: "#/$defs/positive"}
          rtol: {type: number, minimum: 0}
          max_iterations: {type: integer, minimum: 1}
          max_chord_iterations: {type: integer, minimum: 0}
          reuse_contraction: {type: number, minimum: 0, maximum: 1}
          direct_solver: {enum: [superlu, umfpack]}
      adapt:
        type: object
        description: refinement inside the continuation (rtgel.fem.adapt.AdaptSettings; empty - its defaults)
        default: {}
        additionalProperties: false
        properties:
          enabled: {type: boolean}
          j_threshold: {type: number, exclusiveMinimum: 1}
          mark_threshold: {type: number, exclusiveMinimum: 1}
          resolve: {enum: [retrace, transfer]}
          max_refinements: {type: integer, minimum: 0}
          max_dofs: {type: integer, minimum: 0}
      axis_penalty:
        type: object
        description: "consistent penalty on det F - 1 near the axis (rtgel.fem.neohooke.AxisPenalty; empty - off)"
        default: {}
        additionalProperties: false
        properties:
          strength: {type: number, minimum: 0, maximum: 1000}
          width: {type: number, exclusiveMinimum: 0, maximum: 4.4}
      threads: {type: integer, minimum: 1, maximum: 1024, description: "threads of one job (Snakemake scales them down to --cores)"}

  sensitivity:
    type: object
    additionalProperties: false
    required: [h0_over_lc, variants]
    default: {h0_over_lc: [1.0], variants: []}
    description: "the FEM family of a drop subset under variants of the fem settings (rules/sensitivity.smk)"
    properties:
      h0_over_lc: {$ref: "#/$defs/drop_heights", description: "drops of the stage, each one of shapes.h0_over_lc"}
      variants:
        type: array
        items:
          type: object
          additionalProperties: false
          required: [name, fem]
          properties:
            name: {$ref: "#/$defs/file_name"}
            fem:
              type: object
              minProperties: 1
              description: "overrides of fem (mappings merged key by key, material replaced whole); the merged section is checked as fem"
              propertyNames:
                enum: [film_height, cell_radius, mesh, element, condense, material, alpha_max, alpha_step, save_alpha, continuation, newton, adapt, axis_penalty]

  fem3d:
    type: object
    additionalProperties: false
    required: [h0_over_lc, alpha_max, alpha_step, film_height, mesh, threads]
    properties:
      h0_over_lc: {$ref: "#/$defs/drop_heights"}
      alpha_max: {$ref: "#/$defs/positive"}
      alpha_step: {$ref: "#/$defs/positive"}
      film_height: {$ref: "#/$defs/positive"}
      # no default: absent, the 3D check runs fem.material's law (rtgel.config.fem3d_material_section)
      material: {$ref: "#/$defs/material", description: "the 3D check's elastic law (absent - fem.material's)"}
      mesh:
        type: object
        description: overrides of rtgel.fem3d.wedge.WedgeSpec (empty - its defaults)
        additionalProperties: false
        properties:
          h_drop_rel: {$ref: "#/$defs/positive"}
          h_min: {$ref: "#/$defs/positive"}
          h_max: {$ref: "#/$defs/positive"}
          h_core_rel: {$ref: "#/$defs/refinement"}
          core_r: {type: number, minimum: 0}
          core_z: {type: number, minimum: 0}
          h_foot_rel: {$ref: "#/$defs/refinement"}
          h_film: {$ref: "#/$defs/positive"}
          order: {type: integer, minimum: 2, maximum: 4}
      threads: {type: integer, minimum: 1, maximum: 1024, description: "threads of one job (Snakemake scales them down to --cores)"}

  figures:
    type: object
    additionalProperties: false
    required: [drop_to_hair, stretching, lambda_alpha]
    properties:
      drop_to_hair:
        type: object
        additionalProperties: false
        required: [experiment, G_from, G_fit, h0_over_lc, n_load]
        properties:
          experiment: {type: string, description: "an experiments key with omega2_rpm"}
          G_from: {type: string, description: "a hair set (synthetic_<pattern> or a measurement of kind hairs)"}
          G_fit: {enum: [eq3, fem]}
          h0_over_lc: {$ref: "#/$defs/drop_heights"}
          n_load: {type: integer, minimum: 2}
      stretching:
        type: object
        additionalProperties: false
        required: [experiment, G_Pa, omega_steps_rpm, h0_over_lc, n_omega, measured]
        properties:
          experiment: {type: string}
          G_Pa: {$ref: "#/$defs/positive"}
          omega_steps_rpm:
            type: array
            minItems: 1
            uniqueItems: true
            items: {$ref: "#/$defs/positive"}
          h0_over_lc: {$ref: "#/$defs/drop_heights"}
          n_omega: {type: integer, minimum: 2}
          measured: {type: [string, "null"], minLength: 1, description: "CSV with columns drop, omega_rpm, h_mm"}
      lambda_alpha:
        type: object
        additionalProperties: false
        required: [measured]
        properties:
          measured: {type: [string, "null"], minLength: 1, description: "CSV with columns h0_over_lc, alpha, lambda"}

  plotting:
    type: object
    additionalProperties: false
    required: [dpi, column_width_in, colormap]
    properties:
      dpi: {type: integer, minimum: 50, maximum: 2400, description: "dots per inch, in [50, 2400]: from a screen's to a fine print's (matplotlib draws text at it)"}
      column_width_in: {type: number, minimum: 1, maximum: 20, description: "a journal column's width (inches), in [1, 20]"}
      colormap: {type: string}
      hairs:
        type: object
        additionalProperties: false
        properties:
          bins: {type: integer, minimum: 2}
          n_curve_points: {type: integer, minimum: 10}
      evolution:
        type: object
        additionalProperties: false
        properties:
          alpha_tilde_max: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "alpha~ axis of Fig. 4F, at most the 1e3 of a design (rtgel.ranges.ALPHA_TILDE)"}
          n_curves: {type: integer, minimum: 2}
          h_over_lc_max: {type: number, exclusiveMinimum: 0, maximum: 1.0e+4, description: "height axis of Fig. 4F (l_c)"}
          n_curve_points: {type: integer, minimum: 10}
      fem_vs_model:
        type: object
        additionalProperties: false
        properties:
          datasets:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: string}
            description: "hair sets (synthetic_<pattern> or measurements of kind hairs), one panel each"
          bins: {type: integer, minimum: 2}
      drop_to_hair:
        type: object
        additionalProperties: false
        properties:
          scale_bar_mm: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "scale bar (mm), at most a metre"}
          fill_color: {type: string}
      stretching:
        type: object
        additionalProperties: false
        properties:
          shown_h0_over_lc: {type: [number, "null"]}
          drops_per_row: {type: integer, minimum: 1, maximum: 1000}
          scale_bar_mm: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "scale bar (mm), at most a metre"}
          energy_colormap: {type: string}
      lambda_alpha:
        type: object
        additionalProperties: false
        properties:
          inset_width: {type: number, exclusiveMinimum: 0, maximum: 1}
      axisymmetry_check:
        type: object
        additionalProperties: false
        properties:
          energy_colormap: {type: string}
      sensitivity:
        type: object
        additionalProperties: false
        properties:
          h0_over_lc: {$ref: "#/$defs/positive", description: "the drop drawn, one of sensitivity.h0_over_lc (default 1.0)"}

  archive:
    type: object
    additionalProperties: false
    required: [name, reference, compare]
    properties:
      name:
        type: string
        pattern: "^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$"
        description: "archive file name without .tar.gz: ASCII letters, digits, ., _ and -, starting with a letter or digit, at most 64 characters"
      reference: {type: [string, "null"], minLength: 1, description: reference archive or results folder}
      compare:
        type: object
        additionalProperties: false
        required: [rtol, atol]
        properties:
          rtol: {type: number, minimum: 0, exclusiveMaximum: 1, description: "relative tolerance, in [0, 1)"}
          atol: {type: number, minimum: 0}
          variables:
            type: object
            additionalProperties:
              type: object
              additionalProperties: false
              properties:
                rtol: {type: number, minimum: 0, exclusiveMaximum: 1}
                atol: {type: number, minimum: 0}
