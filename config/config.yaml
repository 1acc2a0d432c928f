# hapsal workflow configuration (validated by workflow/schemas/config.schema.yaml).
# Every stage reads only its own section, so changing e.g. `classification` re-runs no
# simulation, torque or feature job.

# Subject sheet: one row per subject (see workflow/schemas/subjects.schema.yaml).
subjects: config/subjects.tsv

# Paper's headline figures (compared against ours in results/paper_comparison.md).
paper_reference: config/paper_reference.yaml

hhi:
  # Section 2.1.4: Sc1-Sc6 twice each, in one randomised order shared by all dyads.
  # Drawn once with random.Random(20210601).shuffle and frozen here so it is auditable.
  trial_order: [Sc5, Sc6, Sc3, Sc3, Sc1, Sc4, Sc6, Sc4, Sc2, Sc5, Sc1, Sc2]
  sample_rate_hz: 1000

features:
  # Denominator tolerance of the wrench metrics (N, N*m): a denominator below eps makes
  # the metric 0 (see hapsal.features.metrics for the physical reading of each case).
  eps: 1.0e-9

figures:
  # Subset sizes whose confusion matrices the paper shows (Figure 2.13); our optimum is added.
  forward_marks: [25, 13, 5, 4]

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

# pHHI digital twin (Chapter 2, Sections 2.1.1-2.1.5, Table 2.1).
# Physical model: 6-DoF box + two impedance-controlled partners with their own intentions.
# Frames: docs/data_formats.md (world X up, object x vertical, E handle at +z, S at -z).
twin_hhi:
  sample_rate_hz: 1000          # F/T output rate (Section 2.1.1)
  physics_substeps: 1           # integration steps per output sample (>= 1 -> >= 1 kHz)
  beeps_s: [0.0, 5.0]           # grasp beep, start beep (Section 2.1.4)
  settle_after_end_s: 2.0       # recorded after E's script finished (object put down)
  max_duration_s: 60.0          # hard cap of a trial
  gravity_m_s2: 9.81

  object:                       # Section 2.1.1
    body_mass_kg: 2.538
    handle_mass_kg: 0.231
    sensor_mass_kg: 0.05
    sensor_outboard_fraction: 0.5   # share of sensor mass on the handle side of the gauge
    size_m: [0.10, 0.25, 0.30]      # x (height), y, z (handle axis)
    handle_com_m:                   # handle (+ outboard sensor) centre of mass, object frame
      E: [0.0, 0.0, 0.20]
      S: [0.0, 0.0, -0.20]
    grip_m:                         # where the hand grasps: 3 cm up, 4 cm outward of sensor
      E: [0.03, 0.0, 0.21]
      S: [0.03, 0.0, -0.21]

  sensors:                      # ATI Mini40 class
    E:
      position_m: [0.0, 0.0, 0.17]
      rotation_sensor_to_object: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    S:
      position_m: [0.0, 0.0, -0.17]
      rotation_sensor_to_object: [[1, 0, 0], [0, -1, 0], [0, 0, -1]]   # 180 deg about x
    noise_force_n: 0.02
    noise_torque_nm: 0.0004
    bias_force_n: 0.15            # sd of the per-trial bias
    bias_torque_nm: 0.004
    resolution_force_n: 0.01
    resolution_torque_nm: 0.000125
    range_force_n: [40.0, 40.0, 120.0]
    range_torque_nm: [2.0, 2.0, 2.0]

  camera:                       # ArUco marker tracker
    rate_hz: 25
    noise_position_m: 0.001
    noise_angle_rad: 0.005

  table:                        # unilateral contact at the 4 bottom corners (not measured)
    stiffness_n_per_m: 30000.0    # per corner
    damping_ns_per_m: 150.0
    tangential_damping_ns_per_m: 300.0
    friction_coefficient: 0.5

  task:
    lift_height_m: 0.15
    d_red_m: 0.40                 # red target = start + d_red along world +Y
    d_black_m: 0.35               # black target = red + d_black along world +Z
    red_direction_world: [0.0, 1.0, 0.0]
    black_direction_world: [0.0, 0.0, 1.0]
    rotation_deg: 90.0
    put_down_depth_m: 0.005       # D aims this far below the resting height
    release_s: 0.5                # weight feed-forward ramp-down after D
    # Subject's constant sequence {U, R_x+, T_z-, T_y+, R_x-, D}; '@target' = world target.
    subject_script: [U, R_x+, "T_z-@red", "T_y+@black", R_x-, D]

  # Table 2.1. Experimenter tokens: '-' hold, 'T_<axis><sign>:<task key>' object-frame relative
  # translation by that distance, R_x+/- relative yaw, U lift, D put down.
  # expected: anticipated behaviour for columns 2..6 (R_x+, T_z-, T_y+, R_x-, D of S).
  scenarios:
    Sc1: {experimenter: [U, R_x+, "-", D, "-", "-"], expected: [HR, CT, "-", "-", "-"]}
    Sc2: {experimenter: [U, "-", "T_y+:d_red_m", "T_z+:d_black_m", R_x+, D],
          expected: [CR, HT, HT, HR, "-"]}
    Sc3: {experimenter: [U, R_x+, "T_z-:d_red_m", "T_y+:d_black_m", "-", D],
          expected: [HR, HT, HT, CR, "-"]}
    Sc4: {experimenter: [U, "-", "T_y+:d_red_m", "-", D, "-"], expected: [CR, HT, CT, "-", "-"]}
    Sc5: {experimenter: [U, R_x+, "T_z-:d_red_m", "T_y+:d_black_m", R_x-, D],
          expected: [HR, HT, HT, HR, "-"]}
    Sc6: {experimenter: [U, "-", "T_y+:d_red_m", "T_z+:d_black_m", "-", D],
          expected: [CR, HT, HT, CR, "-"]}

  primitives:                   # nominal duration = (base + amplitude / speed) / speed_factor
    translation_base_s: 0.6
    translation_speed_m_s: 0.25
    rotation_base_s: 0.6
    rotation_speed_rad_s: 1.2
    vertical_base_s: 0.5
    vertical_speed_m_s: 0.2
    weight_ramp_s: 0.35           # feed-forward weight share ramps in at the start of U
    grip_ramp_s: 0.5              # gentle hold after the grasp beep
    # progress gating (agents slow down / stall when the object lags their reference)
    gate_free_m: 0.012
    gate_stall_m: 0.04
    gate_free_rad: 0.04
    gate_stall_rad: 0.15
    gate_max: 2.0
    skip_distance_m: 0.06         # world-target translations shorter than this are skipped

  agents:
    max_force_n: 40.0             # impedance force saturation per hand
    max_wrist_torque_nm: 2.5
    tremor_cutoff_hz: 4.0         # low-pass of the physiological force noise
    quiet_speed_m_s: 0.025        # object counts as quiet below these (low-passed) speeds
    quiet_rate_rad_s: 0.12
    quiet_filter_s: 0.25          # time constant of the perceived (mean-square) speed
    settle_dwell_s: 0.25          # quiet time before the next primitive is started
    reaction_jitter_s: 0.05       # per-start sd around the dyad's reaction time
    speed_jitter: 0.05            # per-primitive sd of the speed factor
    hold:                         # '-' hold rule (the experimenter's holds in Table 2.1)
      min_hold_s: 4.5      # when the partner never pushed during the hold
      partner_quiet_force_n: 3.0
      partner_quiet_torque_nm: 0.3
      partner_quiet_dwell_s: 0.6
      partner_active_force_n: 6.0     # the partner counts as having pushed against the hold
      partner_active_torque_nm: 0.8   # after this much effort for partner_active_time_s
      partner_active_time_s: 0.3
    subject:                      # yielding (Section 2.1.4)
      yield_error_m: 0.025
      yield_error_rad: 0.08
      follow_stiffness_factor: 0.3
      follow_time_constant_s: 0.15
      follow_rot_time_constant_s: 0.3
      follow_velocity_time_constant_s: 0.25   # follower's perception of the lead velocity

  # Per-dyad parameters: truncated normal {mean, sd, min, max}, drawn from the subject seed.
  dyad:
    experimenter:
      stiffness_n_per_m: {mean: 700.0, sd: 50.0, min: 500.0, max: 900.0}
      damping_ns_per_m: {mean: 45.0, sd: 4.0, min: 30.0, max: 60.0}
      rot_stiffness_nm_per_rad: {mean: 12.0, sd: 1.0, min: 8.0, max: 16.0}
      rot_damping_nms_per_rad: {mean: 0.9, sd: 0.08, min: 0.6, max: 1.3}
      reaction_time_s: {mean: 0.25, sd: 0.03, min: 0.15, max: 0.4}
      speed_factor: {mean: 1.0, sd: 0.05, min: 0.85, max: 1.15}
      force_noise_n: {mean: 0.25, sd: 0.05, min: 0.05, max: 0.5}
      grip_torque_nm: {mean: 0.0, sd: 0.04, min: -0.15, max: 0.15}
      weight_share: {mean: 0.5, sd: 0.03, min: 0.4, max: 0.6}
      ff_acc_gain: {mean: 0.5, sd: 0.1, min: 0.0, max: 1.0}
    subject:
      stiffness_n_per_m: {mean: 400.0, sd: 70.0, min: 250.0, max: 600.0}
      damping_ns_per_m: {mean: 35.0, sd: 6.0, min: 20.0, max: 55.0}
      rot_stiffness_nm_per_rad: {mean: 8.0, sd: 1.5, min: 4.0, max: 12.0}
      rot_damping_nms_per_rad: {mean: 0.6, sd: 0.1, min: 0.3, max: 1.0}
      reaction_time_s: {mean: 0.35, sd: 0.08, min: 0.15, max: 0.7}
      speed_factor: {mean: 1.0, sd: 0.12, min: 0.7, max: 1.4}
      force_noise_n: {mean: 0.3, sd: 0.1, min: 0.05, max: 0.8}
      grip_torque_nm: {mean: 0.0, sd: 0.05, min: -0.2, max: 0.2}
      weight_share: {mean: 0.5, sd: 0.04, min: 0.35, max: 0.65}
      ff_acc_gain: {mean: 0.5, sd: 0.15, min: 0.0, max: 1.0}
      yield_time_s: {mean: 1.2, sd: 0.3, min: 0.6, max: 2.5}
      post_yield_dwell_s: {mean: 1.8, sd: 0.3, min: 1.3, max: 3.0}

  truth:
    decimation_s: 0.01            # internal-state sampling for the ground truth
    min_segment_s: 0.3
    same_target_tolerance_m: 0.15

