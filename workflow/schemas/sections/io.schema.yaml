# JSON Schema (YAML) for config/sections/io.yaml -- raw-data import (hapsal.io).
$schema: "https://json-schema.org/draft/2020-12/schema"
description: "Raw-data import: column map, units, orientation, sensors, checks (hapsal.io)."
type: object
required: [io]
properties:
  io:
    type: object
    additionalProperties: false
    required: [column_map, units, orientation, sensors, gap_policy, max_gap_samples,
               rate_tolerance, checks]
    properties:
      column_map:
        description: "Per study: canonical column -> recorded column name; unlisted = identity."
        type: object
        additionalProperties: false
        properties:
          hhi: {$ref: "#/definitions/column_map_hhi"}
          hri: {$ref: "#/definitions/column_map_hri"}
      units:
        description: "Per study: default declared unit per canonical column (sidecar wins)."
        type: object
        additionalProperties: false
        properties:
          hhi: {$ref: "#/definitions/units_hhi"}
          hri: {$ref: "#/definitions/units_hri"}
      orientation:
        description: "Per study: orientation format of the pose columns (sidecar wins)."
        type: object
        additionalProperties: false
        properties:
          hhi: {$ref: "#/definitions/orientation"}
          hri: {$ref: "#/definitions/orientation"}
      sensors:
        description: "Per study and partner: calibration (and optional geometry) defaults."
        type: object
        additionalProperties: false
        properties:
          hhi:
            type: object
            additionalProperties: false
            properties:
              E: {$ref: "#/definitions/sensor"}
              S: {$ref: "#/definitions/sensor"}
          hri:
            type: object
            additionalProperties: false
            properties:
              H: {$ref: "#/definitions/sensor"}
              R: {$ref: "#/definitions/sensor"}
      checks: {$ref: "#/definitions/checks"}
      gap_policy:
        description: "Non-finite samples: 'error' reports them, 'interpolate' bridges short gaps."
        type: string
        enum: [error, interpolate]
        default: error
      max_gap_samples:
        description: "Longest run of non-finite samples bridged by linear interpolation."
        type: integer
        minimum: 0
        default: 5
      rate_tolerance:
        description: "Allowed relative deviation of 1/median(dt) from the sidecar sample_rate_hz."
        type: number
        exclusiveMinimum: 0
        maximum: 0.5
        default: 0.01
definitions:
  policy:
    type: string
    enum: [error, warn, "off"]
  positive3:
    type: array
    items: {type: number, exclusiveMinimum: 0}
    minItems: 3
    maxItems: 3
  vec3:
    type: array
    items: {type: number}
    minItems: 3
    maxItems: 3
  orientation:
    type: object
    additionalProperties: false
    required: [format]
    properties:
      format:
        type: string
        enum: [euler_xyz, quaternion_wxyz, quaternion_xyzw, matrix]
      columns:
        description: "recorded column names in the format's order (3, 4 or 9)"
        type: array
        items: {type: string, minLength: 1}
        minItems: 3
        maxItems: 9
  sensor:
    type: object
    additionalProperties: false
    properties:
      calibration:
        description: "ATI calibration (hapsal.io.schema.SENSOR_CALIBRATIONS)"
        type: string
        enum: [Mini40/SI-20-1, Mini40/SI-40-2, Mini40/SI-80-4, Mini45/SI-145-5,
               Mini45/SI-290-10, Mini45/SI-580-20]
      range_force_n: {$ref: "#/definitions/positive3"}
      range_torque_nm: {$ref: "#/definitions/positive3"}
      position_m: {$ref: "#/definitions/vec3"}
      rotation_sensor_to_object:
        type: array
        minItems: 3
        maxItems: 3
        items: {$ref: "#/definitions/vec3"}
    dependentRequired:
      range_force_n: [range_torque_nm]
      range_torque_nm: [range_force_n]
  checks:
    description: "Plausibility checks (hapsal.io.plausibility): error, warn or off each."
    type: object
    additionalProperties: false
    properties:
      sample_rate:
        type: object
        additionalProperties: false
        properties:
          policy: {$ref: "#/definitions/policy"}
          min_hz: {type: number, exclusiveMinimum: 0}
          max_hz: {type: number, exclusiveMinimum: 0}
      min_duration:
        type: object
        additionalProperties: false
        properties:
          policy: {$ref: "#/definitions/policy"}
          hhi: {type: number, minimum: 0}
          hri: {type: number, minimum: 0}
      time_gap:
        type: object
        additionalProperties: false
        properties:
          policy: {$ref: "#/definitions/policy"}
          max_samples: {type: integer, minimum: 0}
      range:
        type: object
        additionalProperties: false
        properties:
          policy: {$ref: "#/definitions/policy"}
      saturation:
        type: object
        additionalProperties: false
        properties:
          policy: {$ref: "#/definitions/policy"}
          min_samples: {type: integer, minimum: 2}
          fraction: {type: number, exclusiveMinimum: 0, maximum: 1}
  unit:
    type: string
    enum: ["s", "ms", "us", "N", "mN", "kN", "N*m", "N·m", "N.m", "Nm", "mN*m", "mNm", "N*mm", "Nmm", "m", "cm", "mm", "rad", "mrad", "deg"]
  recorded_name:
    type: string
    minLength: 1
  column_map_hhi:
    type: object
    propertyNames:
      anyOf:
        - enum: ["time", "E_Fx", "E_Fy", "E_Fz", "E_Tx", "E_Ty", "E_Tz", "S_Fx", "S_Fy", "S_Fz", "S_Tx", "S_Ty", "S_Tz", "pos_x", "pos_y", "pos_z", "rot_x", "rot_y", "rot_z"]
    additionalProperties: {$ref: "#/definitions/recorded_name"}
  column_map_hri:
    type: object
    propertyNames:
      anyOf:
        - enum: ["time", "H_Fx", "H_Fy", "H_Fz", "H_Tx", "H_Ty", "H_Tz", "R_Fx", "R_Fy", "R_Fz", "R_Tx", "R_Ty", "R_Tz", "pos_x", "pos_y", "pos_z", "rot_x", "rot_y", "rot_z"]
        - pattern: "^ctrl_"
    additionalProperties: {$ref: "#/definitions/recorded_name"}
  units_hhi:
    type: object
    propertyNames:
      enum: ["time", "E_Fx", "E_Fy", "E_Fz", "E_Tx", "E_Ty", "E_Tz", "S_Fx", "S_Fy", "S_Fz", "S_Tx", "S_Ty", "S_Tz", "pos_x", "pos_y", "pos_z", "rot_x", "rot_y", "rot_z"]
    additionalProperties: {$ref: "#/definitions/unit"}
  units_hri:
    type: object
    propertyNames:
      enum: ["time", "H_Fx", "H_Fy", "H_Fz", "H_Tx", "H_Ty", "H_Tz", "R_Fx", "R_Fy", "R_Fz", "R_Tx", "R_Ty", "R_Tz", "pos_x", "pos_y", "pos_z", "rot_x", "rot_y", "rot_z"]
    additionalProperties: {$ref: "#/definitions/unit"}
