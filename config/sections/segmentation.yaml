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
    # Conflicts (CT, CR): a core where the partners push against each other while the object
    # is (nearly) static, grown to where the opposition rises out of / falls back into the
    # quiet-hold level (hapsal.segmentation.auto._grow_to_onset).
    ct_force_threshold_N: 3.0     # CT core: opposing horizontal E/S force rise above baseline
    ct_max_speed_m_s: 0.02        # CT core: object horizontally (nearly) static; faster motion after the core ends the conflict
    cr_torque_threshold_Nm: 0.5   # CR core: opposing tau_E_x / tau_S_x rise above baseline
    cr_max_yaw_rate_rad_s: 0.05   # CR core: yaw (nearly) static; faster rotation after the core ends the conflict
    ct_onset_force_N: 1.0         # CT extent: opposition above this; ~2x the 99th percentile (0.3-0.45 N) of the smoothed opposition while the dyad holds still (tremor + sensor noise)
    cr_onset_torque_Nm: 0.15      # CR extent: opposition above this; ~2x the 99th percentile (0.05-0.07 N m) of the smoothed opposition while the dyad holds still
    ct_max_excursion_m: 0.1       # a conflict moves the object only by the holder's compliance; a range above 1/4 of the 0.35-0.40 m translations is a considerable movement
    cr_max_excursion_rad: 0.3     # likewise for yaw: 1/5 of the 90 deg rotations (a 2.5 N m wrist torque against an 8 N m/rad arm deflects ~0.3 rad)
    # Reference of the conflict forces (docs/segmentation_pHHI.md). held_state (default): the
    # departure of the partners' differential (internal) wrench from the dyad's held state,
    # read in the quiet hold after each considerable movement (lift, HT, HR), so a constant or
    # drifting squeeze/stretch is no conflict. trailing_quantile: the earlier reading, opposing
    # forces above a trailing low quantile (baseline_* below), kept to measure both readings.
    conflict_reference: held_state
    # Direction of a translation conflict (held_state only; docs/segmentation_pHHI.md).
    # grasp: along the grasp axis z, as the paper describes its conflicts ("in opposite
    # directions to each other along z-axis", 2.1.5); a lateral opposition shows in the
    # torques. horizontal: "the direction of conflict" in the horizontal plane (y, z), and
    # the rotation departure less half the couple of the handle forces (the share one wrist
    # takes when it alone keeps the object from turning), so a lateral push-against-hold is
    # a CT, not a CR. Both readings are measured in docs/segmentation_pHHI.md.
    conflict_axes: grasp
    # held state = median over this long after a movement ends: the partners' settle dwell
    # plus the reaction before the next primitive (0.25 s + >= 0.15 s in the twin's agents,
    # Luce 1986 for simple reaction times), so no primitive can have begun yet
    reference_s: 0.4
    # a conflict ends when its departure falls below this share of its running peak: the
    # yielding partner stops pushing (the opposition collapses) while a slowly drifting
    # squeeze would keep the departure above the onset level; one half = the midpoint of the
    # collapse, robust to force tremor on the plateau (a few % of the held force)
    release_fraction: 0.5
    # ... of its peak over this trailing window: longer than the collapse of a yield (the
    # follower's force decays within ~0.15-0.3 s), shorter than the shortest hold between two
    # conflicts (settle dwell + reaction + a primitive's force build-up, > 1 s)
    release_window_s: 1.0
    baseline_window_s: 10.0       # trailing_quantile: trailing window of the conflict baseline
    baseline_quantile: 0.1        # trailing_quantile: baseline = this rolling quantile
    split_dip_ratio: 0.5          # split HT/HR runs at speed dips below ratio x surrounding peaks (only for repeated kinds, e.g. HT, HT); 0 disables
    min_duration_s: 0.3           # shorter episodes are dropped
    gap_close_s: 0.2              # gaps shorter than this inside an episode are closed
    overlap_tolerance_s: 0.2      # matched episodes may overlap the previous one by this much (clipped)
    # Documented departures from Table 2.1 the matcher accepts (hapsal.segmentation.auto.
    # SEQUENCE_ALTERNATIVES, docs/segmentation_pHHI.md): gave_way (a conflict ended by a
    # compromise or a weakening hold is followed by the harmonious motion of its kind and
    # possibly a renewed conflict), displaced (a later translation begins as a CT). [] =
    # Table 2.1's order only (the earlier reading).
    sequence_alternatives: [gave_way, displaced]
  hri:
    # events (default): split Table 3.1's expected sequence at the trial's logged events
    # (hapsal.segmentation.hri, Sections 3.2.1.2-3.2.1.3); forces: the older force-threshold
    # candidates + matching of hapsal.segmentation.auto (the keys below `events`), kept to
    # report the before/after agreement.
    method: events
    events:
      # Human reaction to the screen's new target (3.2.1.2): a visual choice reaction time.
      # Hick-Hyman law RT = a + b log2(n + 1) with a = 0.20 s (simple visual RT, Kosinski
      # 2008, "A literature review on reaction time") and b = 0.15 s/bit (Hick 1952), one
      # choice (the target changed) -> 0.35 s. Not fitted to any ground truth.
      reaction_s: 0.35
      # Centred moving average of forces and motion before the parking-conflict change
      # point; also the shortest WH or CP part it may cut. Same window as the force method
      # (removes human force tremor and sensor noise, well below the ~1 s movement time).
      smoothing_s: 0.2
    # --- method: forces ---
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
