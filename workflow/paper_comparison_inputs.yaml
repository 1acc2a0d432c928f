# Where the workflow puts each input of the paper comparison (role -> path; the rule
# paper_comparison passes them as --input ROLE=PATH; `hapsal paper-comparison --results
# DIR --layout FILE` reads a results folder of this layout by hand). The package knows
# the roles only (hapsal.report.comparison.INPUTS); this file is the workflow's layout.
classification_hhi: results/tables/classification_hhi.csv
loso_hhi: results/tables/loso_hhi.csv
mdi_ranking_hhi: results/tables/mdi_ranking_hhi.csv
mcnemar_hhi: results/tables/mcnemar_hhi.csv
confusion_FSB_hhi: results/hhi/classification/FSB_rf/confusion.csv
confusion_FPB_hhi: results/hhi/classification/FPB_rf/confusion.csv
confusion_WPB_hhi: results/hhi/classification/WPB_rf/confusion.csv
ci_hhi: results/hhi/compare/ci.csv
dataset_prov_hhi: results/hhi/dataset.parquet.prov.json
dataset_prov_hri: results/hri/dataset.parquet.prov.json
repeated_splits_claims_hhi: results/tables/repeated_splits_claims_hhi.csv
repeated_splits_summary_hhi: results/tables/repeated_splits_summary_hhi.csv
repeated_splits_hhi: results/tables/repeated_splits_hhi.csv
rate_sensitivity_hhi: results/tables/rate_sensitivity_hhi.csv
label_ablation_hhi: results/tables/label_ablation_hhi.csv
segmentation_agreement_hhi: results/tables/segmentation_agreement_hhi.csv
segmentation_readings_hhi: results/tables/segmentation_readings_hhi.csv
segmentation_by_resolution_hhi: results/tables/segmentation_by_resolution_hhi.csv
twin_trials_hhi: results/tables/twin_trials_hhi.csv
matched_sequences_hhi: results/hhi/segments/matched_sequences.csv
twin_sensitivity_claims_hhi: results/sensitivity/claims.csv
ci_hri: results/hri/compare/ci.csv
metrics_hri: results/hri/classification/WPB_rf/metrics.json
task_metrics_hri: results/tables/task_metrics_hri.csv
tukey_hri: results/tables/tukey_hri.csv
anova_hri: results/tables/anova_hri.csv
rm_anova_hri: results/tables/rm_anova_hri.csv
tukey_oracle_hri: results/tables/tukey_oracle_hri.csv
online_quality_hri: results/tables/online_quality_hri.csv
handover_sensitivity_hri: results/tables/handover_sensitivity_hri.csv
deviations_hri: results/tables/deviations_hri.csv
rate_sensitivity_hri: results/tables/rate_sensitivity_hri.csv
cohort_redraws_summary_hri: results/tables/cohort_redraws_hri_summary.csv
