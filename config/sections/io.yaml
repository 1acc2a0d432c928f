# Raw-data import (hapsal.io): column map, units, orientation, sensors, validation policy.
# Used by hapsal.io.readers.load_trial(path, study, config['io']). These are the defaults
# of every subject; a recorded subject's folder may hold an import.yaml that overrides
# them for that subject only (workflow/schemas/import.schema.yaml, docs/data_formats.md).
io:
  # canonical column -> recorded column name, per study. Canonical columns not listed are
  # read under their own name (identity), so the empty maps below are the identity map.
  # Example for a recorded pHHI export: {E_Fx: Fx_exp, E_Fy: Fy_exp, ...}
  column_map:
    hhi: {}
    hri: {}
  # Default declared unit per canonical column, used only where the trial sidecar's
  # 'units' does not declare one (sidecar wins). Values are converted to SI on read.
  # Accepted: s ms us | N mN kN | N*m N·m N.m Nm mN*m mNm N*mm Nmm | m cm mm | rad mrad deg
  units:
    hhi:
      time: s
      E_Fx: N
      E_Fy: N
      E_Fz: N
      E_Tx: "N*m"
      E_Ty: "N*m"
      E_Tz: "N*m"
      S_Fx: N
      S_Fy: N
      S_Fz: N
      S_Tx: "N*m"
      S_Ty: "N*m"
      S_Tz: "N*m"
      pos_x: m
      pos_y: m
      pos_z: m
      rot_x: rad
      rot_y: rad
      rot_z: rad
    hri:
      time: s
      H_Fx: N
      H_Fy: N
      H_Fz: N
      H_Tx: "N*m"
      H_Ty: "N*m"
      H_Tz: "N*m"
      R_Fx: N
      R_Fy: N
      R_Fz: N
      R_Tx: "N*m"
      R_Ty: "N*m"
      R_Tz: "N*m"
      pos_x: m
      pos_y: m
      pos_z: m
      rot_x: rad
      rot_y: rad
      rot_z: rad
  # Orientation format of the pose: euler_xyz (rot_x rot_y rot_z, intrinsic x-y-z),
  # quaternion_wxyz, quaternion_xyzw or matrix (9 columns, row-major); optional
  # 'columns' lists the recorded names in the format's order (hapsal.io.orientation).
  orientation:
    hhi: {format: euler_xyz}
    hri: {format: euler_xyz}
  # Sensor calibration per partner (range check and saturation check), overridden by the
  # trial sidecar's sensors.<K>.calibration / range_force_n + range_torque_nm. Ranges of
  # the ATI metric calibrations are in hapsal.io.schema.SENSOR_CALIBRATIONS (vendor
  # datasheets). Position/rotation may also be given here or in import.yaml, used where
  # a sidecar has none.
  sensors:
    hhi:
      # Sec. 2.1.1 names the ATI Mini40, not its calibration; SI-40-2 (+-40 N in x/y,
      # +-120 N in z, +-2 N*m) is the one the pHHI twin models (twin_hhi.sensors.range_*).
      E: {calibration: Mini40/SI-40-2}
      S: {calibration: Mini40/SI-40-2}
    hri:
      # Sec. 3.1.1 names the ATI Mini45, not its calibration. Human handle: SI-145-5
      # (+-145 N in x/y, +-290 N in z, +-5 N*m). Robot side: SI-290-10 (+-10 N*m), because
      # this sensor carries the object's weight and the human's push over the 0.35 m
      # between the two sensors; the pHRI twin (which models no sensor saturation)
      # reaches |R_Tz| = 9.98 N*m, so SI-145-5 would reject 86 of its 364 default trials.
      H: {calibration: Mini45/SI-145-5}
      R: {calibration: Mini45/SI-290-10}
  # Non-finite samples (NaN/inf) in required channels: 'error' reports the first run;
  # 'interpolate' bridges interior runs of <= max_gap_samples samples linearly in time.
  gap_policy: error
  max_gap_samples: 5
  # Allowed relative deviation of the measured rate (1/median dt) from sample_rate_hz.
  rate_tolerance: 0.01
  # Plausibility checks (hapsal.io.plausibility); policy error (stop with one line),
  # warn (write the line into the torque sidecar's 'warnings' and the log) or off.
  checks:
    sample_rate:         # declared rate must lie in the supported range
      policy: error
      min_hz: 100
      max_hz: 2000
    min_duration:        # seconds from first to last sample
      policy: error
      hhi: 5.0           # the start beep comes 5 s after the grasp beep (Sec. 2.1.4)
      hri: 2.0           # parking needs 2 s at the target (Sec. 3.2.1.2)
    time_gap:            # a timestamp step may skip at most this many samples
      policy: error
      max_samples: 5     # as io.max_gap_samples: the longest gap bridged anywhere
    range:               # |F|, |tau| within the sensor's calibrated range (io.sensors)
      policy: error
    saturation:          # runs of identical values at the range limit (clipped channel)
      # warn: a clipped stretch is local and the rest of the trial is valid; the pHHI
      # twin models SI-40-2 clipping (S12 T01/T10 hold 342/228 samples at 2 N*m).
      policy: warn
      min_samples: 5     # this many identical consecutive samples ...
      fraction: 0.9      # ... at >= 90% of the limit (a tare offset shifts the plateau)
    rest_tilt:           # pHHI: the object lies level on the table before the start beep
      # Sec. 2.1.4: grasp beep, 5 s on the table, start beep, lift. Tilt = angle of the
      # object x-axis from the vertical world X (rot_y, rot_z; the yaw rot_x does not tilt).
      # A quaternion read in the wrong component order or Euler angles of another
      # convention put a level object at ~90-180 deg; the twins rest within 1.3 deg.
      policy: error
      window_s: 4.0      # median tilt over the first 4 s (1 s before the start beep)
      max_deg: 10.0      # a table and a marker/IMU calibration are level to a few degrees
    carry_tilt:          # pHHI: the object is carried level, turned about the vertical only
      # Table 2.1's rotations are R_x, the yaw about the vertical object x-axis, so yaw never
      # tilts. A quaternion read in the wrong component order can pass rest_tilt (the
      # identity read scalar-last is a 180-deg turn about the vertical) and then reads every
      # yaw as a tilt (measured: a 105-deg yaw trial became a 97-deg tilt).
      policy: error
      max_deg: 60.0      # the twins tilt at most 23 deg (lifts, conflicts); a misread yaw ~90
      percentile: 99.0   # of the trial's samples: a few marker glitches do not count