# Automatic segmentation (Section 2.1.5 pHHI; Section 3.2.1.3 pHRI). See
# src/hapsal/segmentation/auto.py for the procedure and the matching rule.
# A trial with raw/<study>/<subject>/<trial>.annotation.csv uses the annotation instead.
segmentation:
  hhi:
    smoothing_s: 0.2              # centred moving-average window for pose, rates and wrenches
    rest_window_s: 4.0            # resting height = median pos_x over the first seconds (grasp beep -> start beep)
    lift_height_m: 0.03           # airborne when pos_x exceeds the resting height by this much
    restrict_to_airborne: true    # candidates only between lift-off and put-down
    ht_speed_threshold_m_s: 0.05  # HT: world horizontal (Y, Z) speed above this
    hr_yaw_rate_threshold_rad_s: 0.15   # HR: |d rot_x / dt| above this
    ct_force_threshold_N: 3.0     # CT: opposing horizontal E/S force rise above baseline
    ct_max_speed_m_s: 0.02        # CT: object horizontally (nearly) static
    cr_torque_threshold_Nm: 0.5   # CR: opposing tau_E_x / tau_S_x rise above baseline
    cr_max_yaw_rate_rad_s: 0.05   # CR: yaw (nearly) static
    baseline_window_s: 10.0       # trailing window of the conflict baseline
    baseline_quantile: 0.1        # baseline = this rolling quantile of the opposition signal
    split_dip_ratio: 0.5          # split HT/HR runs at speed dips below ratio x surrounding peaks (only for repeated kinds, e.g. HT, HT); 0 disables
    min_duration_s: 0.3           # shorter episodes are dropped
    gap_close_s: 0.2              # gaps shorter than this inside an episode are closed
    overlap_tolerance_s: 0.2      # matched episodes may overlap the previous one by this much (clipped)
  hri:
    smoothing_s: 0.2
    wh_speed_threshold_m_s: 0.02  # WH: planar (x, y) speed above this, neither CD nor CP
    direction_min_speed_m_s: 0.05 # motion direction defined above this speed, carried through stops
    cd_force_threshold_N: 3.0     # CD: opposing lateral (perpendicular to motion) H/R forces
    cp_force_threshold_N: 5.0     # CP: opposing H/R forces along the motion (one partner brakes)
    cp_after_peak_fraction: 0.9   # CP only after the speed first reached this share of its peak; null = anywhere
    cp_window_before_stop_s: null # if set, CP only within this time before the final stop
    stop_speed_m_s: 0.01          # final stop = last time the speed exceeds this
    min_duration_s: 0.3
    gap_close_s: 0.2
    overlap_tolerance_s: 0.2

