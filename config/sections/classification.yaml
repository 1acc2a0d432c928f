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
    # 8 trials train, 4 test, for all subjects (2.4.2; the paper does not say which). Default:
    # the second repetition of Sc3 (T04), Sc4 (T08), Sc5 (T10) and Sc1 (T11) with the
    # trial order of `hhi.trial_order`, so every test scenario was also seen in training and
    # the test set holds all four behaviours. A list of trial ids, or an integer k = every
    # k-th trial of the sorted ids (3 -> T03, T06, T09, T12).
    test_trials: [T04, T08, T10, T11]
    # Decimate the 1 kHz features to this rate before training and testing; null = full rate.
    # Rows are training samples, not a signal to reconstruct (hapsal.classification.models.
    # decimate), so the rate sets how many of the highly correlated consecutive samples a
    # forest sees. 10 Hz keeps the default run inside its budget of 55 calibration forests
    # (K = 10 splits; docs/speed.md section 7): each forest costs about 2.7 times less than
    # at 25 Hz. What the rate does to the result is measured in every run (the rate curve,
    # rate_sensitivity_hz below: results/tables/rate_sensitivity_hhi.csv) and the full
    # 1 kHz point by `snakemake wpb_rate_1000` (docs/chapter2_reading.md "Training rate").
    rate_hz: 10
    forward_max: 30             # forward selection over the first 1..forward_max MDI-ranked features
    forward_chunk: 6            # subset sizes per job (one start-up each); 1 = one job per size (cluster)
    # Beyond the paper: how much the trial split moves the numbers. K splits drawn from a
    # scheme (hapsal.classification.repeated); one job per split (its six feature sets, one
    # start-up and one read of the dataset), so a cluster can run k: 100 (224 admissible splits with the default trial order). Cost per split:
    # results/benchmarks/train_split_hhi/ (docs/chapter2_reading.md). k: 10 so that "holds
    # in x of K" can tell a claim that holds in 3/4 of the splits from chance.
    repeated_splits:
      k: 10
      seed: 20240611
      scheme: one_repetition    # n_test_trials scenarios, one repetition each (the other trains); or 'trials'
      n_test_trials: 4          # the paper's 4 of 12 trials
    # WPB on the default split at these rates (Hz; integer divisors of hhi.sample_rate_hz),
    # the default rate_hz among them (its forest is the classification table's own); 1000 Hz
    # is the extra target `snakemake wpb_rate_1000` (not in `all`). Higher rates are left out
    # of the default run for its budget (a forest's cost grows a little faster than its rows:
    # results/benchmarks/train_rate_hhi/); add 100 or 250 here on a larger machine.
    rate_sensitivity_hz: [10, 25, 50]
    # Twin only: these sets also trained/tested on the twins' ground-truth labels (a separate
    # analysis; the default labels never come from the ground truth). [] disables it.
    label_ablation_feature_sets: [FPB, WPB]
  hri:
    classes: [WH, CD, CP]       # Table 3.1 behaviours
    test_trials: 4              # every 4th of the 32 training trials -> 24 train / 8 test (3.2.1.3)
    # The forest is trained and tested on the 125 Hz features decimated to this rate (every
    # 5th sample) and then runs online at the full 125 Hz control rate ("All data is
    # acquired at 125 Hz", 3.1.1; 3.2.1.3 does not say which samples train it). For the
    # budget of docs/speed.md section 7: the 125 Hz forest costs about 5 times more. The
    # 125 Hz reading is measured by `snakemake hri_rate_125` (not in `all`:
    # results/tables/rate_sensitivity_hri.csv; docs/chapter3_reading.md).
    rate_hz: 25
