# pHRI digital twin and robot controller (Chapter 3; hapsal.twin.hri, hapsal.hri.*).
# Robot base frame: x, y horizontal, z up; origin at the robot base. Object frame: origin at
# the object's nominal centre of mass, axes parallel to the base frame (the robot keeps the
# orientation fixed, translation only, 3.2.2.1.1). Units SI (m, s, N, N*m, kg, rad).
# Every value says where it comes from: a section of the dissertation, a citation with the
# measured quantity, or "assumed because ...". No value was chosen to match the paper's results.
# The citations were written from the literature as known to the authors of this file and
# could not be re-checked against the papers here (no internet): verify before relying on one.
twin_hri:
  sample_rate_hz: 125            # DAQ and control rate; assumed: the UR5 (CB3) real-time
                                 # interface runs at 125 Hz, the text (3.1.1) gives no rate
  max_duration_s: 40.0           # safety stop if the human never parks; assumed: several
                                 # times the ~5-10 s of a trial
  object:
    mass_kg: 2.5                 # 3.1.1: 2.5 kg
    damping_Ns_m: 0.0            # optional viscous drag on the object (none: it is in the air)
    # The plexiglass box is 30 x 25 x 10 cm (3.1.1); its extent enters no model (the plant
    # translates the mass in the plane, the wrench is taken about the object-frame origin).
    # true COM minus the declared object-frame origin: a real box with a handle and sensor
    # flanges is never balanced exactly; it makes tau_SUM = com_offset x m (a - g) != 0.
    # Assumed: an imbalance of under a centimetre (not measured).
    com_offset_m: [0.008, 0.0, -0.006]
  sensors:                       # F/T sensor origins (object frame) and sensor->object rotation:
                                 # two ATI Mini45 (3.1.1); positions and mountings assumed from
                                 # Figure 3.1 (one sensor at each 30-cm end, facing each other)
    H:                           # human handle (+x end, the human faces the robot)
      position_m: [0.18, 0.0, 0.03]
      rotation_sensor_to_object: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    R:                           # robot flange side (-x end, towards the robot base)
      position_m: [-0.17, 0.0, 0.0]
      rotation_sensor_to_object: [[-1, 0, 0], [0, -1, 0], [0, 0, 1]]
    # assumed: a few counts of a Mini45's resolution plus DAQ noise, and the robot's own
    # vibration at the flange (hence larger than the pHHI twin's)
    noise_force_N: 0.1           # white sensor noise (sd), every force channel
    noise_torque_Nm: 0.004       # white sensor noise (sd), every torque channel
  geometry:                      # Figure 3.5 layout (values assumed: the paper gives no
                                 # coordinates; chosen inside a UR5's 0.85-m reach)
    base_xy: [0.0, 0.0]          # robot base = origin of the base frame (definition)
    height_m: 0.25               # object height, held constant by the robot; assumed
    start: [0.35, 0.0]           # Q_START; assumed
    # B and E: different directions from the start, differing only along y (E lower).
    # C before B and A beyond B on the start->B line (0.6 and 1.3 of it); F, D likewise on E.
    targets:
      A: [0.74, 0.13]
      B: [0.65, 0.10]
      C: [0.53, 0.06]
      D: [0.74, -0.13]
      E: [0.65, -0.10]
      F: [0.53, -0.06]
    boundary_radius_m: 0.658     # virtual circular task boundary (3.1.3); B and E lie on it
    target_tolerance_m: 0.02     # object "at the target" (screen rectangle turns green, 3.2.1.2);
                                 # assumed: the rectangle's half-size is not given
  switch_timeout_s: 10.0         # show the final target anyway if the progress is never reached;
                                 # assumed: a safety net, longer than any trial's approach
  task_threshold_frac: 0.02      # t_i: |V| above 2% of the trial's max (3.2.2.1.1)
  # t_f: "the ending time of the trial" (3.2.2.1.1); the trial ends with the message after
  # "staying at the target for 2 seconds" (3.2.1.2). trial_end = that message (the hold is
  # inside the window, the sentence read literally); target_reached = the logged
  # target-reached event (hold excluded); speed = last sample above the threshold (earlier
  # reading, decided by the force noise). Both first readings are in paper_comparison.md.
  task_window: trial_end
  task_speed_filter_s: 0.1       # centred moving average of |V| before the 2% test; assumed:
                                 # 0.1 s (13 samples) removes the sample-to-sample sensor noise
                                 # and is short against the ~0.5-s rise of a movement
  park_wait_s: 2.0               # stay at the target 2 s, then the trial ends (3.2.1.2)
  # Ours (not in the paper, twin-only): C3 and C3_oracle effect vs C1 with the first hand-over
  # forced at fixed times toward the human's initial target (results/tables/
  # handover_sensitivity_hri.csv). Cost: subjects x 3 scenarios x repetitions x (1 + 5 x 2)
  # trials = 66 short trials by default (about 10 s of CPU).
  handover_sensitivity:
    times_s: [0.3, 0.5, 0.8, 1.2]
    subjects: 2                  # the first 2 simulated validation subjects
    repetitions: 1
  # Ours, not in `all` (`snakemake cohort_redraws_hri`): the validation cohort re-drawn R times
  # with new seeds; each statement of Section 3.2.2.1.1 as "holds in x of R", the reductions
  # as mean/min/max (results/tables/cohort_redraws_hri*.csv).
  cohort_redraws:
    R: 5
  # Ours, not in `all` (`snakemake deviations_hri`; outside the default run for its budget,
  # docs/speed.md section 7): the deviations table of docs/chapter3_reading.md measured on
  # the twin (hapsal.hri.deviations; results/tables/deviations_hri.csv): 12 config variants
  # (the earlier readings, each fix alone, the default, the other additions changed alone) x
  # every simulated validation subject x 3 scenarios x C1, C2, C3_oracle x repetitions. Cost
  # at 2 repetitions: 1,296 short trials (CPU: results/logs/deviations_hri.log).
  deviations:
    repetitions: 2               # the validation plan's 2 (every C1/C2/C3_oracle trial)
  controller:
    K_A: 0.0167                  # admittance gain, m/(N s)   (3.2)
    tau_A: 0.054                 # admittance time constant, s
    motion_tau_s: 0.03           # UR5 motion-controller lag V_REF -> V (first order); assumed:
                                 # a few control periods of the 125-Hz velocity interface
    n: 30                        # target-estimation buffer (3.2)
    theta_thr: 0.08              # rad (3.2)
    estimator_min_force_N: 0.0   # 3.1.3 gives no force floor: every sample enters the buffer
                                 # (an exactly-zero force, which has no direction, is skipped).
                                 # The former 5-N floor (ours) is measured in
                                 # docs/chapter3_reading.md
    estimator_ray: settled_mean  # ray along the buffer's circular-mean direction theta_AVE, the
                                 # direction that "settled" (3.1.3); last_sample = the earlier
                                 # reading (last sample's force), kept for the measurement
    q_start: trial_start         # Q_START of eq. 3.2 = "the object's starting position" (3.1.3);
                                 # estimate = position when the estimate is accepted (earlier)
    after_cp: follower           # "In CP, robot relinquishes its trajectory and acts as a
                                 # follower to assist the human in parking the object" (3.1):
                                 # no new estimate after a CP (reestimate: as after a CD)
    d_t: 0.08                    # m (3.2)
    d_s: 0.04                    # m (3.2)
    xi: 125.0                    # N/m (3.2)
    fatt_ramp_s: 0.5             # F_ATT scaled gradually to zero after a CD/CP decision (3.1);
                                 # linear over 0.5 s assumed, the paper gives no time
    vote_window: 20              # voting buffer of 20 raw predictions ... (3.2.2.1.1)
    vote_hop: 10                 # ... processed every 10 samples (overlap 10)
  # Simulated human (hapsal.twin.hri.human): F_H = sat(K (x_d - x) + B (v_d - v) + c_hat |v_nom| u
  # + K_I I) - m_arm a. Intrinsic impedance undelayed; plan timing, feed-forward and integral
  # use the delayed, forward-model-extrapolated state. Per-subject draws: normal(mean, sd)
  # clipped to [min, max]. None of these values was chosen to match the paper's results.
  human:
    # Intrinsic endpoint stiffness (muscle + short-latency reflex): a few hundred N/m in the
    # horizontal plane (Mussa-Ivaldi, Hogan & Bizzi 1985, static; Burdet et al. 2001, during
    # movement; Perreault et al. 2004, rising with voluntary force).
    stiffness_N_m:        {mean: 300.0, sd: 60.0, min: 150.0, max: 500.0}
    # Intrinsic endpoint damping: about 5-20 N s/m in a relaxed posture (Perreault et al.
    # 2004); Tsuji et al. 1995 report hand damping rising up to about 30 N s/m while the
    # subject grips and co-contracts (the range's upper clip of 25 stays inside it; value kept).
    damping_Ns_m:         {mean: 12.0, sd: 3.0, min: 5.0, max: 25.0}
    # Effective hand/forearm mass at the endpoint: the one measurement found (Fortineau et
    # al. 2023, PLoS One) gives 0.23-0.89 kg; the earlier "1-2 kg" (attributed to Tsuji et al.
    # 1995; Dolan, Friedman & Nagurka 1993) is not supported. The object must accelerate it
    # with the box. Moved: mean 1.5 -> 0.55 kg (mid-range; sd a third of the half-range,
    # assumed), range [0.8, 2.5] -> [0.23, 0.89].
    arm_mass_kg:          {mean: 0.55, sd: 0.17, min: 0.23, max: 0.89}
    # Slow voluntary integral for the final positioning inside the 2-cm target (the screen
    # turns green only there). Reason: integral time K / K_I of about 2 s, slower than the
    # movement itself, so it only removes the residual error.
    integral_gain_N_m_s:  {mean: 150.0, sd: 30.0, min: 60.0, max: 250.0}
    # Force the arm is willing to exert on the handle. Reason: a comfortable one-arm push,
    # well below standing one-arm push strength (means of 48-106 N across postures; Das &
    # Wang 2004, Int. J. Occup. Saf. Ergon. (JOSE) 10:43; replaces an undated, page-less
    # "50-100 N" attributed to Chaffin's Occupational Biomechanics). Value kept.
    force_max_N:          {mean: 35.0, sd: 5.0, min: 25.0, max: 45.0}
    # Delay of the voluntary (haptic/visual) feedback loop: long-latency transcortical
    # responses at 50-100 ms (Pruszynski & Scott 2012), visually guided online corrections at
    # 100-200 ms (Saunders & Knill 2003; was misquoted as 100-150 ms). Value kept.
    feedback_delay_s:     {mean: 0.12, sd: 0.02, min: 0.08, max: 0.18}
    # Reaction to a new target on the screen (the target switch of TS9-16, ES2, ES3; the
    # start has its own start_reaction_s now): the subject must notice the moved rectangle,
    # pick the new goal and re-plan. Assumed because no measurement for this display was found: a
    # simple reaction (start_reaction_s) plus ~0.1 s for the choice (choice reactions grow
    # with the number of alternatives, Hick 1952). Value kept. (The "0.2-0.25 s" of Luce 1986
    # quoted here before was not checked and is replaced by Woods et al. 2015 below.)
    visual_reaction_s:    {mean: 0.35, sd: 0.05, min: 0.25, max: 0.50}
    # Mean speed of the planned movement (duration = distance / mean speed; minimum-jerk
    # peak = 1.875 x mean). Assumed because no measured self-paced speed of a jointly held
    # 2.5-kg object moved into a 2-cm target was found (searched: Fitts-law aiming, self-paced
    # reaching, loaded reaching, dyadic object transfer, admittance-guided pHRI). What the
    # sources say is the direction: self-selected reach speed falls with added mass and with
    # tighter accuracy (Bruening, Courter, Sukumar, O'Brien & Ahmed 2024, PLoS Comput Biol
    # 20:e1012169; Bock 1993, Behav Brain Res 55:61: velocity fell and duration grew with the
    # hand-held load); preferred durations are longer than the minimum-variance ones (Wang,
    # Xiao, Burdet, Gordon & Schweighofer 2016, J Neurophysiol 116:2342); a dyad's pace is set
    # mostly by its slower partner (doi 10.7554/eLife.109781). Through the follower's 1/K_A =
    # 60 N s/m the planned peak 0.225 m/s costs 13.5 N, 13-28% of one-arm push strength
    # (48-106 N, Das & Wang 2004): an effort-limited pace. The sd (cv 0.17) is of the order of
    # the trait-like between-person vigour differences (Reppert et al. 2018, J Neurophysiol
    # 120:741), not re-measured. Value kept; docs/twin_phri.md lists what was searched.
    mean_speed_m_s:       {mean: 0.12, sd: 0.02, min: 0.08, max: 0.16}
    # Physiological force fluctuations, low-pass (Slifkin & Newell 1999; Jones, Hamilton &
    # Wolpert 2002): about 1 N at 10-20 N, i.e. 5-10% of the force (not "a few %", as this
    # comment said before). Value kept (0.8 N sd).
    force_noise_N:        {mean: 0.8, sd: 0.2, min: 0.3, max: 1.5}
    # Share of the 24.5-N weight the human carries (the robot holds the height). Assumed: a
    # small, person-dependent vertical effort; the paper gives none.
    vertical_force_N:     {mean: 3.0, sd: 1.5, min: 0.0, max: 6.0}
    wrist_torque_noise_Nm: {mean: 0.05, sd: 0.015, min: 0.02, max: 0.1}  # same sources, wrist torques
    noise_tau_s: 0.15            # low-pass time constant of the force/torque fluctuations (same
                                 # sources: most of their power lies below a few Hz)
    integral_zone_m: 0.05        # fine positioning: integrate the error only this close (reason: last 5 cm)
    # Shortest planned movement. Assumed because no source was found for self-paced minimum
    # durations of this task: it binds only when the remaining path is shorter than
    # 0.8 s x mean_speed (6-13 cm), i.e. for some re-plans after a late target switch, and
    # keeps a few-cm correction from being planned in a fraction of a second (the earlier
    # reason "minimum-jerk reaches last >= 0.5-1 s" had no reference). Value kept.
    min_move_time_s: 0.8
    # Progress gating of the plan (lag of the perceived object behind the plan along the
    # path). Reason: a lag below half the 2-cm target tolerance is not corrected (nominal
    # pace); at twice the tolerance the human waits for the object (plan stalls).
    gate_free_m: 0.01
    gate_stall_m: 0.04
    # Effort adaptation dc_hat/dt = gamma eps |v_nom|/v_peak (error/effort trade-off: Emken et
    # al. 2007; Franklin et al. 2008). Effort sharing with a helping partner is *assumed*: Reed
    # & Peshkin 2008, Ganesh et al. 2014 and Takagi et al. 2017 (cited here before) study
    # dyadic performance, not effort sharing. Reason for the value: the feed-forward
    # can move by the follower's whole 1/K_A (60 N s/m) within about one second of a fully
    # stalled or fully carried movement; no direct measurement of this rate was found.
    adaptation_rate_Ns_m_s: 100.0
    # Lag the adaptation sees: nominal_plan = against an own-pace plan that never accepts the
    # partner's progress, so help lets c_hat decay as fast as resistance grows it (eps down
    # to -1); accepted_plan = earlier model (plan jumps to the object, eps >= -1/3). Assumed
    # because an error/effort trade-off (Emken et al. 2007) is symmetric in the error's sign.
    adaptation_lag: nominal_plan
    # Integral zone measured from the human's target (the final positioning, "last 5 cm");
    # plan = earlier model (zone around the plan: active over the whole movement).
    integral_zone_reference: target
    # c_hat before the familiarisation trial. Assumed because the subject has no internal
    # model of the robot yet and the box alone (robot holding its weight) needs almost no
    # horizontal force; every later trial starts from what familiarisation taught. Value kept.
    feedforward_prior_Ns_m: 0.0
    # Simple reaction to the start message (text plus a sound; the start and target
    # rectangles are already on the screen, 3.2.1.2): the plan - and with it the voluntary
    # force - starts this long after the start signal. Source: mean simple visual reaction
    # time 231 ms (213 ms after removing the apparatus' delays) in 1469 adults aged 18-65
    # (Woods, Wyma, Yund, Herron & Reed 2015, Front Hum Neurosci 9:131); the uncorrected
    # 0.23 s is taken because the experiment's own screen and software delay the message too.
    # The response of that test is a button press, so the time includes the force onset. sd and
    # clip assumed (between-person spread, not taken from the paper). Moved: the start used
    # visual_reaction_s (mean 0.35 s, a choice reaction) before; drawn last, so every other
    # draw of a subject keeps its value.
    start_reaction_s:     {mean: 0.23, sd: 0.03, min: 0.15, max: 0.35}
  truth:                         # assumed: well below the 0.08-0.23 m / 0.3-0.6 rad that separate
                                 # the Figure 3.5 targets (our layout), above estimation noise
    same_target_tol_m: 0.05      # robot and human targets closer than this: the same target
    same_line_tol_rad: 0.15      # targets within this angle from the APF start: same direction
  training:
    repetitions: 2               # 3.2.1.2: each scenario twice, 32 trials per subject
    order_seed: 3101             # one fixed randomised order, the same for every subject (3.2.1.2);
                                 # the seed is arbitrary
    order: null                  # or an explicit list of 32 scenario names
    # One WH trial with the robot before the sessions (3.2.1.2), training flow; the human's
    # feed-forward at its end starts every later trial (training and validation subjects).
    familiarisation: {robot: B, human: [B, B]}
    scenarios:                   # Table 3.1; switch_progress: fraction of the way to the
      TS1:  {robot: B, human: [B, B]}          # initial human target at which the screen
      TS2:  {robot: E, human: [E, E]}          # shows the final target (assumed: the paper
                                               # says only "suddenly", 3.2.1.1)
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
    repetitions: 2               # 3.2.2: each condition twice per scenario, 18 trials per subject
    order_seed: 3202             # one fixed randomised order for all subjects (3.2.2); arbitrary seed
    order: null                  # or an explicit list of 18 [scenario, condition] pairs
    conditions: [C1, C2, C3]     # 3.2.2: follower, fixed APF target, ML role switching
    # Ours, not in the paper: C3 with the role switch taken from the twin's ground truth
    # (through the same 20/10 voting buffer) instead of the forest; trials V19-V24 after the
    # paper's 18, so those keep their order. [] to leave it out.
    extra_conditions: [C3_oracle]
    c2_robot_target: B           # C2: fixed APF target whatever the human does (3.2.2: ES1-3
                                 # all start toward B, Figure 3.8)
    scenarios:                   # Figure 3.8: ES1 B; ES2 B then E; ES3 B then C (switch
      ES1: {human: [B, B]}       # progress assumed, the paper says "suddenly")
      ES2: {human: [B, E], switch_progress: 0.35}
      ES3: {human: [B, C], switch_progress: 0.25}