# Classification (Sections 2.4.2, 2.5 pHHI; 3.2.1.3 pHRI). See src/hapsal/classification/:
# models.py (classifiers, trial / L1O splits, decimation), evaluation.py (accuracy, BER,
# confusion, bootstrap CIs, McNemar), selection.py (MDI ranking, forward selection).
classification:
  seed: 20210601                # random_state of every classifier (deterministic forests)
  models:                       # keyword arguments of the estimators (checked by make_classifier)
    rf:                         # Section 2.4.2: 100 trees, information gain, unconstrained depth
      n_estimators: 100
      criterion: entropy
      max_depth: null
      n_jobs: 1                 # trees in parallel; 1 keeps the job to one core
    svm:                        # Section 2.5.2 comparison: StandardScaler + RBF SVC
      C: 10.0
      gamma: scale
    mlp:                        # Section 2.5.2 "ANN": StandardScaler + MLPClassifier
      hidden_layer_sizes: [64, 32]
      max_iter: 300
  bootstrap:                    # subject-clustered percentile bootstrap (beyond the paper)
    n_boot: 1000
    seed: 7
    level: 0.95
  hhi:
    classes: [HT, CT, HR, CR]   # Section 2.1.5 behaviours, confusion-matrix order
    # 8 trials train, 4 test, for all subjects (2.4.2). A list of trial ids, or an integer
    # k = every k-th trial of the sorted ids (3 -> T03, T06, T09, T12).
    test_trials: [T03, T06, T09, T12]
    rate_hz: 50                 # decimate 1 kHz features to this rate before training; null = full rate
    forward_max: 30             # forward selection over the first 1..forward_max MDI-ranked features
  hri:
    classes: [WH, CD, CP]       # Table 3.1 behaviours
    test_trials: 4              # every 4th of the 32 training trials -> 24 train / 8 test (3.2.1.3)
    rate_hz: null               # 125 Hz: train at the control rate the online classifier runs at

