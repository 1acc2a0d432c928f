"""Input roles of ``results/paper_comparison.md`` (:mod:`hapsal.report.comparison`).

A module of its own with no imports, so the Snakefile (``workflow/rules/common.smk``) and
the CLI's ``paper-comparison --help`` text read the roles without importing pandas: every
``snakemake -n`` and every job's argument parser paid about 1 s of CPU for it.
"""

#: Roles of the comparison's input files: role -> what the file is ("optional" roles add a
#: section when given). The paths are the caller's: the rule ``paper_comparison`` passes
#: its declared inputs as ``--input ROLE=PATH`` (the workflow's layout is
#: ``workflow/paper_comparison_inputs.yaml``); the package never assumes a results layout.
INPUTS: dict[str, str] = {
    # Chapter 2 (gate: classification_hhi)
    "classification_hhi": "trial-split runs (summarize-hhi)",
    "loso_hhi": "leave-one-subject-out folds and their mean",
    "mdi_ranking_hhi": "MDI feature ranking (WPB)",
    "mcnemar_hhi": "McNemar tests between runs",
    "confusion_FSB_hhi": "FSB RF confusion",
    "confusion_FPB_hhi": "FPB RF confusion",
    "confusion_WPB_hhi": "WPB RF confusion",
    "ci_hhi": "optional: bootstrap CIs incl. pooled L1O",
    "dataset_prov_hhi": "optional: dataset provenance (training rate)",
    "dataset_prov_hri": "optional: pHRI dataset provenance (training rate)",
    "repeated_splits_claims_hhi": "optional: claims over K trial splits (needs the next two)",
    "repeated_splits_summary_hhi": "accuracy/BER over the K splits",
    "repeated_splits_hhi": "runs of the K splits",
    "rate_sensitivity_hhi": "optional: training-rate sensitivity",
    "label_ablation_hhi": "optional: label-source ablation",
    "segmentation_agreement_hhi": "optional: segmentation vs ground truth",
    "segmentation_readings_hhi": "optional: segmentation vs ground truth under each reading "
                                 "of the conflict direction (ours)",
    "segmentation_by_resolution_hhi": "optional: segmentation vs ground truth per way the "
                                      "twin's conflicts ended (ours)",
    "twin_trials_hhi": "optional: how each simulated trial ended (ours)",
    "matched_sequences_hhi": "optional: per trial, Table 2.1's sequence or the alternative",
    "twin_sensitivity_claims_hhi": "optional: claims over the twin variants of the last "
                                   "twin_sensitivity run (its claims summary)",
    # Chapter 3 (gate: ci_hri)
    "ci_hri": "bootstrap CIs of the pHRI forest",
    "metrics_hri": "pHRI WPB RF metrics",
    "task_metrics_hri": "optional: validation task metrics (needs tukey/anova)",
    "tukey_hri": "Tukey HSD over C1-C3",
    "anova_hri": "one-way ANOVA",
    "rm_anova_hri": "optional: repeated-measures ANOVA",
    "tukey_oracle_hri": "optional: Tukey incl. C3_oracle",
    "online_quality_hri": "optional: online classification in the loop",
    "handover_sensitivity_hri": "optional: C3/C3_oracle vs C1 at forced hand-over times (ours)",
    "deviations_hri": "optional: each reading of the text changed alone, C3_oracle vs C1 "
                      "(ours)",
    "rate_sensitivity_hri": "optional: the pHRI forest at its training rate and at the "
                            "control rate (target hri_rate_125, ours)",
    "cohort_redraws_summary_hri": "optional: statements and reductions over the re-drawn "
                                  "validation cohorts of the last cohort_redraws_hri run",
}

#: Input roles of ``results/at_a_glance.md`` (:mod:`hapsal.report.glance`), here for the
#: same reason: ``hapsal report glance --help`` lists them without importing pandas.
GLANCE_INPUTS: dict[str, str] = {
    "reference": "the paper's figures (config/paper_reference.yaml)",
    "config_used": "the run's whole config (provenance/config_used.yaml)",
    "provenance": "a .prov.json sidecar of the run: names its commit",
    **{role: INPUTS[role] for role in (
        "classification_hhi", "loso_hhi", "segmentation_agreement_hhi",
        "ci_hri", "metrics_hri", "task_metrics_hri", "tukey_hri")},
    "segmentation_agreement_hri": "pHRI segmentation vs ground truth",
}
