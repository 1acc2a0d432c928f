# Glue shared by all rules: the validated config, the subject sheet, the plan and the one
# way rules pass config to their stages. The logic lives in the package (hapsal.plan:
# pure functions of the config and the sheet, tested in tests/plan/); this file only calls
# it with `config` and names what the rules use.

import json
import os
import sys
from pathlib import Path

import yaml
from snakemake.logging import logger

from hapsal.config import validate_config
from hapsal.plan import sheet as _sheet
from hapsal.plan import targets as _targets
from hapsal.plan import params as _params
from hapsal.plan.params import TWIN_HRI_NOT_SIMULATED, StageParams, canonical
from hapsal.plan.study import (
    ALT_MODELS,
    HRI_VALIDATION_DIR,
    STUDIES,
    SUMMARY_HHI_TABLES,
    build_plan,
    run_files,
)

# The rules call the package's `hapsal` command from the environment running Snakemake.
os.environ["PATH"] = (
    f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"
)

# Core keys and every section, against workflow/schemas/ (hapsal.config: the one validator).
validate_config(config)


def cancel_scheduler_timers():
    """Cancel the scheduler's pending re-check timers (run by onsuccess/onerror)."""
    import threading

    for thread in threading.enumerate():
        if isinstance(thread, threading.Timer):
            thread.cancel()


# The pHRI forest (the longest single job) gates the Chapter 3 closed-loop chain: when jobs
# wait, the pHRI chain's go first, so the forest runs beside the pHHI twin instead of at the
# end. Rule priorities change only the order (a profile's `prioritize` would also add
# train_rf_hri to the targets of every run, e.g. of one pHHI file).
HRI_CHAIN_PRIORITY = 1


def chain_priority(study):
    return HRI_CHAIN_PRIORITY if study == "hri" else 0


def _fail(message):
    raise ValueError(message)


SHEET_PATH = str(config["subjects"])
SUBJECTS = _sheet.load_subject_sheet(SHEET_PATH)
_sheet.check_orphan_raw_folders(SUBJECTS, SHEET_PATH)
IMPORT_SPECS = _sheet.import_specs(SUBJECTS)
PLAN = build_plan(config, SUBJECTS)
# a trial file outside the trial plan (e.g. T13.csv for 12 trials) is read by no rule
for _path in PLAN.unplanned_trial_files():
    logger.warning(
        f"hapsal: warning: {_path}: trial not in the trial plan (hhi.trial_order / "
        "twin_hri training or validation plan); the workflow ignores it. Fix: rename it "
        "after a planned trial, or move it out of the subject's folder."
    )

# The one way rules pass config to their stages (hapsal.plan.params), each key passed
# recorded; the Snakefile's last line makes a key passed nowhere a load-time error.
stage_params = StageParams(
    config,
    per_subject={"io": _sheet.subject_io(config["io"], SUBJECTS, IMPORT_SPECS)},
)

# Each stage's keys (hapsal.plan.params), built here once: recorded before the check.
SEGMENTATION = {}
for _study in STUDIES:
    _keys, _drop, _idle = _params.segmentation_keys(config, _study)
    SEGMENTATION[_study] = stage_params("segmentation", *_keys, drop=_drop)
    stage_params.set_idle("segmentation", *_idle)
# each subject's io: the global section merged with its import.yaml
SUBJECT_IO = stage_params.subjects("io")
Q_START_ARG = {
    s: _params.q_start_flag(
        config,
        stage_params.value("twin_hri.controller.q_start") if s == "hri" else None,
        s,
    )
    for s in STUDIES
}
CLASSES = {
    s: " ".join(stage_params.value(f"classification.{s}.classes")) for s in STUDIES
}
RATE_ARG = {
    s: _params.rate_flag(stage_params.value(f"classification.{s}.rate_hz"))
    for s in STUDIES
}
# recording rate of each study's trials (fallback of the dataset stage)
SOURCE_RATE = {
    "hhi": stage_params.value("hhi.sample_rate_hz"),
    "hri": stage_params.value("twin_hri.sample_rate_hz"),
}
TRAIN = {
    (s, m): stage_params("classification", *_params.train_keys(s, m))
    for s, m in [("hhi", "rf"), ("hri", "rf"), *(("hhi", m) for m in ALT_MODELS)]
}
TRAIN_HELD_OUT = stage_params(
    "classification", *_params.train_keys("hhi", "rf", default_split=False)
)
BOOTSTRAP = stage_params("classification", "bootstrap")
# the features stage (the default labels and the ground-truth ablation)
FEATURES = stage_params("features", "eps")
HANDOVER_DROPS = _params.handover_drops(config)