# pHRI digital twin and robot controller (Chapter 3; hapsal.twin.hri, hapsal.hri.*).
# Robot base frame: x, y horizontal, z up; origin at the robot base. Object frame: origin at
# the object's nominal centre of mass, axes parallel to the base frame (the robot keeps the
# orientation fixed, translation only, 3.2.2.1.1). Units SI (m, s, N, N*m, kg, rad).
twin_hri:
  sample_rate_hz: 125            # DAQ and control rate (3.1.1)
  max_duration_s: 40.0           # safety stop if the human never parks
  object:
    mass_kg: 2.5                 # 3.1.1
    damping_Ns_m: 0.0            # optional viscous drag on the object (none: it is in the air)
    dims_m: [0.30, 0.25, 0.10]   # plexiglass box (3.1.1), informative only
    # true COM minus the declared object-frame origin: a real box with a handle and sensor
    # flanges is never balanced exactly; it makes tau_SUM = com_offset x m (a - g) != 0.
    com_offset_m: [0.008, 0.0, -0.006]
  sensors:                       # F/T sensor origins (object frame) and sensor->object rotation
    H:                           # human handle (+x end, the human faces the robot)
      position_m: [0.18, 0.0, 0.03]
      rotation_sensor_to_object: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    R:                           # robot flange side (-x end, towards the robot base)
      position_m: [-0.17, 0.0, 0.0]
      rotation_sensor_to_object: [[-1, 0, 0], [0, -1, 0], [0, 0, 1]]
    noise_force_N: 0.1           # white sensor noise (sd), every force channel
    noise_torque_Nm: 0.004       # white sensor noise (sd), every torque channel
  geometry:                      # Figure 3.5 layout (values chosen; the paper gives none)
    base_xy: [0.0, 0.0]
    height_m: 0.25               # object height, held constant by the robot
    start: [0.35, 0.0]           # Q_START
    # B and E: different directions from the start, differing only along y (E lower).
    # C before B and A beyond B on the start->B line (0.6 and 1.3 of it); F, D likewise on E.
    targets:
      A: [0.74, 0.13]
      B: [0.65, 0.10]
      C: [0.53, 0.06]
      D: [0.74, -0.13]
      E: [0.65, -0.10]
      F: [0.53, -0.06]
    boundary_radius_m: 0.658     # virtual circular task boundary (B and E lie on it)
    target_tolerance_m: 0.02     # object "at the target" (screen rectangle turns green)
  switch_timeout_s: 10.0         # show the final target anyway if the progress is never reached
  task_threshold_frac: 0.02      # t_i/t_f: |V| above 2% of the trial's max (3.2.2.1.1)
  park_wait_s: 2.0               # stay at the target 2 s, then the trial ends (3.2.1.2)
  controller:
    K_A: 0.0167                  # admittance gain, m/(N s)   (3.2)
    tau_A: 0.054                 # admittance time constant, s
    motion_tau_s: 0.03           # UR5 motion-controller lag V_REF -> V (first order)
    n: 30                        # target-estimation buffer
    theta_thr: 0.08              # rad
    estimator_min_force_N: 5.0   # human forces below this are not used for the direction (assumption)
    d_t: 0.08                    # m
    d_s: 0.04                    # m
    xi: 125.0                    # N/m
    fatt_ramp_s: 0.5             # F_ATT scaled linearly to zero after a CD/CP decision
    vote_window: 20
    vote_hop: 10
  human:                         # per-subject parameters: normal(mean, sd) clipped to [min, max]
    stiffness_N_m:        {mean: 200.0, sd: 30.0, min: 120.0, max: 300.0}
    damping_Ns_m:         {mean: 25.0, sd: 5.0, min: 10.0, max: 40.0}
    feedforward_gain:     {mean: 0.6, sd: 0.15, min: 0.2, max: 1.0}   # share of v_ref/K_A
    integral_gain_N_m_s:  {mean: 150.0, sd: 30.0, min: 60.0, max: 250.0}
    force_max_N:          {mean: 35.0, sd: 5.0, min: 25.0, max: 45.0}
    feedback_delay_s:     {mean: 0.12, sd: 0.02, min: 0.08, max: 0.18}
    visual_reaction_s:    {mean: 0.35, sd: 0.05, min: 0.25, max: 0.50}
    mean_speed_m_s:       {mean: 0.12, sd: 0.02, min: 0.08, max: 0.16}
    force_noise_N:        {mean: 0.8, sd: 0.2, min: 0.3, max: 1.5}
    vertical_force_N:     {mean: 3.0, sd: 1.5, min: 0.0, max: 6.0}    # weight the human carries
    wrist_torque_noise_Nm: {mean: 0.05, sd: 0.015, min: 0.02, max: 0.1}
    noise_tau_s: 0.15            # low-pass time constant of the human force/torque noise
    integral_zone_m: 0.05        # fine positioning: integrate the error only this close
    min_move_time_s: 0.8         # shortest minimum-jerk movement
  truth:
    same_target_tol_m: 0.05      # robot and human targets closer than this: the same target
    same_line_tol_rad: 0.15      # targets within this angle from the APF start: same direction
  training:
    repetitions: 2
    order_seed: 3101             # one fixed randomised order, the same for every subject
    order: null                  # or an explicit list of 32 scenario names
    scenarios:                   # Table 3.1; switch_progress: fraction of the way to the
      TS1:  {robot: B, human: [B, B]}          # initial human target at which the screen
      TS2:  {robot: E, human: [E, E]}          # shows the final target
      TS3:  {robot: B, human: [E, E]}
      TS4:  {robot: E, human: [B, B]}
      TS5:  {robot: B, human: [A, A]}
      TS6:  {robot: B, human: [C, C]}
      TS7:  {robot: E, human: [D, D]}
      TS8:  {robot: E, human: [F, F]}
      TS9:  {robot: B, human: [B, F], switch_progress: 0.4}
      TS10: {robot: E, human: [E, B], switch_progress: 0.4}
      TS11: {robot: E, human: [B, D], switch_progress: 0.4}
      TS12: {robot: E, human: [B, F], switch_progress: 0.4}
      TS13: {robot: B, human: [E, A], switch_progress: 0.4}
      TS14: {robot: B, human: [E, C], switch_progress: 0.4}
      TS15: {robot: E, human: [B, E], switch_progress: 0.4}
      TS16: {robot: B, human: [E, B], switch_progress: 0.4}
  validation:
    repetitions: 2
    order_seed: 3202
    order: null                  # or an explicit list of 18 [scenario, condition] pairs
    conditions: [C1, C2, C3]
    c2_robot_target: B           # C2: fixed APF target whatever the human does
    scenarios:
      ES1: {human: [B, B]}
      ES2: {human: [B, E], switch_progress: 0.35}
      ES3: {human: [B, C], switch_progress: 0.25}

# Statistics (Section 3.2.2.1.1 task performance): one-way ANOVA with Tukey post-hoc tests,
# optional repeated-measures ANOVA. See src/hapsal/statistics/anova.py.
statistics:
  alpha: 0.05            # family-wise level of the Tukey confidence intervals (95 % CI)
  effect_size: hedges    # pingouin pairwise_tukey effect size column
  rm_correction: true    # report Greenhouse-Geisser corrected p (p_GG_corr) in rm_anova
