"""Tests of ``hapsal.plan.study`` (src/hapsal/plan/study.py), by behaviour."""

from __future__ import annotations

from pathlib import Path

import pytest

from hapsal.config import load_workflow_config, validate_config
from hapsal.plan.sheet import load_subject_sheet
from hapsal.plan.study import (
    build_plan,
    forward_chunks,
    forward_runs,
    rate_key,
    rate_runs,
    run_files,
    split_dirs,
)

ROOT = Path(__file__).resolve().parents[2]
HEADER = "subject\tstudy\texperiment\tsource\tseed\tpath\n"


def tiny_config() -> dict:
    """The shipped config with the tiny overrides (2 pHHI trials: T01 = Sc4, T02 = Sc5)."""
    return validate_config(load_workflow_config(ROOT / "config/config.yaml",
                                                (ROOT / "config/test/config.yaml",)))


def plan_of(tmp_path, rows, config=None):
    path = tmp_path / "subjects.tsv"
    path.write_text(HEADER + "".join(r + "\n" for r in rows))
    cfg = config or tiny_config()
    cfg["subjects"] = str(path)
    return build_plan(cfg, load_subject_sheet(path))


TWO_DYADS = ["S01\thhi\tmain\tsimulated\t1001\t", "S02\thhi\tmain\tsimulated\t1002\t"]
PHRI = ["RT01\thri\ttraining\tsimulated\t2001\t", "RV01\thri\tvalidation\tsimulated\t3001\t"]


def test_run_files_and_rate_keys():
    assert run_files("r/WPB_rf", ["mdi.csv"]) == [
        "r/WPB_rf/predictions.parquet", "r/WPB_rf/metrics.json", "r/WPB_rf/confusion.csv",
        "r/WPB_rf/mdi.csv", "r/WPB_rf/predictions.parquet.prov.json",
        "r/WPB_rf/metrics.json.prov.json", "r/WPB_rf/confusion.csv.prov.json"]
    assert (rate_key(25), rate_key(12.5), rate_key("50")) == ("25", "12.5", "50")


def test_forward_sizes_are_cut_in_chunks():
    assert forward_chunks(5, 2) == [[1, 2], [3, 4], [5]]
    assert forward_chunks(3, 6) == [[1, 2, 3]]
    assert forward_chunks(2, 1) == [[1], [2]]
    # the size of all WPB features is the WPB forest itself: no job fits it
    assert forward_chunks(5, 2, n_wpb=5) == [[1, 2], [3, 4]]
    assert forward_chunks(6, 3, n_wpb=3) == [[1, 2, 4], [5, 6]]


def test_forward_selection_of_every_wpb_feature_reuses_the_wpb_forest():
    assert forward_runs(3, n_wpb=3) == {1: "results/hhi/forward/1", 2: "results/hhi/forward/2",
                                        3: "results/hhi/classification/WPB_rf"}
    assert forward_runs(2, n_wpb=30) == {1: "results/hhi/forward/1", 2: "results/hhi/forward/2"}


def test_the_default_rate_reuses_the_classification_forest():
    assert rate_runs([25, 50], "25") == {"25": "results/hhi/classification/WPB_rf",
                                         "50": "results/hhi/rates/50/WPB_rf"}


def test_a_split_repeating_the_default_split_reads_the_classification_forests():
    splits = {"001": ["T03", "T01"], "002": ["T02", "T04"]}
    dirs = split_dirs(splits, ["FSB", "WPB"], ["T01", "T03"])
    assert dirs == {("001", "FSB"): "results/hhi/classification/FSB_rf",
                    ("001", "WPB"): "results/hhi/classification/WPB_rf",
                    ("002", "FSB"): "results/hhi/splits/002/FSB_rf",
                    ("002", "WPB"): "results/hhi/splits/002/WPB_rf"}
    # every k-th trial of the dataset's ids: the dataset decides, so nothing is mapped
    assert set(split_dirs(splits, ["WPB"], 2).values()) == {
        "results/hhi/splits/001/WPB_rf", "results/hhi/splits/002/WPB_rf"}


