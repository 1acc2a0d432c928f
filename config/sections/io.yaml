# Raw-data import (hapsal.io): column map, units, validation policy.
# Used by hapsal.io.readers.load_trial(path, study, config['io']).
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
  # Non-finite samples (NaN/inf) in required channels: 'error' reports the first run;
  # 'interpolate' bridges interior runs of <= max_gap_samples samples linearly in time.
  gap_policy: error
  max_gap_samples: 5
  # Allowed relative deviation of the measured rate (1/median dt) from sample_rate_hz.
  rate_tolerance: 0.01
