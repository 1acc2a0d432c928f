# GENERATED from src/hapsal/config_models.py (TwinHri) -- do not edit.
# Regenerate: hapsal config schemas --write   (check: hapsal config schemas --check)
$defs:
  CohortRedraws:
    additionalProperties: false
    description: Cohort re-draws (ours, not in `all`; hapsal.hri.cohorts).
    properties:
      R:
        default: 5
        description: Number of re-drawn validation cohorts.
        minimum: 1
        type: integer
    type: object
  Controller:
    additionalProperties: false
    properties:
      K_A:
        exclusiveMinimum: 0
        type: number
      after_cp:
        default: follower
        description: 'After a CP decision: stay a follower for the rest of the trial (3.1) or estimate
          a new target as after a CD.'
        enum:
        - follower
        - reestimate
        type: string
      d_s:
        exclusiveMinimum: 0
        type: number
      d_t:
        exclusiveMinimum: 0
        type: number
      estimator_min_force_N:
        default: 0.0
        description: Force floor of the target estimator [N]; 0 = Section 3.1.3 (no floor).
        minimum: 0
        type: number
      estimator_ray:
        default: settled_mean
        description: 'Ray direction of the target estimate: the buffer''s circular mean (3.1.3) or the
          last sample''s force.'
        enum:
        - settled_mean
        - last_sample
        type: string
      fatt_ramp_s:
        exclusiveMinimum: 0
        type: number
      motion_tau_s:
        exclusiveMinimum: 0
        type: number
      n:
        minimum: 1
        type: integer
      q_start:
        default: trial_start
        description: 'Q_START of eq. 3.2: the object''s position at the trial start (3.1.3) or at the
          accepted estimate.'
        enum:
        - trial_start
        - estimate
        type: string
      tau_A:
        exclusiveMinimum: 0
        type: number
      theta_thr:
        exclusiveMinimum: 0
        type: number
      vote_hop:
        minimum: 1
        type: integer
      vote_window:
        minimum: 1
        type: integer
      xi:
        exclusiveMinimum: 0
        type: number
    required:
    - K_A
    - tau_A
    - motion_tau_s
    - n
    - theta_thr
    - d_t
    - d_s
    - xi
    - fatt_ramp_s
    - vote_window
    - vote_hop
    type: object
  Deviations:
    additionalProperties: false
    description: The deviations table (ours; hapsal.hri.deviations, docs/chapter3_reading.md).
    properties:
      repetitions:
        default: 2
        description: First N repetitions of each scenario x condition (C1, C2, C3_oracle) of the validation
          plan run per variant, for every simulated validation subject.
        minimum: 1
        type: integer
    type: object
  Familiarisation:
    additionalProperties: false
    properties:
      human:
        items:
          type: string
        maxItems: 2
        minItems: 2
        type: array
      robot:
        type: string
    required:
    - robot
    - human
    type: object
  Geometry:
    additionalProperties: false
    properties:
      base_xy:
        items:
          type: number
        maxItems: 2
        minItems: 2
        type: array
      boundary_radius_m:
        exclusiveMinimum: 0
        type: number
      height_m:
        type: number
      start:
        items:
          type: number
        maxItems: 2
        minItems: 2
        type: array
      target_tolerance_m:
        exclusiveMinimum: 0
        type: number
      targets:
        $ref: '#/$defs/Targets'
    required:
    - base_xy
    - height_m
    - start
    - targets
    - boundary_radius_m
    - target_tolerance_m
    type: object
  HandoverSensitivity:
    additionalProperties: false
    description: Hand-over sensitivity (ours; hapsal.hri.handover_sensitivity).
    properties:
      repetitions:
        default: 1
        description: Repetitions per scenario and run.
        minimum: 1
        type: integer
      subjects:
        default: 2
        description: First N simulated validation subjects used.
        minimum: 1
        type: integer
      times_s:
        default:
        - 0.3
        - 0.5
        - 0.8
        - 1.2
        description: Forced first hand-over times [s] of C3/C3_oracle.
        items:
          exclusiveMinimum: 0
          type: number
        minItems: 1
        type: array
    type: object
  HriDist:
    additionalProperties: false
    properties:
      max:
        type: number
      mean:
        type: number
      min:
        type: number
      sd:
        minimum: 0
        type: number
    required:
    - mean
    - sd
    type: object
  HriDistPos:
    additionalProperties: false
    properties:
      max:
        type: number
      mean:
        type: number
      min:
        exclusiveMinimum: 0
        type: number
      sd:
        minimum: 0
        type: number
    required:
    - mean
    - sd
    - min
    type: object
  HriObject:
    additionalProperties: false
    properties:
      com_offset_m:
        items:
          type: number
        maxItems: 3
        minItems: 3
        type: array
      damping_Ns_m:
        default: 0.0
        minimum: 0
        type: number
      mass_kg:
        exclusiveMinimum: 0
        type: number
    required:
    - mass_kg
    type: object
  HriSensorPose:
    additionalProperties: false
    properties:
      position_m:
        items:
          type: number
        maxItems: 3
        minItems: 3
        type: array
      rotation_sensor_to_object:
        items:
          items:
            type: number
          maxItems: 3
          minItems: 3
          type: array
        maxItems: 3
        minItems: 3
        type: array
    required:
    - position_m
    - rotation_sensor_to_object
    type: object
  HriSensors:
    additionalProperties: false
    properties:
      H:
        $ref: '#/$defs/HriSensorPose'
      R:
        $ref: '#/$defs/HriSensorPose'
      noise_force_N:
        minimum: 0
        type: number
      noise_torque_Nm:
        minimum: 0
        type: number
    required:
    - H
    - R
    - noise_force_N
    - noise_torque_Nm
    type: object
  HriTruth:
    additionalProperties: false
    properties:
      same_line_tol_rad:
        minimum: 0
        type: number
      same_target_tol_m:
        minimum: 0
        type: number
    required:
    - same_target_tol_m
    - same_line_tol_rad
    type: object
  Human:
    additionalProperties: false
    properties:
      adaptation_lag:
        default: nominal_plan
        description: Plan the effort adaptation's lag is measured against (hapsal.twin.hri.human).
        enum:
        - nominal_plan
        - accepted_plan
        type: string
      adaptation_rate_Ns_m_s:
        minimum: 0
        type: number
      arm_mass_kg:
        $ref: '#/$defs/HriDist'
      damping_Ns_m:
        $ref: '#/$defs/HriDist'
      feedback_delay_s:
        $ref: '#/$defs/HriDistPos'
      feedforward_prior_Ns_m:
        minimum: 0
        type: number
      force_max_N:
        $ref: '#/$defs/HriDistPos'
      force_noise_N:
        $ref: '#/$defs/HriDist'
      gate_free_m:
        minimum: 0
        type: number
      gate_stall_m:
        exclusiveMinimum: 0
        type: number
      integral_gain_N_m_s:
        $ref: '#/$defs/HriDistPos'
      integral_zone_m:
        minimum: 0
        type: number
      integral_zone_reference:
        default: target
        description: Final-positioning integral active near the target or near the plan.
        enum:
        - target
        - plan
        type: string
      mean_speed_m_s:
        $ref: '#/$defs/HriDistPos'
      min_move_time_s:
        exclusiveMinimum: 0
        type: number
      noise_tau_s:
        exclusiveMinimum: 0
        type: number
      start_reaction_s:
        $ref: '#/$defs/HriDistPos'
      stiffness_N_m:
        $ref: '#/$defs/HriDist'
      vertical_force_N:
        $ref: '#/$defs/HriDist'
      visual_reaction_s:
        $ref: '#/$defs/HriDist'
      wrist_torque_noise_Nm:
        $ref: '#/$defs/HriDist'
    required:
    - stiffness_N_m
    - damping_Ns_m
    - arm_mass_kg
    - integral_gain_N_m_s
    - force_max_N
    - feedback_delay_s
    - visual_reaction_s
    - mean_speed_m_s
    - force_noise_N
    - vertical_force_N
    - wrist_torque_noise_Nm
    - noise_tau_s
    - integral_zone_m
    - min_move_time_s
    - gate_free_m
    - gate_stall_m
    - adaptation_rate_Ns_m_s
    - feedforward_prior_Ns_m
    - start_reaction_s
    type: object
  Targets:
    additionalProperties:
      items:
        type: number
      maxItems: 2
      minItems: 2
      type: array
    properties:
      A:
        items:
          type: number
        maxItems: 2
        minItems: 2
        type: array
      B:
        items:
          type: number
        maxItems: 2
        minItems: 2
        type: array
      C:
        items:
          type: number
        maxItems: 2
        minItems: 2
        type: array
      D:
        items:
          type: number
        maxItems: 2
        minItems: 2
        type: array
      E:
        items:
          type: number
        maxItems: 2
        minItems: 2
        type: array
      F:
        items:
          type: number
        maxItems: 2
        minItems: 2
        type: array
    required:
    - A
    - B
    - C
    - D
    - E
    - F
    type: object
  Training:
    additionalProperties: false
    properties:
      familiarisation:
        $ref: '#/$defs/Familiarisation'
      order:
        items:
          type: string
        type:
        - array
        - 'null'
      order_seed:
        type: integer
      repetitions:
        minimum: 1
        type: integer
      scenarios:
        additionalProperties:
          $ref: '#/$defs/TrainingScenario'
        type: object
    required:
    - repetitions
    - order_seed
    - familiarisation
    - scenarios
    type: object
  TrainingScenario:
    additionalProperties: false
    properties:
      human:
        items:
          type: string
        maxItems: 2
        minItems: 2
        type: array
      robot:
        type: string
      switch_progress:
        exclusiveMinimum: 0
        maximum: 1
        type:
        - number
        - 'null'
    required:
    - robot
    - human
    type: object
  TwinHri:
    additionalProperties: false
    properties:
      cohort_redraws:
        $ref: '#/$defs/CohortRedraws'
        default:
          R: 5
      controller:
        $ref: '#/$defs/Controller'
      deviations:
        $ref: '#/$defs/Deviations'
        default:
          repetitions: 2
      geometry:
        $ref: '#/$defs/Geometry'
      handover_sensitivity:
        $ref: '#/$defs/HandoverSensitivity'
        default:
          repetitions: 1
          subjects: 2
          times_s:
          - 0.3
          - 0.5
          - 0.8
          - 1.2
      human:
        $ref: '#/$defs/Human'
      max_duration_s:
        exclusiveMinimum: 0
        type: number
      object:
        $ref: '#/$defs/HriObject'
      park_wait_s:
        minimum: 0
        type: number
      sample_rate_hz:
        exclusiveMinimum: 0
        type: number
      sensors:
        $ref: '#/$defs/HriSensors'
      switch_timeout_s:
        exclusiveMinimum: 0
        type: number
      task_speed_filter_s:
        default: 0.1
        description: Centred moving average of the speed before the 2% threshold test [s].
        minimum: 0
        type: number
      task_threshold_frac:
        default: 0.02
        exclusiveMaximum: 1
        exclusiveMinimum: 0
        type: number
      task_window:
        default: trial_end
        description: 't_f of the task metrics (3.2.2.1.1): end of the trial (hold included), the logged
          target-reached event (hold excluded), or the last above-threshold sample.'
        enum:
        - trial_end
        - target_reached
        - speed
        type: string
      training:
        $ref: '#/$defs/Training'
      truth:
        $ref: '#/$defs/HriTruth'
      validation:
        $ref: '#/$defs/Validation'
    required:
    - sample_rate_hz
    - max_duration_s
    - switch_timeout_s
    - park_wait_s
    - object
    - sensors
    - geometry
    - controller
    - human
    - truth
    - training
    - validation
    type: object
  Validation:
    additionalProperties: false
    properties:
      c2_robot_target:
        type: string
      conditions:
        items:
          enum:
          - C1
          - C2
          - C3
          type: string
        type: array
      extra_conditions:
        items:
          const: C3_oracle
          type: string
        type:
        - array
        - 'null'
      order:
        items:
          items:
            type: string
          maxItems: 2
          minItems: 2
          type: array
        type:
        - array
        - 'null'
      order_seed:
        type: integer
      repetitions:
        minimum: 1
        type: integer
      scenarios:
        additionalProperties:
          $ref: '#/$defs/ValidationScenario'
        type: object
    required:
    - repetitions
    - order_seed
    - conditions
    - c2_robot_target
    - scenarios
    type: object
  ValidationScenario:
    additionalProperties: false
    properties:
      human:
        items:
          type: string
        maxItems: 2
        minItems: 2
        type: array
      switch_progress:
        exclusiveMinimum: 0
        maximum: 1
        type:
        - number
        - 'null'
    required:
    - human
    type: object
$schema: https://json-schema.org/draft/2020-12/schema
description: pHRI digital twin and robot controller (hapsal.twin.hri, hapsal.hri; Chapter 3).
properties:
  twin_hri:
    $ref: '#/$defs/TwinHri'
required:
- twin_hri
type: object