def test_two_dyads_give_exactly_these_chapter2_runs(tmp_path):
    plan = plan_of(tmp_path, TWO_DYADS)
    assert plan.hhi_scenario == {"T01": "Sc4", "T02": "Sc5"}
    assert plan.hhi_trials == ["T01", "T02"] and plan.hhi_raw_subjects == ["S01", "S02"]
    assert plan.hhi_trial_args() == "T01:Sc4 T02:Sc5"
    assert plan.seed_of("S02") == 1002
    assert plan.forward_chunks == [[1, 2, 3]]
    sets = ["FSB", "FPB", "TSB", "TPB", "WSB", "WPB"]
    assert plan.hhi_runs == (
        {f"{s}_rf": f"results/hhi/classification/{s}_rf" for s in sets}
        | {"WPB_svm": "results/hhi/classification/WPB_svm",
           "WPB_mlp": "results/hhi/classification/WPB_mlp",
           "L1O_S01": "results/hhi/loso/S01", "L1O_S02": "results/hhi/loso/S02",
           "forward_1": "results/hhi/forward/1", "forward_2": "results/hhi/forward/2",
           "forward_3": "results/hhi/forward/3"})
    # 2 trials, 1 test trial each: the only two admissible splits, each drawn once
    assert sorted(plan.hhi_splits.values()) == [["T01"], ["T02"]]
    assert sorted(plan.hhi_splits) == ["001", "002"]
    assert len(plan.split_runs) == 12  # 2 splits x 6 feature sets
    # the tiny default split is T02: that draw is the classification table's forests
    repeat = next(k for k, t in plan.hhi_splits.items() if t == ["T02"])
    assert {plan.split_dirs[k, s] for k, s in plan.split_runs if k == repeat} == {
        f"results/hhi/classification/{s}_rf" for s in sets}
    assert {plan.split_dirs[k, s] for k, s in plan.split_runs if k != repeat} == {
        f"results/hhi/splits/{k}/{s}_rf" for k in plan.hhi_splits if k != repeat
        for s in sets}
    assert plan.hhi_rate_key == "25"
    assert plan.rate_runs == {"25": "results/hhi/classification/WPB_rf",
                              "50": "results/hhi/rates/50/WPB_rf"}
    assert plan.ablation_dirs == [
        "results/hhi/classification/FPB_rf", "results/hhi/ablation_truth/FPB_rf",
        "results/hhi/classification/WPB_rf", "results/hhi/ablation_truth/WPB_rf"]
    assert plan.fig25_subject == "S01" and plan.fig25_trials == ["T01", "T02"]
    assert plan.study_files("results/{study}/torque/{subject}/{trial}.parquet", "hhi") == [
        "results/hhi/torque/S01/T01.parquet", "results/hhi/torque/S01/T02.parquet",
        "results/hhi/torque/S02/T01.parquet", "results/hhi/torque/S02/T02.parquet"]
    assert plan.hri_train_subjects == [] and plan.hri_online_trials() == []


def test_recorded_dyads_have_no_ablation(tmp_path):
    folder = tmp_path / "R1"
    folder.mkdir()
    for t in ("T01", "T02"):
        (folder / f"{t}.parquet").write_text("x")
    plan = plan_of(tmp_path, [f"R1\thhi\tmain\trecorded\t\t{folder}"])
    assert plan.ablation_sets == [] and plan.ablation_dirs == []
    assert plan.truth_subjects["hhi"] == []
    assert plan.raw_trial("hhi", "R1", "T02") == str(folder / "T02.parquet")


def test_phri_plans_name_trials_and_the_online_trials(tmp_path):
    plan = plan_of(tmp_path, PHRI)
    # the tiny training order: 8 trials T01..T08
    assert plan.hri_train_trials == [f"T{i:02d}" for i in range(1, 9)]
    # 9 paper trials (3 scenarios x C1-C3 once) then C3_oracle, ours (3 x 2 repetitions)
    assert plan.hri_valid_trials == [f"V{i:02d}" for i in range(1, 16)]
    assert [c for _, _, c in plan.hri_valid_plan].count("C3") == 3
    online = plan.hri_online_trials()
    assert len(online) == 3 + 6 and online[0] == "results/hri/validation/RV01/V03.parquet"
    assert plan.hri_fig39_trials() == [f"results/hri/validation/RV01/{t}.parquet"
                                       for t in ("V03", "V06", "V09")]
    assert plan.hri_fig39_truth() == [f"results/hri/validation/RV01/{t}.truth.csv"
                                      for t in ("V03", "V06", "V09")]
    assert plan.handover_sensitivity_subjects() == ["RV01"]
    assert plan.statistics_hri_tables == ["anova", "tukey", "rm_anova", "anova_oracle",
                                          "tukey_oracle"]
    assert plan.study_subjects == {"hhi": [], "hri": ["RT01"]}


