"""Tests of the workflow (Snakefile, workflow/rules): rule params."""

from __future__ import annotations

from pathlib import Path

import pytest
from workflow_copy import copy_repo, planned_shells

# ------------------------------------------------------------------------------------------
# A rule's params hold exactly the config keys its stage reads (issue 14, point 2).
#
# Snakemake re-runs a job when its params change (the ``params`` rerun trigger), so a
# param that holds a whole config section re-runs every job of the rule whenever any key
# of the section changes. Here one key at a time is changed on the tiny config and the
# jobs whose params (hence shell command, which carries every param) differ are compared
# against the stages that read that key. ``snakemake -n --forceall -p`` lists every job
# with its shell command, so no run is needed; everything downstream of those jobs then
# re-runs because its inputs change, and nothing else does.


# record_environment writes the whole config (config_used.yaml): every key is its param.
ALWAYS = {"record_environment"}


FOREST_RULES = {
    "train_rf_hhi", "train_rf_hri", "loso_fold_hhi", "train_split_hhi", "train_rate_hhi",
    "train_truth_hhi", "forward_hhi_01_03", "train_rate_hri",
}


@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    return copy_repo(tmp_path_factory.mktemp("params"))


def _jobs(work: Path, override: dict | None = None) -> dict[tuple[str, str], str]:
    """(rule, outputs) -> shell command of every job of the tiny DAG (dry run)."""
    return {(rule, output): shell for rule, output, shell in planned_shells(work, override)}


@pytest.fixture(scope="module")
def baseline(work) -> dict[tuple[str, str], str]:
    return _jobs(work)


def _changed_jobs(work, baseline, override) -> set[tuple[str, str]]:
    """(rule, outputs) of the jobs whose params differ after ``override``."""
    after = _jobs(work, override)
    assert set(after) == set(baseline), "the override must not change the DAG's jobs"
    return {job for job, shell in after.items() if shell != baseline[job]}


def _changed(work, baseline, override) -> set[str]:
    """Rules with at least one job whose params differ after ``override``."""
    return {rule for rule, _ in _changed_jobs(work, baseline, override)}


@pytest.mark.slow
def test_dry_run_lists_every_job_with_its_command(baseline):
    rules = {rule for rule, _ in baseline}
    assert {"simulate_hhi", "torque_hhi", "features", "dataset", "compare",
            "train_rf_hri", "task_metrics_hri", "manifest",
            "deviations_hri", "train_rate_hri", "hri_rate_125"} <= rules  # and outside `all`
    assert all(shell.startswith("hapsal ") for shell in baseline.values())


@pytest.mark.slow
def test_forest_setting_reruns_only_the_forests(work, baseline):
    changed = _changed(work, baseline,
                       {"classification": {"models": {"rf": {"n_estimators": 7}}}})
    assert changed == FOREST_RULES | ALWAYS


@pytest.mark.slow
def test_svm_setting_reruns_only_the_svm(work, baseline):
    jobs = _changed_jobs(work, baseline, {"classification": {"models": {"svm": {"C": 3.0}}}})
    assert {rule for rule, _ in jobs} == {"train_alt_hhi"} | ALWAYS
    # of the two train_alt_hhi jobs (SVM, MLP), only the SVM's
    moved = [out for rule, out in jobs if rule == "train_alt_hhi"]
    assert len(moved) == 1 and "WPB_svm" in moved[0]


@pytest.mark.slow
def test_hhi_segmentation_threshold_reruns_only_hhi_segments(work, baseline):
    changed = _changed(work, baseline,
                       {"segmentation": {"hhi": {"ct_force_threshold_N": 2.5}}})
    # the readings table segments the same trials under both readings of 2.1.5
    assert changed == {"segment_hhi", "segmentation_readings_hhi"} | ALWAYS


@pytest.mark.slow
def test_hri_force_method_keys_do_not_touch_the_event_segmentation(work, baseline):
    # the default pHRI method is `events`: the force-threshold keys are read by nothing
    changed = _changed(work, baseline,
                       {"segmentation": {"hri": {"cd_force_threshold_N": 4.0}}})
    assert changed == ALWAYS
    changed = _changed(work, baseline, {"segmentation": {"hri": {"events": {"reaction_s": 0.4}}}})
    assert changed == {"segment_hri"} | ALWAYS


@pytest.mark.slow
def test_twin_parameters_rerun_only_their_twin(work, baseline):
    changed = _changed(work, baseline, {"twin_hhi": {"agents": {"max_force_n": 41.0}}})
    assert changed == {"simulate_hhi"} | ALWAYS
    # a validation-only setting leaves the training trials alone
    # (the deviations table re-simulates every variant from the whole section)
    changed = _changed(work, baseline, {"twin_hri": {"validation": {"c2_robot_target": "E"}}})
    assert changed == {"simulate_hri_validation", "deviations_hri"} | ALWAYS
    changed = _changed(work, baseline,
                       {"twin_hri": {"human": {"force_max_N": {"mean": 36.0}}}})
    assert changed == {"simulate_hri_training", "simulate_hri_validation",
                       "handover_sensitivity_hri", "deviations_hri"} | ALWAYS


@pytest.mark.slow
def test_task_metric_threshold_reruns_only_the_task_metrics(work, baseline):
    changed = _changed(work, baseline, {"twin_hri": {"task_threshold_frac": 0.03}})
    # the hand-over sensitivity and the deviations table compute the same task metrics on
    # their own trials
    assert changed == {"task_metrics_hri", "handover_sensitivity_hri", "deviations_hri"} | ALWAYS
