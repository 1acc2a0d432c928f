# GENERATED from src/hapsal/config_models.py (Io) -- do not edit.
# Regenerate: hapsal config schemas --write   (check: hapsal config schemas --check)
$defs:
  CarryTiltCheck:
    additionalProperties: false
    properties:
      max_deg:
        exclusiveMinimum: 0
        maximum: 180
        type: number
      percentile:
        exclusiveMinimum: 0
        maximum: 100
        type: number
      policy:
        enum:
        - error
        - warn
        - 'off'
        type: string
    type: object
  Checks:
    additionalProperties: false
    description: 'Plausibility checks (hapsal.io.plausibility): error, warn or off each.'
    properties:
      carry_tilt:
        $ref: '#/$defs/CarryTiltCheck'
      min_duration:
        $ref: '#/$defs/MinDurationCheck'
      range:
        $ref: '#/$defs/RangeCheck'
      rest_tilt:
        $ref: '#/$defs/RestTiltCheck'
      sample_rate:
        $ref: '#/$defs/SampleRateCheck'
      saturation:
        $ref: '#/$defs/SaturationCheck'
      time_gap:
        $ref: '#/$defs/TimeGapCheck'
    type: object
  ColumnMaps:
    additionalProperties: false
    properties:
      hhi:
        additionalProperties:
          minLength: 1
          type: string
        propertyNames:
          enum:
          - time
          - E_Fx
          - E_Fy
          - E_Fz
          - E_Tx
          - E_Ty
          - E_Tz
          - S_Fx
          - S_Fy
          - S_Fz
          - S_Tx
          - S_Ty
          - S_Tz
          - pos_x
          - pos_y
          - pos_z
          - rot_x
          - rot_y
          - rot_z
        type: object
      hri:
        additionalProperties:
          minLength: 1
          type: string
        type: object
    type: object
  Io:
    additionalProperties: false
    properties:
      checks:
        $ref: '#/$defs/Checks'
      column_map:
        $ref: '#/$defs/ColumnMaps'
        description: 'Per study: canonical column -> recorded column name; unlisted = identity.'
      gap_policy:
        description: 'Non-finite samples: ''error'' reports them, ''interpolate'' bridges short gaps.'
        enum:
        - error
        - interpolate
        type: string
      max_gap_samples:
        description: Longest run of non-finite samples bridged by linear interpolation.
        minimum: 0
        type: integer
      orientation:
        $ref: '#/$defs/Orientations'
        description: 'Per study: orientation format of the pose columns (sidecar wins).'
      rate_tolerance:
        description: Allowed relative deviation of 1/median(dt) from the sidecar sample_rate_hz.
        exclusiveMinimum: 0
        maximum: 0.5
        type: number
      sensors:
        $ref: '#/$defs/IoSensors'
        description: 'Per study and partner: calibration (and optional geometry) defaults.'
      units:
        $ref: '#/$defs/Units'
        description: 'Per study: default declared unit per canonical column (sidecar wins).'
    required:
    - column_map
    - units
    - orientation
    - sensors
    - checks
    - gap_policy
    - max_gap_samples
    - rate_tolerance
    type: object
  IoHhiSensors:
    additionalProperties: false
    properties:
      E:
        $ref: '#/$defs/IoSensor'
      S:
        $ref: '#/$defs/IoSensor'
    type: object
  IoHriSensors:
    additionalProperties: false
    properties:
      H:
        $ref: '#/$defs/IoSensor'
      R:
        $ref: '#/$defs/IoSensor'
    type: object
  IoSensor:
    additionalProperties: false
    dependentRequired:
      range_force_n:
      - range_torque_nm
      range_torque_nm:
      - range_force_n
    properties:
      calibration:
        description: ATI calibration (hapsal.io.schema.SENSOR_CALIBRATIONS)
        enum:
        - Mini40/SI-20-1
        - Mini40/SI-40-2
        - Mini40/SI-80-4
        - Mini45/SI-145-5
        - Mini45/SI-290-10
        - Mini45/SI-580-20
        type: string
      position_m:
        items:
          type: number
        maxItems: 3
        minItems: 3
        type: array
      range_force_n:
        items:
          exclusiveMinimum: 0
          type: number
        maxItems: 3
        minItems: 3
        type: array
      range_torque_nm:
        items:
          exclusiveMinimum: 0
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
    type: object
  IoSensors:
    additionalProperties: false
    properties:
      hhi:
        $ref: '#/$defs/IoHhiSensors'
      hri:
        $ref: '#/$defs/IoHriSensors'
    type: object
  MinDurationCheck:
    additionalProperties: false
    properties:
      hhi:
        minimum: 0
        type: number
      hri:
        minimum: 0
        type: number
      policy:
        enum:
        - error
        - warn
        - 'off'
        type: string
    type: object
  Orientation:
    additionalProperties: false
    properties:
      columns:
        description: recorded column names in the format's order (3, 4 or 9)
        items:
          minLength: 1
          type: string
        maxItems: 9
        minItems: 3
        type: array
      format:
        enum:
        - euler_xyz
        - quaternion_wxyz
        - quaternion_xyzw
        - matrix
        type: string
    required:
    - format
    type: object
  Orientations:
    additionalProperties: false
    properties:
      hhi:
        $ref: '#/$defs/Orientation'
      hri:
        $ref: '#/$defs/Orientation'
    type: object
  RangeCheck:
    additionalProperties: false
    properties:
      policy:
        enum:
        - error
        - warn
        - 'off'
        type: string
    type: object
  RestTiltCheck:
    additionalProperties: false
    properties:
      max_deg:
        exclusiveMinimum: 0
        maximum: 180
        type: number
      policy:
        enum:
        - error
        - warn
        - 'off'
        type: string
      window_s:
        exclusiveMinimum: 0
        type: number
    type: object
  SampleRateCheck:
    additionalProperties: false
    properties:
      max_hz:
        exclusiveMinimum: 0
        type: number
      min_hz:
        exclusiveMinimum: 0
        type: number
      policy:
        enum:
        - error
        - warn
        - 'off'
        type: string
    type: object
  SaturationCheck:
    additionalProperties: false
    properties:
      fraction:
        exclusiveMinimum: 0
        maximum: 1
        type: number
      min_samples:
        minimum: 2
        type: integer
      policy:
        enum:
        - error
        - warn
        - 'off'
        type: string
    type: object
  TimeGapCheck:
    additionalProperties: false
    properties:
      max_samples:
        minimum: 0
        type: integer
      policy:
        enum:
        - error
        - warn
        - 'off'
        type: string
    type: object
  Unit:
    description: Declared unit of a raw column (hapsal.io.schema.UNIT_TABLE); a named definition, as workflow/schemas/import.schema.yaml
      refers to it.
    enum:
    - s
    - ms
    - us
    - N
    - mN
    - kN
    - N*m
    - N·m
    - N.m
    - Nm
    - mN*m
    - mNm
    - N*mm
    - Nmm
    - m
    - cm
    - mm
    - rad
    - mrad
    - deg
    type: string
  Units:
    additionalProperties: false
    properties:
      hhi:
        additionalProperties:
          $ref: '#/$defs/Unit'
        propertyNames:
          enum:
          - time
          - E_Fx
          - E_Fy
          - E_Fz
          - E_Tx
          - E_Ty
          - E_Tz
          - S_Fx
          - S_Fy
          - S_Fz
          - S_Tx
          - S_Ty
          - S_Tz
          - pos_x
          - pos_y
          - pos_z
          - rot_x
          - rot_y
          - rot_z
        type: object
      hri:
        additionalProperties:
          $ref: '#/$defs/Unit'
        propertyNames:
          enum:
          - time
          - H_Fx
          - H_Fy
          - H_Fz
          - H_Tx
          - H_Ty
          - H_Tz
          - R_Fx
          - R_Fy
          - R_Fz
          - R_Tx
          - R_Ty
          - R_Tz
          - pos_x
          - pos_y
          - pos_z
          - rot_x
          - rot_y
          - rot_z
        type: object
    type: object
$schema: https://json-schema.org/draft/2020-12/schema
description: 'Raw-data import: column map, units, orientation, sensors, checks (hapsal.io).'
properties:
  io:
    $ref: '#/$defs/Io'
required:
- io
type: object