# ---------------------------------------------------------------- names the rules use
subjects = PLAN.subjects
seed_of = PLAN.seed_of
raw_trial = PLAN.raw_trial
validation_trial = PLAN.validation_trial
study_files = PLAN.study_files
# inputs of per-trial files: a folder a job writes as a whole stands for its files
stage_inputs = PLAN.stage_inputs
hri_online_trials = PLAN.hri_online_trials
handover_sensitivity_subjects = PLAN.handover_sensitivity_subjects
deviations_subjects = PLAN.deviations_subjects
hri_fig39_trials = PLAN.hri_fig39_trials
hri_fig39_truth = PLAN.hri_fig39_truth
role_args = _targets.role_args
_fig = _targets.fig
HHI_TRIALS = PLAN.hhi_trials
HHI_SUBJECTS = PLAN.hhi_subjects
HHI_SIMULATED = PLAN.hhi_simulated
HHI_FEATURE_LEVEL = PLAN.hhi_feature_level
HHI_RAW_SUBJECTS = PLAN.hhi_raw_subjects
HRI_TRAIN_TRIALS = PLAN.hri_train_trials
HRI_VALID_TRIALS = PLAN.hri_valid_trials
HRI_TRAIN_SUBJECTS = PLAN.hri_train_subjects
HRI_VALID_SUBJECTS = PLAN.hri_valid_subjects
HRI_EXTRA_CONDITIONS = PLAN.hri_extra_conditions
STUDY_TRIALS = PLAN.study_trials
STUDY_SUBJECTS = PLAN.study_subjects
DATASET_SUBJECTS = PLAN.dataset_subjects
TRUTH_SUBJECTS = PLAN.truth_subjects
FEATURE_SETS = PLAN.feature_sets
FORWARD_CHUNKS = PLAN.forward_chunks
HHI_RUNS = PLAN.hhi_runs
COMPARE_RUNS = PLAN.compare_runs
COMPARE_PAIRS = PLAN.compare_pairs
HHI_SPLITS = PLAN.hhi_splits
SPLIT_RUNS = PLAN.split_runs
SPLIT_DIRS = PLAN.split_dirs
RATE_RUNS = PLAN.rate_runs
HRI_RATE_RUNS = PLAN.hri_rate_runs
HHI_RATE_KEY = PLAN.hhi_rate_key
ABLATION_SETS = PLAN.ablation_sets
ABLATION_DIRS = PLAN.ablation_dirs
STATISTICS_HRI_TABLES = PLAN.statistics_hri_tables
FIG25_SUBJECT = PLAN.fig25_subject
FIG25_TRIALS = PLAN.fig25_trials
rate_table_args = PLAN.rate_table_args


def all_targets(report=True):
    """Every default target; ``report=False``: without the report (the manifest's inputs)."""
    return _targets.all_targets(PLAN, report)


def hhi_trial_args(wildcards=None):
    return PLAN.hhi_trial_args()


def validation_sidecars(subject):
    """The sidecar of each validation trial (the twin's, or beside a recorded file)."""
    return [
        str(Path(validation_trial(subject, t)).with_suffix(".json"))
        for t in HRI_VALID_TRIALS
    ]


# The per-trial files the agreement stages compare (segments against the twin's truth).
AGREEMENT_TABLE = "results/{study}/torque/{subject}/{trial}.parquet"
AGREEMENT_SEGMENTS = "results/{study}/segments/{subject}/{trial}.csv"
AGREEMENT_TRUTH = "raw/{study}/{subject}/{trial}.truth.csv"


def truth_files(pattern, study):
    """``pattern`` over the study's simulated subjects (those with a ground truth)."""
    return study_files(pattern, study, TRUTH_SUBJECTS[study])


def segment_raw_files(study, subject):
    """The raw trials pHRI's event-based segmentation reads (pHHI's reads none)."""
    if study != "hri":
        return []
    return [raw_trial(study, subject, t) for t in STUDY_TRIALS[study]]


