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
