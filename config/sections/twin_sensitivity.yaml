# Twin sensitivity analysis (issue 13, beyond the paper): `snakemake twin_sensitivity`,
# not part of `all`. M variants of the pHHI twin are drawn from the ranges below; each
# variant re-simulates the pHHI dyads of the subject sheet (same dyad seeds) and reruns the
# Chapter 2 analysis (six feature sets on the trial split, L1O on WPB); the summary reports
# per claim "holds in x of M variants", per accuracy its spread and the parameters it is
# most sensitive to (docs/twin_phhi.md, "Twin sensitivity analysis"; hapsal.twin.sensitivity).
twin_sensitivity:
  m: 4                # variants (one Snakemake job each; a cluster can run m: 100)
  seed: 20261215      # seed of the design (scipy.stats.qmc); same seed -> same variants
  method: lhs         # lhs: Latin hypercube; sobol: Saltelli design (n(d+2) <= m variants,
                      # n a power of 2) with first-order Sobol indices when n >= 4
  # Dotted twin_hhi keys (config/sections/twin_hhi.yaml) with the [lo, hi] range a variant
  # value is drawn from; one line per parameter. How a value sets its key: a number is
  # replaced; a per-dyad {mean, sd, min, max} distribution gets mean = value and its
  # min/max shifted by the same amount (sd and width kept); a per-dyad [lo, hi] range is
  # re-centred on the value (width kept). Each comment gives the range's source or reason.
  parameters:
    # Hold stiffness of the experimenter (mean over dyads): relaxed-to-braced hand stiffness
    # of the holding arm is a few hundred to about 1000 N/m (Mussa-Ivaldi, Hogan & Bizzi
    # 1985, J Neurosci 5:2732; rises with co-contraction, Burdet et al. 2001, Nature 414:446).
    dyad.experimenter.stiffness_n_per_m: [400.0, 1000.0]
    # Subject's arm stiffness (mean): same sources; the subject is the compliant partner of
    # the protocol (Section 2.1.4), so the range starts lower.
    dyad.subject.stiffness_n_per_m: [250.0, 700.0]
    # Time the subject resists before yielding (mean; each dyad's value moves with it): not
    # measured in the dissertation; assumed 0.8-2.0 s around the twin's 0.6-2.5 s window
    # (issue 13), i.e. from about one voluntary correction (~0.5 s) to several.
    dyad.subject.yield_time_s: [0.8, 2.0]
    # Between-dyad spread of the subject's movement speed (sd of the speed factor): assumed
    # 5-25%, from near-uniform to the large between-person differences of self-paced
    # point-to-point movement times; the twin's default is 12%.
    dyad.subject.speed_factor.sd: [0.05, 0.25]
    # Subject's reaction time to the partner's motion (mean): assumed 0.2-0.5 s, from a
    # simple reaction (~0.2 s) to a choice reaction of a partner who must first notice the
    # partner's intention; default 0.35 s.
    dyad.subject.reaction_time_s: [0.2, 0.5]
    # Physiological force noise of the subject's hand (mean, N): assumed 0.1-0.6 N, a few
    # percent of the 5-20 N hand forces of the task (signal-dependent noise of a few percent
    # of the force, Jones, Hamilton & Wolpert 2002, J Neurophysiol 88:1533).
    dyad.subject.force_noise_n: [0.1, 0.6]
    # Stiffness of the yielded subject as a fraction of its own (follower compliance):
    # assumed 0.15-0.6, from a nearly passive follower to one that keeps half its stiffness.
    agents.subject.follow_stiffness_factor: [0.15, 0.6]
    # Dyad-level internal squeeze (+) / stretch (-) force (mean over dyads, N): the sign is
    # assumed symmetric and |f| a few N, below the 10-30 N total partner interaction forces
    # (Sawers et al. 2017; see twin_hhi.yaml internal_force); the dyads' spread (sd 4 N) is kept.
    internal_force.dyad_mean_N: [-4.0, 4.0]
    # Within-trial drift of the internal force (OU sd, N): assumed 0-3 N (twin_hhi.yaml).
    internal_force.within_trial_sd_N: [0.0, 3.0]
    # Compromise: fraction of the way each partner moves toward the other's target: assumed
    # 0.25-0.75 around the symmetric half-way (twin_hhi.yaml conflict).
    conflict.compromise_fraction: [0.25, 0.75]
    # Weakening hold: decay time of the holder's impedance (s): assumed 0.2-1.5 s, from faster
    # than any yield to about the subjects' yield time (twin_hhi.yaml conflict). It overlaps
    # the yield-time range above, so in some variants the subject yields before the hold
    # has decayed; the hold then holds firm again (docs/twin_phhi.md, hold weakens).
    conflict.hold_decay_time_s: [0.2, 1.5]
    # Between-dyad coefficients of variation of self-chosen amplitude and of speed:
    # amplitude assumed 0-20% (Gordon, Ghilardi & Ghez 1994: extent errors grow with
    # distance); speed 5-25% around the 15% of self-paced reaching vigour (Reppert et al.
    # 2018; Labaune et al. 2020). Not varied: conflict.resolution_probabilities (three shares
    # summing to one; a one-number range cannot set them).
    dyad.amplitude_cv: [0.0, 0.2]
    dyad.speed_cv: [0.05, 0.25]
