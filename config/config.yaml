# hapsal workflow configuration (typed in src/hapsal/config_models.py; validated by the
# schemas generated from it, workflow/schemas/config.schema.yaml and sections/).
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

# Stage parameters live one file per stage in config/sections/ (loaded by the Snakefile
# after this file; a --configfile given on the command line overrides any of them):
# io, twin_hhi, segmentation, classification, twin_hri, statistics.
