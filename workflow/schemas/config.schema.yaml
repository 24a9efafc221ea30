$schema: "https://json-schema.org/draft/2020-12/schema"
description: rtgel configuration (config.yaml). Units are in the key names.
type: object
additionalProperties: false
required: [melts, cylinders_R_m, experiments, instability, shapes, plotting]

$defs:
  positive:
    type: number
    exclusiveMinimum: 0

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
    items: {$ref: "#/$defs/positive"}

  experiments:
    type: object
    minProperties: 1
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
      viscosity_Pa_s: {$ref: "#/$defs/positive"}
      coating_thickness_m: {$ref: "#/$defs/positive"}
      omega1_rpm_range:
        type: array
        minItems: 2
        maxItems: 2
        items: {$ref: "#/$defs/positive"}
      n_omega1: {type: integer, minimum: 2}

  shapes:
    type: object
    additionalProperties: false
    required: [h0_over_lc, include_stability_limit, n_profile_points, rtol]
    properties:
      h0_over_lc:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/positive"}
      include_stability_limit: {type: boolean}
      n_profile_points: {type: integer, minimum: 11}
      rtol: {type: number, exclusiveMinimum: 0, maximum: 1.0e-4}

  plotting:
    type: object
    additionalProperties: false
    required: [dpi, column_width_in, colormap]
    properties:
      dpi: {type: integer, minimum: 50}
      column_width_in: {$ref: "#/$defs/positive"}
      colormap: {type: string}