def import_files(subject, study, trials):
    """A recorded subject's import.yaml and sidecars (inputs of its torque job)."""
    return _sheet.import_files(SUBJECTS, IMPORT_SPECS, subject, trials)


def raw_meta_files(subject, study, trials):
    """The twin's sidecars, or a recorded subject's import.yaml and existing sidecars."""
    return _sheet.raw_meta_files(SUBJECTS, IMPORT_SPECS, study, subject, trials)


def _fig39_recorded():
    """Fig. 3.9's subject (the first validation subject) if it is recorded, else None."""
    s = HRI_VALID_SUBJECTS[0] if HRI_VALID_SUBJECTS else None
    return s if s is not None and SUBJECTS.loc[s]["source"] != "simulated" else None


def fig39_io_flag():
    """A recorded Fig. 3.9 subject's io: its trials are read as its torque job reads them."""
    s = _fig39_recorded()
    return "" if s is None else _params.io_args(SUBJECT_IO[s], s)


def fig39_meta_files():
    """A recorded Fig. 3.9 subject's import.yaml and sidecars (none for the twin's)."""
    s = _fig39_recorded()
    trials = [Path(t).stem for t in hri_fig39_trials()]
    return [] if s is None else import_files(s, "hri", trials)


def feature_trial(subject, trial):
    return _sheet.feature_trial(SUBJECTS, SHEET_PATH, subject, trial)


def annotation_files(subject, study):
    return _sheet.annotation_files(SUBJECTS, subject, STUDY_TRIALS[study])


def feature_annotation_files(subject):
    """The ``<trial>.annotation.csv`` beside a `source: features` subject's tables."""
    from hapsal.io.feature_tables import annotation_beside

    files = (annotation_beside(feature_trial(subject, t)) for t in HHI_TRIALS)
    return [str(p) for p in files if p.is_file()]


def out_dir(output, index=0):
    """Folder of a rule's declared output (shell lines never hard-code results/...)."""
    return str(Path(output[index]).parent)


# Where each input of the paper comparison and of the README block lives (role -> path):
# the workflow's layout, one file each (the package knows only the roles).
with open(workflow.source_path("../paper_comparison_inputs.yaml")) as _fh:
    COMPARISON_FILES = yaml.safe_load(_fh)
with open(workflow.source_path("../glance_inputs.yaml")) as _fh:
    GLANCE_FILES = yaml.safe_load(_fh)


def paper_comparison_inputs(wildcards):
    # The outputs of the targets outside `all` (the last `snakemake twin_sensitivity` run's
    # claims, the `cohort_redraws_hri` summary, the `deviations_hri` and `hri_rate_125`
    # tables) are an input only when the file exists at DAG-build time (a fresh default
    # run never schedules those targets), taken as on disk (before_update: no producer is
    # looked up, so a config change that would re-run them does not make `snakemake`
    # re-run them; docs/twin_sensitivity.md).
    # role -> the keyword of hapsal.plan.targets.paper_comparison_inputs that adds it
    optional = {
        "twin_sensitivity_claims_hhi": "twin_sensitivity_run",
        "cohort_redraws_summary_hri": "cohort_redraws_run",
        "deviations_hri": "deviations_run",
        "rate_sensitivity_hri": "hri_rate_run",
    }
    ran = {kw: os.path.exists(COMPARISON_FILES[role]) for role, kw in optional.items()}
    paths = _targets.paper_comparison_inputs(PLAN, COMPARISON_FILES, **ran)
    for role in optional:
        if role in paths:
            paths[role] = before_update(COMPARISON_FILES[role])
    return paths


def glance_inputs(wildcards):
    return _targets.glance_inputs(PLAN, GLANCE_FILES, config["paper_reference"])


def declared_outputs_json():
    """``[[regex, rule], ...]``: every rule's declared outputs, so that the manifest names
    each file's rule from the workflow itself."""
    from snakemake.io import is_flagged

    def outputs(rule, directory):
        return [
            f.regex().pattern
            for f in rule.output
            if is_flagged(f, "directory") == directory
        ]

    rules_out = [(r.name, outputs(r, False)) for r in workflow.rules]
    dirs_out = [(r.name, outputs(r, True)) for r in workflow.rules]
    return canonical(
        _targets.declared_outputs(rules_out, [(n, d) for n, d in dirs_out if d])
    )
