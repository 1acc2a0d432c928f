# JSON Schema (YAML) for config/sections/twin_hri.yaml -- pHRI twin and controller (Chapter 3).
$schema: "https://json-schema.org/draft/2020-12/schema"
description: "pHRI digital twin and robot controller (hapsal.twin.hri, hapsal.hri)."
type: object
required: [twin_hri]
properties:
  twin_hri:
    type: object
    additionalProperties: false
    required: [sample_rate_hz, max_duration_s, object, sensors, geometry, switch_timeout_s,
               park_wait_s, controller, human, truth, training, validation]
    properties:
      sample_rate_hz: {type: number, exclusiveMinimum: 0, default: 125}
      max_duration_s: {type: number, exclusiveMinimum: 0, default: 40.0}
      switch_timeout_s: {type: number, exclusiveMinimum: 0, default: 10.0}
      park_wait_s: {type: number, minimum: 0, default: 2.0}
      task_threshold_frac: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.02}
      object:
        type: object
        additionalProperties: false
        required: [mass_kg]
        properties:
          mass_kg: {type: number, exclusiveMinimum: 0, default: 2.5}
          damping_Ns_m: {type: number, minimum: 0, default: 0.0}
          dims_m: {$ref: "#/definitions/vec3"}
          com_offset_m: {$ref: "#/definitions/vec3"}
      sensors:
        type: object
        additionalProperties: false
        required: [H, R, noise_force_N, noise_torque_Nm]
        properties:
          H: {$ref: "#/definitions/sensor"}
          R: {$ref: "#/definitions/sensor"}
          noise_force_N: {type: number, minimum: 0}
          noise_torque_Nm: {type: number, minimum: 0}
      geometry:
        type: object
        additionalProperties: false
        required: [base_xy, height_m, start, targets, boundary_radius_m, target_tolerance_m]
        properties:
          base_xy: {$ref: "#/definitions/vec2"}
          height_m: {type: number}
          start: {$ref: "#/definitions/vec2"}
          targets:
            type: object
            required: [A, B, C, D, E, F]
            additionalProperties: {$ref: "#/definitions/vec2"}
          boundary_radius_m: {type: number, exclusiveMinimum: 0}
          target_tolerance_m: {type: number, exclusiveMinimum: 0}
      controller:
        type: object
        additionalProperties: false
        required: [K_A, tau_A, motion_tau_s, n, theta_thr, d_t, d_s, xi, fatt_ramp_s,
                   vote_window, vote_hop]
        properties:
          K_A: {type: number, exclusiveMinimum: 0, default: 0.0167}
          tau_A: {type: number, exclusiveMinimum: 0, default: 0.054}
          motion_tau_s: {type: number, exclusiveMinimum: 0, default: 0.03}
          n: {type: integer, minimum: 1, default: 30}
          theta_thr: {type: number, exclusiveMinimum: 0, default: 0.08}
          estimator_min_force_N: {type: number, minimum: 0, default: 5.0}
          d_t: {type: number, exclusiveMinimum: 0, default: 0.08}
          d_s: {type: number, exclusiveMinimum: 0, default: 0.04}
          xi: {type: number, exclusiveMinimum: 0, default: 125.0}
          fatt_ramp_s: {type: number, exclusiveMinimum: 0, default: 0.5}
          vote_window: {type: integer, minimum: 1, default: 20}
          vote_hop: {type: integer, minimum: 1, default: 10}
      human:
        type: object
        additionalProperties: false
        required: [stiffness_N_m, damping_Ns_m, arm_mass_kg, integral_gain_N_m_s,
                   force_max_N, feedback_delay_s, visual_reaction_s, mean_speed_m_s,
                   force_noise_N, vertical_force_N, wrist_torque_noise_Nm, noise_tau_s,
                   integral_zone_m, min_move_time_s, gate_free_m, gate_stall_m,
                   adaptation_rate_Ns_m_s, feedforward_prior_Ns_m]
        properties:
          stiffness_N_m: {$ref: "#/definitions/dist"}
          damping_Ns_m: {$ref: "#/definitions/dist"}
          arm_mass_kg: {$ref: "#/definitions/dist"}
          integral_gain_N_m_s: {$ref: "#/definitions/dist_pos"}
          force_max_N: {$ref: "#/definitions/dist_pos"}
          feedback_delay_s: {$ref: "#/definitions/dist_pos"}
          visual_reaction_s: {$ref: "#/definitions/dist"}
          mean_speed_m_s: {$ref: "#/definitions/dist_pos"}
          force_noise_N: {$ref: "#/definitions/dist"}
          vertical_force_N: {$ref: "#/definitions/dist"}
          wrist_torque_noise_Nm: {$ref: "#/definitions/dist"}
          noise_tau_s: {type: number, exclusiveMinimum: 0}
          integral_zone_m: {type: number, minimum: 0}
          min_move_time_s: {type: number, exclusiveMinimum: 0}
          gate_free_m: {type: number, minimum: 0}
          gate_stall_m: {type: number, exclusiveMinimum: 0}
          adaptation_rate_Ns_m_s: {type: number, minimum: 0}
          feedforward_prior_Ns_m: {type: number, minimum: 0}
      truth:
        type: object
        additionalProperties: false
        required: [same_target_tol_m, same_line_tol_rad]
        properties:
          same_target_tol_m: {type: number, minimum: 0}
          same_line_tol_rad: {type: number, minimum: 0}
      training:
        type: object
        additionalProperties: false
        required: [repetitions, order_seed, scenarios, familiarisation]
        properties:
          repetitions: {type: integer, minimum: 1, default: 2}
          order_seed: {type: integer}
          order: {type: [array, "null"], items: {type: string}}
          familiarisation:
            type: object
            additionalProperties: false
            required: [robot, human]
            properties:
              robot: {type: string}
              human: {$ref: "#/definitions/human_targets"}
          scenarios:
            type: object
            additionalProperties:
              type: object
              additionalProperties: false
              required: [robot, human]
              properties:
                robot: {type: string}
                human: {$ref: "#/definitions/human_targets"}
                switch_progress: {$ref: "#/definitions/progress"}
      validation:
        type: object
        additionalProperties: false
        required: [repetitions, order_seed, conditions, c2_robot_target, scenarios]
        properties:
          repetitions: {type: integer, minimum: 1, default: 2}
          order_seed: {type: integer}
          order:
            type: [array, "null"]
            items: {type: array, minItems: 2, maxItems: 2, items: {type: string}}
          conditions:
            type: array
            items: {enum: [C1, C2, C3]}
          extra_conditions:
            type: [array, "null"]
            items: {enum: [C3_oracle]}
          c2_robot_target: {type: string, default: B}
          scenarios:
            type: object
            additionalProperties:
              type: object
              additionalProperties: false
              required: [human]
              properties:
                human: {$ref: "#/definitions/human_targets"}
                switch_progress: {$ref: "#/definitions/progress"}
definitions:
  vec2: {type: array, minItems: 2, maxItems: 2, items: {type: number}}
  vec3: {type: array, minItems: 3, maxItems: 3, items: {type: number}}
  sensor:
    type: object
    additionalProperties: false
    required: [position_m, rotation_sensor_to_object]
    properties:
      position_m: {$ref: "#/definitions/vec3"}
      rotation_sensor_to_object:
        type: array
        minItems: 3
        maxItems: 3
        items: {$ref: "#/definitions/vec3"}
  dist:
    type: object
    additionalProperties: false
    required: [mean, sd]
    properties:
      mean: {type: number}
      sd: {type: number, minimum: 0}
      min: {type: number}
      max: {type: number}
  dist_pos:
    allOf:
      - {$ref: "#/definitions/dist"}
      - properties: {min: {type: number, exclusiveMinimum: 0}}
        required: [min]
  human_targets: {type: array, minItems: 2, maxItems: 2, items: {type: string}}
  progress: {type: [number, "null"], exclusiveMinimum: 0, maximum: 1}
