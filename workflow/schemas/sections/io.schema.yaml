# JSON Schema (YAML) for config/sections/io.yaml -- raw-data import (hapsal.io).
$schema: "https://json-schema.org/draft/2020-12/schema"
description: "Raw-data import: column map, declared units, validation policy (hapsal.io)."
type: object
required: [io]
properties:
  io:
    type: object
    additionalProperties: false
    required: [column_map, units, gap_policy, max_gap_samples, rate_tolerance]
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
