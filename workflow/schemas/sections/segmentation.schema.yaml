# JSON Schema (YAML) for config/sections/segmentation.yaml -- automatic segmentation
# (hapsal.segmentation.auto; Section 2.1.5 pHHI, Section 3.2.1.3 pHRI).
$schema: "https://json-schema.org/draft/2020-12/schema"
description: "Automatic behaviour segmentation thresholds and windows, per study."
type: object
required: [segmentation]
properties:
  segmentation:
    type: object
    additionalProperties: false
    required: [hhi, hri]
    properties:
      hhi:
        type: object
        additionalProperties: false
        required: [smoothing_s, rest_window_s, lift_height_m, restrict_to_airborne,
                   ht_speed_threshold_m_s, hr_yaw_rate_threshold_rad_s, ct_force_threshold_N,
                   ct_max_speed_m_s, cr_torque_threshold_Nm, cr_max_yaw_rate_rad_s,
                   ct_onset_force_N, cr_onset_torque_Nm, ct_max_excursion_m, cr_max_excursion_rad,
                   baseline_window_s, baseline_quantile, split_dip_ratio, min_duration_s,
                   gap_close_s, overlap_tolerance_s]
        properties:
          smoothing_s: {$ref: "#/definitions/positive", description: "Centred moving-average window (s)."}
          rest_window_s: {$ref: "#/definitions/positive", description: "Resting height = median pos_x over the first seconds."}
          lift_height_m: {$ref: "#/definitions/nonnegative", description: "Airborne when pos_x exceeds rest by this (m)."}
          restrict_to_airborne: {type: boolean, description: "Candidates only while airborne."}
          ht_speed_threshold_m_s: {$ref: "#/definitions/positive", description: "HT: horizontal speed above (m/s)."}
          hr_yaw_rate_threshold_rad_s: {$ref: "#/definitions/positive", description: "HR: |yaw rate| above (rad/s)."}
          ct_force_threshold_N: {$ref: "#/definitions/positive", description: "CT: opposing horizontal force rise above baseline (N)."}
          ct_max_speed_m_s: {$ref: "#/definitions/positive", description: "CT: horizontal speed below (m/s)."}
          cr_torque_threshold_Nm: {$ref: "#/definitions/positive", description: "CR: opposing tau_x rise above baseline (N m)."}
          cr_max_yaw_rate_rad_s: {$ref: "#/definitions/positive", description: "CR: |yaw rate| below (rad/s)."}
          ct_onset_force_N: {$ref: "#/definitions/positive", description: "CT extent: opposing force rise above (N)."}
          cr_onset_torque_Nm: {$ref: "#/definitions/positive", description: "CR extent: opposing torque rise above (N m)."}
          ct_max_excursion_m: {$ref: "#/definitions/positive", description: "A conflict's horizontal pose range stays below (m)."}
          cr_max_excursion_rad: {$ref: "#/definitions/positive", description: "A conflict's yaw range stays below (rad)."}
          baseline_window_s: {$ref: "#/definitions/positive", description: "Trailing baseline window (s)."}
          baseline_quantile: {type: number, minimum: 0, maximum: 1, description: "Rolling quantile used as baseline."}
          split_dip_ratio: {type: number, minimum: 0, maximum: 1, description: "Split repeated HT/HR at dips below ratio x peaks; 0 disables."}
          min_duration_s: {$ref: "#/definitions/nonnegative", description: "Shortest kept episode (s)."}
          gap_close_s: {$ref: "#/definitions/nonnegative", description: "Gaps shorter than this are closed (s)."}
          overlap_tolerance_s: {$ref: "#/definitions/nonnegative", description: "Allowed overlap with the previous matched episode (s), clipped."}
      hri:
        type: object
        additionalProperties: false
        required: [method, events, smoothing_s, wh_speed_threshold_m_s, direction_min_speed_m_s,
                   cd_force_threshold_N, cp_force_threshold_N, cp_after_peak_fraction,
                   cp_window_before_stop_s,
                   stop_speed_m_s, min_duration_s, gap_close_s, overlap_tolerance_s]
        properties:
          method:
            enum: [events, forces]
            description: "events: split Table 3.1's sequence at the logged events (hapsal.segmentation.hri); forces: force-threshold candidates (hapsal.segmentation.auto)."
          events:
            type: object
            additionalProperties: false
            required: [reaction_s, smoothing_s]
            description: "Event-based pHRI segmentation (method: events)."
            properties:
              reaction_s: {$ref: "#/definitions/nonnegative", description: "Visual choice reaction time after the screen shows a new target (s)."}
              smoothing_s: {$ref: "#/definitions/positive", description: "Moving-average window of forces and motion for the WH->CP change point; shortest WH/CP part (s)."}
          smoothing_s: {$ref: "#/definitions/positive"}
          wh_speed_threshold_m_s: {$ref: "#/definitions/positive", description: "WH: planar speed above (m/s)."}
          direction_min_speed_m_s: {$ref: "#/definitions/positive", description: "Motion direction defined above this speed (m/s)."}
          cd_force_threshold_N: {$ref: "#/definitions/positive", description: "CD: opposing lateral forces above (N)."}
          cp_force_threshold_N: {$ref: "#/definitions/positive", description: "CP: opposing forces along the motion above (N)."}
          cp_after_peak_fraction:
            description: "CP only after the speed first reached this share of its peak; null = anywhere."
            oneOf: [{type: "null"}, {type: number, exclusiveMinimum: 0, maximum: 1}]
          cp_window_before_stop_s:
            description: "If a number, CP only within this time before the final stop; null = anywhere."
            oneOf: [{type: "null"}, {$ref: "#/definitions/positive"}]
          stop_speed_m_s: {$ref: "#/definitions/positive", description: "Final stop = last time the speed exceeds this (m/s)."}
          min_duration_s: {$ref: "#/definitions/nonnegative"}
          gap_close_s: {$ref: "#/definitions/nonnegative"}
          overlap_tolerance_s: {$ref: "#/definitions/nonnegative"}
definitions:
  positive: {type: number, exclusiveMinimum: 0}
  nonnegative: {type: number, minimum: 0}
