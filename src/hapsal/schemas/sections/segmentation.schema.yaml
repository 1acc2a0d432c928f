# GENERATED from src/hapsal/config_models.py (Segmentation) -- do not edit.
# Regenerate: hapsal config schemas --write   (check: hapsal config schemas --check)
$defs:
  Segmentation:
    additionalProperties: false
    properties:
      hhi:
        $ref: '#/$defs/SegmentationHhi'
      hri:
        $ref: '#/$defs/SegmentationHri'
    required:
    - hhi
    - hri
    type: object
  SegmentationEvents:
    additionalProperties: false
    description: 'Event-based pHRI segmentation (method: events).'
    properties:
      reaction_s:
        description: Visual choice reaction time after the screen shows a new target (s).
        minimum: 0
        type: number
      smoothing_s:
        description: Moving-average window of forces and motion for the WH->CP change point; shortest
          WH/CP part (s).
        exclusiveMinimum: 0
        type: number
    required:
    - reaction_s
    - smoothing_s
    type: object
  SegmentationHhi:
    additionalProperties: false
    properties:
      baseline_quantile:
        description: Rolling quantile used as baseline.
        maximum: 1
        minimum: 0
        type: number
      baseline_window_s:
        description: Trailing baseline window (s).
        exclusiveMinimum: 0
        type: number
      conflict_axes:
        default: grasp
        description: 'held_state: translation conflicts along the grasp axis z only (grasp), or in the
          horizontal plane with the rotation departure less half the handle-force couple (horizontal).'
        enum:
        - grasp
        - horizontal
        type: string
      conflict_reference:
        description: 'Reference of the conflict forces: departure from the held state (default) or opposition
          above a trailing quantile.'
        enum:
        - held_state
        - trailing_quantile
        type: string
      cr_max_excursion_rad:
        description: A conflict's yaw range stays below (rad).
        exclusiveMinimum: 0
        type: number
      cr_max_yaw_rate_rad_s:
        description: 'CR: |yaw rate| below (rad/s).'
        exclusiveMinimum: 0
        type: number
      cr_onset_torque_Nm:
        description: 'CR extent: opposing torque rise above (N m).'
        exclusiveMinimum: 0
        type: number
      cr_torque_threshold_Nm:
        description: 'CR: opposing tau_x rise above baseline (N m).'
        exclusiveMinimum: 0
        type: number
      ct_force_threshold_N:
        description: 'CT: opposing horizontal force rise above baseline (N).'
        exclusiveMinimum: 0
        type: number
      ct_max_excursion_m:
        description: A conflict's horizontal pose range stays below (m).
        exclusiveMinimum: 0
        type: number
      ct_max_speed_m_s:
        description: 'CT: horizontal speed below (m/s).'
        exclusiveMinimum: 0
        type: number
      ct_onset_force_N:
        description: 'CT extent: opposing force rise above (N).'
        exclusiveMinimum: 0
        type: number
      gap_close_s:
        description: Gaps shorter than this are closed (s).
        minimum: 0
        type: number
      hr_yaw_rate_threshold_rad_s:
        description: 'HR: |yaw rate| above (rad/s).'
        exclusiveMinimum: 0
        type: number
      ht_speed_threshold_m_s:
        description: 'HT: horizontal speed above (m/s).'
        exclusiveMinimum: 0
        type: number
      lift_height_m:
        description: Airborne when pos_x exceeds rest by this (m).
        minimum: 0
        type: number
      min_duration_s:
        description: Shortest kept episode (s).
        minimum: 0
        type: number
      overlap_tolerance_s:
        description: Allowed overlap with the previous matched episode (s), clipped.
        minimum: 0
        type: number
      reference_s:
        description: Held state = median over this long after each considerable movement (s).
        exclusiveMinimum: 0
        type: number
      release_fraction:
        description: A conflict ends when its departure falls below this share of its recent peak.
        maximum: 1
        minimum: 0
        type: number
      release_window_s:
        description: Trailing window of that peak (s).
        exclusiveMinimum: 0
        type: number
      rest_window_s:
        description: Resting height = median pos_x over the first seconds.
        exclusiveMinimum: 0
        type: number
      restrict_to_airborne:
        description: Candidates only while airborne.
        type: boolean
      sequence_alternatives:
        description: Documented departures from Table 2.1 the matcher accepts; [] = the table only.
        items:
          enum:
          - gave_way
          - displaced
          type: string
        type: array
      smoothing_s:
        description: Centred moving-average window (s).
        exclusiveMinimum: 0
        type: number
      split_dip_ratio:
        description: Split repeated HT/HR at dips below ratio x peaks; 0 disables.
        maximum: 1
        minimum: 0
        type: number
    required:
    - smoothing_s
    - rest_window_s
    - lift_height_m
    - restrict_to_airborne
    - ht_speed_threshold_m_s
    - hr_yaw_rate_threshold_rad_s
    - ct_force_threshold_N
    - ct_max_speed_m_s
    - cr_torque_threshold_Nm
    - cr_max_yaw_rate_rad_s
    - ct_onset_force_N
    - cr_onset_torque_Nm
    - ct_max_excursion_m
    - cr_max_excursion_rad
    - conflict_reference
    - reference_s
    - release_fraction
    - release_window_s
    - baseline_window_s
    - baseline_quantile
    - split_dip_ratio
    - min_duration_s
    - gap_close_s
    - overlap_tolerance_s
    - sequence_alternatives
    type: object
  SegmentationHri:
    additionalProperties: false
    properties:
      cd_force_threshold_N:
        description: 'CD: opposing lateral forces above (N).'
        exclusiveMinimum: 0
        type: number
      cp_after_peak_fraction:
        description: CP only after the speed first reached this share of its peak; null = anywhere.
        exclusiveMinimum: 0
        maximum: 1
        type:
        - number
        - 'null'
      cp_force_threshold_N:
        description: 'CP: opposing forces along the motion above (N).'
        exclusiveMinimum: 0
        type: number
      cp_window_before_stop_s:
        description: If a number, CP only within this time before the final stop; null = anywhere.
        exclusiveMinimum: 0
        type:
        - number
        - 'null'
      direction_min_speed_m_s:
        description: Motion direction defined above this speed (m/s).
        exclusiveMinimum: 0
        type: number
      events:
        $ref: '#/$defs/SegmentationEvents'
      gap_close_s:
        description: Gaps shorter than this are closed (s).
        minimum: 0
        type: number
      method:
        description: 'events: split Table 3.1''s sequence at the logged events (hapsal.segmentation.hri_events);
          forces: force-threshold candidates (hapsal.segmentation.auto).'
        enum:
        - events
        - forces
        type: string
      min_duration_s:
        description: Shortest kept episode (s).
        minimum: 0
        type: number
      overlap_tolerance_s:
        description: Allowed overlap with the previous matched episode (s), clipped.
        minimum: 0
        type: number
      smoothing_s:
        description: Centred moving-average window (s).
        exclusiveMinimum: 0
        type: number
      stop_speed_m_s:
        description: Final stop = last time the speed exceeds this (m/s).
        exclusiveMinimum: 0
        type: number
      wh_speed_threshold_m_s:
        description: 'WH: planar speed above (m/s).'
        exclusiveMinimum: 0
        type: number
    required:
    - method
    - events
    - smoothing_s
    - wh_speed_threshold_m_s
    - direction_min_speed_m_s
    - cd_force_threshold_N
    - cp_force_threshold_N
    - cp_after_peak_fraction
    - cp_window_before_stop_s
    - stop_speed_m_s
    - min_duration_s
    - gap_close_s
    - overlap_tolerance_s
    type: object
$schema: https://json-schema.org/draft/2020-12/schema
description: Automatic behaviour segmentation thresholds and windows, per study (hapsal.segmentation.auto;
  Section 2.1.5 pHHI, Section 3.2.1.3 pHRI).
properties:
  segmentation:
    $ref: '#/$defs/Segmentation'
required:
- segmentation
type: object