def test_stage_folders_stand_for_their_files_and_recorded_files_for_themselves(tmp_path):
    """Plan.stage_dirs: the folders one job writes as a whole (the twins' raw and
    validation trials, every subject's torque and segment tables); stage_inputs replaces
    a file inside one by its folder, once and in order, and keeps every other file."""
    folder = tmp_path / "R1"
    folder.mkdir()
    for t in ("T01", "T02"):
        (folder / f"{t}.parquet").write_text("x")
    plan = plan_of(tmp_path, TWO_DYADS[:1] + PHRI + [f"R1\thhi\tmain\trecorded\t\t{folder}"])
    assert plan.stage_dirs == {
        "raw/hhi/S01", "raw/hri/RT01", "results/hri/validation/RV01",
        "results/hhi/torque/S01", "results/hhi/segments/S01",
        "results/hhi/torque/R1", "results/hhi/segments/R1",  # recorded: results only
        "results/hri/torque/RT01", "results/hri/segments/RT01",
        "results/hri/torque/RV01"}  # validation trials have torque, no segments
    recorded = [plan.raw_trial("hhi", "R1", t) for t in ("T01", "T02")]
    files = [plan.raw_trial("hhi", "S01", t) for t in ("T01", "T02")] + recorded
    assert plan.stage_inputs(files) == ["raw/hhi/S01", *recorded]
    assert plan.stage_inputs(plan.study_files(
        "results/{study}/segments/{subject}/{trial}.csv", "hhi") + ["x/y.csv"]) == [
        "results/hhi/segments/S01", "results/hhi/segments/R1", "x/y.csv"]
    # a file beside (not inside) a subject's folder is its own input
    assert plan.stage_inputs(["results/hhi/segments/matched_sequences.csv"]) == [
        "results/hhi/segments/matched_sequences.csv"]
    assert plan.stage_inputs([]) == []


@pytest.mark.parametrize("k", [0])
def test_no_repeated_splits_when_k_is_zero(tmp_path, k):
    cfg = tiny_config()
    cfg["classification"]["hhi"]["repeated_splits"]["k"] = k
    assert plan_of(tmp_path, TWO_DYADS, cfg).hhi_splits == {}


def test_plan_lookups_answer_as_the_sheet_functions_do(tmp_path):
    """The dict-backed look-ups (built once for speed) give sheet.subjects/raw_trial's
    answers, a recorded subject still goes through the folder search, and a returned
    subject list is a copy (extending it does not change the next answer)."""
    from hapsal.plan import sheet as sh

    rec = tmp_path / "rec"
    rec.mkdir()
    (rec / "T01.csv").write_text("t\n0\n")
    plan = plan_of(tmp_path, [*TWO_DYADS, f"S03\thhi\tmain\trecorded\t\t{rec}", *PHRI])
    for args in [("hhi",), ("hhi", "main", "simulated"), ("hri", "validation"), ("hri",)]:
        assert plan.subjects(*args) == sh.subjects(plan.sheet, *args)
    assert plan.subjects("hhi", source="recorded") == ["S03"]
    plan.subjects("hhi").append("X")
    assert plan.subjects("hhi") == ["S01", "S02", "S03"]
    assert plan.raw_trial("hhi", "S02", "T02") == "raw/hhi/S02/T02.parquet"
    assert plan.raw_trial("hhi", "S03", "T01") == str(rec / "T01.csv")
    with pytest.raises(ValueError, match="subject S03: no file T02"):
        plan.raw_trial("hhi", "S03", "T02")
    assert plan.validation_trial("RV01", "T03") == "results/hri/validation/RV01/T03.parquet"
    assert plan.seed_of("S01") == 1001


@pytest.mark.parametrize(("rate_hz", "expected"), [
    (25, {"25": "results/hri/classification/WPB_rf", "125": "results/hri/rates/125/WPB_rf"}),
    (None, {"125": "results/hri/classification/WPB_rf"}),   # trained at the control rate
    (125, {"125": "results/hri/classification/WPB_rf"}),
])
def test_the_phri_rate_table_pairs_the_forest_with_the_control_rate(tmp_path, rate_hz,
                                                                    expected):
    cfg = tiny_config()
    cfg["classification"]["hri"]["rate_hz"] = rate_hz
    assert plan_of(tmp_path, PHRI, cfg).hri_rate_runs == expected
